"""The model checker on hand-built models: every static operator, errors, memo, deep formulas."""


import numpy as np
import pytest

from del_core.errors import FormulaSyntaxError, ModelError, UnknownAgentError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import (
    Checker,
    TransitiveClosure,
    check,
    extension,
    holds_at,
    intersect_relations,
    worlds_where,
)
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EverybodyKnows,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
)

p, q = Atom("p"), Atom("q")


def three_worlds() -> KripkeModel:
    """w0: p; w1: p, q; w2: nothing. a: {w0,w1}{w2}; b: {w0}{w1,w2}."""
    return KripkeModel(
        agents=("a", "b"),
        world_names=("w0", "w1", "w2"),
        atoms=("p", "q"),
        valuation=np.array([[True, False], [True, True], [False, False]]),
        knowledge={"a": Partition.from_blocks([[0, 1], [2]], 3),
                   "b": Partition.from_blocks([[0], [1, 2]], 3)},
        designated=(0,),
    )


def chain_model() -> KripkeModel:
    """A sparse frame: w0 -> w1 -> w2 (a dead end), w3 -> w3; p everywhere but w2."""
    return KripkeModel(
        agents=("a",),
        world_names=("w0", "w1", "w2", "w3"),
        atoms=("p",),
        valuation=np.array([[True], [True], [False], [True]]),
        knowledge={"a": SparseRelation.from_edges([(0, 1), (1, 2), (3, 3)], 4)},
        designated=(0,),
    )


def values(model, formula) -> list[bool]:
    return extension(model, formula).tolist()


def test_constants_atoms_and_connectives():
    model = three_worlds()
    assert values(model, Top()) == [True, True, True]
    assert values(model, Bottom()) == [False, False, False]
    assert values(model, p) == [True, True, False]
    assert values(model, Not(p)) == [False, False, True]
    assert values(model, And((p, q))) == [False, True, False]
    assert values(model, Or((q, Not(p)))) == [False, True, True]
    assert values(model, And((p, Not(q), Top()))) == [True, False, False]
    assert values(model, Implies(p, q)) == [False, True, True]
    assert values(model, Iff(p, q)) == [False, True, True]


def test_atoms_the_model_never_mentions_are_false():
    model = three_worlds()
    assert values(model, Atom("r")) == [False, False, False]
    assert values(model, Predicate("track", ("A1", "p11_2"))) == [False, False, False]
    assert values(model, Observes("A2", "A1")) == [False, False, False]


def test_predicate_and_observability_atoms_use_their_valuation_keys():
    model = KripkeModel(("a",), ("w0", "w1"), ("track(A1,p11_2)", "A1@A2"),
                        np.array([[True, False], [False, True]]),
                        {"a": Partition.identity(2)}, designated=(0,))
    assert values(model, Predicate("track", ("A1", "p11_2"))) == [True, False]
    assert values(model, Observes("A2", "A1")) == [False, True]


def test_knowledge_on_partitions():
    model = three_worlds()
    assert values(model, Knows("a", p)) == [True, True, False]
    assert values(model, Knows("b", p)) == [True, False, False]
    assert values(model, Knows("a", q)) == [False, False, False]
    assert values(model, KnowsWhether("a", q)) == [False, False, True]
    assert values(model, KnowsWhether("b", q)) == [True, False, False]
    assert values(model, Believes("a", p)) == values(model, Knows("a", p))


def test_group_modalities_on_partitions():
    model = three_worlds()
    assert values(model, EverybodyKnows(("a", "b"), p)) == [True, False, False]
    # D: a ∩ b is the identity here, so D_{a,b} φ is φ.
    assert values(model, DistributedKnowledge(("a", "b"), q)) == [False, True, False]
    # C: the union connects all three worlds, so C_{a,b} φ holds iff φ holds everywhere.
    assert values(model, CommonKnowledge(("a", "b"), p)) == [False, False, False]
    assert values(model, CommonKnowledge(("a", "b"), Or((p, Not(p))))) == [True, True, True]
    assert values(model, CommonKnowledge(("a",), p)) == values(model, Knows("a", p))
    assert values(model, CommonBelief(("a", "b"), p)) == values(model, CommonKnowledge(
        ("a", "b"), p))


