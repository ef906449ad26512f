"""Epistemic planning: search over actions (event models) from an initial pointed model to a
model where a goal formula holds, with states reduced by bisimulation contraction.

>>> from del_core.planning import Action, SearchBudget, plan, search
>>> sorted(SEARCHES)
['astar', 'bfs', 'greedy']
"""

from __future__ import annotations

from del_core.planning.actions import Action
from del_core.planning.heuristics import HEURISTICS
from del_core.planning.plans import Plan, SearchStatistics, replay
from del_core.planning.search import (
    SEARCHES,
    SearchBudget,
    SearchResult,
    Status,
    plan,
    search,
)
from del_core.planning.states import State, canonical_state, perspective

__all__ = [
    "HEURISTICS",
    "SEARCHES",
    "Action",
    "Plan",
    "SearchBudget",
    "SearchResult",
    "SearchStatistics",
    "State",
    "Status",
    "canonical_state",
    "perspective",
    "plan",
    "replay",
    "search",
]
