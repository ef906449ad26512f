"""Consecutive numbers: the model and the conversation, against a set-based simulation."""

from __future__ import annotations

import pytest

from del_core.errors import ModelError
from del_core.examples import consecutive_numbers as cn


def simulated_conversation(anne: int, bill: int, first: str, bound: int) -> list[bool]:
    """The conversation computed with sets of pairs and nothing of the library."""
    pairs = {(a, b) for a in range(bound + 1) for b in range(bound + 1) if abs(a - b) == 1}

    def knows(speaker: str, pair: tuple[int, int]) -> bool:
        own = 0 if speaker == cn.ANNE else 1
        alike = [p for p in pairs if p[own] == pair[own]]
        return len({p[1 - own] for p in alike}) == 1

    said, known, speaker = [], set(), first
    while known != {cn.ANNE, cn.BILL}:
        truth = knows(speaker, (anne, bill))
        pairs = {p for p in pairs if knows(speaker, p) == truth}
        said.append(truth)
        if truth:
            known.add(speaker)
        speaker = cn.BILL if speaker == cn.ANNE else cn.ANNE
    return said


def test_model_layout() -> None:
    model = cn.initial_model(1, 2, bound=3)
    assert model.world_names == ("(0,1)", "(1,0)", "(1,2)", "(2,1)", "(2,3)", "(3,2)")
    assert model.world_names[model.designated[0]] == "(1,2)"
    assert model.knowledge["anne"].successors(model.world("(1,2)")).tolist() == [1, 2]
    assert model.knowledge["bill"].successors(model.world("(1,2)")).tolist() == [2, 5]
    assert model.true_atoms(model.world("(2,3)")) == ("number(anne,2)", "number(bill,3)")
    assert model.check("K_anne (number(bill,0) | number(bill,2))")


def test_the_classic_conversation() -> None:
    statements = cn.dialogue(2, 3)
    assert [s.text for s in statements] == [
        "anne: I don't know", "bill: I don't know", "anne: I know", "bill: I know"]
    assert statements[-1].model.check("K_anne number(bill,3) & K_bill number(anne,2)")
    # After Anne's "I know", (4,3) is gone: Anne would not have known there.
    assert "(4,3)" in statements[1].model.world_names
    assert "(4,3)" not in statements[2].model.world_names


def test_each_statement_is_true_when_made() -> None:
    statements = cn.dialogue(5, 4, first=cn.BILL)
    model = cn.initial_model(5, 4)
    bound = cn.default_bound(5, 4)
    for statement in statements:
        assert model.check(cn.knows_number(statement.speaker, bound)) is statement.knows
        model = statement.model


@pytest.mark.parametrize("first", [cn.ANNE, cn.BILL])
def test_conversations_agree_with_the_simulation_and_ignore_the_bound(first: str) -> None:
    for anne in range(0, 11):
        for bill in (anne - 1, anne + 1):
            if bill < 0:
                continue
            said = [s.knows for s in cn.dialogue(anne, bill, first=first)]
            assert said == simulated_conversation(anne, bill, first, 30), (anne, bill)
            assert said == [s.knows for s in cn.dialogue(anne, bill, first=first, bound=40)]
            assert len(said) <= min(anne, bill) + 3


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: cn.initial_model(2, 4), "not one apart"),
        (lambda: cn.initial_model(-1, 0), "not a natural number"),
        (lambda: cn.initial_model(2, 3, bound=2), "below the numbers"),
        (lambda: cn.dialogue(2, 3, first="carl"), "no agent 'carl'"),
        (lambda: cn.knows_number("carl", 3), "no agent 'carl'"),
    ],
)
def test_bad_parameters(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()


