"""Parity with the Rust CLI on the paper's Section V-A (set point) and V-B (formation)
runs: the Python package calls the same library, so the numbers must be identical (bit
for bit: the same code on the same machine; IEEE arithmetic without fast-math does not
depend on the optimisation level)."""

from __future__ import annotations

import csv
import json
import subprocess

import numpy as np
import pytest

import vtol

RUNS = ["paper_set_point", "paper_formation"]  # Section V-A, Section V-B


def cli_run(vtol_sim, scenario, out):
    subprocess.run([str(vtol_sim), "run", str(scenario), "--out", str(out), "-q"], check=True)
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "log.csv", newline="") as f:
        rows = list(csv.reader(f))
    return summary, rows


def strip_wall(summary):
    """The summary without its wall-clock time (the only field that is not a result)."""
    s = dict(summary)
    removed = s.pop("wall_time_s", None)
    return s, removed


@pytest.mark.parametrize("name", RUNS)
def test_run_scenario_matches_cli(vtol_sim, scenario_file, tmp_path, name):
    path = scenario_file(name)
    cli_summary, rows = cli_run(vtol_sim, path, tmp_path / "cli")
    run = vtol.run_scenario(path, out_dir=tmp_path / "py", dataframe=False)

    a, wall_a = strip_wall(cli_summary)
    b, wall_b = strip_wall(run.summary)
    assert wall_a is not None and wall_b is not None, "summary.json lost its wall_time_s"
    assert a == b
    # The files the package writes are the CLI's, byte for byte.
    assert (tmp_path / "py" / "log.csv").read_bytes() == (tmp_path / "cli" / "log.csv").read_bytes()

    header, body = rows[0], rows[1:]
    assert list(run.columns) == header
    cols = run.columns
    assert len(cols["t_s"]) == len(body) > 0
    for j, name_j in enumerate(header):
        got = cols[name_j]
        if name_j == "heading_fallback":
            want = np.array([r[j] in ("1", "true") for r in body])
            np.testing.assert_array_equal(got, want)
        else:
            want = np.array([float(r[j]) for r in body])
            # log.csv prints shortest round-trip decimals, so parsing gives the same f64.
            np.testing.assert_array_equal(got, want, err_msg=name_j)


@pytest.mark.parametrize("name", RUNS)
def test_summary_agrees_with_cli_table(vtol_sim, scenario_file, tmp_path, name):
    """The final errors of every follower, as the CLI's summary.json reports them, are
    what the Python log ends with (the summary is computed from that log)."""
    path = scenario_file(name)
    summary, _ = cli_run(vtol_sim, path, tmp_path / "cli")
    run = vtol.run_scenario(path, dataframe=False)
    cols = run.columns
    last = cols["t_s"] == cols["t_s"][-1]
    for f in summary["followers"]:
        row = np.flatnonzero(last & (cols["agent"] == f["id"]))
        assert row.size == 1
        assert cols["e_p_norm_m"][row[0]] == f["final_position_error_m"]
        assert cols["e_att_deg"][row[0]] == f["final_attitude_error_deg"]


def test_dataframe_when_pandas_installed(scenario_file):
    pd = pytest.importorskip("pandas")
    run = vtol.run_scenario(scenario_file("paper_set_point"))
    assert isinstance(run.log, pd.DataFrame)
    assert list(run.log.columns) == list(run.columns)
    np.testing.assert_array_equal(run.log["p_x_m"].to_numpy(), run.columns["p_x_m"])


def test_formation_steps_match_the_run(scenario_file):
    """Stepping a Formation from Python gives the states the run logged."""
    path = scenario_file("paper_formation")
    run = vtol.run_scenario(path, dataframe=False)
    cols = run.columns
    f = vtol.Formation.from_file(path)
    agents = f.followers + 1
    t_log = np.unique(cols["t_s"])
    k = 3  # the third log instant after t = 0
    steps = round(t_log[k] / f.step_s)
    f.step(steps=steps)
    assert f.time == pytest.approx(t_log[k], abs=1e-12)
    rows = np.flatnonzero(cols["t_s"] == t_log[k])
    assert rows.size == agents
    p = f.positions()
    assert p.shape == (agents, 3)
    for a in range(agents):
        r = rows[cols["agent"][rows] == a][0]
        np.testing.assert_array_equal(p[a], [cols["p_x_m"][r], cols["p_y_m"][r], cols["p_z_m"][r]])
        np.testing.assert_array_equal(
            vtol.to_euler(f.attitudes()[a]), [cols["phi_rad"][r], cols["theta_rad"][r], cols["psi_rad"][r]]
        )
    outs = f.outputs()
    assert outs["thrust"].shape == (agents - 1,)
    assert outs["torque"].shape == (agents - 1, 3)
    assert np.all(np.isfinite(outs["thrust"]))


def test_diagnostics_columns(scenario_file):
    """The law's diagnostics columns of log.csv: the leader's documented values
    (docs/log-format.md) and, for the followers, e_E (17) recomputed from the logged R_c
    and attitude quaternions by an independent route, e_E = v / (2w) for q_E = q_c* q."""
    run = vtol.run_scenario(scenario_file("paper_formation"), dataframe=False)
    c = run.columns
    lead = c["agent"] == 0
    for a, b in zip("wxyz", "wxyz"):
        np.testing.assert_array_equal(c[f"rc_q_{a}"][lead], c[f"q_{b}"][lead])
    for name in ("e_e_x", "e_e_y", "e_e_z", "lyap_v_p", "lyap_v_r", "heading_ref", "heading_switches"):
        assert np.all(c[name][lead] == 0), name
    assert c["heading_ref"].dtype.kind == "u" and c["heading_switches"].dtype.kind == "u"
    fol = ~lead
    assert fol.sum() == 3 * lead.sum()
    qc = np.stack([c[f"rc_q_{k}"][fol] for k in "wxyz"], axis=1)
    q = np.stack([c[f"q_{k}"][fol] for k in "wxyz"], axis=1)
    # q_E = conj(q_c) * q (Hamilton product).
    w1, v1 = qc[:, 0], -qc[:, 1:]
    w2, v2 = q[:, 0], q[:, 1:]
    w = w1 * w2 - np.sum(v1 * v2, axis=1)
    v = w1[:, None] * v2 + w2[:, None] * v1 + np.cross(v1, v2)
    e_e = np.stack([c[f"e_e_{k}"][fol] for k in "xyz"], axis=1)
    # Unit quaternions with a few ulps of conversion error and w near 1: 1e-12 is wide.
    assert np.all(w > 0.1)
    np.testing.assert_allclose(e_e, v / (2 * w[:, None]), rtol=0, atol=1e-12)
    assert np.all(c["lyap_v_p"][fol] >= 0) and np.all(c["lyap_v_r"][fol] >= 0)
