"""Model checking timings on muddy children, and the reference evaluator of the tests for ratio.

For n = 8, 12, 16, 18 children (2^n worlds, child i confuses the worlds that differ in bit i,
actual world: the first half of the children muddy):

1. model build time: the numpy builder below, and ``from_observations`` from the library;
2. time per operator on a checker whose atoms are already known: ``K_ci mi`` and ``Kw_ci mi``
   (the median over the n children), ``C_G φ`` for the whole group G (first call, which builds
   the connected components of the union, and later calls, which reuse them), and the same
   over the same relations given as sparse matrices (``Csp``: one breadth-first search per
   formula over the union graph, built by the first call);
3. ``!Kw_c0 m0 & ... & !Kw_c(n-1) m(n-1)`` (n Kw operators) end to end on a fresh checker,
   from the formula's text;
4. peak memory: the process's maximum resident set size after each size, and the traced
   allocations (tracemalloc) of building the model and checking the formula of 3;
5. the reference evaluator of tests/helpers at n = 8 and 10 on the formula of 3 and on
   ``C_G (m0 | ... )``, against the checker on the same model: the ratio.

Run: ``python benchmarks/bench_checker.py [--repeats N] [--sizes 8 12 16 18]``. Figures are
medians over the repeats.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import sys
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np
from timing import median_seconds, timed

from del_core.models.builders import from_observations
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Atom, CommonKnowledge, Formula, Knows, KnowsWhether, Or
from del_core.syntax.parser import parse


def muddy_children(n: int) -> KripkeModel:
    """2^n worlds (bit i of the index: child i muddy; names ``w`` + one digit per child);
    child i confuses w with w xor 2^i; the first half of the children are muddy."""
    worlds = np.arange(2**n, dtype=np.int64)
    valuation = ((worlds[:, None] >> np.arange(n)) & 1).astype(bool)
    digits = np.where(valuation, ord("1"), ord("0")).astype(np.uint8)
    names = tuple(np.char.add("w", digits.view(f"S{n}").reshape(-1).astype(str)).tolist())
    knowledge = {f"c{i}": Partition(worlds & ~(1 << i)) for i in range(n)}
    actual = (1 << (n // 2)) - 1
    return KripkeModel(tuple(knowledge), names, tuple(f"m{i}" for i in range(n)), valuation,
                       knowledge, designated=(actual,))


def library_muddy_children(n: int) -> KripkeModel:
    atoms = [f"m{i}" for i in range(n)]
    observes = {f"c{i}": [a for a in atoms if a != f"m{i}"] for i in range(n)}
    return from_observations(observes, atoms, actual=set(atoms[: n // 2]))


def as_sparse(model: KripkeModel) -> KripkeModel:
    """The same model with every relation given as a sparse matrix."""
    knowledge = {a: SparseRelation(r.to_csr()) for a, r in model.knowledge.items()}
    return KripkeModel(model.agents, model.world_names, model.atoms, model.valuation, knowledge,
                       model.designated)


def nobody_knows_text(n: int) -> str:
    return " & ".join(f"!Kw_c{i} m{i}" for i in range(n))


def at_least_one(n: int) -> Formula:
    return Or(tuple(Atom(f"m{i}") for i in range(n)))






def fresh_with_atoms(model: KripkeModel) -> Checker:
    checker = Checker(model)
    for atom in model.atoms:
        checker.extension(Atom(atom))
    return checker


def per_operator(model: KripkeModel, make: Callable[[int], Formula], repeats: int) -> float:
    """Median over repeats of the median over children of one operator's time."""
    n = len(model.agents)

    def one_round() -> float:
        checker = fresh_with_atoms(model)
        return statistics.median(timed(lambda i=i: checker.extension(make(i))) for i in range(n))

    return statistics.median(one_round() for _ in range(repeats))


