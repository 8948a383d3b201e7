"""vtol: full-state tracking and formation control of under-actuated VTOL UAVs.

Python bindings of the Rust crates of vtol, after Peng, Guo & Geng, "Full State Tracking
and Formation Control for Under-Actuated VTOL UAVs", IEEE Access 7 (2019). Equation
numbers in the docstrings are the paper's.

Conventions (see :mod:`vtol.frames` for conversions from z-up/FLU simulators):
inertial z axis **down**, gravity ``+g e3``, body axes FRD, thrust along ``-R e3``,
``R`` maps body -> inertial, ``omega`` and ``tau`` in the body frame, SI units.

A vehicle state is the tuple ``(position, velocity, attitude, angular_velocity)``:
3-vector, 3-vector, 3x3 rotation matrix, 3-vector (numpy arrays or sequences).

Bad input raises ``ValueError`` with the Rust message (non-finite values included);
a simulation that fails on valid input raises ``RuntimeError``; file errors ``OSError``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Dict, Optional, Sequence, Tuple, Union

from . import frames
from ._vtol import (
    ROTATION_TOLERANCE,
    ControlOutput,
    Controller,
    Formation,
    Gains,
    TrackingReference,
    VehicleParams,
    angle,
    exp,
    from_euler,
    geodesic,
    hat,
    log,
    step,
    step_closed_loop,
    to_euler,
    vee,
)
from . import _vtol

__all__ = [
    "ROTATION_TOLERANCE",
    "ControlOutput",
    "Controller",
    "Formation",
    "Gains",
    "TrackingReference",
    "VehicleParams",
    "angle",
    "exp",
    "from_euler",
    "frames",
    "geodesic",
    "hat",
    "log",
    "merge",
    "run_scenario",
    "step",
    "step_closed_loop",
    "sweep",
    "to_euler",
    "vee",
    "ScenarioRun",
]

Scenario = Union[str, "os.PathLike[str]"]


def scenario_text(scenario: Scenario) -> str:
    """The TOML text of ``scenario``: a path to a ``.toml`` file, or the TOML text itself.

    A ``str`` is read as a path when it names an existing file, otherwise as TOML."""
    if isinstance(scenario, os.PathLike):
        return Path(scenario).read_text(encoding="utf-8")
    if isinstance(scenario, str) and "\n" not in scenario and Path(scenario).is_file():
        return Path(scenario).read_text(encoding="utf-8")
    if isinstance(scenario, str):
        return scenario
    raise TypeError(f"scenario: expected a path or TOML text, got {type(scenario).__name__}")


class ScenarioRun:
    """A finished run: ``log`` (a pandas DataFrame when pandas is installed and
    ``dataframe`` was not False, else a dict of numpy arrays named as the columns of
    log.csv, one row per agent per log instant), ``columns`` (always the dict) and
    ``summary`` (the dict of summary.json)."""

    def __init__(self, columns: Dict[str, Any], summary: Dict[str, Any], log: Any):
        self.columns = columns
        self.summary = summary
        self.log = log

    def __iter__(self):
        return iter((self.log, self.summary))

    def __repr__(self) -> str:
        return f"ScenarioRun(scenario={self.summary.get('scenario')!r}, rows={len(self.columns['t_s'])})"


_CSV_ORDER = (
    "t_s agent p_x_m p_y_m p_z_m v_x_m_s v_y_m_s v_z_m_s phi_rad theta_rad psi_rad "
    "omega_x_rad_s omega_y_rad_s omega_z_rad_s f_n tau_x_n_m tau_y_n_m tau_z_n_m "
    "e_p_x_m e_p_y_m e_p_z_m e_p_norm_m e_att_deg e_v_x_m_s e_v_y_m_s e_v_z_m_s "
    "e_omega_x_rad_s e_omega_y_rad_s e_omega_z_rad_s e_omega_norm_rad_s heading_fallback "
    "q_w q_x q_y q_z rc_q_w rc_q_x rc_q_y rc_q_z e_e_x e_e_y e_e_z lyap_v_p lyap_v_r "
    "f_margin_21_n heading_ref heading_switches"
).split()


def run_scenario(
    scenario: Scenario,
    *,
    out_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
    dataframe: Optional[bool] = None,
) -> ScenarioRun:
    """Runs a scenario (path or TOML text), as ``vtol-sim run`` does (Algorithm 1 over
    the scenario's horizon, Section V). With ``out_dir`` also writes scenario.toml,
    log.csv, summary.json and the figures there. ``log, summary = run_scenario(...)``
    unpacks. ``dataframe``: None (a DataFrame if pandas imports), True (require pandas)
    or False (dict of arrays)."""
    text = scenario_text(scenario)
    columns, summary_json = _vtol.run_scenario_text(
        text, None if out_dir is None else os.fspath(out_dir)
    )
    columns = {name: columns[name] for name in _CSV_ORDER}
    log: Any = columns
    if dataframe is not False:
        try:
            import pandas as pd
        except ImportError:
            if dataframe:
                raise
        else:
            log = pd.DataFrame(columns, copy=False)
    return ScenarioRun(columns, json.loads(summary_json), log)


def _shard_dir(root: Path, k: int, n: int) -> Path:
    return root / f"shard-{k}-of-{n}"


def _run_shard(text: str, samples: int, seed: int, k: int, n: int, out: str,
               threads: Optional[int]) -> Tuple[int, str]:
    """One shard, in one Python call (the GIL is released while Rust runs it)."""
    _vtol.sweep_shard(text, samples, seed, out, (k, n), threads)
    return k, out


def sweep(
    scenario: Scenario,
    *,
    samples: int,
    seed: int,
    out_dir: Union[str, "os.PathLike[str]"],
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
    client: Any = None,
    shards: Optional[int] = None,
    work_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
    progress: Any = None,
) -> Dict[str, Any]:
    """A Monte Carlo sweep of ``samples`` samples with ``seed`` around ``scenario``
    (ranges from its ``[sweep]`` table), written to ``out_dir`` exactly as
    ``vtol-sim sweep`` writes it (samples.csv, sweep.json, scenario.toml, figures).
    Returns the summary (sweep.json) as a dict.

    * ``shard=(k, n)``: run only shard k of n (1-based) into ``out_dir``, as
      ``vtol-sim sweep --shard k/n``; one Python call, the GIL released throughout.
    * ``client=`` a ``dask.distributed.Client`` with ``shards=n``: submits one task per
      shard (each runs its shard in Rust, writing to ``work_dir``/shard-k-of-n; the
      default ``work_dir`` is ``out_dir``/shards, which must be visible to the workers
      and this process: a shared file system or one machine), calls
      ``progress(done, n)`` as shards complete, and merges them into ``out_dir`` with
      vtol-sim's merge (byte-identical to the unsharded sweep). Dask retries a shard
      whose worker is lost (``retries=2``); a shard that still fails is named in the
      error, and the merge refuses an incomplete set naming the missing shards.
    * ``threads``: worker threads per shard (default: one per core).
    """
    text = scenario_text(scenario)
    out = Path(out_dir)
    if client is None:
        if shards is not None:
            raise ValueError("shards= needs client= (a dask.distributed.Client)")
        return json.loads(
            _vtol.sweep_shard(text, samples, seed, os.fspath(out), shard, threads)
        )
    if shard is not None:
        raise ValueError("shard= and client= exclude each other: give shards= instead")
    if shards is None or shards < 1:
        raise ValueError(f"shards: expected a shard count >= 1 with client=, got {shards}")
    if shards > samples:
        raise ValueError(f"shards: {shards} shards for {samples} samples")
    from dask.distributed import as_completed

    root = Path(work_dir) if work_dir is not None else out / "shards"
    root.mkdir(parents=True, exist_ok=True)
    futures = {
        client.submit(
            _run_shard, text, samples, seed, k, shards,
            os.fspath(_shard_dir(root, k, shards)), threads,
            key=f"vtol-sweep-{seed}-{samples}-{k}-of-{shards}-{os.getpid()}-{id(root)}",
            retries=2, pure=False,
        ): k
        for k in range(1, shards + 1)
    }
    failed = {}
    done = 0
    for fut in as_completed(futures):
        k = futures[fut]
        try:
            fut.result()
        except Exception as e:  # noqa: BLE001 - reported below with the shard named
            failed[k] = e
        done += 1
        if progress is not None:
            progress(done, shards)
    if failed:
        names = ", ".join(f"{k}/{shards}" for k in sorted(failed))
        first = failed[min(failed)]
        raise RuntimeError(f"sweep: shard(s) {names} failed: {first}") from first
    dirs = [_shard_dir(root, k, shards) for k in range(1, shards + 1)]
    missing = [f"{k}/{shards}" for k, d in enumerate(dirs, 1) if not (d / "sweep.json").is_file()]
    if missing:
        raise ValueError(f"merge: missing shard(s) {', '.join(missing)} (no sweep.json under {root})")
    return merge(dirs, out)


def merge(dirs: Sequence[Union[str, "os.PathLike[str]"]],
          out_dir: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """Merges shard folders into ``out_dir`` as ``vtol-sim merge`` does; ValueError for an
    incomplete or inconsistent set (naming the missing shards). Returns the summary."""
    return json.loads(_vtol.merge([os.fspath(d) for d in dirs], os.fspath(out_dir)))