def test_box_is_vacuous_at_dead_ends_and_common_knowledge_needs_one_step():
    model = chain_model()
    assert values(model, Knows("a", p)) == [True, False, True, True]
    assert values(model, Knows("a", Bottom())) == [False, False, True, False]
    # C over paths of one step or more: w0 reaches w1 and w2; w2 reaches nothing, so even
    # C_a false holds there; w3 only reaches itself.
    assert values(model, CommonKnowledge(("a",), p)) == [False, False, True, True]
    assert values(model, CommonKnowledge(("a",), Bottom())) == [False, False, True, False]
    assert values(model, CommonKnowledge(("a",), Not(p))) == [False, True, True, False]


def test_common_knowledge_on_a_sparse_cycle_includes_the_start():
    # w0 -> w1 -> w0: the start is reached again in two steps.
    model = KripkeModel(("a", "b"), ("w0", "w1", "w2"), ("p",),
                        np.array([[False], [True], [True]]),
                        {"a": SparseRelation.from_edges([(0, 1)], 3),
                         "b": SparseRelation.from_edges([(1, 0), (2, 1)], 3)},
                        designated=(0,))
    assert values(model, CommonKnowledge(("a",), p)) == [True, True, True]
    assert values(model, CommonKnowledge(("a", "b"), p)) == [False, False, False]
    assert values(model, CommonKnowledge(("b",), p)) == [True, False, False]  # w2 -> w1 -> w0


def test_mixed_groups_combine_partitions_and_sparse_relations():
    model = KripkeModel(("a", "b"), ("w0", "w1", "w2", "w3"), ("p",),
                        np.array([[True], [True], [True], [False]]),
                        {"a": Partition.from_blocks([[0, 1], [2, 3]], 4),
                         "b": SparseRelation.from_edges([(0, 1), (1, 2), (2, 2), (3, 0)], 4)},
                        designated=(0,))
    # D: a ∩ b = {(0,1), (2,2)}; w1 and w3 have no common successor.
    assert values(model, DistributedKnowledge(("a", "b"), Bottom())) == [False, True, False, True]
    assert values(model, DistributedKnowledge(("a", "b"), p)) == [True, True, True, True]
    # C: w0 -b-> w1 -b-> w2 -a-> w3 where p fails; everything reaches w3.
    assert values(model, CommonKnowledge(("a", "b"), p)) == [False, False, False, False]
    assert values(model, CommonKnowledge(("b",), p)) == [True, True, True, True]


def test_intersection_of_partitions_is_the_meet():
    a = Partition.from_blocks([[0, 1, 2, 3], [4, 5]], 6)
    b = Partition.from_blocks([[0, 1], [2, 3, 4], [5]], 6)
    c = Partition.from_blocks([[0], [1, 2, 3, 4, 5]], 6)
    assert intersect_relations([a, b, c]) == Partition.from_blocks(
        [[0], [1], [2, 3], [4], [5]], 6)
    sparse = SparseRelation.from_edges([(0, 1), (2, 4), (4, 4), (5, 4)], 6)
    assert intersect_relations([a, sparse]) == SparseRelation.from_edges(
        [(0, 1), (4, 4), (5, 4)], 6)
    assert intersect_relations([sparse, sparse]) == sparse


def test_transitive_closure_components_of_partitions():
    a = Partition.from_blocks([[0, 1], [2], [3, 4]], 5)
    b = Partition.from_blocks([[0], [1, 2], [3], [4]], 5)
    closure = TransitiveClosure(("a", "b"), (a, b))
    assert closure.components == Partition.from_blocks([[0, 1, 2], [3, 4]], 5)
    assert closure.path_to(0, np.array([False, False, True, False, False])) == (
        ("a", 1), ("b", 2))
    assert closure.path_to(0, np.array([False, False, False, True, False])) is None


def test_belief_relations_separate_from_knowledge():
    model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[False], [True]]),
                        {"a": Partition.total(2)}, designated=(0,),
                        belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)})
    assert values(model, Believes("a", p)) == [True, True]
    assert values(model, Knows("a", p)) == [False, False]
    assert values(model, CommonBelief(("a",), p)) == [True, True]
    assert values(model, CommonKnowledge(("a",), p)) == [False, False]


@pytest.mark.parametrize("formula", [
    Knows("c", p), Believes("c", p), KnowsWhether("c", p), EverybodyKnows(("a", "c"), p),
    DistributedKnowledge(("c",), p), CommonKnowledge(("b", "c"), p),
    CommonBelief(("c",), p), And((p, Not(Knows("c", q)))),
])
def test_unknown_agent_is_an_error_naming_it(formula):
    with pytest.raises(UnknownAgentError, match="'c'"):
        extension(three_worlds(), formula)


