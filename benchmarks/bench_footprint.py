"""What a user pays before the first answer: installed size per extra, and start-up time.

Sizes are read from the running environment's installed metadata (install ``.[test]`` first,
which holds every extra): for the base and for each extra, the distributions its requirements
pull in (transitively, markers evaluated) and the bytes of their installed files.

Start-up is timed as whole processes, interleaved (one run of each command per round) so that
the machine's load falls on all alike; figures are medians over the rounds, and ratios are
taken against ``python -c 'import numpy'``, the floor of any numpy command-line tool.

Run: ``python benchmarks/bench_footprint.py [--rounds N]`` (default 21).
"""

from __future__ import annotations

import argparse
import importlib.metadata as metadata
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROJECT = "epiplan"
EXTRAS = ("render", "planner", "symbolic", "testing", "cluster", "test")


def _key(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _requirements(distribution: str, extras: frozenset[str]) -> list:
    """The requirements of ``distribution`` that apply with ``extras`` on this interpreter."""
    from packaging.requirements import Requirement  # only for sizes: the base has no packaging

    found = []
    try:
        texts = metadata.requires(distribution) or ()
    except metadata.PackageNotFoundError:
        return found  # not installed here: reported as missing
    for text in texts:
        requirement = Requirement(text)
        marker = requirement.marker
        if marker is None or any(marker.evaluate({"extra": extra}) for extra in extras | {""}):
            found.append(requirement)
    return found


def closure(extras: frozenset[str]) -> set[str]:
    """Every distribution (normalised name) that ``pip install '.[extras]'`` installs."""
    seen: set[str] = set()
    pending = [(PROJECT, extras)]
    while pending:
        name, wanted = pending.pop()
        key = _key(name)
        if (key, wanted) in seen:
            continue
        seen.add((key, wanted))
        for requirement in _requirements(name, wanted):
            pending.append((requirement.name, frozenset(requirement.extras)))
    return {key for key, _ in seen}


def installed_bytes(name: str) -> int:
    distribution = metadata.distribution(name)
    total = 0
    for file in distribution.files or ():
        path = Path(distribution.locate_file(file))
        if path.is_file():
            total += path.stat().st_size
    return total


def report_sizes() -> None:
    sizes = {_key(d.metadata["Name"]): installed_bytes(d.metadata["Name"])
             for d in metadata.distributions()}
    base = closure(frozenset())
    print(f"{'install':<22} {'dists':>5} {'MB':>8} {'MB beyond base':>15}")
    rows = [("base (pip install .)", base)]
    rows += [(f".[{extra}]", closure(frozenset({extra}))) for extra in EXTRAS]
    for label, names in rows:
        missing = sorted(n for n in names if n not in sizes)
        total = sum(sizes.get(n, 0) for n in names) / 1e6
        beyond = sum(sizes.get(n, 0) for n in names - base) / 1e6
        note = f"  (not installed here: {', '.join(missing)})" if missing else ""
        print(f"{label:<22} {len(names):>5} {total:>8.1f} {beyond:>15.1f}{note}")
    heaviest = sorted(((sizes.get(n, 0), n) for n in base), reverse=True)
    print("base distributions: " + ", ".join(f"{n} {b / 1e6:.1f} MB" for b, n in heaviest))


def _command(name: str) -> str:
    """The console script beside this interpreter (the one this environment installed)."""
    beside = Path(sys.executable).with_name(name)
    found = str(beside) if beside.exists() else shutil.which(name)
    if found is None:
        sys.exit(f"{name} is not installed")
    return found


def report_startup(rounds: int) -> None:
    del_check, del_plan = _command("del-check"), _command("del-plan")
    muddy = str(ROOT / "examples" / "muddy3.json")
    coin = ROOT / "examples" / "planning" / "coin_in_the_box"
    coin_json = [str(coin / "initial.json"), "--actions", str(coin / "actions.json"), "--goal"]
    commands = {
        "python -c 'import numpy'": [sys.executable, "-c", "import numpy"],
        "del-check --help": [del_check, "--help"],
        "del-check muddy3.json 'K_c0 m0'": [del_check, muddy, "K_c0 m0"],
        "del-plan --help": [del_plan, "--help"],
        "del-plan coin problem.txt (mA*)": [del_plan, str(coin / "problem.txt")],
        "del-plan coin JSON --goal 'B_a tail'": [del_plan, *coin_json, "B_a tail"],
        "del-plan coin JSON, goal true at once": [del_plan, *coin_json, "has_key_a"],
        "python -c 'import del_core'": [sys.executable, "-c", "import del_core"],
        "python -c 'import epiplan.tasks'": [sys.executable, "-c", "import epiplan.tasks"],
    }
    times: dict[str, list[float]] = {label: [] for label in commands}
    for _ in range(rounds):
        for label, command in commands.items():
            start = time.perf_counter()
            subprocess.run(command, capture_output=True, check=False)
            times[label].append(time.perf_counter() - start)
    medians = {label: statistics.median(values) for label, values in times.items()}
    floor = medians["python -c 'import numpy'"]
    print(f"\nstart-up, median of {rounds} interleaved rounds ({del_check})")
    print(f"{'command':<40} {'median s':>9} {'min s':>7} {'x numpy':>8}")
    for label, values in times.items():
        print(f"{label:<40} {medians[label]:>9.3f} {min(values):>7.3f} "
              f"{medians[label] / floor:>8.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=21)
    parser.add_argument("--no-sizes", action="store_true")
    arguments = parser.parse_args()
    if not arguments.no_sizes:
        report_sizes()
    report_startup(arguments.rounds)


if __name__ == "__main__":
    main()
