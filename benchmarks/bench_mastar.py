"""mA* problem files against the compiled JSON encodings of the same domains: time to load,
time to search (breadth-first), plan length and the number of actions loaded, medians of a
few runs in this process.

Run: ``python benchmarks/bench_mastar.py [--runs N]`` from the repository root.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from del_core import load_actions, load_model
from del_core.mastar import load_problem
from del_core.planning import plan

PLANNING = Path(__file__).resolve().parents[1] / "examples" / "planning"
DOMAINS = ("coin_in_the_box", "grapevine_3", "selective_communication", "grapevine_5")


def _timed(function):
    started = time.perf_counter()
    result = function()
    return result, time.perf_counter() - started


def measure(domain: str, runs: int) -> list[tuple[str, float, float, int, int]]:
    """(encoding, median load seconds, median search seconds, plan length, actions)."""
    folder = PLANNING / domain
    goal = str(load_problem(folder / "problem.txt").goal)
    loaders = {
        "mA*": lambda: (lambda p: (p.initial, p.actions))(load_problem(folder / "problem.txt")),
        "compiled": lambda: (load_model(folder / "initial.json"),
                             load_actions(folder / "actions.json")),
    }
    rows = []
    for encoding, load in loaders.items():
        loads, searches = [], []
        for _ in range(runs):
            (initial, actions), seconds = _timed(load)
            loads.append(seconds)
            found, seconds = _timed(lambda: plan(initial, actions, goal))  # noqa: B023
            searches.append(seconds)
        rows.append((encoding, statistics.median(loads), statistics.median(searches),
                     len(found), len(actions)))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    print(f"{'domain':<24} {'encoding':<9} {'load s':>8} {'search s':>9} {'length':>6} "
          f"{'actions':>7}")
    for domain in DOMAINS:
        for encoding, load, search, length, count in measure(domain, args.runs):
            print(f"{domain:<24} {encoding:<9} {load:>8.3f} {search:>9.3f} {length:>6} "
                  f"{count:>7}")


if __name__ == "__main__":
    main()
