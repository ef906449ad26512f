"""Plan search: from an initial pointed model, through actions (event models), to a model where
a goal formula holds.

States are canonical (:mod:`del_core.planning.states`): each successor is the product update of
its parent with an applicable action, reduced to the contraction of its generated submodel, so
bisimilar states are expanded once (a state's key is its reduced model written out). The goal
test and the applicability test are formula checks on the state's model.

Searches, by name (:data:`SEARCHES`):

- ``bfs``: breadth-first, goal test when a state is generated; its plans are shortest.
- ``astar``: A*, f = g + h (g the plan length so far, h a heuristic of
  :mod:`del_core.planning.heuristics`), goal test when a state is expanded; shortest plans when
  h never overestimates (``zero`` does, ``goal-count``, the default, may not).
- ``greedy``: greedy best-first on h alone, goal test at generation; fast, plans not shortest.

With ``coordinated=True`` the plans are implicitly coordinated (Engesser, Bolander, Mattmüller
and Nebel, 2017): each action is applied to the state as its executing agent sees it (the
designated worlds replaced by every world the agent considers possible there,
:func:`~del_core.planning.states.perspective`), so the agent knows the action is applicable
and, step by step, that the rest of the plan reaches the goal. Every action needs an agent.

A search ends with a plan, with the proof that none exists within ``max_depth`` actions (every
state up to that depth expanded), or with its node or time budget used up
(:class:`SearchBudget`): :func:`search` says which in :attr:`SearchResult.status`; :func:`plan`
returns the plan or None, and raises ``SearchBudgetError`` for the third case. A product larger
than the budget's model size (``SearchBudget.models``, a ``del_core.Budget``) is a
``BudgetError``.

>>> import numpy as np
>>> from del_core.models.event_builders import announcement_event, factual_change_event
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> room = KripkeModel(("a",), ("w",), (), np.zeros((1, 0)), {"a": Partition.total(1)}, (0,))
>>> actions = [Action("on", factual_change_event({"light": True}, ("a",)), agent="a"),
...            Action("say", announcement_event("light", ("a",)), agent="a")]
>>> found = plan(room, actions, "K_a light")
>>> found.names, found.statistics.expanded
(('on',), 1)
>>> plan(room, actions[1:], "K_a light") is None
True
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from enum import Enum

from del_core.budget import Budget
from del_core.errors import PlanningError, SearchBudgetError
from del_core.messages import listed, quoted
from del_core.models.kripke import KripkeModel
from del_core.planning.actions import Action
from del_core.planning.heuristics import HEURISTICS, Heuristic
from del_core.planning.plans import Plan, SearchStatistics, check_actions
from del_core.planning.sharing import shared
from del_core.planning.states import State, canonical_state, perspective
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_with_origins
from del_core.syntax.formula import And, AtomicFormula, Formula, Not, as_formula

__all__ = ["SEARCHES", "Progress", "SearchBudget", "SearchResult", "Status", "plan", "search"]

Progress = Callable[[SearchStatistics], None]
"""Called now and then during a search with the figures so far."""


@dataclass(frozen=True)
class SearchBudget:
    """At most ``max_nodes`` expanded nodes and ``max_seconds`` of wall-clock time (None: no
    limit), and no model larger than ``models`` (a ``del_core.Budget``)."""

    max_nodes: int | None = None
    max_seconds: float | None = None
    models: Budget = field(default_factory=Budget)

    def __post_init__(self) -> None:
        if self.max_nodes is not None and (not isinstance(self.max_nodes, int)
                                           or self.max_nodes < 1):
            raise PlanningError(f"SearchBudget.max_nodes must be a positive integer, not "
                             f"{self.max_nodes!r}")
        if self.max_seconds is not None and not self.max_seconds > 0:
            raise PlanningError(f"SearchBudget.max_seconds must be positive, not "
                             f"{self.max_seconds!r}")


class Status(str, Enum):
    """How a search ended (members equal their text)."""

    FOUND = "found"
    NO_PLAN = "no-plan"
    EXHAUSTED = "exhausted"


@dataclass(frozen=True)
class SearchResult:
    """The ``status``, the ``plan`` (when found), the ``statistics`` and, when the budget was
    used up, the ``exhausted`` error that says which part."""

    status: Status
    plan: Plan | None
    statistics: SearchStatistics
    exhausted: SearchBudgetError | None = None


def _conjuncts(precondition: Formula) -> tuple[Formula, ...]:
    """The precondition's conjuncts, literals first: it holds at every designated world when
    each does, and checking them one by one stops at the first that fails (most actions of a
    state are not applicable, and a literal usually says so)."""
    parts = precondition.operands if isinstance(precondition, And) else (precondition,)

    def is_literal(part: Formula) -> bool:
        inner = part.operand if isinstance(part, Not) else part
        return isinstance(inner, AtomicFormula)

    return tuple(sorted(parts, key=lambda part: not is_literal(part)))


@dataclass(frozen=True, eq=False)
class _Node:
    """A search node without its state (states stay only in the open list): how it was
    reached."""

    parent: _Node | None
    action: int
    depth: int


class _Search:
    """One search's problem, counters, seen states and clock."""

    def __init__(self, actions: Sequence[Action], goal: Formula, budget: SearchBudget,
                 coordinated: bool, progress: Progress | None, interval: float) -> None:
        self.actions = tuple(actions)
        *preconditions, self.goal = shared([*(a.precondition for a in actions), goal])
        self.conditions = [_conjuncts(precondition) for precondition in preconditions]
        self.budget = budget
        self.coordinated = coordinated
        self.progress = progress
        self.interval = interval
        self.started = time.perf_counter()
        self.last_report = self.started
        self.expanded = self.generated = self.duplicates = self.depth = 0
        self.seen: dict[tuple, int] = {}

    def statistics(self) -> SearchStatistics:
        return SearchStatistics(self.expanded, self.generated, self.duplicates, len(self.seen),
                                self.depth, time.perf_counter() - self.started)

    def checker(self, model: KripkeModel) -> Checker:
        return Checker(model, budget=self.budget.models)

    def _check_time(self) -> float:
        now = time.perf_counter()
        limit = self.budget.max_seconds
        if limit is not None and now - self.started > limit:
            raise SearchBudgetError("seconds", now - self.started, limit)
        return now

    def expand(self, node: _Node) -> None:
        """Count an expansion, within the budget, and report progress when it is time."""
        limit = self.budget.max_nodes
        if limit is not None and self.expanded >= limit:
            raise SearchBudgetError("nodes", self.expanded, limit)
        now = self._check_time()
        self.expanded += 1
        self.depth = max(self.depth, node.depth)
        if self.progress is not None and now - self.last_report >= self.interval:
            self.last_report = now
            self.progress(self.statistics())

    def successors(self, state: State) -> Iterator[tuple[int, State]]:
        """(action index, successor state) for every applicable action, in action order."""
        views: dict[str | None, tuple[KripkeModel, Checker] | None] = {}
        for index, action in enumerate(self.actions):
            agent = action.agent if self.coordinated else None
            if agent not in views:
                model = perspective(state.model, agent) if agent is not None else state.model
                views[agent] = (model, self.checker(model)) if model.designated else None
            view = views[agent]
            if view is None or not all(map(view[1].check, self.conditions[index])):
                continue
            event_model = action.event_model_at(view[1])
            if event_model is None:
                continue  # observers or effects not determined at the designated worlds
            self._check_time()
            self.generated += 1
            product, _, _ = product_with_origins(view[0], event_model, checker=view[1],
                                                 budget=self.budget.models)
            yield index, canonical_state(product)

    def is_new(self, key: tuple, depth: int) -> bool:
        """Whether a state reached at ``depth`` is new, or reached by a shorter plan than
        before (then recorded); otherwise it counts as a duplicate."""
        known = self.seen.get(key)
        if known is not None and known <= depth:
            self.duplicates += 1
            return False
        self.seen[key] = depth
        return True

    def plan(self, node: _Node, search: str) -> Plan:
        indices = []
        while node.parent is not None:
            indices.append(node.action)
            node = node.parent
        return Plan(tuple(self.actions[i] for i in reversed(indices)), search, self.coordinated,
                    self.statistics())


