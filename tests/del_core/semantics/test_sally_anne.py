"""Sally-Anne false belief with factual change (examples.md): ``p`` Sally is in the room, ``t``
the marble is in the basket. Sally puts the marble in the basket, leaves, Anne moves it while
Sally does not see, Sally returns. Then Sally believes the marble is in the basket while it is in
the box."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from del_core.io import load_event_model, load_model
from del_core.models.event_builders import factual_change_event, observed_action_event
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import SparseRelation
from del_core.semantics.update import product_update
from del_core.syntax.formula import Atom, Believes, Bottom, Formula, Not, Top

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
STEPS = ("sally_put.json", "sally_leaves.json", "anne_moves.json", "sally_returns.json")
TEXT_CHECKS = [("!t", True), ("B_S t", True), ("B_A !t", True), ("B_A B_S t", True),
               ("B_S !t", False)]
p, t = Atom("p"), Atom("t")
AGENTS = ("S", "A")
CHECKS = [
    (Not(t), True),
    (Believes("S", t), True),
    (Believes("A", Not(t)), True),
    (Believes("A", Believes("S", t)), True),
    (Believes("S", Not(t)), False),
]


def loop(size: int = 1) -> SparseRelation:
    return SparseRelation.from_edges([(k, k) for k in range(size)], size)


def start() -> KripkeModel:
    """sally_start.json: one world ``w`` where Sally is in the room."""
    return KripkeModel(agents=AGENTS, world_names=("w",), atoms=("p",),
                       valuation=np.array([[True]]),
                       knowledge={agent: loop() for agent in AGENTS}, designated=(0,))


def public_change(atom: str, value: Formula) -> EventModel:
    """sally_put.json, sally_leaves.json, sally_returns.json: one event ``e``, seen by both."""
    return EventModel(agents=AGENTS, event_names=("e",), preconditions=(Top(),),
                      postconditions=({atom: value},),
                      knowledge={agent: loop() for agent in AGENTS}, designated=(0,))


def anne_moves() -> EventModel:
    """anne_moves.json: ``move`` (pre t, t := false) which Anne sees; Sally sees ``skip``."""
    return EventModel(
        agents=AGENTS, event_names=("move", "skip"), preconditions=(t, Top()),
        postconditions=({"t": Bottom()}, {}),
        knowledge={"A": loop(2), "S": SparseRelation.from_edges([(0, 1), (1, 1)], 2)},
        designated=(0,))


def story_as_in_the_files() -> KripkeModel:
    model = start()
    for event_model in (public_change("t", Top()), public_change("p", Bottom()), anne_moves(),
                        public_change("p", Top())):
        model = product_update(model, event_model)
    return model


def story_with_builders() -> KripkeModel:
    """The same story through the builders: Sally's ignorance is now S5 knowledge plus a false
    belief (she cannot tell the move from nothing, and believes nothing happened)."""
    model = start()
    model = product_update(model, factual_change_event({"t": True}, AGENTS))
    model = product_update(model, factual_change_event({"p": False}, AGENTS))
    move = factual_change_event({"t": False}, AGENTS, precondition=t)
    model = product_update(model, observed_action_event(move, "A"))
    return product_update(model, factual_change_event({"p": True}, AGENTS))


def story_from_the_files() -> KripkeModel:
    model = load_model(EXAMPLES / "sally_start.json")
    for step in STEPS:
        model = product_update(model, load_event_model(EXAMPLES / step))
    return model


@pytest.mark.parametrize(("formula", "expected"), TEXT_CHECKS)
def test_sally_anne_loaded_from_the_example_files(formula, expected):
    assert story_from_the_files().check(formula) is expected


def test_the_example_files_hold_the_models_built_here():
    assert load_model(EXAMPLES / "sally_start.json") == start()
    assert load_event_model(EXAMPLES / "anne_moves.json") == anne_moves()
    assert story_from_the_files() == story_as_in_the_files()


@pytest.mark.parametrize(("formula", "expected"), CHECKS, ids=[str(f) for f, _ in CHECKS])
def test_sally_anne_as_in_the_example_files(formula, expected):
    assert story_as_in_the_files().check(formula) is expected


@pytest.mark.parametrize(("formula", "expected"), CHECKS, ids=[str(f) for f, _ in CHECKS])
def test_sally_anne_with_builders(formula, expected):
    assert story_with_builders().check(formula) is expected


def test_the_updated_model_has_two_worlds():
    model = story_as_in_the_files()
    assert model.world_names == ("w.e.e.move.e", "w.e.e.skip.e")
    assert [model.world_names[w] for w in model.designated] == ["w.e.e.move.e"]
    assert model.true_atoms(0) == ("p",) and model.true_atoms(1) == ("p", "t")
    assert model.knowledge["S"].edges().tolist() == [[0, 1], [1, 1]]
    assert model.knowledge["A"].edges().tolist() == [[0, 0], [1, 1]]


def test_sally_knows_she_cannot_tell_with_builders():
    model = story_with_builders()
    assert model.n_worlds == 2
    assert not model.check(Believes("S", Not(t)))
    assert model.belief["S"].edges().tolist() == [[0, 1], [1, 1]]
