"""Textbook cases checked statically: muddy children and a false-belief model."""

from functools import reduce

import numpy as np
import pytest

from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import Checker, check, holds_at
from del_core.syntax.formula import (
    And,
    Announcement,
    Atom,
    Believes,
    CommonBelief,
    CommonKnowledge,
    EverybodyKnows,
    Formula,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
)


def muddy_children(n: int, muddy: set[int]) -> KripkeModel:
    """Worlds are the 2^n mud patterns (bit i: child i is muddy, named ``w`` + one digit per
    child); child i sees every forehead but its own: it confuses w with w xor 2^i."""
    worlds = np.arange(2**n, dtype=np.int64)
    valuation = ((worlds[:, None] >> np.arange(n)) & 1).astype(bool)
    names = tuple("w" + "".join("1" if bit else "0" for bit in row) for row in valuation)
    knowledge = {f"c{i}": Partition(worlds & ~(1 << i)) for i in range(n)}
    actual = sum(1 << i for i in muddy)
    return KripkeModel(tuple(knowledge), names, tuple(f"m{i}" for i in range(n)), valuation,
                       knowledge, designated=(actual,))


def conjunction(items) -> Formula:
    items = tuple(items)
    return items[0] if len(items) == 1 else And(items)


def at_least_one(n: int) -> Formula:
    return Or(tuple(Atom(f"m{i}") for i in range(n))) if n > 1 else Atom("m0")


def nobody_knows(n: int) -> Formula:
    return conjunction(Not(KnowsWhether(f"c{i}", Atom(f"m{i}"))) for i in range(n))


def knows_own_state(child: int) -> Formula:
    return KnowsWhether(f"c{child}", Atom(f"m{child}"))


CASES = [(n, k) for n in (1, 2, 3, 4, 5) for k in range(1, n + 1)] + [(7, 3), (8, 6)]


@pytest.mark.parametrize(("n", "k"), CASES)
def test_initially_nobody_knows_anywhere(n, k):
    model = muddy_children(n, set(range(k)))
    checker = Checker(model)
    assert checker.extension(nobody_knows(n)).all()
    assert checker.check(at_least_one(n))
    assert not checker.check(CommonKnowledge(tuple(model.agents), at_least_one(n)))


@pytest.mark.parametrize(("n", "k"), CASES)
def test_everybody_knows_nested_k_minus_one_times_but_not_k(n, k):
    model = muddy_children(n, set(range(k)))
    group = tuple(model.agents)
    nested = at_least_one(n)
    for depth in range(k + 1):
        assert check(model, nested) == (depth < k)
        nested = EverybodyKnows(group, nested)


@pytest.mark.parametrize(("n", "k"), CASES)
def test_muddy_children_know_after_exactly_k_minus_one_rounds(n, k):
    muddy = set(range(n - k, n))  # the last k children this time
    model = muddy_children(n, muddy).restrict(muddy_children(n, muddy).valuation.any(axis=1))
    assert check(model, CommonKnowledge(tuple(model.agents), at_least_one(n)))
    for _ in range(k - 1):
        assert check(model, nobody_knows(n))
        checker = Checker(model)
        model = model.restrict(checker.extension(nobody_knows(n)))
    checker = Checker(model)
    for child in range(n):
        assert checker.check(knows_own_state(child)) == (child in muddy)
    assert checker.check(conjunction(Knows(f"c{i}", Atom(f"m{i}")) for i in muddy))


@pytest.mark.parametrize(("n", "k"), [(3, 1), (3, 2), (3, 3), (4, 2), (5, 3)])
def test_the_rounds_as_announcement_formulas(n, k):
    muddy = set(range(k))
    model = muddy_children(n, muddy)
    muddy_know = conjunction(Knows(f"c{i}", Atom(f"m{i}")) for i in muddy)
    clean_ignorant = conjunction(
        [Not(knows_own_state(i)) for i in range(n) if i not in muddy] or [Top()])

    def after_rounds(rounds: int, formula: Formula) -> Formula:
        inner = reduce(lambda body, _: Announcement(nobody_knows(n), body), range(rounds),
                       formula)
        return Announcement(at_least_one(n), inner)

    assert check(model, after_rounds(k - 1, And((muddy_know, clean_ignorant))))
    if k > 1:  # one round earlier, no muddy child knows yet
        some_muddy_knows = Or(tuple(knows_own_state(i) for i in muddy))
        assert check(model, after_rounds(k - 2, Not(some_muddy_knows)))


def test_the_three_children_example_of_the_spec():
    # examples.md: w110 actual; after the father and one round, c0 and c1 know, c2 does not.
    model = muddy_children(3, {0, 1})
    assert model.world_names[model.designated[0]] == "w110"
    announced = model.restrict(Checker(model).extension(at_least_one(3)))
    after_round = announced.restrict(Checker(announced).extension(nobody_knows(3)))
    checker = Checker(after_round)
    assert checker.worlds_where(And((Knows("c0", Atom("m0")), Knows("c1", Atom("m1"))))) == (
        "w110",)
    assert sorted(checker.worlds_where(Knows("c2", Atom("m2")))) == ["w011", "w101"]


def false_belief_model() -> KripkeModel:
    """Sally left; Anne moved the marble out of the basket (t false at w_box, the actual world).

    Sally cannot tell the two worlds apart but believes nothing changed (w_basket); Anne knows
    where the marble is and believes what she knows."""
    return KripkeModel(
        agents=("S", "A"),
        world_names=("w_basket", "w_box"),
        atoms=("t",),
        valuation=np.array([[True], [False]]),
        knowledge={"S": Partition.total(2), "A": Partition.identity(2)},
        belief={"S": SparseRelation.from_edges([(0, 0), (1, 0)], 2)},
        designated=(1,),
    )


def test_belief_differs_from_knowledge():
    model = false_belief_model()
    t = Atom("t")
    checker = Checker(model)
    assert checker.check(Not(t))
    assert checker.check(Believes("S", t)) and not checker.check(Knows("S", t))
    assert checker.check(Not(KnowsWhether("S", t)))
    assert checker.check(Knows("A", Not(t))) and checker.check(Believes("A", Not(t)))
    assert checker.check(Knows("A", Believes("S", t)))
    assert checker.check(Believes("S", Believes("A", t)))
    # Belief is not factive, knowledge is.
    assert not checker.check(Implies(Believes("S", t), t))
    assert checker.extension(Implies(Knows("S", t), t)).all()
    # t is no common belief (Anne believes !t), though it is among Sally's beliefs alone.
    assert not checker.check(CommonBelief(("A", "S"), t))
    assert holds_at(model, "w_basket", CommonBelief(("S",), t))
    assert not checker.check(CommonKnowledge(("A", "S"), Knows("A", Not(t))))
