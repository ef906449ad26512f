"""Hypothesis strategies for event models, so users can property-test their own updates.

>>> from hypothesis import given
>>> @given(event_models(agents=("a",), atoms=("p",), max_events=2))
... def test_designated_events_exist(event_model):
...     assert event_model.designated
>>> test_designated_events_exist()
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from hypothesis import strategies as st

from del_core.models.events import EventModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    Bottom,
    Formula,
    Knows,
    Not,
    Or,
    Top,
)

__all__ = ["FRAMES", "event_models", "event_formulas", "relations"]

#: The kinds of relation the strategies draw: ``s5`` a partition, ``kd45`` a serial, transitive
#: and euclidean sparse relation, ``any`` an arbitrary sparse relation (dead ends allowed).
FRAMES = ("s5", "kd45", "any")


def event_formulas(
    agents: Sequence[str] = ("a", "b"), atoms: Sequence[str] = ("p", "q"), *, modal: bool = True,
    max_leaves: int = 6,
) -> st.SearchStrategy[Formula]:
    """Small formulas over ``atoms``: constants, atoms, ¬, ∧, ∨ and, when ``modal``, K_a and
    B_a for the given agents (the shapes preconditions and postconditions usually take)."""
    leaves = st.one_of(st.sampled_from([Atom(atom) for atom in atoms]),
                       st.sampled_from([Top(), Bottom()]))

    def extend(children: st.SearchStrategy[Formula]) -> st.SearchStrategy[Formula]:
        pairs = st.tuples(children, children)
        branches = [
            children.map(Not),
            pairs.map(And),
            pairs.map(Or),
        ]
        if modal and agents:
            branches.append(st.builds(Knows, st.sampled_from(tuple(agents)), children))
            branches.append(st.builds(Believes, st.sampled_from(tuple(agents)), children))
        return st.one_of(*branches)

    return st.recursive(leaves, extend, max_leaves=max_leaves)


@st.composite
def relations(draw: st.DrawFn, size: int, frames: Sequence[str] = FRAMES) -> Relation:
    """A relation over 0..size-1 of one of the given frame kinds (see ``FRAMES``)."""
    unknown = sorted(set(frames) - set(FRAMES))
    if unknown or not frames:
        raise ValueError(f"frames must be a non-empty selection of {', '.join(FRAMES)}, "
                         f"got {list(frames)}")
    frame = draw(st.sampled_from(tuple(frames)))
    if frame == "s5":
        labels = draw(st.lists(st.integers(0, max(size - 1, 0)), min_size=size, max_size=size))
        return Partition(np.array(labels, dtype=np.int64))
    if frame == "kd45":
        # Every cluster points to a non-empty subset of itself: serial, transitive, euclidean.
        clusters = draw(st.lists(st.integers(0, max(size - 1, 0)), min_size=size, max_size=size))
        edges = []
        for cluster in set(clusters):
            members = [w for w in range(size) if clusters[w] == cluster]
            targets = draw(st.lists(st.sampled_from(members), min_size=1, unique=True))
            edges.extend((w, v) for w in members for v in targets)
        return SparseRelation.from_edges(edges, size)
    pairs = st.tuples(st.integers(0, size - 1), st.integers(0, size - 1))
    edges = draw(st.lists(pairs, max_size=size * size, unique=True)) if size else []
    return SparseRelation.from_edges(edges, size)


@st.composite
def event_models(
    draw: st.DrawFn,
    agents: Sequence[str] = ("a", "b"),
    atoms: Sequence[str] = ("p", "q"),
    max_events: int = 3,
    frames: Sequence[str] = FRAMES,
    with_postconditions: bool = True,
    with_beliefs: bool = True,
    formulas: st.SearchStrategy[Formula] | None = None,
) -> EventModel:
    """Event models over ``agents`` with 1..max_events events named ``e0``, ``e1`` ...

    Preconditions (``true`` with a fair chance, so products are rarely empty) and, when
    ``with_postconditions``, postconditions assigning a subset of ``atoms`` are drawn from
    ``formulas`` (default: ``event_formulas(agents, atoms)``). Each agent's knowledge relation,
    and when ``with_beliefs`` possibly a separate belief relation, is of a kind in ``frames``.
    At least one event is designated.
    """
    formula_strategy = formulas if formulas is not None else event_formulas(agents, atoms)
    size = draw(st.integers(1, max_events))
    preconditions = tuple(
        draw(st.one_of(st.just(Top()), formula_strategy)) for _ in range(size)
    )
    postconditions = []
    for _ in range(size):
        assigned = draw(st.lists(st.sampled_from(tuple(atoms)), unique=True)) if (
            with_postconditions and atoms) else []
        postconditions.append({atom: draw(formula_strategy) for atom in assigned})
    knowledge = {agent: draw(relations(size, frames)) for agent in agents}
    belief = {}
    if with_beliefs:
        for agent in draw(st.lists(st.sampled_from(tuple(agents)), unique=True)):
            belief[agent] = draw(relations(size, frames))
    designated = draw(st.lists(st.integers(0, size - 1), min_size=1, unique=True))
    return EventModel(
        agents=tuple(agents),
        event_names=tuple(f"e{index}" for index in range(size)),
        preconditions=preconditions,
        postconditions=tuple(postconditions),
        knowledge=knowledge,
        designated=tuple(designated),
        belief=belief,
    )
