"""Heuristics for best-first plan search: an estimate of how many actions a state is from the
goal, computed with the state's checker.

- ``goal-count``: the number of the goal's top-level conjuncts that do not hold at every
  designated world (``B_a sb & B_b sc & !B_a sc`` counts three). It is 0 exactly at goal
  states and cheap (each conjunct is a formula check, sharing the checker's memo), but not
  admissible: one action can make several conjuncts true, so A* with it may return a plan
  longer than the shortest (breadth-first search always returns a shortest one).
- ``planning-graph``: the sum, over the goal's top-level conjuncts, of the level at which the
  epistemic relaxed planning graph of the state (:mod:`del_core.planning.planning_graph`)
  reaches each. 0 exactly at goal states (level 0 is a formula check of the conjunct), at
  least the goal-count elsewhere, and finite everywhere (no state is cut off), but not
  admissible: the levels of conjuncts one action reaches together are all counted, and the
  relaxation ignores how an action that helps one literal may undo another (but for the
  protected goal literals of :mod:`del_core.planning.relaxation`).
- ``zero``: 0 everywhere; A* with it is uniform-cost search, shortest plans guaranteed.

A heuristic is built once per search, from the goal and the actions (:data:`HEURISTICS`), and
then called on each state's checker.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.semantics.checker import Checker
>>> from del_core.syntax.parser import parse
>>> model = KripkeModel(("a",), ("w0",), ("p",), np.array([[True]]), {"a": Partition.total(1)},
...                     (0,))
>>> estimate = HEURISTICS["goal-count"](parse("p & q & K_a p"), ())
>>> estimate(Checker(model))
1
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from del_core.planning.actions import Action
from del_core.semantics.checker import Checker
from del_core.syntax.formula import And, Formula

__all__ = ["HEURISTICS", "Heuristic", "HeuristicFactory", "goal_count", "planning_graph",
           "zero"]

Heuristic = Callable[[Checker], int]
"""An estimate of the number of actions from the state a checker holds to the goal."""

HeuristicFactory = Callable[[Formula, Sequence[Action]], Heuristic]
"""A heuristic built for one search from its goal and its actions."""


def goal_count(goal: Formula, actions: Sequence[Action] = ()) -> Heuristic:
    """The number of top-level conjuncts of ``goal`` false at some designated world."""
    conjuncts = goal.operands if isinstance(goal, And) else (goal,)

    def estimate(checker: Checker) -> int:
        return sum(not checker.check(conjunct) for conjunct in conjuncts)

    return estimate


def planning_graph(goal: Formula, actions: Sequence[Action]) -> Heuristic:
    """The sum of the goal conjuncts' levels in the state's relaxed planning graph."""
    from del_core.planning.planning_graph import PlanningGraph

    graph = PlanningGraph(goal, actions)
    return lambda checker: sum(graph.levels(checker))


def zero(goal: Formula, actions: Sequence[Action] = ()) -> Heuristic:
    """0 everywhere (A* becomes uniform-cost search)."""
    return lambda checker: 0


HEURISTICS: dict[str, HeuristicFactory] = {
    "goal-count": goal_count,
    "planning-graph": planning_graph,
    "zero": zero,
}
"""Each heuristic by name, built from the goal formula and the actions."""
