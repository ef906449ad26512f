"""Hypothesis strategies for Kripke models, so users can property-test their own formulas.

``kripke_models(...)`` draws small models: S5 frames (every agent's knowledge a ``Partition``),
arbitrary frames (any sparse relation, dead ends and all), KD45 frames (serial, transitive,
euclidean sparse relations) or a mix, optionally with a separate belief relation per agent.

>>> from hypothesis import given
>>> @given(kripke_models(frames="s5"))
... def test_knowledge_is_factive(model):
...     from del_core.semantics.checker import extension
...     from del_core.syntax.formula import Atom, Knows
...     assert not (extension(model, Knows("a", Atom("p"))) & ~extension(model, Atom("p"))).any()
>>> test_knowledge_is_factive()
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp
from hypothesis import strategies as st

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation

__all__ = [
    "FRAMES",
    "partitions",
    "sparse_relations",
    "kd45_relations",
    "relations",
    "kripke_models",
    "pointed_models",
]

#: The frame classes ``kripke_models`` draws from.
FRAMES = ("s5", "any", "kd45", "mixed")


def partitions(n_worlds: int) -> st.SearchStrategy[Partition]:
    """Equivalence relations (S5) over n worlds, as partitions.

    >>> from hypothesis import find
    >>> find(partitions(3), lambda partition: partition.n_blocks == 2).n_worlds
    3
    """
    labels = st.lists(st.integers(0, max(n_worlds - 1, 0)), min_size=n_worlds,
                      max_size=n_worlds)
    return labels.map(lambda values: Partition(np.array(values, dtype=np.int64)))


def sparse_relations(n_worlds: int) -> st.SearchStrategy[SparseRelation]:
    """Arbitrary relations over n worlds (not necessarily serial, reflexive or transitive).

    >>> from hypothesis import find
    >>> find(sparse_relations(3), lambda relation: relation.edge_count() == 0).edges().tolist()
    []
    """
    cells = st.lists(st.booleans(), min_size=n_worlds * n_worlds, max_size=n_worlds * n_worlds)
    return cells.map(lambda values: SparseRelation(
        sp.csr_matrix(np.array(values, dtype=bool).reshape(n_worlds, n_worlds))))


@st.composite
def kd45_relations(draw: st.DrawFn, n_worlds: int) -> SparseRelation:
    """Serial, transitive and euclidean relations over n worlds (belief frames).

    Each world gets a cluster label and a flag; within a cluster the flagged worlds (or, if none
    is flagged, the cluster's smallest world) are the ones every member of the cluster
    considers possible: w R v iff w, v share the cluster and v is one of its believed worlds.

    >>> from hypothesis import find
    >>> relation = find(kd45_relations(4), lambda relation: relation.edge_count() > 4)
    >>> bool((relation.matrix.sum(axis=1) > 0).all())
    True
    """
    labels = np.array(draw(st.lists(st.integers(0, max(n_worlds - 1, 0)),
                                    min_size=n_worlds, max_size=n_worlds)), dtype=np.int64)
    believed = np.array(draw(st.lists(st.booleans(), min_size=n_worlds, max_size=n_worlds)),
                        dtype=bool)
    clusters, first = np.unique(labels, return_index=True)
    flagged = np.bincount(np.searchsorted(clusters, labels), weights=believed,
                          minlength=len(clusters))
    believed[first[flagged == 0]] = True
    same_cluster = labels[:, None] == labels[None, :]
    return SparseRelation(sp.csr_matrix(same_cluster & believed[None, :]))


def relations(n_worlds: int, frames: str = "s5") -> st.SearchStrategy[Relation]:
    """Relations over n worlds of one frame class of ``FRAMES``.

    >>> from hypothesis import find
    >>> isinstance(find(relations(2, "s5"), lambda relation: True), Partition)
    True
    """
    if frames == "s5":
        return partitions(n_worlds)
    if frames == "any":
        return sparse_relations(n_worlds)
    if frames == "kd45":
        return kd45_relations(n_worlds)
    if frames == "mixed":
        return st.one_of(partitions(n_worlds), sparse_relations(n_worlds),
                         kd45_relations(n_worlds))
    raise ValueError(f"unknown frame class {frames!r}: choose one of {', '.join(FRAMES)}")


@st.composite
def kripke_models(
    draw: st.DrawFn,
    agents: Sequence[str] = ("a", "b"),
    atoms: Sequence[str] = ("p", "q"),
    max_worlds: int = 6,
    frames: str = "s5",
    separate_beliefs: bool = False,
    pointed: bool = True,
    *,
    min_worlds: int = 1,
    belief_frames: str = "kd45",
) -> KripkeModel:
    """Kripke models with worlds ``w0``, ``w1``, ... (between ``min_worlds`` and ``max_worlds``),
    a random valuation of ``atoms`` and one knowledge relation per agent of the class
    ``frames`` (``"s5"``: partitions, ``"any"``: arbitrary sparse relations, ``"kd45"``,
    ``"mixed"``: a different class per agent).

    With ``separate_beliefs`` every agent also gets a belief relation of class
    ``belief_frames`` (KD45 by default); otherwise belief is knowledge. With ``pointed`` the
    model has one or more designated worlds, without it none.

    >>> from hypothesis import find
    >>> model = find(kripke_models(agents=("a",), atoms=("p",), max_worlds=3),
    ...              lambda model: model.n_worlds == 3)
    >>> model.agents, model.world_names, len(model.designated) >= 1
    (('a',), ('w0', 'w1', 'w2'), True)
    """
    if frames not in FRAMES or belief_frames not in FRAMES:
        raise ValueError(f"frame classes are {', '.join(FRAMES)}")
    if not 1 <= min_worlds <= max_worlds:
        raise ValueError("need 1 <= min_worlds <= max_worlds")
    agents, atoms = tuple(agents), tuple(atoms)
    n = draw(st.integers(min_worlds, max_worlds))
    cells = draw(st.lists(st.booleans(), min_size=n * len(atoms), max_size=n * len(atoms)))
    valuation = np.array(cells, dtype=bool).reshape(n, len(atoms))
    knowledge = {agent: draw(relations(n, frames)) for agent in agents}
    belief = ({agent: draw(relations(n, belief_frames)) for agent in agents}
              if separate_beliefs else {})
    designated: tuple[int, ...] = ()
    if pointed:
        designated = tuple(sorted(draw(st.sets(st.integers(0, n - 1), min_size=1))))
    return KripkeModel(
        agents=agents,
        world_names=tuple(f"w{index}" for index in range(n)),
        atoms=atoms,
        valuation=valuation,
        knowledge=knowledge,
        designated=designated,
        belief=belief,
    )


@st.composite
def pointed_models(draw: st.DrawFn, **options: object) -> tuple[KripkeModel, int]:
    """A model of ``kripke_models(**options)`` and one of its worlds (an index).

    >>> from hypothesis import find
    >>> model, world = find(pointed_models(max_worlds=2), lambda pair: pair[1] == 1)
    >>> model.n_worlds
    2
    """
    model = draw(kripke_models(**options))
    return model, draw(st.integers(0, model.n_worlds - 1))
