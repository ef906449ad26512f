"""How deep the robots' models must stay exact: the k of k-bisimilarity that every decision of a
strategy needs, derived from its decision formulas and its events.

A robot decides by formulas of modal depth at most k (the paper's strategy: ``K_Ai``,
``B_Ai`` and ``B_Ai B_Aj``, so k = 2). The contraction of its model to k-bisimilarity
(``del_core.contract(model, depth=k)``) answers every such formula exactly, and stays exact
through later updates, provided

- (a) every event's pre- and postconditions are propositional (an update by such events keeps
  k-bisimilarity),
- (b) belief revision ranks worlds by their valuation alone (the paper's rank, the number of
  behaviours past the first, is), so revision keeps k-bisimilarity too, and
- (c) whatever compares models (the consensus tests against the observer's view) compares
  k-bisimilarity. The observer keeps k + 1: its view of a robot is re-pointed at that robot's
  knowledge cell, one step of the relation away from the truth.

A robot's decisions look through its own relations first and its teammates' second
(``K_Ai``, ``B_Ai``, ``B_Ai B_Aj``), so its model keeps only those paths
(``del_core.bounded_contraction`` with those agents per level, :func:`contraction_levels`):
what its teammates believe about each other, or about it beyond one level, is gone, and with
it the growth that private group talk brings.

:func:`model_depth` checks (a) on the strategy's events for the team shape and returns None
(full bisimulation, exact for everything) when a condition fails, when the strategy does not
say which formulas it asks (no ``decision_formulas``) or asks for whole models
(``bounded_models = False``); any new event must be built so that (a) holds, or the depth
falls back to None by itself.

>>> from epiplan.epistemic.names import TeamShape
>>> from epiplan.epistemic.strategy import PAPER_STRATEGY
>>> model_depth(TeamShape(3), PAPER_STRATEGY)
2
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import lru_cache

from del_core import EventModel, agents_by_level, bisimulation_depth
from epiplan.epistemic.events import communication_event, failure_event, reset_event
from epiplan.epistemic.names import TeamShape
from epiplan.epistemic.strategy import Strategy

__all__ = ["contraction_levels", "model_depth"]


def _events(shape: TeamShape, strategy: Strategy) -> Iterator[EventModel]:
    """Every kind of event a model of this shape goes through, once each."""
    for j in shape.robots:
        yield failure_event(shape, j)
    for b in shape.behaviours:
        yield strategy.meeting_event(shape, b, None)
        yield strategy.advance_event(shape, b)
    yield communication_event(shape, shape.robots[:2])
    yield reset_event(shape)


def _propositional(event: EventModel) -> bool:
    formulas = [*event.preconditions,
                *(value for post in event.postconditions for value in post.values())]
    return all(bisimulation_depth(formula) == 0 for formula in formulas)


def _derived(shape: TeamShape, strategy: Strategy) -> int | None:
    asked = getattr(strategy, "decision_formulas", None)
    if asked is None or not getattr(strategy, "bounded_models", True):
        return None
    depths = [bisimulation_depth(f) for robot in shape.robots for f in asked(shape, robot)]
    if not depths or any(d is None for d in depths):
        return None
    if not all(_propositional(event) for event in _events(shape, strategy)):
        return None
    return max(depths)


@lru_cache(maxsize=64)
def _cached(shape: TeamShape, strategy: Strategy) -> int | None:
    return _derived(shape, strategy)


def model_depth(shape: TeamShape, strategy: Strategy) -> int | None:
    """The k to which a robot's model is contracted (None: full bisimulation), derived once per
    team shape and strategy."""
    try:
        return _cached(shape, strategy)
    except TypeError:  # an unhashable strategy: derive it each time
        return _derived(shape, strategy)


def contraction_levels(shape: TeamShape, strategy: Strategy, robot: int | None
                       ) -> tuple[tuple[str, ...], ...] | None:
    """The agents robot ``robot``'s decision formulas look through at each nesting level (the
    paper's: its own, then its teammates'), to which its model is contracted; for the observer
    (``robot`` None) every agent on k + 1 levels (see condition (c)). None: whole models."""
    depth = model_depth(shape, strategy)
    if depth is None:
        return None
    if robot is None:
        return (tuple(shape.agents),) * (depth + 1)
    return _robot_levels(shape, strategy, robot, depth)


@lru_cache(maxsize=256)
def _robot_levels(shape: TeamShape, strategy: Strategy, robot: int, depth: int
                  ) -> tuple[tuple[str, ...], ...]:
    levels: list[set[str]] = [set() for _ in range(depth)]
    for formula in strategy.decision_formulas(shape, robot):
        for level, agents in enumerate(agents_by_level(formula)):
            levels[level].update(agents)
    return tuple(tuple(sorted(level)) for level in levels)
