"""mA* problem files against the compiled JSON encodings of the same domains: time to load,
time to search (breadth-first), plan length and the number of actions loaded, medians of a
few runs in this process.

Run: ``python benchmarks/bench_mastar.py [--runs N]`` from the repository root. With
``--grapevine N [N ...]`` it writes Grapevine with N agents in mA* (the same domain as
``examples/planning/grapevine_5/problem.txt``, goal ``B(a, sb), B(b, sc), -B(a, sc)``) and
times whole ``del-plan`` processes on it: A* and greedy with each heuristic, wall seconds and
peak memory.
"""

from __future__ import annotations

import argparse
import statistics
import string
import subprocess
import sys
import tempfile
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


def grapevine_problem(count: int) -> str:
    """Grapevine with ``count`` agents in mA*: two rooms, a secret per agent; an agent moves,
    or tells a secret it believes to everyone in its room (they observe what happens in it)."""
    agents = string.ascii_lowercase[:count]
    lines = [f"fluent {', '.join(f'at_{a}_{r}' for a in agents for r in (1, 2))};",
             f"fluent {', '.join(f's{a}' for a in agents)};"]
    moves = [(f"{way}_{a}", a, start, end) for a in agents
             for way, start, end in (("right", 1, 2), ("left", 2, 1))]
    shares = [(f"share_{a}_s{b}_{r}", a, b, r) for a in agents for b in agents for r in (1, 2)]
    lines.append(f"action {', '.join(name for name, *_ in moves + shares)};")
    lines.append(f"agent {', '.join(agents)};")
    for name, a, start, end in moves:
        lines += [f"executable {name} if at_{a}_{start};",
                  f"{name} causes at_{a}_{end}, -at_{a}_{start};"]
        lines += [f"{o} observes {name} if at_{o}_{start};" for o in agents]
    for name, a, b, room in shares:
        lines += [f"executable {name} if B({a}, s{b}), at_{a}_{room};", f"{name} announces s{b};"]
        lines += [f"{o} observes {name} if at_{o}_{room};" for o in agents]
    group = ", ".join(agents)
    lines.append("initially " + ", ".join([f"at_{a}_1, -at_{a}_2" for a in agents]
                                          + [f"s{a}" for a in agents]) + ";")
    lines += [f"initially C([{group}], at_{a}_1, -at_{a}_2);" for a in agents]
    lines += [f"initially C([{group}], B({a}, s{a}) | B({a}, -s{a}));" for a in agents]
    lines += ["goal B(a, sb);", "goal B(b, sc);", "goal -B(a, sc);"]
    return "\n".join(lines) + "\n"


_MEASURED = ("import resource, sys\nfrom del_core.cli_plan import main\nstatus = main(sys.argv[1:])"
             "\nprint(f'peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB',"
             " file=sys.stderr)\nraise SystemExit(status)")


def time_grapevine(count: int) -> None:
    """Whole del-plan processes on Grapevine with ``count`` agents, one per search setting."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"grapevine_{count}.txt"
        path.write_text(grapevine_problem(count))
        for search in ("astar", "greedy"):
            for heuristic in ("planning-graph", "goal-count"):
                command = [sys.executable, "-c", _MEASURED, str(path), "--search", search,
                           "--heuristic", heuristic, "--max-seconds", "300"]
                started = time.perf_counter()
                done = subprocess.run(command, capture_output=True, text=True, check=False)
                seconds = time.perf_counter() - started
                peak = done.stderr.strip().splitlines()[-1]
                summary = (done.stdout.strip().splitlines() or [done.stderr.strip()])[-1]
                print(f"grapevine {count} {search:<6} {heuristic:<14} {seconds:7.2f} s "
                      f"{peak}  {summary}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--grapevine", type=int, nargs="+", metavar="N",
                        help="time del-plan on Grapevine with N agents written in mA*")
    args = parser.parse_args()
    if args.grapevine:
        for count in args.grapevine:
            time_grapevine(count)
        return
    print(f"{'domain':<24} {'encoding':<9} {'load s':>8} {'search s':>9} {'length':>6} "
          f"{'actions':>7}")
    for domain in DOMAINS:
        for encoding, load, search, length, count in measure(domain, args.runs):
            print(f"{domain:<24} {encoding:<9} {load:>8.3f} {search:>9.3f} {length:>6} "
                  f"{count:>7}")


if __name__ == "__main__":
    main()
