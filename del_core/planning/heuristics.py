"""Heuristics for best-first plan search: an estimate of how many actions a state is from the
goal, computed with the state's checker.

- ``goal-count``: the number of the goal's top-level conjuncts that do not hold at every
  designated world (``B_a sb & B_b sc & !B_a sc`` counts three). It is 0 exactly at goal
  states and cheap (each conjunct is a formula check, sharing the checker's memo), but not
  admissible: one action can make several conjuncts true, so A* with it may return a plan
  longer than the shortest (breadth-first search always returns a shortest one).
- ``zero``: 0 everywhere; A* with it is uniform-cost search, shortest plans guaranteed.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.semantics.checker import Checker
>>> from del_core.syntax.parser import parse
>>> model = KripkeModel(("a",), ("w0",), ("p",), np.array([[True]]), {"a": Partition.total(1)},
...                     (0,))
>>> estimate = HEURISTICS["goal-count"](parse("p & q & K_a p"))
>>> estimate(Checker(model))
1
"""

from __future__ import annotations

from collections.abc import Callable

from del_core.semantics.checker import Checker
from del_core.syntax.formula import And, Formula

__all__ = ["HEURISTICS", "Heuristic", "goal_count", "zero"]

Heuristic = Callable[[Checker], int]
"""An estimate of the number of actions from the state a checker holds to the goal."""


def goal_count(goal: Formula) -> Heuristic:
    """The number of top-level conjuncts of ``goal`` false at some designated world."""
    conjuncts = goal.operands if isinstance(goal, And) else (goal,)

    def estimate(checker: Checker) -> int:
        return sum(not checker.check(conjunct) for conjunct in conjuncts)

    return estimate


def zero(goal: Formula) -> Heuristic:
    """0 everywhere (A* becomes uniform-cost search)."""
    return lambda checker: 0


HEURISTICS: dict[str, Callable[[Formula], Heuristic]] = {
    "goal-count": goal_count,
    "zero": zero,
}
"""Each heuristic by name, built from the goal formula."""
