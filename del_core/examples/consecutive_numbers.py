"""Consecutive numbers: Anne and Bill are whispered two natural numbers one apart.

Each hears only their own number, and both know that the numbers are consecutive. Suppose Anne
hears 2 and Bill 3. The following truthful conversation takes place:

- Anne: "I don't know your number." (she could be facing 1 or 3)
- Bill: "I don't know your number." (2 or 4)
- Anne: "I know your number." (Bill would have known, had he heard 1)
- Bill: "I know your number." (Anne would not have known, had she heard 4)

Every statement is a public announcement of ``K_x number(y,v)`` for some v (:func:`knows_number`)
or of its negation. The model: worlds are the pairs (a, b) of numbers with |a - b| = 1 up to a
bound (named ``(2,3)``), atoms ``number(anne,a)`` and ``number(bill,b)``, agents ``anne`` and
``bill``, each knowing the partition by their own number. The bound only matters near its own
end (there, the larger number betrays the smaller); the default bound lies far enough above the
actual numbers that it never reaches them during the conversation.

>>> [statement.text for statement in dialogue(2, 3)]
["anne: I don't know", "bill: I don't know", 'anne: I know', 'bill: I know']
>>> model = initial_model(2, 3)
>>> model.world_names[model.designated[0]], model.check(knows_number("anne", 12))
('(2,3)', False)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from del_core.errors import ModelError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.update import announce
from del_core.syntax.formula import Formula, Knows, Not, Or, Predicate

__all__ = [
    "ANNE",
    "BILL",
    "number",
    "default_bound",
    "initial_model",
    "knows_number",
    "Statement",
    "dialogue",
]

ANNE = "anne"
"""The agent told the first number."""
BILL = "bill"
"""The agent told the second number."""


def number(agent: str, value: int) -> Predicate:
    """The atom ``number(agent,value)``: the agent was told ``value``.

    >>> number("bill", 3).key
    'number(bill,3)'
    """
    return Predicate("number", (agent, str(value)))


def _check_numbers(anne: int, bill: int) -> None:
    for value in (anne, bill):
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise ModelError(f"consecutive numbers: {value!r} is not a natural number")
    if abs(anne - bill) != 1:
        raise ModelError(f"consecutive numbers: {anne} and {bill} are not one apart")


def default_bound(anne: int, bill: int) -> int:
    """The largest number of the default model, ``2 * max + 4``. The conversation ends after
    at most ``min + 3`` statements, and the bound's effect (near it, the larger number betrays
    the smaller) creeps down by one number per statement, so it never reaches the actual pair.

    >>> default_bound(2, 3)
    10
    """
    return 2 * max(anne, bill) + 4


def initial_model(anne: int, bill: int, *, bound: int | None = None) -> KripkeModel:
    """Every pair (a, b) of numbers from 0 to ``bound`` one apart, pointed at (anne, bill);
    Anne's partition groups the pairs by a, Bill's by b.

    >>> model = initial_model(0, 1, bound=3)
    >>> model.world_names
    ('(0,1)', '(1,0)', '(1,2)', '(2,1)', '(2,3)', '(3,2)')
    """
    _check_numbers(anne, bill)
    top = default_bound(anne, bill) if bound is None else bound
    if top < max(anne, bill):
        raise ModelError(f"consecutive numbers: the bound {top} is below the numbers "
                         f"{anne} and {bill}")
    first = np.repeat(np.arange(top + 1), 2)
    second = first + np.tile([-1, 1], top + 1)
    keep = (second >= 0) & (second <= top)
    first, second = first[keep], second[keep]
    values = np.arange(top + 1)
    valuation = np.concatenate([first[:, None] == values, second[:, None] == values], axis=1)
    names = tuple(f"({a},{b})" for a, b in zip(first.tolist(), second.tolist(), strict=True))
    atoms = tuple(number(agent, v).key for agent in (ANNE, BILL) for v in range(top + 1))
    return KripkeModel(
        agents=(ANNE, BILL),
        world_names=names,
        atoms=atoms,
        valuation=valuation,
        knowledge={ANNE: Partition(first), BILL: Partition(second)},
        designated=(names.index(f"({anne},{bill})"),),
    )


def _other(agent: str) -> str:
    return BILL if agent == ANNE else ANNE


def knows_number(agent: str, bound: int) -> Formula:
    """The agent knows the other's number: ``K_agent number(other,0) | ... |
    K_agent number(other,bound)``.

    >>> str(knows_number("anne", 1))
    'K_anne number(bill, 0) | K_anne number(bill, 1)'
    """
    if agent not in (ANNE, BILL):
        raise ModelError(f"consecutive numbers: no agent {agent!r} (anne, bill)")
    other = _other(agent)
    return Or(tuple(Knows(agent, number(other, v)) for v in range(bound + 1)))


@dataclass(frozen=True)
class Statement:
    """One truthful statement of the conversation and the model after it was announced."""

    speaker: str
    knows: bool
    model: KripkeModel

    @property
    def text(self) -> str:
        """``anne: I know`` or ``anne: I don't know``."""
        return f"{self.speaker}: " + ("I know" if self.knows else "I don't know")


def dialogue(anne: int, bill: int, *, bound: int | None = None, first: str = ANNE
             ) -> list[Statement]:
    """The conversation: starting with ``first``, the two take turns saying truthfully whether
    they know the other's number, each statement announced publicly, until both have said
    "I know".

    >>> [s.knows for s in dialogue(0, 1)], [s.knows for s in dialogue(0, 1, first=BILL)]
    ([True, True], [False, True, True])
    """
    model = initial_model(anne, bill, bound=bound)
    top = len(model.atoms) // 2 - 1
    if first not in (ANNE, BILL):
        raise ModelError(f"consecutive numbers: no agent {first!r} (anne, bill)")
    statements: list[Statement] = []
    known: set[str] = set()
    speaker = first
    while known != {ANNE, BILL}:
        if len(statements) > 2 * top + 4:
            raise ModelError(f"consecutive numbers: no end of the conversation within the "
                             f"bound {top}")
        claim = knows_number(speaker, top)
        knows = model.check(claim)
        model = announce(model, claim if knows else Not(claim))
        statements.append(Statement(speaker, knows, model))
        if knows:
            known.add(speaker)
        speaker = _other(speaker)
    return statements
