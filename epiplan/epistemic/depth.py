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

from del_core import EventModel, bisimulation_depth
from epiplan.epistemic.events import communication_event, failure_event, reset_event
from epiplan.epistemic.names import TeamShape
from epiplan.epistemic.strategy import Strategy

__all__ = ["model_depth", "observer_depth"]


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


def observer_depth(shape: TeamShape, strategy: Strategy) -> int | None:
    """The observer's depth: one more than the robots' (see condition (c))."""
    depth = model_depth(shape, strategy)
    return None if depth is None else depth + 1
