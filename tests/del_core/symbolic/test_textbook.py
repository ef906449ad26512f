"""The classic puzzles built directly as structures give the explicit models' answers, and
the structures' own rules (laws, observables, relations, errors) hold."""

from __future__ import annotations

import subprocess
import sys

import pytest

from del_core.budget import ModelTooLargeError
from del_core.errors import ModelError, UnknownAgentError, UpdateError
from del_core.examples import (
    dining_cryptographers,
    drinking_logicians,
    muddy_children,
    russian_cards,
)
from del_core.models.event_builders import factual_change_event, private_announcement_event
from del_core.semantics.checker import Checker
from del_core.symbolic import BeliefStructure, KnowledgeStructure, SymbolicChecker, announce
from del_core.symbolic.transformers import update
from del_core.symbolic.translation import to_explicit
from del_core.syntax.formula import Atom, Not


@pytest.mark.parametrize(("n", "muddy"), [(3, "110"), (4, "1011"), (5, "11111"), (6, "000100")])
def test_muddy_children_round_by_round_as_the_explicit_model(n, muddy):
    explicit = list(muddy_children.protocol(n, muddy))
    symbolic = list(muddy_children.symbolic_protocol(n, muddy))
    assert [s.n_worlds for s in symbolic] == [m.n_worlds for m in explicit]
    know = muddy_children.muddy_children_know(muddy, n)
    nobody = muddy_children.nobody_knows(n)
    assert [s.check(know) for s in symbolic] == [m.check(know) for m in explicit]
    assert [s.check(nobody) for s in symbolic] == [m.check(nobody) for m in explicit]
    assert [to_explicit(s) == m for s, m in zip(symbolic, explicit, strict=True)] == (
        [True] * len(explicit))


def test_muddy_children_at_forty_children_take_as_many_rounds_as_muddy_children():
    rounds = list(muddy_children.symbolic_protocol(40, muddy=range(0, 40, 4)))
    assert len(rounds) == 10
    assert rounds[-1].check(muddy_children.muddy_children_know(range(0, 40, 4), 40))
    assert not rounds[-2].check(muddy_children.muddy_children_know(range(0, 40, 4), 40))


def test_the_explicit_model_of_forty_children_is_refused_naming_the_symbolic_backend():
    with pytest.raises(ModelTooLargeError) as caught:
        muddy_children.initial_model(40)
    message = str(caught.value)
    assert "1,099,511,627,776 worlds" in message and "symbolic backend" in message


@pytest.mark.parametrize("thirsty", ["111", "101", "011", "000", "1111", "1110"])
def test_drinking_logicians_answer_alike(thirsty):
    n = len(thirsty)
    explicit = [a.text for a in drinking_logicians.answers(n, thirsty)]
    assert [a.text for a in drinking_logicians.answers(n, thirsty, symbolic=True)] == explicit


@pytest.mark.parametrize("hands", [
    russian_cards.CLASSIC_ANNOUNCEMENT,
    ("012", "345", "346", "356", "456"),
    ("012", "034", "056", "135", "146", "236"),
])
def test_russian_cards_announcements_are_judged_alike(hands):
    structure = russian_cards.knowledge_structure()
    assert structure.n_worlds == 140
    assert russian_cards.is_safe(hands, structure) == russian_cards.is_safe(hands)


def test_russian_cards_bob_then_knows_and_carol_does_not():
    after = announce(russian_cards.knowledge_structure(),
                     russian_cards.alice_announces(russian_cards.CLASSIC_ANNOUNCEMENT))
    assert after.n_worlds == 20
    assert after.check(russian_cards.bob_knows_alice_hand(7))
    assert after.check(russian_cards.carol_ignorant(7))
    assert not after.check(russian_cards.alice_knows_bob_hand(7))


@pytest.mark.parametrize(("payer", "heads"), [(None, set()), (1, {2}), (3, {1, 3}), (2, {1})])
def test_dining_cryptographers_stay_anonymous(payer, heads):
    structure = dining_cryptographers.knowledge_structure(3, payer, heads)
    model = dining_cryptographers.initial_model(3, payer, heads)
    assert structure.n_worlds == model.n_worlds == 32
    after_symbolic = dining_cryptographers.announce_all(structure)
    after_explicit = dining_cryptographers.announce_all(model)
    assert after_symbolic.n_worlds == after_explicit.n_worlds
    formulas = [dining_cryptographers.anonymity(3),
                dining_cryptographers.everyone_knows_whether_a_cryptographer_paid(3),
                "K_d1 paid2 | K_d1 paid3", "C_{d1,d2,d3} (nsa | paid1 | paid2 | paid3)"]
    for formula in formulas:
        assert after_symbolic.check(formula) == after_explicit.check(formula)
    assert after_symbolic.check(dining_cryptographers.anonymity(3))


def test_dining_cryptographers_at_twenty():
    after = dining_cryptographers.announce_all(
        dining_cryptographers.knowledge_structure(20, payer=7, heads={1, 2, 3}))
    assert after.check(dining_cryptographers.anonymity(20))
    assert after.check(dining_cryptographers.everyone_knows_whether_a_cryptographer_paid(20))


