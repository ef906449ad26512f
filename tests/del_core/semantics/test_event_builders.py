"""Event-model builders: their shape, and what agents know and believe after using them."""

from __future__ import annotations

import numpy as np
import pytest

from del_core.errors import ModelError
from del_core.models.event_builders import (
    announcement_event,
    factual_change_event,
    observed_action_event,
    private_announcement_event,
    semi_private_announcement_event,
)
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.update import announce, product_update, product_with_origins
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    Bottom,
    Knows,
    KnowsWhether,
    Not,
    Top,
)

p, q = Atom("p"), Atom("q")
AGENTS = ("a", "b")


def coin(agents: tuple[str, ...] = AGENTS) -> KripkeModel:
    """Two worlds, h (p) and t (not p), nobody can tell them apart, h actual."""
    return KripkeModel(agents=agents, world_names=("h", "t"), atoms=("p",),
                       valuation=np.array([[True], [False]]),
                       knowledge={agent: Partition.total(2) for agent in agents},
                       designated=(0,))


def test_announcement_event_is_one_public_event():
    event_model = announcement_event(p, AGENTS)
    assert event_model.event_names == ("e",) and event_model.designated == (0,)
    assert event_model.preconditions == (p,)
    assert all(event_model.knowledge[a] == Partition.total(1) for a in AGENTS)
    assert not event_model.belief and not event_model.changed_atoms()


def test_update_with_the_announcement_event_is_the_announcement_renamed():
    model = coin()
    updated, world_of, _ = product_with_origins(model, announcement_event(p, AGENTS))
    announced = announce(model, p)
    assert updated.world_names == tuple(f"{name}.e" for name in announced.world_names)
    assert [model.world_names[w] for w in world_of] == list(announced.world_names)
    assert updated.designated == announced.designated
    assert all(updated.knowledge[a] == announced.knowledge[a] for a in AGENTS)


def test_builders_accept_text_formulas():
    assert announcement_event("p & q", AGENTS).preconditions == (And((p, q)),)
    assert semi_private_announcement_event("!p", "a", AGENTS).preconditions == (Not(p),
                                                                                Not(Not(p)))
    assert dict(factual_change_event({"q": "p"}, AGENTS).postconditions[0]) == {"q": p}


def test_factual_change_makes_p_true_everywhere_and_everyone_sees_it():
    model = coin()
    after = product_update(model, factual_change_event({"p": True}, AGENTS))
    assert after.world_names == ("h.e", "t.e")
    assert after.check(Knows("a", p) & Knows("b", p))
    cleared = product_update(model, factual_change_event({"p": False, "q": p}, AGENTS))
    assert cleared.check(Knows("a", Not(p)))
    assert cleared.holds_at("h.e", q) and not cleared.holds_at("t.e", q)


def test_conditional_factual_change_happens_only_where_its_precondition_holds():
    event_model = factual_change_event({"q": Top()}, AGENTS, precondition=p)
    assert event_model.preconditions == (p,)
    after = product_update(coin(), event_model)
    assert after.world_names == ("h.e",) and after.check(q)


def test_semi_private_announcement_b_sees_that_a_learns_whether_p():
    event_model = semi_private_announcement_event(p, ("a",), AGENTS)
    assert event_model.event_names == ("yes", "no")
    assert event_model.designated == (0, 1)
    assert event_model.preconditions == (p, Not(p))
    model = coin().with_designated([0, 1])
    after = product_update(model, event_model)
    assert after.world_names == ("h.yes", "t.no") and after.designated == (0, 1)
    assert after.check(KnowsWhether("a", p))
    assert after.check(Knows("b", KnowsWhether("a", p)))
    assert not after.holds_at("h.yes", KnowsWhether("b", p))


def test_semi_private_announcement_to_several_learners():
    agents = ("a", "b", "c")
    event_model = semi_private_announcement_event(p, ("a", "b"), agents)
    assert event_model.knowledge["a"] == event_model.knowledge["b"] == Partition.identity(2)
    assert event_model.knowledge["c"] == Partition.total(2)


def test_private_announcement_others_believe_nothing_happened():
    event_model = private_announcement_event(p, ("a",), AGENTS)
    assert event_model.event_names == ("e", "skip")
    assert event_model.preconditions == (p, Top())
    assert event_model.designated == (0,)
    assert event_model.knowledge["a"] == Partition.identity(2)
    assert event_model.knowledge["b"] == Partition.total(2)
    assert event_model.belief["b"].edges().tolist() == [[0, 1], [1, 1]]
    after = product_update(coin(), event_model)
    assert after.world_names == ("h.e", "h.skip", "t.skip")
    assert after.check(Knows("a", p))
    assert after.check(Believes("b", Not(Knows("a", p))))
    assert after.check(Not(Knows("b", Knows("a", p))) & Not(Knows("b", Not(Knows("a", p)))))
    # a knows that b believes a is still ignorant.
    assert after.check(Knows("a", Believes("b", Not(Knows("a", p)))))


