"""The symbolic backend against the explicit one and against a naive BDD translation.

Muddy children, the full protocol with every child muddy: the father's announcement, n - 1
rounds of "nobody knows whether", then the check that every child knows. Measured side by side
in one run, in-process, medians of repeats:

* explicit: ``del_core.examples.muddy_children.protocol`` (2^n worlds; only where it fits);
* symbolic: ``symbolic_protocol`` (knowledge structures, ``del_core.symbolic``);
* naive: a direct ``dd.cudd`` translation of the same idea, written here (K_i φ as
  ∀(V \\ O_i)(θ → φ), Kw as two of them, announcements as θ ∧ φ), with reordering off and on;
* symbolic with CUDD's dynamic reordering switched on.

Then dining cryptographers (n = 50: structure, announcements, the anonymity check), symbolic
event models on muddy n = 40 (k event bits, 2^k events, applied without listing them, and the
same event model listed), structure files written and read, and whole ``del-check`` processes
on a knowledge-structure file (start-up included).

Run: ``python benchmarks/bench_symbolic.py [n ...]`` (default 10 14 18 20 40 60 100; the
explicit backend up to n = 20).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from timing import median_seconds

from del_core.examples import dining_cryptographers, muddy_children
from del_core.symbolic.manager import manager

EXPLICIT_UP_TO = 20


def explicit_protocol(n: int) -> int:
    rounds = list(muddy_children.protocol(n))
    assert rounds[-1].check(muddy_children.muddy_children_know(None, n))
    return len(rounds)


def symbolic_protocol(n: int) -> int:
    rounds = list(muddy_children.symbolic_protocol(n))
    assert rounds[-1].check(muddy_children.muddy_children_know(None, n))
    return len(rounds)


def naive_protocol(n: int, reordering: bool) -> int:
    """The direct translation: a fresh manager, formulas evaluated operator by operator."""
    from dd import cudd

    bdd = cudd.BDD()
    bdd.configure(reordering=reordering)
    names = [f"m{i}" for i in range(n)]
    bdd.declare(*names)
    atoms = [bdd.var(name) for name in names]
    law = bdd.false
    for atom in atoms:
        law |= atom
    actual = dict.fromkeys(names, True)
    rounds = 1
    while True:
        nobody = bdd.true
        for name, atom in zip(names, atoms, strict=True):
            knows = bdd.forall([name], law.implies(atom))
            knows_not = bdd.forall([name], law.implies(~atom))
            nobody &= ~(knows | knows_not)
        if bdd.let(actual, nobody) != bdd.true:
            return rounds
        law &= nobody
        rounds += 1


def with_reordering(action):
    def run():
        manager().configure(reordering=True)
        try:
            return action()
        finally:
            manager().configure(reordering=False)
    return run


def repeats_for(n: int) -> int:
    return 5 if n <= 40 else 3


def muddy_table(sizes: list[int]) -> None:
    print("Muddy children, full protocol, every child muddy (seconds, medians)")
    print(f"{'n':>4} {'explicit':>9} {'symbolic':>9} {'naive':>9} {'naive+reord':>12} "
          f"{'sym+reord':>10} {'naive/sym':>10} {'expl/sym':>9}")
    for n in sizes:
        repeats = repeats_for(n)
        assert symbolic_protocol(n) == naive_protocol(n, False) == n
        symbolic = median_seconds(lambda n=n: symbolic_protocol(n), repeats)
        naive = median_seconds(lambda n=n: naive_protocol(n, False), repeats)
        reordered = median_seconds(lambda n=n: naive_protocol(n, True), 1 if n > 60 else repeats)
        symbolic_reordered = median_seconds(with_reordering(lambda n=n: symbolic_protocol(n)),
                                            1 if n > 60 else repeats)
        explicit = (median_seconds(lambda n=n: explicit_protocol(n), 1 if n > 12 else repeats)
                    if n <= EXPLICIT_UP_TO else None)
        shown = f"{explicit:9.3f}" if explicit is not None else f"{'-':>9}"
        ratio = f"{explicit / symbolic:9.1f}" if explicit is not None else f"{'-':>9}"
        print(f"{n:>4} {shown} {symbolic:9.3f} {naive:9.3f} {reordered:12.3f} "
              f"{symbolic_reordered:10.3f} {naive / symbolic:10.1f} {ratio}", flush=True)


def dining_table(sizes: list[int]) -> None:
    print("\nDining cryptographers: structure, every announcement, the anonymity check "
          "(seconds, medians)")
    for n in sizes:
        def run(n=n):
            structure = dining_cryptographers.knowledge_structure(n, payer=n // 2, heads={1, 2})
            after = dining_cryptographers.announce_all(structure)
            assert after.check(dining_cryptographers.anonymity(n))
        print(f"{n:>4} {median_seconds(run, 3):9.3f}", flush=True)


def structure_file(n: int, folder: Path) -> Path:
    atoms = [f"m{i}" for i in range(n)]
    path = folder / f"muddy{n}.json"
    path.write_text(json.dumps({
        "format": "knowledge-structure",
        "agents": [f"c{i}" for i in range(n)],
        "vocabulary": atoms,
        "law": "true",
        "observables": {f"c{i}": [a for k, a in enumerate(atoms) if k != i] for i in range(n)},
        "actual": atoms,
    }))
    return path


def del_check_table(sizes: list[int]) -> None:
    beside = Path(sys.executable).with_name("del-check")  # this environment's command first
    command = str(beside) if beside.exists() else shutil.which("del-check")
    if command is None:
        print("\ndel-check is not installed: whole-process timings skipped")
        return
    print("\ndel-check on a knowledge-structure file, the whole protocol as --announce steps "
          "(seconds, medians, start-up included)")
    import del_core

    # An installed wheel has its bytecode compiled; an editable install under
    # PYTHONDONTWRITEBYTECODE would compile every module in every process.
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(Path(del_core.__file__).parent)],
                   check=True, capture_output=True)
    start = time.perf_counter()
    subprocess.run([command, "--help"], capture_output=True, check=True)
    print(f"start-up (del-check --help): {time.perf_counter() - start:.3f} s")
    imports = [sys.executable, "-c", "import del_core.cli, del_core.cli.symbolic, "
               "del_core.io.structures, del_core.symbolic.transformers, del_core.syntax.parser"]
    loading = median_seconds(lambda: subprocess.run(imports, check=True), 3)
    print(f"a process that imports what a structure file needs (dd and lark, no numpy): "
          f"{loading:.3f} s")
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            path = structure_file(n, Path(folder))
            father = " | ".join(f"m{i}" for i in range(n))
            nobody = " & ".join(f"!Kw_c{i} m{i}" for i in range(n))
            everyone = " & ".join(f"K_c{i} m{i}" for i in range(n))
            rounds = [arg for _ in range(n - 1) for arg in ("--announce", nobody)]
            arguments = [command, str(path), "--announce", father, *rounds, everyone]

            def run(arguments=arguments):
                result = subprocess.run(arguments, capture_output=True, text=True, check=False)
                if result.stdout != "true\n":
                    raise SystemExit(f"del-check: {result.stdout}{result.stderr}")

            process = median_seconds(run, repeats_for(n))
            in_process = median_seconds(lambda n=n: symbolic_protocol(n), repeats_for(n))
            print(f"{n:>4} {process:9.3f}   (in-process {in_process:.3f}, "
                  f"difference {process - in_process:+.3f})", flush=True)


def told_transformer(n: int, bits: int):
    """The first ``bits`` children each learn privately whether they are muddy: event atoms
    b_i <-> m_i, child i observing b_i (2^bits events)."""
    from del_core.models.symbolic_events import KnowledgeTransformer

    return KnowledgeTransformer(
        [f"c{i}" for i in range(n)], [f"b{i}" for i in range(bits)],
        " & ".join(f"(b{i} <-> m{i})" for i in range(bits)),
        observables={f"c{i}": [f"b{i}"] if i < bits else [] for i in range(n)})


def transformer_table(n: int, bit_counts: list[int]) -> None:
    """A symbolic event model on muddy children, against the same event model listed."""
    from del_core.symbolic.transformers import update

    print(f"\nSymbolic event models on muddy n = {n}: the first k children learn privately "
          "whether they are muddy (2^k events; seconds, medians)")
    print(f"{'k':>4} {'events':>9} {'update':>9} {'+ check':>9} {'listed':>9}")
    children = muddy_children.knowledge_structure(n)
    knows = lambda k: " & ".join(f"K_c{i} m{i}" for i in range(k))  # noqa: E731
    for k in bit_counts:
        told = told_transformer(n, k)
        applied = median_seconds(lambda told=told: update(children, told), 5)

        def checked(told=told, k=k):
            assert update(children, told).check(knows(k))

        with_check = median_seconds(checked, 5)
        listed = "-"
        if k <= 10:
            event_model = told.to_event_model()
            listed = f"{median_seconds(lambda e=event_model: update(children, e), 3):9.3f}"
        print(f"{k:>4} {2 ** k:>9,} {applied:9.3f} {with_check:9.3f} {listed:>9}", flush=True)


def structure_files_table(n: int) -> None:
    """Writing and reading a structure after half the protocol (hidden-free) and after a
    symbolic update (hidden variables)."""
    from del_core.io import dumps_structure, structure_file_from_dict
    from del_core.symbolic import same_structure
    from del_core.symbolic.transformers import update

    print(f"\nStructure files, muddy n = {n} (medians)")
    rounds = list(muddy_children.symbolic_protocol(n))
    for label, structure in (("after round n/2", rounds[n // 2]),
                             ("after 20 event bits", update(rounds[0],
                                                            told_transformer(n, 20)))):
        text = dumps_structure(structure)
        write = median_seconds(lambda s=structure: dumps_structure(s), 3)
        read = median_seconds(lambda t=text: structure_file_from_dict(json.loads(t)), 3)
        assert same_structure(structure, structure_file_from_dict(json.loads(text)).structure)
        print(f"{label:>20}: {len(text):>9,} bytes, {structure.law.dag_size:>7,} BDD nodes, "
              f"write {write:.3f} s, read {read:.3f} s", flush=True)


def main(sizes: list[int]) -> None:
    manager()  # the manager's start-up is not part of any measurement
    muddy_table(sizes)
    dining_table([10, 20, 50])
    transformer_table(40, [4, 8, 10, 16, 20])
    structure_files_table(40)
    del_check_table([n for n in sizes if n >= 40])


if __name__ == "__main__":
    main([int(arg) for arg in sys.argv[1:]] or [10, 14, 18, 20, 40, 60, 100])
