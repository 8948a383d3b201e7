"""Wall time of one Monte Carlo sweep run two ways on the same machine (not a test):

1. the plain CLI, `vtol-sim sweep` (one process, rayon over every core);
2. `vtol.sweep(..., client=, shards=)` on a `dask.distributed.LocalCluster` of worker
   processes (one thread each), one task per shard, merged by the Rust merge.

Both use the same scenario, sample count and seed, so their `samples.csv` must be
byte-identical; the script checks that and exits 1 when they differ.

    python crates/python/bench/bench_dask_sweep.py --vtol-sim target/release/vtol-sim \
        [--scenario scenarios/paper_formation.toml] [--samples 64] [--shards 4] [--workers 2]

Needs the extension built (`pip install ./crates/python`), `dask[distributed]`, and a
`vtol-sim` binary (`cargo build --release -p vtol-sim`). Build both in the same profile
for a like-for-like comparison.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import vtol


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--vtol-sim", required=True, help="path of the vtol-sim binary")
    ap.add_argument("--scenario", default="scenarios/paper_formation.toml")
    ap.add_argument("--samples", type=int, default=64)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--shards", type=int, default=4)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        cli_out = Path(tmp) / "cli"
        dask_out = Path(tmp) / "dask"
        t0 = time.perf_counter()
        subprocess.run(
            [args.vtol_sim, "sweep", args.scenario, "--samples", str(args.samples),
             "--seed", str(args.seed), "--out", str(cli_out), "--quiet"],
            check=True,
        )
        t_cli = time.perf_counter() - t0

        with LocalCluster(n_workers=args.workers, threads_per_worker=1,
                          processes=True) as cluster, Client(cluster) as client:
            t0 = time.perf_counter()
            vtol.sweep(args.scenario, samples=args.samples, seed=args.seed,
                       out_dir=str(dask_out), client=client, shards=args.shards, threads=1)
            t_dask = time.perf_counter() - t0

        same = (cli_out / "samples.csv").read_bytes() == (dask_out / "samples.csv").read_bytes()

    print(f"{args.samples} samples, seed {args.seed}, {args.scenario}")
    print(f"  CLI sweep (one process, all cores):                {t_cli:7.2f} s")
    print(f"  Dask LocalCluster ({args.workers} workers x 1 thread, {args.shards} shards): "
          f"{t_dask:7.2f} s")
    print(f"  samples.csv byte-identical: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