def test_check_holds_at_and_worlds_where():
    model = three_worlds()
    assert check(model, p) and not check(model, q)
    assert check(model.with_designated([0, 1]), p)
    assert not check(model.with_designated([0, 2]), p)
    assert holds_at(model, "w1", q) and holds_at(model, 1, q) and not holds_at(model, 0, q)
    assert holds_at(model, np.int64(2), Not(p))
    assert worlds_where(model, p) == ("w0", "w1")
    assert worlds_where(model, Bottom()) == ()
    assert model.check(Knows("a", p)) and model.worlds_where(q) == ("w1",)


def test_check_without_designated_worlds_is_an_error():
    model = three_worlds().with_designated([])
    with pytest.raises(ModelError, match="no designated world"):
        check(model, p)
    assert extension(model, p).tolist() == [True, True, False]


def test_unknown_worlds_are_errors():
    model = three_worlds()
    with pytest.raises(ModelError, match="'w9'"):
        holds_at(model, "w9", p)
    with pytest.raises(ModelError, match="out of range"):
        holds_at(model, 3, p)
    with pytest.raises(ModelError, match="out of range"):
        holds_at(model, -1, p)


def test_formulas_as_text():
    model = three_worlds()
    assert values(model, "K_a p & !K_b p") == [False, True, False]
    assert values(model, "C_{a,b} (p | !p)") == [True, True, True]
    assert model.holds_at("w2", "Kw_a q") and model.check("D_{a,b} p")
    with pytest.raises(FormulaSyntaxError):
        extension(model, "K_a (p &")
    with pytest.raises(TypeError):
        extension(model, 42)


def test_extensions_are_read_only_and_memoised():
    model = three_worlds()
    checker = Checker(model)
    first = checker.extension(And((Knows("a", p), q)))
    assert not first.flags.writeable
    assert checker.computed == 4  # p, K_a p, q, the conjunction
    assert checker.extension(And((Knows("a", p), q))) is first
    checker.extension(Or((Knows("a", p), q)))
    assert checker.computed == 5  # only the disjunction is new
    checker.extension(Not(Knows("a", p)))
    assert checker.computed == 6
    assert checker.extension("K_a p") is checker.extension(Knows("a", p))


def test_shared_subformulas_are_computed_once():
    model = three_worlds()
    checker = Checker(model)
    shared = CommonKnowledge(("a", "b"), Knows("a", p))
    checker.extension(And((shared, Not(shared), Or((shared, q)))))
    # p, K_a p, C, !C, q, C | q, the conjunction
    assert checker.computed == 7


def test_group_structures_are_built_once_per_group():
    checker = Checker(three_worlds())
    checker.extension(And((CommonKnowledge(("a", "b"), p), CommonKnowledge(("a", "b"), q))))
    assert checker.closure(("a", "b")) is checker.closure(("a", "b"))
    assert checker.intersection(("a", "b")) is checker.intersection(("a", "b"))


def test_deep_formulas_do_not_recurse():
    model = three_worlds()
    depth = 10_000
    negations = p
    for _ in range(depth):
        negations = Not(negations)
    assert values(model, negations) == values(model, p)  # an even number of negations
    knowledge = p
    for index in range(depth):
        knowledge = Knows("ab"[index % 2], knowledge)
    assert values(model, knowledge) == [False, False, False]
    conjunction = q
    for _ in range(depth):
        conjunction = And((p, conjunction))
    assert values(model, conjunction) == [False, True, False]
    common = p
    for _ in range(depth):
        common = CommonKnowledge(("a", "b"), Or((q, common)))
    assert values(model, common) == [False, False, False]


def test_large_partition_model_matches_the_definition():
    rng = np.random.default_rng(7)
    n = 5_000
    labels = rng.integers(0, 400, size=n)
    truth = rng.random(n) < 0.97
    model = KripkeModel(("a",), tuple(f"w{i}" for i in range(n)), ("p",), truth[:, None],
                        {"a": Partition(labels)}, designated=(0,))
    expected = np.array([truth[labels == labels[w]].all() for w in range(n)])
    assert (extension(model, Knows("a", p)) == expected).all()




def test_relation_kinds_are_an_enum_that_still_accepts_its_text():
    from del_core.semantics.checker import BELIEF, KNOWLEDGE, RelationKind

    assert RelationKind("belief") is BELIEF and KNOWLEDGE == "knowledge"
    checker = Checker(three_worlds())
    assert checker.relations(("a", "b"), "belief") == checker.relations(("a", "b"), BELIEF)
    with pytest.raises(ValueError, match="relation kind must be 'knowledge' or 'belief'"):
        checker.relations(("a",), "desire")