def _best_first(run: _Search, start: State, max_depth: int | None, heuristic: Heuristic,
                weight_of_depth: int, goal_at_generation: bool) -> _Node | None:
    """Best-first search on (weight_of_depth x g + h, h, order of generation): A* for weight
    1, greedy for 0, breadth-first for weight 1 and h = 0 (first in, first out within a
    depth). Each entry carries whether its state is a goal, decided with the checker that
    computed h."""
    counter = 0

    def entry(node: _Node, state: State) -> tuple[tuple[int, int, int], _Node, State, bool]:
        nonlocal counter
        checker = run.checker(state.model)
        estimate = heuristic(checker)
        counter += 1
        priority = (weight_of_depth * node.depth + estimate, estimate, counter)
        return priority, node, state, checker.check(run.goal)

    root = _Node(None, -1, 0)
    first = entry(root, start)
    if first[3]:
        return root
    heap = [first]
    while heap:
        _, node, state, is_goal = heapq.heappop(heap)
        if is_goal:
            return node
        if run.seen.get(state.key, node.depth) < node.depth:
            continue  # reached by a shorter plan since this entry was pushed
        if max_depth is not None and node.depth >= max_depth:
            continue
        run.expand(node)
        for index, child_state in run.successors(state):
            if not run.is_new(child_state.key, node.depth + 1):
                continue
            child = entry(_Node(node, index, node.depth + 1), child_state)
            if goal_at_generation and child[3]:
                return child[1]
            heapq.heappush(heap, child)
    return None