def test_observed_action_observers_see_which_event_others_believe_nothing_happened():
    flip = factual_change_event({"p": Not(p)}, AGENTS)
    event_model = observed_action_event(flip, "a")
    assert event_model.event_names == ("e", "skip")
    assert event_model.preconditions == (Top(), Top())
    assert dict(event_model.postconditions[1]) == {}
    after = product_update(coin(), event_model)
    assert after.world_names == ("h.e", "h.skip", "t.e", "t.skip")
    actual = after.world_names[after.designated[0]]
    assert actual == "h.e" and not after.holds_at(actual, p)
    assert after.check(Not(KnowsWhether("a", p)))
    assert after.check(Believes("b", Not(KnowsWhether("a", p))))
    assert after.check(Knows("a", Believes("b", Not(KnowsWhether("a", p)))))


def test_observed_action_keeps_the_observers_relations_and_beliefs():
    action = EventModel(
        agents=AGENTS, event_names=("x", "y"), preconditions=(p, Not(p)),
        postconditions=({}, {}),
        knowledge={"a": SparseRelation.from_edges([(0, 0), (0, 1), (1, 1)], 2),
                   "b": Partition.identity(2)},
        belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)}, designated=(0, 1))
    event_model = observed_action_event(action, ("a",))
    assert event_model.designated == (0, 1)
    assert event_model.knowledge["a"].edges().tolist() == [[0, 0], [0, 1], [1, 1], [2, 2]]
    assert event_model.belief["a"].edges().tolist() == [[0, 1], [1, 1], [2, 2]]
    assert event_model.knowledge["b"] == Partition.total(3)
    assert event_model.belief["b"].edges().tolist() == [[0, 2], [1, 2], [2, 2]]
    both = observed_action_event(action, AGENTS)
    assert both.knowledge["b"] == Partition(np.array([0, 1, 2]))
    assert set(both.belief) == {"a"}


def test_builder_errors_name_what_is_wrong():
    with pytest.raises(ModelError, match="at least one agent"):
        announcement_event(p, ())
    with pytest.raises(ModelError, match=r"learners 'z' not among the agents \(a, b\)"):
        semi_private_announcement_event(p, ("a", "z"), AGENTS)
    with pytest.raises(ModelError, match="observers 'z'"):
        private_announcement_event(p, "z", AGENTS)
    action = EventModel(agents=AGENTS, event_names=("skip",), preconditions=(Bottom(),),
                        postconditions=({},),
                        knowledge={a: Partition.total(1) for a in AGENTS}, designated=(0,))
    with pytest.raises(ModelError, match="already has an event named 'skip'"):
        observed_action_event(action, "a")


def test_factual_change_stores_atoms_by_their_valuation_key():
    change = factual_change_event({"track(A1, p11_2)": True, "A2 @ A1": "p", Atom("r"): False},
                                  AGENTS)
    assert dict(change.postconditions[0]) == {"track(A1,p11_2)": Top(), "A1@A2": p,
                                             "r": Bottom()}


def test_factual_change_makes_the_spelled_atom_true_where_formulas_look_for_it():
    model = KripkeModel(AGENTS, ("w",), ("track(A1,p11_2)",), np.array([[False]]),
                        {agent: Partition.total(1) for agent in AGENTS}, (0,))
    after = product_update(model, factual_change_event({"track(A1, p11_2)": True}, AGENTS))
    assert after.atoms == ("track(A1,p11_2)",) and after.check("track(A1,p11_2)")


@pytest.mark.parametrize(
    ("assignments", "message"),
    [
        ({"p &": True}, r"'p &' is not an atom: expected a formula after '&'"),
        ({"true": True}, r"'true' is not an atom: expected an atom"),
        ({"p": True, " p": False}, r"atom 'p' is assigned twice"),
        ({"track(A1,p)": True, "track(A1, p)": False}, r"atom 'track\(A1,p\)' is assigned twice"),
        ({3: True}, r"an atom is its text or an atom node, not int 3"),
    ],
)
def test_factual_change_refuses_what_is_not_one_atom(assignments, message):
    with pytest.raises(ModelError, match=r"^factual_change_event: " + message):
        factual_change_event(assignments, AGENTS)
