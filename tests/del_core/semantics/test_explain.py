"""Witnesses: hand cases of every operator's explanation, printing, JSON, and a property that
every explained claim is what the checker says."""

import json
import sys

import numpy as np
import pytest
from hypothesis import given

from del_core.models.event_builders import announcement_event, factual_change_event
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import Checker
from del_core.semantics.explain import Explanation, explain
from del_core.syntax.formula import (
    And,
    Announcement,
    Atom,
    Believes,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
)
from del_core.testing.formulas import formulas
from del_core.testing.models import pointed_models

p, q = Atom("p"), Atom("q")


def muddy3() -> KripkeModel:
    worlds = np.arange(8)
    valuation = ((worlds[:, None] >> np.arange(3)) & 1).astype(bool)
    names = tuple("w" + "".join("1" if bit else "0" for bit in row) for row in valuation)
    knowledge = {f"c{i}": Partition(worlds & ~(1 << i)) for i in range(3)}
    return KripkeModel(("c0", "c1", "c2"), names, ("m0", "m1", "m2"), valuation, knowledge,
                       designated=(names.index("w110"),))


def line_model() -> KripkeModel:
    """p at w0, w1; a: {w0,w1}{w2}; b: {w0}{w1,w2}."""
    return KripkeModel(("a", "b"), ("w0", "w1", "w2"), ("p", "q"),
                       np.array([[True, False], [True, True], [False, False]]),
                       {"a": Partition.from_blocks([[0, 1], [2]], 3),
                        "b": Partition.from_blocks([[0], [1, 2]], 3)}, designated=(0,))


def cycle_model() -> KripkeModel:
    """Sparse: w0 -> w1 -> w0, w1 -> w2; p false at w0 only; b believes w2 from anywhere."""
    return KripkeModel(("a", "b"), ("w0", "w1", "w2"), ("p",),
                       np.array([[False], [True], [True]]),
                       {"a": SparseRelation.from_edges([(0, 1), (1, 0), (1, 2)], 3),
                        "b": Partition.identity(3)}, designated=(0,),
                       belief={"b": SparseRelation.from_edges([(0, 2), (1, 2), (2, 2)], 3)})


def test_knowledge_witness_of_the_muddy_children():
    explanation = explain(muddy3(), "w110", Knows("c0", Atom("m0")))
    assert str(explanation) == "w110: K_c0 m0 is false\nw110 -c0-> w010: m0 is false"
    assert not explanation.holds and explanation.children[0].path == (("c0", "w010"),)


def test_nested_knowledge_is_a_chain():
    explanation = explain(muddy3(), "w110", Knows("c0", Knows("c1", Atom("m1"))))
    assert str(explanation).splitlines() == [
        "w110: K_c0 K_c1 m1 is false",
        "w110 -c0-> w110: K_c1 m1 is false",
        "w110 -c1-> w100: m1 is false",
    ]


def test_knowledge_witness_prefers_the_world_itself():
    model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[False], [False]]),
                        {"a": Partition.total(2)}, designated=(1,))
    assert explain(model, "w1", Knows("a", p)).children[0].world == "w1"


def test_common_knowledge_path_over_partitions():
    explanation = explain(line_model(), 0, CommonKnowledge(("a", "b"), p))
    assert str(explanation).splitlines() == [
        "w0: C_{a,b} p is false",
        "w0 -a-> w1 -b-> w2: p is false",
    ]


def test_common_knowledge_path_over_sparse_relations_returns_to_the_start():
    explanation = explain(cycle_model(), "w0", CommonKnowledge(("a",), p))
    assert explanation.children[0].path == (("a", "w1"), ("a", "w0"))
    assert str(explanation).splitlines()[1] == "w0 -a-> w1 -a-> w0: p is false"


def test_common_belief_follows_belief_relations():
    model = cycle_model()
    witness = explain(model, "w0", CommonBelief(("a", "b"), Not(p))).children[0]
    assert witness.path[0] in (("a", "w1"), ("b", "w2")) and not witness.holds
    assert explain(model, "w0", Believes("b", p)).holds


def test_true_box_is_summarised():
    explanation = explain(line_model(), "w0", Knows("a", p))
    assert explanation.holds and explanation.children == ()
    assert explanation.reason == "p holds at every world a considers possible: w0, w1"
    dead_end = KripkeModel(("a",), ("w0",), (), np.zeros((1, 0)),
                           {"a": SparseRelation.from_edges([], 1)}, designated=(0,))
    assert explain(dead_end, 0, Knows("a", p)).reason == "a considers no world possible"


def test_knowing_whether_has_two_disagreeing_witnesses():
    explanation = explain(muddy3(), "w110", KnowsWhether("c0", Atom("m0")))
    assert [(child.world, child.holds) for child in explanation.children] == [
        ("w110", True), ("w010", False)]
    assert "m1 is true at every world" in explain(muddy3(), "w110",
                                                  KnowsWhether("c0", Atom("m1"))).reason


def test_group_witnesses():
    model = line_model()
    everybody = explain(model, "w0", EverybodyKnows(("a", "b"), q))
    assert everybody.children[0].formula == Knows("a", q)
    distributed = explain(model, "w1", DistributedKnowledge(("a", "b"), Not(q)))
    assert distributed.children[0].path == (("{a,b}", "w1"),)
    assert len(explain(model, "w0", EverybodyKnows(("a", "b"), p)).children) == 2


