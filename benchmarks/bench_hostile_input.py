"""del_core under hostile input: how fast loading grows with the number of distinct atoms, and
how fast an input over a limit is refused.

1. Loading: model files with 10k, 40k and 100k distinct atoms spread over 100 worlds (the last
   about 1 MB), loaded by ``load_model``; medians, the time per atom and its ratio to the
   smallest size (linear loading keeps the ratio near 1).
2. Refusals:
   - the product that would exceed the default budget: a 4-world model whose update with a
     2-event model doubles the worlds and quadruples the relation entries; the model after 12
     updates (16,384 worlds, 134 million relation entries) is built once, then the 13th update
     is timed (537 million entries: refused before anything is built);
   - the issue's reproducer end to end, ``del-check`` in this process with ``'[E]' * 14 + 'p'``:
     with the default budget (the 13th update refused) and with ``--max-worlds 100000`` (the
     9th), both before any product is built (the chain's forced growth);
   - a 100,000-world file whose dense valuation would need 10 GB (2.9 MB of JSON);
   - a link to ``/dev/zero`` as the model.

Run: ``python benchmarks/bench_hostile_input.py [--repeats N]``. Figures are medians over the
repeats (the end-to-end default chain runs once).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from timing import median_seconds, timed

from del_core.budget import Budget
from del_core.cli import main as del_check
from del_core.errors import BudgetError
from del_core.io import dumps_model, load_model
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Top


def atoms_file(folder: Path, count: int) -> Path:
    worlds = {f"w{i}": [f"p{j}" for j in range(i, count, 100)] for i in range(100)}
    path = folder / f"atoms{count}.json"
    path.write_text(json.dumps({"agents": ["a"], "worlds": worlds,
                                "relations": {"a": {"partition": [list(worlds)]}},
                                "designated": ["w0"]}))
    return path


def dense_file(folder: Path) -> Path:
    names = [f"w{i}" for i in range(100_000)]
    path = folder / "dense.json"
    path.write_text(json.dumps({"agents": ["a"],
                                "worlds": {name: [f"p{i}"] for i, name in enumerate(names)},
                                "relations": {"a": {"partition": [names]}},
                                "designated": ["w0"]}))
    return path


def doubling() -> tuple[KripkeModel, EventModel]:
    edges = [(i, j) for block in ((0, 1), (2, 3)) for i in block for j in block]
    model = KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
                        np.array([[True], [False], [True], [False]]),
                        {"a": SparseRelation.from_edges(edges, 4)}, designated=(0,))
    event_model = EventModel(agents=("a",), event_names=("e0", "e1"),
                             preconditions=(Top(), Top()), postconditions=({}, {}),
                             knowledge={"a": Partition.total(2)}, designated=(0, 1))
    return model, event_model


def doubling_file(folder: Path) -> Path:
    model, event_model = doubling()
    path = folder / "doubling.json"
    path.write_text(dumps_model(model, event_models={"E": event_model}))
    return path


def thirteenth_update(repeats: int) -> str:
    """The time to refuse the 13th update of the doubling model, built 12 times first."""
    model, event_model = doubling()
    deep = Checker(model, {"E": event_model}).after_update("E")
    for _ in range(11):
        deep = deep.checker.after_update("E")
    built = deep.checker.model
    entries = sum(relation.edge_count() for relation in built.knowledge.values())
    step = Checker(built, {"E": event_model})
    seconds = median_seconds(lambda: refused(lambda: step.after_update("E")), repeats)
    return (f"the 13th update of the doubling model ({built.n_worlds:,} worlds, {entries:,} "
            f"relation entries -> {4 * entries:,}), refused by the default budget "
            f"({Budget().max_relation_entries:,}): {seconds * 1e3:.1f} ms")


def refused(action) -> None:
    """Run ``action``, which must be refused (a BudgetError, or del-check's status 2)."""
    with contextlib.redirect_stderr(io.StringIO()):
        try:
            status = action()
        except BudgetError:
            return
    if status != 2:
        raise SystemExit(f"not refused: {action}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    repeats = parser.parse_args().repeats
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        print("1. loading distinct atoms (100 worlds)")
        print(f"{'atoms':>8} {'file MB':>8} {'load s':>8} {'us/atom':>8} {'ratio':>6}")
        first = None
        for count in (10_000, 40_000, 100_000):
            path = atoms_file(folder, count)
            seconds = median_seconds(lambda path=path: load_model(path), repeats)
            per_atom = seconds / count * 1e6
            first = first or per_atom
            print(f"{count:>8} {path.stat().st_size / 1e6:>8.2f} {seconds:>8.3f} "
                  f"{per_atom:>8.2f} {per_atom / first:>6.2f}")

        print("\n2. refusals")
        print(thirteenth_update(repeats))
        chain = "[E]" * 14 + "p"
        doubling_path = str(doubling_file(folder))
        small = median_seconds(lambda: refused(lambda: del_check(
            [doubling_path, chain, "--max-worlds", "100000"])), repeats)
        print(f"del-check doubling.json '[E]'*14+'p' --max-worlds 100000 (9th refused): "
              f"{small:.3f} s")
        whole = timed(lambda: refused(lambda: del_check([doubling_path, chain])))
        print(f"del-check doubling.json '[E]'*14+'p', default budget (13th refused), once: "
              f"{whole:.2f} s")
        dense = str(dense_file(folder))
        seconds = median_seconds(lambda: refused(lambda: del_check([dense, "p0"])), repeats)
        print(f"del-check on a 100,000-world file needing a 10 GB valuation: {seconds:.3f} s")
        zero = folder / "zero.json"
        zero.symlink_to("/dev/zero")
        seconds = median_seconds(lambda: refused(lambda: del_check([str(zero), "p"])), repeats)
        print(f"del-check on a link to /dev/zero: {seconds * 1e3:.2f} ms")
    print(f"(load time includes JSON decoding; {time.strftime('%Y-%m-%d %H:%M')})")


if __name__ == "__main__":
    main()
