"""The epistemic planner (``del_core.planning``) on the standard domains: plan length, nodes
expanded, states, wall time and peak memory, by search.

Each case runs in a fresh process (so its peak resident memory is its own: the interpreter,
numpy and scipy included) with a time limit; a case over the limit is reported as such.

* Grapevine with 3, 4, 5 and 6 agents, deep's ``pl_5`` goal (B_a sb, B_b sc, B_c sa, not B_a
  sc, not B_c sb: 5 actions in the literature for 3, 4 and 5 agents);
* Coin in the Box, ``pl_5`` (C_{a,b,c} tail) and ``pl_7``;
* Selective Communication, ``pl_5`` and ``pl_8``;

each with breadth-first search (shortest plans), A* and greedy best-first (both with the
goal-count heuristic).

Run: ``python benchmarks/bench_planning.py [--limit SECONDS] [CASE ...]`` where a case is
``grapevine:5:pl_5``, ``coin_in_the_box:pl_5``, ... (default: all of the above; limit 300 s).

``--heuristics`` compares the heuristics instead, in this process: A* and greedy search with
``goal-count`` and ``planning-graph`` on Coin in the Box ``pl_7``, Grapevine 3, 4, 5 ``pl_5``
and Selective Communication ``pl_5`` (or the cases given), the median search time of
``--runs`` runs (3; the planning graph's construction included), states expanded, plan length.
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time

SEARCHES = ("bfs", "astar", "greedy")
CASES = [
    *(f"grapevine:{n}:pl_5" for n in (3, 4, 5, 6)),
    "coin_in_the_box:pl_5", "coin_in_the_box:pl_7",
    "selective_communication:pl_5", "selective_communication:pl_8",
]

_CHILD = """
import json, resource, sys, time
from del_core.examples.planning_domains import PROBLEMS
from del_core.planning import search
domain, *arguments = sys.argv[1].split(":")
arguments = [int(a) if a.isdigit() else a for a in arguments]
problem = PROBLEMS[domain](*arguments)
started = time.perf_counter()
result = search(problem.initial, problem.actions, problem.goal, search=sys.argv[2])
seconds = time.perf_counter() - started
assert result.plan is None or result.plan.replay(problem.initial).check(problem.goal)
print(json.dumps({"length": len(result.plan) if result.plan else None,
                  "stated": problem.plan_length, "status": result.status.value,
                  "statistics": result.statistics.to_dict(), "seconds": seconds,
                  "actions": len(problem.actions), "worlds": problem.initial.n_worlds,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def run(case: str, search: str, limit: float) -> dict[str, object] | None:
    """One case in a fresh process: its figures, or None when over the time limit."""
    try:
        done = subprocess.run([sys.executable, "-c", _CHILD, case, search],
                              capture_output=True, text=True, timeout=limit, check=True)
    except subprocess.TimeoutExpired:
        return None
    return json.loads(done.stdout)


HEURISTIC_CASES = ["coin_in_the_box:pl_7", *(f"grapevine:{n}:pl_5" for n in (3, 4, 5)),
                   "selective_communication:pl_5"]


def compare_heuristics(cases: list[str], runs: int) -> None:
    """A* and greedy with each heuristic on each case, in this process: median seconds."""
    from del_core.examples.planning_domains import PROBLEMS
    from del_core.planning import search

    print(f"{'case':30} {'search':7} {'heuristic':15} {'length':>6} {'expanded':>9} "
          f"{'generated':>9} {'median s':>9}")
    for case in cases:
        domain, *arguments = case.split(":")
        problem = PROBLEMS[domain](*(int(a) if a.isdigit() else a for a in arguments))
        for name in ("astar", "greedy"):
            for heuristic in ("goal-count", "planning-graph"):
                seconds = []
                for _ in range(runs):
                    started = time.perf_counter()
                    result = search(problem.initial, problem.actions, problem.goal,
                                    search=name, heuristic=heuristic)
                    seconds.append(time.perf_counter() - started)
                assert result.plan.replay(problem.initial).check(problem.goal)
                figures = result.statistics
                print(f"{case:30} {name:7} {heuristic:15} {len(result.plan):>6} "
                      f"{figures.expanded:>9,} {figures.generated:>9,} "
                      f"{statistics.median(seconds):>9.3f}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cases", nargs="*")
    parser.add_argument("--limit", type=float, default=300.0)
    parser.add_argument("--searches", nargs="+", default=list(SEARCHES))
    parser.add_argument("--heuristics", action="store_true",
                        help="compare the heuristics with A* and greedy search, in-process")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    if args.heuristics:
        compare_heuristics(args.cases or HEURISTIC_CASES, args.runs)
        return
    args.cases = args.cases or CASES
    print(f"{'case':30} {'search':7} {'length':>6} {'stated':>6} {'expanded':>9} "
          f"{'states':>8} {'seconds':>9} {'peak MB':>8}")
    for case in args.cases:
        for search in args.searches:
            figures = run(case, search, args.limit)
            if figures is None:
                print(f"{case:30} {search:7} over the limit of {args.limit:g} s", flush=True)
                continue
            statistics = figures["statistics"]
            length = "-" if figures["length"] is None else figures["length"]
            stated = "-" if figures["stated"] is None else figures["stated"]
            print(f"{case:30} {search:7} {length:>6} {stated:>6} {statistics['expanded']:>9,} "
                  f"{statistics['states']:>8,} {figures['seconds']:>9.2f} "
                  f"{figures['peak_mb']:>8.0f}", flush=True)
    print(f"(this process's own peak: "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB)")


if __name__ == "__main__":
    main()
