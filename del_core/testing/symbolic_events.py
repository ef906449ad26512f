"""Hypothesis strategies for symbolic event models (knowledge and belief transformers), so
users can property-test updates that never list their events.

>>> from hypothesis import given
>>> from del_core.errors import ModelError
>>> @given(symbolic_event_models(agents=("a",), atoms=("p",)))
... def test_events_are_valuations(transformer):
...     try:
...         listed = transformer.to_event_model()
...     except ModelError:  # the law allows no event, or none is designated
...         return
...     assert len(listed.event_names) <= 2 ** len(transformer.event_vocabulary)
>>> test_events_are_valuations()
"""

from __future__ import annotations

from collections.abc import Sequence

from hypothesis import strategies as st

from del_core.models.symbolic_events import (
    BeliefTransformer,
    KnowledgeTransformer,
    SymbolicEventModel,
    literal,
)
from del_core.syntax.formula import And, Atom, Bottom, Formula, Iff, Not, Or, Top
from del_core.testing.formulas import formulas as formula_strategy

__all__ = ["boolean_formulas", "symbolic_event_models"]


def boolean_formulas(atoms: Sequence[str]) -> st.SearchStrategy[Formula]:
    """Boolean formulas (connectives and constants) over ``atoms``, at most six leaves."""
    leaves: st.SearchStrategy[Formula] = st.one_of(
        st.sampled_from([Top(), Bottom()]),
        *([st.sampled_from([Atom(atom) for atom in atoms])] if atoms else []))
    return st.recursive(leaves, lambda inner: st.one_of(
        inner.map(Not),
        st.tuples(inner, inner).map(And),
        st.tuples(inner, inner).map(Or),
        st.tuples(inner, inner).map(lambda pair: Iff(*pair))), max_leaves=6)


@st.composite
def symbolic_event_models(
    draw: st.DrawFn,
    agents: Sequence[str] = ("a", "b"),
    atoms: Sequence[str] = ("p", "q"),
    event_atoms: Sequence[str] = ("x", "y"),
    kind: str = "any",
    with_postconditions: bool = True,
    with_beliefs: bool = True,
) -> SymbolicEventModel:
    """Transformers over ``agents`` with some of ``event_atoms`` as their event vocabulary.

    The event law is a disjunction of clauses "these event literals, and this precondition"
    (preconditions from ``del_core.testing.formulas`` over the agents and atoms, depth 1, so
    modal ones too); postconditions assign a random subset of ``atoms`` to formulas that mix
    event atoms with such preconditions. ``kind`` is ``knowledge`` (observables: a random
    subset of the event atoms per agent), ``belief`` (a random Boolean relation over the
    event atoms and their primed copies) or ``any``; with ``with_beliefs`` some agents get a
    belief relation. The designated formula is a random Boolean formula over the event atoms
    or true; it may designate no event the law allows (filter with ``assume`` if needed).
    """
    if kind not in ("knowledge", "belief", "any"):
        raise ValueError("kind is knowledge, belief or any")
    agents = tuple(agents)
    events = tuple(draw(st.lists(st.sampled_from(tuple(event_atoms)), unique=True,
                                 max_size=len(event_atoms))))
    preconditions = st.one_of(st.just(Top()), formula_strategy(agents, tuple(atoms),
                                                               max_depth=1))
    event_literals = st.lists(st.tuples(st.sampled_from(events), st.booleans()),
                              max_size=len(events)) if events else st.just([])

    def clause(literals: list[tuple[str, bool]], pre: Formula) -> Formula:
        parts = tuple(literal(name, value) for name, value in dict(literals).items())
        return And((*parts, pre)) if parts else pre

    clauses = draw(st.lists(st.builds(clause, event_literals, preconditions),
                            min_size=1, max_size=3))
    law = clauses[0] if len(clauses) == 1 else Or(tuple(clauses))
    post: dict[str, Formula] = {}
    if with_postconditions:
        for atom in draw(st.lists(st.sampled_from(tuple(atoms)), unique=True)):
            mixed = st.one_of(boolean_formulas(events), preconditions,
                              st.tuples(boolean_formulas(events), preconditions).map(
                                  lambda pair: Iff(*pair)))
            post[atom] = draw(mixed)
    twins = events + tuple(f"{name}__primed" for name in events)
    belief = {}
    if with_beliefs and events:
        for agent in draw(st.lists(st.sampled_from(agents), unique=True)):
            belief[agent] = draw(boolean_formulas(twins))
    designated = draw(st.one_of(st.just(Top()), boolean_formulas(events)))
    chosen = draw(st.sampled_from(("knowledge", "belief"))) if kind == "any" else kind
    if chosen == "knowledge":
        observables = {agent: draw(st.lists(st.sampled_from(events), unique=True))
                       if events else [] for agent in agents}
        return KnowledgeTransformer(agents, events, law, observables=observables,
                                    postconditions=post, designated=designated, belief=belief)
    relations = {agent: draw(boolean_formulas(twins)) for agent in agents}
    return BeliefTransformer(agents, events, law, relations=relations, postconditions=post,
                             designated=designated, belief=belief)
