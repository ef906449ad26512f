"""Dynamic modalities: public announcements and event-model updates inside formulas."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from reference_semantics import extension as reference_extension

from del_core.errors import ModelError, UpdateError
from del_core.models.event_builders import (
    announcement_event,
    factual_change_event,
    private_announcement_event,
    semi_private_announcement_event,
)
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.checker import Checker, extension
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    Atom,
    Believes,
    Bottom,
    CommonKnowledge,
    EventUpdate,
    EventUpdateDual,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Top,
)
from del_core.testing.events import event_models
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")
p, q = Atom("p"), Atom("q")


def coin() -> KripkeModel:
    """Four worlds over p, q; a observes q, b observes nothing."""
    valuation = np.array([[False, False], [False, True], [True, False], [True, True]])
    return KripkeModel(AGENTS, ("w00", "w01", "w10", "w11"), ATOMS, valuation,
                       {"a": Partition(np.array([0, 1, 0, 1])), "b": Partition.total(4)},
                       designated=(3,))


def values(model, formula, events=None) -> list[bool]:
    return extension(model, formula, events).tolist()


def valid(model, formula, events=None) -> bool:
    return bool(extension(model, formula, events).all())


# -- announcements -------------------------------------------------------------------------------


def test_announcement_restricts_then_maps_back():
    model = coin()
    assert values(model, Knows("a", p)) == [False] * 4
    assert values(model, Announcement(p, Knows("a", p))) == [True] * 4
    assert values(model, AnnouncementDual(p, Knows("a", p))) == [False, False, True, True]
    # After announcing q, a knows q trivially; b learns q too.
    assert values(model, Announcement(q, Knows("b", q))) == [True] * 4
    assert values(model, AnnouncementDual(q, Knows("b", p))) == [False] * 4
    # An announcement false at a world makes the box true and the diamond false there.
    assert values(model, Announcement(Bottom(), Bottom())) == [True] * 4
    assert values(model, AnnouncementDual(Top(), Top())) == [True] * 4


def test_announcements_nest_and_change_common_knowledge():
    model = coin()
    group = ("a", "b")
    assert values(model, CommonKnowledge(group, Implies(p, q))) == [False] * 4
    after = Announcement(Implies(p, q), CommonKnowledge(group, Implies(p, q)))
    assert values(model, after) == [True] * 4
    # Moore: announcing "p and b does not know p" makes it false.
    moore = And((p, Not(Knows("b", p))))
    assert values(model, AnnouncementDual(moore, moore)) == [False] * 4
    assert values(model, Announcement(p, Announcement(q, Knows("b", And((p, q)))))) == [True] * 4


def test_announcement_models_are_built_once():
    checker = Checker(coin())
    first = checker.after_announcement(p)
    checker.extension(And((Announcement(p, q), AnnouncementDual(p, Knows("a", q)))))
    assert checker.after_announcement(p) is first
    assert first.checker.model.world_names == ("w10", "w11")
    assert first.kept.tolist() == [2, 3]


def test_deeply_nested_announcements():
    model = coin()
    formula = Knows("a", p)
    for _ in range(3_000):
        formula = Announcement(p, formula)
    assert values(model, formula) == [True] * 4


# -- event models --------------------------------------------------------------------------------


def test_public_event_is_the_announcement():
    model = coin()
    events = {"A": announcement_event(p, AGENTS)}
    for operand in (Knows("a", p), Knows("b", q), CommonKnowledge(AGENTS, p)):
        assert values(model, EventUpdate("A", "e", operand), events) == values(
            model, Announcement(p, operand))
        assert values(model, EventUpdateDual("A", None, operand), events) == values(
            model, AnnouncementDual(p, operand))


def test_private_announcement_leaves_the_other_agent_ignorant():
    model = coin()
    events = {"P": private_announcement_event(p, ("b",), AGENTS)}
    after = And((Knows("b", p), Not(Knows("a", p)), Believes("a", Not(Knows("b", p)))))
    assert values(model, EventUpdate("P", "e", after), events) == [True] * 4
    assert values(model, EventUpdateDual("P", "e", Top()), events) == [False, False, True, True]
    # The skip event is executable everywhere, and after it b still does not know p.
    assert values(model, EventUpdateDual("P", "skip", Not(Knows("b", p))), events) == [True] * 4


def test_semi_private_announcement_and_designated_events():
    model = coin()
    events = {"S": semi_private_announcement_event(p, ("b",), AGENTS)}
    learns = KnowsWhether("b", p)
    assert values(model, EventUpdate("S", None, learns), events) == [True] * 4
    assert values(model, EventUpdate("S", None, Knows("a", KnowsWhether("b", p))),
                  events) == [True] * 4
    assert values(model, EventUpdate("S", None, KnowsWhether("a", p)), events) == [False] * 4
    # [S:yes] is vacuous where p is false; <S:no> needs p false.
    assert values(model, EventUpdate("S", "yes", Bottom()), events) == [True, True, False, False]
    assert values(model, EventUpdateDual("S", "no", Top()), events) == [True, True, False, False]


def test_factual_change():
    model = coin()
    events = {"F": factual_change_event({"p": Not(p), "r": q}, AGENTS)}
    assert values(model, EventUpdate("F", "e", Not(p)), events) == values(model, p)
    assert values(model, EventUpdate("F", None, Iff(Atom("r"), q)), events) == [True] * 4
    assert values(model, EventUpdate("F", "e", KnowsWhether("a", Atom("r"))), events) == [True] * 4


def test_event_products_are_built_once_and_nest():
    model = coin()
    events = {"F": factual_change_event({"p": Not(p)}, AGENTS)}
    checker = Checker(model, events)
    twice = EventUpdate("F", "e", EventUpdate("F", "e", p))
    assert checker.extension(twice).tolist() == values(model, p)
    product = checker.after_update("F")
    checker.extension(EventUpdateDual("F", None, q))
    assert checker.after_update("F") is product
    assert product.checker.after_update("F").checker.model.world_names[0] == "w00.e.e"


def test_unknown_event_models_and_events_are_errors_naming_them():
    model = coin()
    with pytest.raises(ModelError, match="'Missing'"):
        extension(model, EventUpdate("Missing", None, p))
    events = {"A": announcement_event(p, AGENTS)}
    with pytest.raises(ModelError, match=r"'nope'.*'A'"):
        extension(model, EventUpdateDual("A", "nope", p), events)


def test_event_model_with_other_agents_is_an_update_error():
    events = {"A": announcement_event(p, ("a",))}
    with pytest.raises(UpdateError, match="'b'"):
        extension(coin(), EventUpdate("A", None, p), events)


# -- laws as properties --------------------------------------------------------------------------


models = kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                       belief_frames="mixed", max_worlds=5)
small = formulas(agents=AGENTS, atoms=ATOMS, max_depth=2)
small_dynamic = formulas(agents=AGENTS, atoms=ATOMS, max_depth=2, dynamic=True)


@given(models, formulas(agents=AGENTS, atoms=ATOMS, max_depth=3, dynamic=True))
def test_announcements_agree_with_the_reference(model, formula):
    assert values(model, formula) == reference_extension(model, formula)




@given(models, small_dynamic, small_dynamic, st.sampled_from(AGENTS))
def test_reduction_axioms_with_compound_operands(model, phi, psi, agent):
    assert valid(model, Iff(Announcement(phi, Knows(agent, psi)),
                            Implies(phi, Knows(agent, Announcement(phi, psi)))))
    assert valid(model, Iff(Announcement(phi, Not(psi)),
                            Implies(phi, Not(Announcement(phi, psi)))))
    assert valid(model, Iff(Announcement(phi, And((psi, q))),
                            And((Announcement(phi, psi), Announcement(phi, q)))))
    assert valid(model, Iff(AnnouncementDual(phi, psi), And((phi, Announcement(phi, psi)))))
    assert valid(model, Iff(AnnouncementDual(phi, psi), Not(Announcement(phi, Not(psi)))))




@st.composite
def models_events_and_formulas(draw):
    model = draw(models)
    event_model = draw(event_models(agents=AGENTS, atoms=ATOMS, max_events=3))
    formula = draw(formulas(agents=AGENTS, atoms=ATOMS, max_depth=3, dynamic=True,
                            event_models={"E": event_model.event_names}))
    return model, {"E": event_model}, formula


@given(models_events_and_formulas())
def test_event_modalities_agree_with_the_reference(case):
    model, events, formula = case
    assert values(model, formula, events) == reference_extension(model, formula, events)


@given(models, event_models(agents=AGENTS, atoms=ATOMS, max_events=3), small)
def test_event_dualities(model, event_model, psi):
    events = {"E": event_model}
    for event in (*event_model.event_names, None):
        assert valid(model, Iff(EventUpdateDual("E", event, psi),
                                Not(EventUpdate("E", event, Not(psi)))), events)
    designated = [EventUpdate("E", event_model.event_names[e], psi)
                  for e in event_model.designated]
    every = designated[0] if len(designated) == 1 else And(tuple(designated))
    assert valid(model, Iff(EventUpdate("E", None, psi), every), events)
    for index, name in enumerate(event_model.event_names):
        pre = event_model.preconditions[index]
        assert valid(model, Iff(EventUpdateDual("E", name, Top()), pre), events)
