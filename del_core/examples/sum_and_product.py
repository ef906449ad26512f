"""Sum and product (Freudenthal, 1969): find x and y from a conversation about them.

Two numbers x and y with 2 ≤ x < y and x + y ≤ 100 are chosen. S is told their sum, P their
product, and both know this much. Then:

1. S: "I know that you don't know the numbers." (``K_S !P knows``)
2. P: "Now I know them." (``P knows``)
3. S: "Now I know them too." (``S knows``)

Each statement is a public announcement. The model has one world per pair (2352 of them,
named ``(4,13)``), atoms ``x(4)`` and ``y(13)`` for the two numbers, agents ``S`` and ``P``
whose partitions group the pairs with the same sum, the same product. "P knows the numbers" is
``(K_P x(2) | K_P x(3) | ...) & (K_P y(3) | ...)`` (:func:`knows_pair`). After the three
statements 145, 86 and finally 1 pair remain: (4, 13).

>>> sizes = [model.n_worlds for model in conversation()]
>>> sizes
[2352, 145, 86, 1]
>>> solutions()
[(4, 13)]
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from del_core.errors import ModelError, UpdateError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.update import announce
from del_core.syntax.formula import And, Formula, Knows, Not, Or, Predicate

__all__ = [
    "SUM",
    "PRODUCT",
    "DEFAULT_BOUND",
    "first_number",
    "second_number",
    "pairs",
    "initial_model",
    "knows_pair",
    "statements",
    "conversation",
    "solutions",
]

SUM = "S"
"""The agent told x + y."""
PRODUCT = "P"
"""The agent told x * y."""
DEFAULT_BOUND = 100


def first_number(value: int) -> Predicate:
    """The atom ``x(value)``: the smaller number is ``value``."""
    return Predicate("x", (str(value),))


def second_number(value: int) -> Predicate:
    """The atom ``y(value)``: the larger number is ``value``."""
    return Predicate("y", (str(value),))


def _check_bound(bound: int) -> None:
    if not isinstance(bound, int) or isinstance(bound, bool) or bound < 5:
        raise ModelError(f"sum and product: the bound on x + y must be an integer of at "
                         f"least 5 (2 + 3), got {bound!r}")


def pairs(bound: int = DEFAULT_BOUND) -> np.ndarray:
    """Every pair (x, y) with 2 ≤ x < y and x + y ≤ bound, as rows of an (n, 2) array in
    increasing order of x, then y.

    >>> len(pairs()), pairs(7).tolist()
    (2352, [[2, 3], [2, 4], [2, 5], [3, 4]])
    """
    _check_bound(bound)
    x, y = np.meshgrid(np.arange(2, bound + 1), np.arange(2, bound + 1), indexing="ij")
    keep = (x < y) & (x + y <= bound)
    return np.column_stack([x[keep], y[keep]])


def initial_model(bound: int = DEFAULT_BOUND, actual: tuple[int, int] | None = (4, 13)
                  ) -> KripkeModel:
    """One world per pair; S's partition by x + y, P's by x * y. Pointed at ``actual``, or at
    every pair when ``actual`` is None (to find the pairs the conversation leaves).

    >>> model = initial_model()
    >>> model.n_worlds, model.world_names[model.designated[0]], model.knowledge["S"].n_blocks
    (2352, '(4,13)', 96)
    """
    numbers = pairs(bound)
    x, y = numbers[:, 0], numbers[:, 1]
    first_values = np.unique(x)
    second_values = np.unique(y)
    valuation = np.concatenate([x[:, None] == first_values, y[:, None] == second_values], axis=1)
    atoms = tuple([first_number(int(v)).key for v in first_values]
                  + [second_number(int(v)).key for v in second_values])
    names = tuple(f"({a},{b})" for a, b in numbers.tolist())
    if actual is None:
        designated = tuple(range(len(names)))
    else:
        name = f"({actual[0]},{actual[1]})"
        if name not in names:
            raise ModelError(f"sum and product: {actual!r} is not a pair with 2 <= x < y and "
                             f"x + y <= {bound}")
        designated = (names.index(name),)
    return KripkeModel(
        agents=(SUM, PRODUCT),
        world_names=names,
        atoms=atoms,
        valuation=valuation,
        knowledge={SUM: Partition(x + y), PRODUCT: Partition(x * y)},
        designated=designated,
    )


def _values(model: KripkeModel, name: str) -> list[str]:
    return [atom for atom in model.atoms if atom.startswith(f"{name}(")]


def knows_pair(agent: str, model: KripkeModel) -> Formula:
    """The agent knows both numbers: ``(K_a x(2) | K_a x(3) | ...) & (K_a y(3) | ...)`` over
    the numbers of the model.

    >>> str(knows_pair("P", initial_model(6, actual=None)))
    'K_P x(2) & (K_P y(3) | K_P y(4))'
    """

    def knows_one(name: str, atom_of) -> Formula:
        options = [Knows(agent, atom_of(int(atom[len(name) + 1:-1])))
                   for atom in _values(model, name)]
        return options[0] if len(options) == 1 else Or(tuple(options))

    return And((knows_one("x", first_number), knows_one("y", second_number)))


def statements(model: KripkeModel) -> tuple[Formula, Formula, Formula]:
    """The three announcements: ``K_S !(P knows)``, ``P knows``, ``S knows``."""
    product_knows = knows_pair(PRODUCT, model)
    return (Knows(SUM, Not(product_knows)), product_knows, knows_pair(SUM, model))


def conversation(bound: int = DEFAULT_BOUND, actual: tuple[int, int] | None = (4, 13)
                 ) -> Iterator[KripkeModel]:
    """The start model and the model after each of the three statements."""
    model = initial_model(bound, actual)
    yield model
    for statement in statements(model):
        model = announce(model, statement)
        yield model


def solutions(bound: int = DEFAULT_BOUND) -> list[tuple[int, int]]:
    """The pairs the conversation can be about: those left after the three statements (none
    when some statement is true of no pair).

    >>> solutions(30), solutions(65)
    ([], [(4, 13)])
    """
    try:
        *_, last = conversation(bound, actual=None)
    except UpdateError:
        return []
    return [tuple(int(n) for n in name[1:-1].split(",")) for name in last.world_names]
