"""Hypothesis strategies for event models, so users can property-test their own updates.

>>> from hypothesis import given
>>> @given(event_models(agents=("a",), atoms=("p",), max_events=2))
... def test_designated_events_exist(event_model):
...     assert event_model.designated
>>> test_designated_events_exist()
"""

from __future__ import annotations

from collections.abc import Sequence

from hypothesis import strategies as st

from del_core.models.events import EventModel
from del_core.syntax.formula import Formula, Top
from del_core.testing.formulas import formulas as formula_strategy
from del_core.testing.models import FRAMES, relations

__all__ = ["event_models"]


@st.composite
def event_models(
    draw: st.DrawFn,
    agents: Sequence[str] = ("a", "b"),
    atoms: Sequence[str] = ("p", "q"),
    max_events: int = 3,
    frames: str = "mixed",
    with_postconditions: bool = True,
    with_beliefs: bool = True,
    *,
    belief_frames: str = "kd45",
    formulas: st.SearchStrategy[Formula] | None = None,
) -> EventModel:
    """Event models over ``agents`` with 1..max_events events named ``e0``, ``e1`` ...

    Preconditions (``true`` half the time, so products are rarely empty) and, when
    ``with_postconditions``, postconditions assigning a random subset of ``atoms`` come from
    ``formulas`` (default: ``del_core.testing.formulas`` over the agents and atoms, depth 2).
    Each agent's knowledge relation over events is of the frame class ``frames`` (as for
    ``kripke_models``: ``s5``, ``any``, ``kd45`` or ``mixed``); when ``with_beliefs``, a random
    subset of the agents also gets a belief relation of class ``belief_frames``. At least one
    event is designated.

    >>> from hypothesis import find
    >>> find(event_models(max_events=2), lambda e: e.n_events == 2).event_names
    ('e0', 'e1')
    """
    if frames not in FRAMES or belief_frames not in FRAMES:
        raise ValueError(f"frame classes are {', '.join(FRAMES)}")
    if max_events < 1:
        raise ValueError("an event model needs at least one event: max_events >= 1")
    agents, atoms = tuple(agents), tuple(atoms)
    drawn = formulas if formulas is not None else formula_strategy(agents, atoms, max_depth=2)
    size = draw(st.integers(1, max_events))
    preconditions = tuple(draw(st.one_of(st.just(Top()), drawn)) for _ in range(size))
    postconditions = []
    for _ in range(size):
        assigned = (draw(st.lists(st.sampled_from(atoms), unique=True))
                    if with_postconditions and atoms else [])
        postconditions.append({atom: draw(drawn) for atom in assigned})
    knowledge = {agent: draw(relations(size, frames)) for agent in agents}
    believers = draw(st.lists(st.sampled_from(agents), unique=True)) if with_beliefs else []
    belief = {agent: draw(relations(size, belief_frames)) for agent in believers}
    designated = draw(st.lists(st.integers(0, size - 1), min_size=1, unique=True))
    return EventModel(
        agents=agents,
        event_names=tuple(f"e{index}" for index in range(size)),
        preconditions=preconditions,
        postconditions=tuple(postconditions),
        knowledge=knowledge,
        designated=tuple(designated),
        belief=belief,
    )
