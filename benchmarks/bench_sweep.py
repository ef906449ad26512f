"""Sweep throughput: paper-scale missions per minute on local worker processes and on a Dask
LocalCluster with as many workers.

Runs the same small sweep (``--maps`` maps x the three methods, one failure, 2 robots) once on
``--workers`` local processes and once on a ``LocalCluster`` of ``--workers`` single-threaded
worker processes (loopback), and prints the missions per minute of each and their ratio.

Run: ``python benchmarks/bench_sweep.py [--maps 2] [--workers 2]`` (needs the cluster extra).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from epiplan.missions.grid import Sweep
from epiplan.missions.runner import run_sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=1000, help="root seed (not a result seed)")
    args = parser.parse_args()
    sweep = Sweep(maps=args.maps, seed=args.seed, failures=(1,))
    count = len(sweep.missions())
    rates = {}
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        run_sweep(sweep, Path(folder) / "local", workers=args.workers)
        rates["local processes"] = count / (time.perf_counter() - started) * 60
        from distributed import LocalCluster

        with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=None) as cluster:
            started = time.perf_counter()
            run_sweep(sweep, Path(folder) / "dask", scheduler=cluster.scheduler_address)
            rates["Dask LocalCluster"] = count / (time.perf_counter() - started) * 60
    print(f"{count} missions ({args.maps} maps x 3 methods, 1 failure, 2 robots), "
          f"{args.workers} workers")
    for name, rate in rates.items():
        print(f"{name:<18} {rate:6.2f} missions/min")
    print(f"Dask / local: {rates['Dask LocalCluster'] / rates['local processes']:.2f}")


if __name__ == "__main__":
    main()