SEARCHES: dict[str, Callable[[_Search, State, int | None, Heuristic], _Node | None]] = {
    "bfs": lambda run, start, depth, h: _best_first(run, start, depth, lambda checker: 0, 1,
                                                    True),
    "astar": lambda run, start, depth, h: _best_first(run, start, depth, h, 1, False),
    "greedy": lambda run, start, depth, h: _best_first(run, start, depth, h, 0, True),
}
"""Each search by name: breadth-first, A*, greedy best-first."""


def search(initial: KripkeModel, actions: Sequence[Action], goal: Formula | str, *,
           search: str = "bfs", heuristic: str = "goal-count", max_depth: int | None = None,
           budget: SearchBudget | None = None, coordinated: bool = False,
           progress: Progress | None = None, progress_interval: float = 1.0) -> SearchResult:
    """Search for a sequence of ``actions`` after which ``goal`` holds at every designated
    world, starting from ``initial`` (the module's docstring describes the searches);
    ``progress`` is called with the figures so far every ``progress_interval`` seconds.

    Raises ``PlanningError`` for an unknown search or heuristic, two actions of one name,
    actions whose agents are not the model's, or (``coordinated``) an action without an agent.
    """
    if search not in SEARCHES:
        raise PlanningError(f"unknown search {quoted(search)} (searches: "
                            f"{listed(sorted(SEARCHES))})")
    if heuristic not in HEURISTICS:
        raise PlanningError(f"unknown heuristic {quoted(heuristic)} (heuristics: "
                            f"{listed(sorted(HEURISTICS))})")
    if max_depth is not None and (not isinstance(max_depth, int) or max_depth < 0):
        raise PlanningError(f"max_depth must be a whole number of actions, not {max_depth!r}")
    if not initial.designated:
        raise PlanningError("the initial model has no designated world")
    check_actions(actions, initial.agents, coordinated)
    target = as_formula(goal)
    run = _Search(actions, target, budget or SearchBudget(), coordinated, progress,
                  progress_interval)
    start = canonical_state(initial)
    run.seen[start.key] = 0
    try:
        estimate = HEURISTICS[heuristic](run.goal, run.actions)
        found = SEARCHES[search](run, start, max_depth, estimate)
    except SearchBudgetError as error:
        return SearchResult(Status.EXHAUSTED, None, run.statistics(), error)
    if found is None:
        return SearchResult(Status.NO_PLAN, None, run.statistics())
    result = run.plan(found, search)
    return SearchResult(Status.FOUND, result, result.statistics)


_search = search  # for plan(), whose argument ``search`` hides the function


def plan(initial: KripkeModel, actions: Sequence[Action], goal: Formula | str, *,
         search: str = "bfs", heuristic: str = "goal-count", max_depth: int | None = None,
         budget: SearchBudget | None = None, coordinated: bool = False,
         progress: Progress | None = None) -> Plan | None:
    """A plan from ``initial`` to ``goal``, or None when none exists within ``max_depth``
    actions; ``SearchBudgetError`` when the budget runs out first (arguments as for
    :func:`search`)."""
    result = _search(initial, actions, goal, search=search, heuristic=heuristic,
                     max_depth=max_depth, budget=budget, coordinated=coordinated,
                     progress=progress)
    if result.exhausted is not None:
        raise result.exhausted
    return result.plan