def test_factual_change_keeps_what_agents_saw_before():
    light = KnowledgeStructure(["on", "q"], "true", {"a": ["on"], "b": []}, actual=["q"])
    flip = factual_change_event({"on": Not(Atom("on"))}, ("a", "b"))
    after = update(light, flip)
    assert after.check("on & K_a on & !K_b on & K_b (K_a on | K_a !on)")
    events = {"F": flip}
    checker = SymbolicChecker(light, events)
    assert checker.check("[F] K_a on") and checker.check("[F:e] !on -> false | K_a on")
    assert not checker.check("<F> K_b on")


def test_private_announcement_gives_false_beliefs_over_primed_twins():
    coin = KnowledgeStructure(["p"], "true", {"a": [], "b": []}, actual=["p"])
    told = private_announcement_event(Atom("p"), ("a",), ("a", "b"))
    after = update(coin, told)
    assert set(after.belief) == {"b"}
    explicit = Checker(to_explicit(after))
    for formula in ["K_a p", "B_b K_a p", "B_b !K_a p", "K_b K_a p", "B_a B_b !K_a p",
                    "CB_{a,b} p"]:
        assert after.check(formula) == explicit.check(formula), formula
    assert after.check("K_a p & B_b !K_a p")


def test_arbitrary_event_relations_make_belief_structures():
    coin = KnowledgeStructure(["p"], "true", {"a": [], "b": ["p"]}, actual=["p"])
    from del_core.models.events import EventModel
    from del_core.models.relations import Partition, SparseRelation

    lie = EventModel(("a", "b"), ("true", "lie"), (Atom("p"), Not(Atom("p"))), ({}, {}),
                     {"a": SparseRelation.from_edges([(0, 0), (1, 0)], 2),
                      "b": Partition.identity(2)}, (0,))
    after = update(coin, lie)
    assert isinstance(after, BeliefStructure)
    explicit = Checker(to_explicit(after))
    for formula in ["K_a p", "K_b p", "K_a K_b p", "C_{a,b} p", "D_{a,b} p"]:
        assert after.check(formula) == explicit.check(formula), formula


def test_belief_structures_quantify_over_primed_twins():
    dream = BeliefStructure(["p"], "true", {"a": "p'", "b": "p <-> p'"}, actual=[])
    assert dream.check("!p & K_a p & K_a K_a p & !K_b p & K_b !p")
    assert dream.valid("K_a p") and not dream.valid("p")


def test_every_static_operator_on_a_small_structure():
    structure = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"], "b": ["q"]},
                                   actual=["p", "q"])
    checker = SymbolicChecker(structure)
    explicit = Checker(to_explicit(structure))
    formulas = ["K_a p", "Kw_b q", "E_{a,b} (p | q)", "D_{a,b} (p & q)", "C_{a,b} (p | q)",
                "C_{a,b} p", "B_a p", "CB_{a,b} (p|q)", "p -> q", "p <-> q", "[!p] K_b q",
                "<!!q> K_b p", "[!false] false", "<!false> true"]
    for formula in formulas:
        assert checker.check(formula) == explicit.check(formula), formula
    assert checker.worlds_where("K_a p") == explicit.worlds_where("K_a p")


@pytest.mark.parametrize(("build", "message"), [
    (lambda: KnowledgeStructure(["p", "p"], "true", {"a": []}), "vocabulary: 'p' listed twice"),
    (lambda: KnowledgeStructure(["p"], "true", {"a": ["q"]}), "'q' is not in the vocabulary"),
    (lambda: KnowledgeStructure(["p"], "p & !p", {"a": []}), "unsatisfiable"),
    (lambda: KnowledgeStructure(["p"], "p", {"a": []}, actual=[]), "does not satisfy the law"),
    (lambda: KnowledgeStructure(["p"], "K_a p", {"a": []}), "not a Boolean formula"),
    (lambda: KnowledgeStructure(["p"], "true", {"a": []}, actual=["r"]),
     "'r' is not in the vocabulary"),
])
def test_bad_structures_are_refused_with_a_reason(build, message):
    with pytest.raises(ModelError, match=message):
        build()


def test_unknown_agents_and_impossible_announcements_are_errors():
    structure = KnowledgeStructure(["p"], "true", {"a": ["p"]}, actual=["p"])
    with pytest.raises(UnknownAgentError, match="unknown agent 'z'"):
        structure.check("K_z p")
    with pytest.raises(UpdateError, match="false at every designated world"):
        announce(structure, "!p")
    with pytest.raises(ModelError, match="no such world 'w2'"):
        structure.holds_at("w2", "p")


def test_importing_without_dd_names_the_symbolic_extra():
    code = ("import sys; sys.modules['dd'] = None\n"
            "try:\n    import del_core.symbolic\n"
            "except Exception as error:\n    print(type(error).__name__, error)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout == ("MissingExtraError del_core.symbolic needs dd.cudd, which the "
                             "'symbolic' extra installs: pip install 'epiplan[symbolic]'\n")
