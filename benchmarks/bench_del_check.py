"""Muddy children through the ``del-check`` command: JSON load + checking, and the full protocol.

For each n the script writes the 2^n-world model file with ``del_core.examples.muddy_children``
(worlds ``w`` + bits, every child muddy), then times, as whole processes (start-up included,
medians of repeats):

* static: one formula with n ``Kw`` operators (``!Kw_c0 m0 & ... & !Kw_c{n-1} m{n-1}``);
* protocol: the father's announcement, then n-1 rounds of "nobody knows whether", then the
  check that every child knows (all children muddy, so exactly n-1 rounds are needed).

Run: ``python benchmarks/bench_del_check.py [n ...]`` (default 8 12 16).
"""

from __future__ import annotations

import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from del_core.examples import muddy_children
from del_core.io import save_model


def timed(command: list[str], repeats: int) -> tuple[float, str]:
    times, output = [], ""
    for _ in range(repeats):
        start = time.perf_counter()
        result = subprocess.run(command, capture_output=True, text=True, check=False)
        times.append(time.perf_counter() - start)
        if result.returncode == 2:
            raise SystemExit(f"del-check failed: {result.stderr}")
        output = result.stdout
    return statistics.median(times), output


def main(sizes: list[int]) -> None:
    command = shutil.which("del-check") or sys.exit("del-check is not installed")
    startup, _ = timed([command, "--help"], 3)
    print(f"process start-up (del-check --help): {startup:.3f} s")
    print(f"{'n':>3} {'worlds':>8} {'file MB':>8} {'static s':>9} {'protocol s':>11} answers")
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            path = Path(folder) / f"muddy{n}.json"
            save_model(muddy_children.initial_model(n), path)  # every child muddy
            nobody = " & ".join(f"!Kw_c{i} m{i}" for i in range(n))
            father = " | ".join(f"m{i}" for i in range(n))
            everyone = " & ".join(f"K_c{i} m{i}" for i in range(n))
            repeats = 3 if n <= 16 else 1
            static, static_out = timed([command, str(path), nobody], repeats)
            rounds = [arg for _ in range(n - 1) for arg in ("--announce", nobody)]
            protocol, protocol_out = timed(
                [command, str(path), "--announce", father, *rounds, everyone, nobody], repeats)
            answers = " ".join(static_out.split() + protocol_out.split())
            size_mb = path.stat().st_size / 1e6
            print(f"{n:>3} {2 ** n:>8} {size_mb:>8.1f} {static:>9.3f} {protocol:>11.3f} {answers}")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [8, 12, 16])