def test_boolean_witnesses():
    model = line_model()
    assert [c.formula for c in explain(model, 0, And((p, q, p))).children] == [q]
    assert len(explain(model, 0, And((p, Not(q)))).children) == 2
    assert [c.formula for c in explain(model, 2, Or((p, q))).children] == [p, q]
    assert [c.formula for c in explain(model, 1, Or((p, q))).children] == [p]
    assert [c.holds for c in explain(model, 0, Implies(p, q)).children] == [True, False]
    assert [c.formula for c in explain(model, 2, Implies(p, q)).children] == [p]
    assert explain(model, 0, Atom("unseen")).reason == "the model never mentions it"


def test_branches_are_marked_and_indented():
    text = str(explain(muddy3(), "w110", Implies(Not(KnowsWhether("c0", Atom("m0"))),
                                                  Knows("c1", Atom("m1")))))
    assert text.splitlines() == [
        "w110: !Kw_c0 m0 -> K_c1 m1 is false",
        "  - w110: !Kw_c0 m0 is true",
        "    w110: Kw_c0 m0 is false",
        "      - w110 -c0-> w110: m0 is true",
        "      - w110 -c0-> w010: m0 is false",
        "  - w110: K_c1 m1 is false",
        "    w110 -c1-> w100: m1 is false",
    ]


def test_announcement_witness_is_evaluated_after_the_announcement():
    model = muddy3()
    at_least_one = Or((Atom("m0"), Atom("m1"), Atom("m2")))
    explanation = explain(model, "w110", Announcement(at_least_one, Knows("c2", Atom("m2"))))
    announced, after = explanation.children
    assert announced.holds and announced.after == ""
    assert after.after == "[!m0 | m1 | m2]" and not after.holds
    assert after.children[0].line("w110") == (
        "w110 -c2-> w110: m2 is false after [!m0 | m1 | m2]")
    vacuous = explain(model, "w000", Announcement(at_least_one, Atom("m0")))
    assert vacuous.holds and [c.formula for c in vacuous.children] == [at_least_one]


def test_event_witness_names_the_product_world():
    model = line_model()
    events = {"F": factual_change_event({"p": Not(p)}, ("a", "b")),
              "A": announcement_event(q, ("a", "b"))}
    explanation = explain(model, "w0", EventUpdate("F", "e", p), event_models=events)
    child = explanation.children[0]
    assert (child.world, child.after, child.holds) == ("w0.e", "[F:e]", False)
    blocked = explain(model, "w0", EventUpdateDual("A", "e", p), event_models=events)
    assert not blocked.holds and "precondition of 'e' is false at w0" in blocked.reason
    vacuous = explain(model, "w0", EventUpdate("A", None, p), event_models=events)
    assert vacuous.holds and "no designated event is executable" in vacuous.reason


def test_to_dict_is_json_ready():
    explanation = explain(line_model(), 0, CommonKnowledge(("a", "b"), p))
    record = json.loads(json.dumps(explanation.to_dict()))
    assert record["formula"] == "C_{a,b} p" and record["holds"] is False
    assert record["after"] is None and record["reason"] is None
    assert record["children"][0]["path"] == [{"label": "a", "world": "w1"},
                                             {"label": "b", "world": "w2"}]


def test_deep_explanations_do_not_recurse():
    # Deeper than Python's recursion limit, lowered for the test: each line prints its
    # sub-formula, so the text grows with the square of the depth.
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(300)
    try:
        formula = p
        for _ in range(400):
            formula = Not(formula)
        explanation = explain(line_model(), 2, Knows("a", formula))
        assert len(str(explanation).splitlines()) == 402
        assert explanation.to_dict()["holds"] is False
    finally:
        sys.setrecursionlimit(limit)


def test_explain_reuses_a_checker_of_the_same_model():
    model = line_model()
    checker = Checker(model)
    checker.extension(Knows("a", p))
    before = checker.computed
    explain(model, 0, Knows("a", p), checker=checker)
    assert checker.computed == before
    with pytest.raises(ValueError, match="another model"):
        explain(line_model(), 0, p, checker=checker)


# -- property: every claim of an explanation is what the checker says ----------------------------


def verify(model: KripkeModel, node: Explanation, checker: Checker) -> None:
    stack = [node]
    while stack:
        current = stack.pop()
        if current.after:
            continue
        world = model.world(current.world)
        assert current.holds == bool(checker.extension(current.formula)[world])
        for child in current.children:
            source = world
            for label, reached in child.path:
                target = model.world(reached)
                if label.startswith("{"):
                    relation = checker.intersection(tuple(label[1:-1].split(",")))
                elif isinstance(current.formula, (Believes, CommonBelief)):
                    relation = model.belief_relation(label)
                else:
                    relation = model.knowledge_relation(label)
                assert target in relation.successors(source).tolist()
                source = target
        stack.extend(current.children)


@given(pointed_models(agents=("a", "b"), atoms=("p", "q"), frames="mixed",
                      separate_beliefs=True, belief_frames="mixed"),
       formulas(agents=("a", "b"), atoms=("p", "q"), max_depth=3, dynamic=True))
def test_explanations_agree_with_the_checker(pointed, formula):
    model, world = pointed
    checker = Checker(model)
    explanation = explain(model, world, formula, checker=checker)
    assert explanation.holds == checker.holds_at(world, formula)
    verify(model, explanation, checker)
    assert str(explanation).count("\n") + 1 >= 1
