"""Bisimulation contraction timings: muddy-children partition models (2^10 .. 2^16 worlds),
random sparse models (10^3 .. 10^5 worlds), and 1,000 small 64-world models in a row.

Run: ``python benchmarks/bench_bisimulation.py [--repeats N]``. Every figure is the median
over the repeats.
"""

from __future__ import annotations

import argparse

import numpy as np
import scipy.sparse as sp
from timing import median_seconds

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.bisimulation import contract


def muddy_children_model(n_children: int, valuation: str) -> KripkeModel:
    """Worlds: who is muddy (bit i: child i); child i cannot tell worlds apart that differ only
    in its own bit. ``valuation`` picks the atoms: ``"all"`` (m_i for every child: already
    minimal), ``"first"`` (m_0 only: two classes) or ``"nobody"`` (one atom true where nobody is
    muddy: classes split round after round, by distance to that world)."""
    worlds = np.arange(2 ** n_children, dtype=np.int64)
    bits = ((worlds[:, None] >> np.arange(n_children)) & 1).astype(bool)
    agents = tuple(f"c{i}" for i in range(n_children))
    knowledge = {agent: Partition(worlds & ~(1 << i)) for i, agent in enumerate(agents)}
    if valuation == "all":
        atoms, values = tuple(f"m{i}" for i in range(n_children)), bits
    elif valuation == "first":
        atoms, values = ("m0",), bits[:, :1]
    else:
        atoms, values = ("nobody",), (worlds == 0)[:, None]
    names = tuple(f"w{w}" for w in worlds.tolist())
    return KripkeModel(agents, names, atoms, values, knowledge, (int(worlds[-1]),))


def random_sparse_model(n_worlds: int, seed: int, copies: int = 1) -> KripkeModel:
    """Two agents with about three random successors per world and two random atoms. With
    ``copies > 1`` the model is a blown-up copy of a random model ``copies`` times smaller:
    each world has ``copies`` bisimilar copies, each edge goes to a random copy of its target,
    so the contraction has (at most) ``n_worlds / copies`` worlds."""
    rng = np.random.default_rng(seed)
    base = n_worlds // copies
    base_valuation = rng.random((base, 2)) < 0.5
    origin = np.arange(n_worlds) % base
    knowledge = {}
    for agent in ("a", "b"):
        sources = rng.integers(0, base, 3 * base)
        targets = rng.integers(0, base, 3 * base)
        rows = (sources[None, :] + base * np.arange(copies)[:, None]).reshape(-1)
        columns = targets[None, :].repeat(copies, axis=0).reshape(-1)
        columns = columns + base * rng.integers(0, copies, columns.size)
        matrix = sp.csr_matrix((np.ones(rows.size, dtype=bool), (rows, columns)),
                               shape=(n_worlds, n_worlds))
        knowledge[agent] = SparseRelation(matrix)
    names = tuple(f"w{w}" for w in range(n_worlds))
    return KripkeModel(("a", "b"), names, ("p", "q"), base_valuation[origin], knowledge, (0,))


def small_models(count: int, seed: int) -> list[KripkeModel]:
    """``count`` 64-world models, each four shuffled bisimilar copies of a random 16-world model:
    three agents with random partitions (2 to 8 blocks), a sparse belief relation for one of
    them (edges to random copies), two atoms. Each contracts to at most 16 worlds."""
    rng = np.random.default_rng(seed)
    models = []
    for _ in range(count):
        origin = rng.permutation(64) % 16
        atoms = (rng.random((16, 2)) < 0.5)[origin]
        knowledge = {agent: Partition(rng.integers(0, rng.integers(2, 9), 16)[origin])
                     for agent in ("a", "b", "c")}
        sources, targets = rng.integers(0, 16, 24), rng.integers(0, 16, 24)
        copy_of = np.argsort(origin, kind="stable").reshape(16, 4)
        rows = np.flatnonzero(np.isin(origin, sources))
        edges = [(int(w), int(copy_of[t, rng.integers(0, 4)]))
                 for w in rows for t in targets[sources == origin[w]]]
        belief = {"a": SparseRelation.from_edges(edges, 64)}
        models.append(KripkeModel(("a", "b", "c"), tuple(f"w{k}" for k in range(64)),
                                  ("p", "q"), atoms, knowledge, (0,), belief))
    return models


def chain_model(n_worlds: int) -> KripkeModel:
    """One agent, edges w -> w+1, no atom: the worst case of refinement by rounds, where each
    round splits one world off the end of the chain (n rounds)."""
    edges = np.column_stack([np.arange(n_worlds - 1), np.arange(1, n_worlds)])
    relation = SparseRelation.from_edges(edges.tolist(), n_worlds)
    return KripkeModel(("a",), tuple(f"w{k}" for k in range(n_worlds)), (),
                       np.zeros((n_worlds, 0), dtype=bool), {"a": relation}, (0,))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    repeats = parser.parse_args().repeats

    print("muddy-children partition models (one agent per child)")
    print(f"{'children':>8} {'worlds':>7} {'valuation':>9} {'classes':>7} {'median s':>9}")
    for n_children in (10, 12, 14, 16):
        for valuation in ("all", "first", "nobody"):
            model = muddy_children_model(n_children, valuation)
            seconds = median_seconds(lambda model=model: contract(model), repeats)
            print(f"{n_children:>8} {model.n_worlds:>7} {valuation:>9} "
                  f"{contract(model).n_worlds:>7} {seconds:>9.4f}")

    print("\nrandom sparse models (two agents, ~3 successors each)")
    print(f"{'worlds':>7} {'copies':>6} {'classes':>7} {'median s':>9} {'us/world':>8}")
    for n_worlds in (1_000, 10_000, 100_000):
        for copies in (1, 10):
            model = random_sparse_model(n_worlds, seed=n_worlds, copies=copies)
            seconds = median_seconds(lambda model=model: contract(model), repeats)
            print(f"{n_worlds:>7} {copies:>6} {contract(model).n_worlds:>7} {seconds:>9.4f} "
                  f"{1e6 * seconds / n_worlds:>8.2f}")

    print("\nworst case: a chain, one world split off per round")
    print(f"{'worlds':>7} {'median s':>9} {'ms/round':>8}")
    for n_worlds in (250, 1_000, 4_000):
        model = chain_model(n_worlds)
        seconds = median_seconds(lambda model=model: contract(model), repeats)
        print(f"{n_worlds:>7} {seconds:>9.4f} {1e3 * seconds / n_worlds:>8.3f}")

    models = small_models(1_000, seed=0)
    seconds = median_seconds(lambda: [contract(m) for m in models], repeats)
    sizes = [contract(m).n_worlds for m in models]
    print(f"\n1,000 small models (64 worlds, 3 agents, one belief): {seconds:.3f} s in all, "
          f"{1e3 * seconds / len(models):.3f} ms per contraction "
          f"(contracted sizes {min(sizes)}..{max(sizes)})")


if __name__ == "__main__":
    main()
