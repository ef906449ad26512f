"""Product update and announcement timings through the API.

1. Muddy children, full protocol: build the model (2^n worlds, every child muddy), announce
   "at least one of you is muddy", then n-1 rounds of "nobody knows whether they are muddy"
   (after which every child knows), for n = 10, 14, 16, 18; the same protocol by product
   update with the one-event announcement model, and for n = 10 once by the naive reference
   update of the tests (``reference_product_update`` in tests/helpers/reference_semantics.py)
   for the ratio.
2. Chains of 1,000 product updates on a 64-world model (six atoms, three agents each seeing
   two of them): size-preserving peeks and public flips, without and with the bisimulation
   contraction after each update; with private announcements added; with privately observed
   flips added (false beliefs about facts). The contracted models stay bounded.

Run: ``python benchmarks/bench_update.py [--repeats N] [--sizes 10 14 16 18]``. Figures are
medians over the repeats (per step: the median over steps of one run, then over repeats).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from del_core.models.event_builders import (
    announcement_event,
    factual_change_event,
    observed_action_event,
    private_announcement_event,
    semi_private_announcement_event,
)
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.bisimulation import contract
from del_core.semantics.update import announce, product_update
from del_core.syntax.formula import And, Atom, Formula, KnowsWhether, Not, Or


def muddy_children(n: int) -> KripkeModel:
    """2^n worlds (bit i of the index: child i muddy, names ``w`` + bits), child i cannot tell
    worlds apart that differ in its own bit only; every child muddy."""
    worlds = np.arange(2**n, dtype=np.int64)
    bits = ((worlds[:, None] >> np.arange(n - 1, -1, -1)) & 1).astype(bool)
    agents = tuple(f"c{i}" for i in range(n))
    knowledge = {agent: Partition(worlds & ~(1 << (n - 1 - i))) for i, agent in enumerate(agents)}
    names = tuple(f"w{w:0{n}b}" for w in worlds.tolist())
    return KripkeModel(agents, names, tuple(f"m{i}" for i in range(n)), bits, knowledge,
                       (int(worlds[-1]),))


def at_least_one(n: int) -> Formula:
    return Or(tuple(Atom(f"m{i}") for i in range(n)))


def nobody_knows(n: int) -> Formula:
    return And(tuple(Not(KnowsWhether(f"c{i}", Atom(f"m{i}"))) for i in range(n)))


def muddy_protocol(n: int, step) -> tuple[list[float], KripkeModel]:
    """Times of build, father, and each round; ``step(model, formula)`` announces."""
    times = []
    start = time.perf_counter()
    model = muddy_children(n)
    times.append(time.perf_counter() - start)
    for formula in [at_least_one(n)] + [nobody_knows(n)] * (n - 1):
        start = time.perf_counter()
        model = step(model, formula)
        times.append(time.perf_counter() - start)
    return times, model


def by_restriction(model: KripkeModel, formula: Formula) -> KripkeModel:
    return announce(model, formula)


def by_product(model: KripkeModel, formula: Formula) -> KripkeModel:
    return product_update(model, announcement_event(formula, model.agents))


def by_reference(model: KripkeModel, formula: Formula) -> KripkeModel:
    from reference_semantics import kripke_model, plain_model, reference_product_update

    return kripke_model(reference_product_update(plain_model(model),
                                                 announcement_event(formula, model.agents)))


def report_muddy(sizes: list[int], repeats: int) -> None:
    print("muddy children: build, announce 'at least one', n-1 rounds of 'nobody knows whether'")
    print(f"{'n':>3} {'worlds':>8} {'method':>12} {'build s':>9} {'father s':>9} "
          f"{'round s':>9} {'total s':>9} {'final':>6}")
    for n in sizes:
        for label, step in (("announce", by_restriction), ("product", by_product)):
            runs = [muddy_protocol(n, step) for _ in range(repeats)]
            final = runs[0][1]
            assert final.check(And(tuple(KnowsWhether(f"c{i}", Atom(f"m{i}")) for i in range(n))))
            build = statistics.median(times[0] for times, _ in runs)
            father = statistics.median(times[1] for times, _ in runs)
            rounds = statistics.median(statistics.median(times[2:]) for times, _ in runs)
            total = statistics.median(sum(times) for times, _ in runs)
            print(f"{n:>3} {2**n:>8} {label:>12} {build:>9.4f} {father:>9.4f} {rounds:>9.4f} "
                  f"{total:>9.3f} {final.n_worlds:>6}", flush=True)


def report_reference(n: int) -> None:
    """One protocol step (the father's announcement) by the reference update, against ours."""
    model = muddy_children(n)
    start = time.perf_counter()
    reference = by_reference(model, at_least_one(n))
    reference_seconds = time.perf_counter() - start
    fast = statistics.median(_timed(lambda: by_product(model, at_least_one(n)))
                             for _ in range(5))
    assert reference == by_product(model, at_least_one(n))
    print(f"reference update, n = {n}, father's announcement: {reference_seconds:.2f} s; "
          f"vectorised product {fast * 1000:.2f} ms; ratio {reference_seconds / fast:.0f}x")


def _timed(action) -> float:
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


# -- the chain of 1,000 updates -------------------------------------------------------------------

CHAIN_AGENTS = ("a", "b", "c")
CHAIN_ATOMS = tuple(f"p{k}" for k in range(6))


def chain_model(seed: int) -> KripkeModel:
    """64 worlds (every valuation of p0..p5); agent a sees p0, p1, b sees p2, p3, c sees p4, p5;
    a random actual world."""
    worlds = np.arange(64, dtype=np.int64)
    bits = ((worlds[:, None] >> np.arange(6)) & 1).astype(bool)
    knowledge = {agent: Partition(worlds & (0b11 << (2 * k)))
                 for k, agent in enumerate(CHAIN_AGENTS)}
    actual = int(np.random.default_rng(seed).integers(64))
    return KripkeModel(CHAIN_AGENTS, tuple(f"w{w}" for w in worlds.tolist()), CHAIN_ATOMS, bits,
                       knowledge, (actual,))


def chain_event(scenario: str, step: int, model: KripkeModel) -> EventModel:
    """The step-th event model of a scenario, cycling over the atoms and agents.

    ``public``: a semi-private peek (an agent learns whether p_k, the others see it) and a
    public flip of p_k, in turn. ``private announcements``: those and, every third step, an agent
    privately told the actual value of p_k (the others believe nothing happened). ``private
    flips``: peeks, public flips and, every third step, a flip of p_k only one agent observes."""
    atom = Atom(CHAIN_ATOMS[step % 6])
    kind = step % (2 if scenario == "public" else 3)
    if kind == 0:
        return semi_private_announcement_event(atom, CHAIN_AGENTS[(step + 1) % 3], CHAIN_AGENTS)
    if kind == 1:
        return factual_change_event({atom.name: Not(atom)}, CHAIN_AGENTS)
    agent = CHAIN_AGENTS[step % 3]
    if scenario == "private announcements":
        actual = model.designated[0]
        told = atom if model.holds_at(actual, atom) else Not(atom)
        return private_announcement_event(told, agent, CHAIN_AGENTS)
    return observed_action_event(factual_change_event({atom.name: Not(atom)}, CHAIN_AGENTS), agent)


def run_chain(scenario: str, length: int, minimize: bool, seed: int
              ) -> tuple[list[float], list[float], list[int]]:
    """Update times, contraction times and model sizes along one chain."""
    model = chain_model(seed)
    update_times, contract_times, sizes = [], [], []
    for step in range(length):
        event_model = chain_event(scenario, step, model)
        start = time.perf_counter()
        model = product_update(model, event_model)
        update_times.append(time.perf_counter() - start)
        if minimize:
            start = time.perf_counter()
            model = contract(model)
            contract_times.append(time.perf_counter() - start)
        sizes.append(model.n_worlds)
    return update_times, contract_times, sizes


CHAINS = (("public", False), ("public", True), ("private announcements", True),
          ("private flips", True))


def report_chain(repeats: int, length: int = 1000) -> None:
    print(f"\nchain of {length} product updates from a 64-world model (medians)")
    print(f"{'scenario':>22} {'contract':>8} {'update ms':>10} {'contract ms':>12} "
          f"{'total s':>8} {'largest':>8} {'final':>6}")
    for scenario, minimize in CHAINS:
        runs = [run_chain(scenario, length, minimize, seed) for seed in range(repeats)]
        per_update = statistics.median(statistics.median(u) for u, _, _ in runs)
        per_contract = (statistics.median(statistics.median(c) for _, c, _ in runs)
                        if minimize else 0.0)
        total = statistics.median(sum(u) + sum(c) for u, c, _ in runs)
        largest = max(max(s) for _, _, s in runs)
        final = statistics.median(s[-1] for _, _, s in runs)
        print(f"{scenario:>22} {'yes' if minimize else 'no':>8} {per_update * 1000:>10.3f} "
              f"{per_contract * 1000:>12.3f} {total:>8.2f} {largest:>8} {final:>6.0f}",
              flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 14, 16, 18])
    parser.add_argument("--reference-size", type=int, default=10,
                        help="n for the reference comparison (0: skip)")
    arguments = parser.parse_args()
    report_muddy(arguments.sizes, arguments.repeats)
    if arguments.reference_size:
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "helpers"))
        report_reference(arguments.reference_size)
    report_chain(arguments.repeats)


if __name__ == "__main__":
    main()
