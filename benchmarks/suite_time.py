"""The test suite's time and coverage: wall and CPU seconds, test counts, line and branch coverage.

Runs the suite as CI does (``HYPOTHESIS_PROFILE=ci``, the default ``-m 'not slow'``) twice, in
child processes: once plain, for its time (wall, and user + sys CPU of pytest and every process
it waited for, which the shared 2-core machine disturbs less than wall time), and once under
coverage.py with the ``[tool.coverage]`` settings of pyproject.toml (branch coverage of del_core
and epiplan, subprocesses included), for its coverage. Needs the ``dev`` extra (coverage).

Run: ``python benchmarks/suite_time.py [--no-coverage] [--durations N] [PYTEST ARGS ...]``
from the repository root (the suite runs on every core, as ``addopts`` says; ``-n 0`` times it
on one). The figures of issue 11 are in benchmarks/suite_time.md.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUMMARY = re.compile(r"(\d+) (passed|failed|skipped|deselected|xfailed|xpassed|errors?)")


def _cpu_of_children() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(command: list[str], environment: dict[str, str]) -> tuple[float, float, str]:
    """Wall and CPU seconds of ``command`` (with what it waited for) and its last line."""
    cpu, start = _cpu_of_children(), time.perf_counter()
    result = subprocess.run(command, cwd=ROOT, env=environment, capture_output=True, text=True,
                            check=False)
    wall, cpu = time.perf_counter() - start, _cpu_of_children() - cpu
    if result.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr}")
    sys.stdout.write(result.stdout if "--durations" in " ".join(command) else "")
    lines = [line for line in result.stdout.splitlines() if SUMMARY.search(line)]
    return wall, cpu, lines[-1] if lines else "(no summary line)"


def counts(summary: str) -> dict[str, int]:
    """The counts of pytest's summary line, by outcome."""
    return {outcome.rstrip("s") if outcome == "errors" else outcome: int(number)
            for number, outcome in SUMMARY.findall(summary)}


def coverage_report(environment: dict[str, str], pytest_args: list[str]) -> dict:
    """coverage.py's JSON report of del_core and epiplan over one run of the suite."""
    with tempfile.TemporaryDirectory() as folder:
        data = str(Path(folder) / ".coverage")
        environment = environment | {"COVERAGE_FILE": data}
        run([sys.executable, "-m", "coverage", "run", "-m", "pytest", "-q", *pytest_args],
            environment)
        subprocess.run([sys.executable, "-m", "coverage", "combine", "-q"], cwd=ROOT,
                       env=environment, check=True)
        report = Path(folder) / "coverage.json"
        subprocess.run([sys.executable, "-m", "coverage", "json", "-q", "-o", str(report)],
                       cwd=ROOT, env=environment, check=True)
        return json.loads(report.read_text())


def totals(report: dict) -> dict[str, float]:
    """Line and branch coverage in per cent, with the numbers of statements and branches."""
    totals = report["totals"]
    return {
        "statements": totals["num_statements"],
        "lines": 100 * totals["covered_lines"] / totals["num_statements"],
        "branches": totals["num_branches"],
        "branch": 100 * totals["covered_branches"] / totals["num_branches"],
        "combined": totals["percent_covered"],
    }


def covered(report: dict) -> set[tuple[str, int | tuple[int, int]]]:
    """Every covered line and branch of a report, by file."""
    return {(name, tuple(item) if isinstance(item, list) else item)
            for name, data in report["files"].items()
            for item in data["executed_lines"] + data.get("executed_branches", [])}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-coverage", action="store_true", help="time the suite only")
    parser.add_argument("--durations", type=int, help="print pytest's N slowest (0: all)")
    parser.add_argument("--save", type=Path, help="write the coverage report (JSON) here")
    parser.add_argument("--against", type=Path,
                        help="list the lines and branches a saved report covers and this misses")
    options, pytest_args = parser.parse_known_args()
    environment = dict(os.environ, HYPOTHESIS_PROFILE="ci")
    command = [sys.executable, "-m", "pytest", "-q", *pytest_args]
    if options.durations is not None:
        command.append(f"--durations={options.durations}")
    wall, cpu, summary = run(command, environment)
    print(f"suite: {summary}")
    print(f"tests: {counts(summary)}")
    print(f"wall {wall:.1f} s, CPU (user + sys) {cpu:.1f} s")
    if not options.no_coverage:
        report = coverage_report(environment, pytest_args)
        if options.save:
            options.save.write_text(json.dumps(report))
        figures = totals(report)
        print(f"coverage of del_core and epiplan: lines {figures['lines']:.2f} % of "
              f"{figures['statements']}, branches {figures['branch']:.2f} % of "
              f"{figures['branches']}, combined {figures['combined']:.2f} %")
        if options.against:
            lost = sorted(covered(json.loads(options.against.read_text())) - covered(report),
                          key=str)
            print(f"covered in {options.against} and not now: {len(lost)}")
            for name, item in lost:
                print(f"  {name}: {item}")


if __name__ == "__main__":
    main()