def common_knowledge_times(model: KripkeModel, repeats: int) -> tuple[float, float]:
    """The first ``C_G`` on a checker (it builds the group's closure) and later ones."""
    group = tuple(model.agents)
    formulas = [CommonKnowledge(group, at_least_one(len(group))),
                CommonKnowledge(group, Atom("m0")), CommonKnowledge(group, Knows("c0", Atom("m1")))]
    firsts, laters = [], []
    for _ in range(repeats):
        checker = fresh_with_atoms(model)
        for formula in formulas:
            checker.extension(formula.operand)
        firsts.append(timed(lambda c=checker: c.extension(formulas[0])))
        laters.append(statistics.median(timed(lambda f=f, c=checker: c.extension(f))
                                        for f in formulas[1:]))
    return statistics.median(firsts), statistics.median(laters)


def peak_rss_megabytes() -> float:
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / 1024 if sys.platform != "darwin" else peak / 2**20


def traced_megabytes(n: int) -> float:
    tracemalloc.start()
    model = muddy_children(n)
    Checker(model).check(nobody_knows_text(n))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    del model
    return peak / 2**20


def reference_comparison(n: int, repeats: int) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "helpers"))
    from reference_semantics import extension as reference_extension

    model = muddy_children(n)
    for label, formula in (("n Kw", parse(nobody_knows_text(n))),
                           ("C_G", CommonKnowledge(tuple(model.agents), at_least_one(n)))):
        fast = median_seconds(lambda f=formula: Checker(model).extension(f), repeats)
        slow = median_seconds(lambda f=formula: reference_extension(model, f), max(1, repeats // 2))
        agree = Checker(model).extension(formula).tolist() == reference_extension(model, formula)
        print(f"  n={n:2d} {label:5s} checker {fast * 1e3:9.2f} ms   reference "
              f"{slow * 1e3:10.1f} ms   ratio {slow / fast:8.0f}x   agree={agree}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--sizes", type=int, nargs="+", default=[8, 12, 16, 18])
    args = parser.parse_args()
    print("muddy children: times are medians over "
          f"{args.repeats} repeats (ms); memory in MB")
    print(f"{'n':>3} {'worlds':>8} {'build':>8} {'library':>8} {'K':>7} {'Kw':>7} "
          f"{'C first':>8} {'C again':>8} {'Csp first':>9} {'Csp again':>9} {'n Kw':>8} "
          f"{'rss':>7} {'traced':>7}")
    for n in args.sizes:
        repeats = args.repeats if n < 18 else max(1, args.repeats // 2)
        build = median_seconds(lambda n=n: muddy_children(n), repeats)
        library = median_seconds(lambda n=n: library_muddy_children(n), repeats)
        model = muddy_children(n)
        k_time = per_operator(model, lambda i: Knows(f"c{i}", Atom(f"m{i}")), repeats)
        kw_time = per_operator(model, lambda i: KnowsWhether(f"c{i}", Atom(f"m{i}")), repeats)
        c_first, c_again = common_knowledge_times(model, repeats)
        sparse_first, sparse_again = common_knowledge_times(as_sparse(model),
                                                            max(1, repeats // 2))
        text = nobody_knows_text(n)
        whole = median_seconds(lambda m=model, t=text: Checker(m).check(t), repeats)
        traced = traced_megabytes(n)
        print(f"{n:3d} {2**n:8d} {build * 1e3:8.1f} {library * 1e3:8.1f} {k_time * 1e3:7.2f} "
              f"{kw_time * 1e3:7.2f} {c_first * 1e3:8.1f} {c_again * 1e3:8.2f} "
              f"{sparse_first * 1e3:9.1f} {sparse_again * 1e3:9.1f} {whole * 1e3:8.1f} "
              f"{peak_rss_megabytes():7.0f} "
              f"{traced:7.1f}")
    print("reference evaluator (tests/helpers/reference_semantics.py) against the checker:")
    for n in (8, 10):
        reference_comparison(n, args.repeats)


if __name__ == "__main__":
    main()
