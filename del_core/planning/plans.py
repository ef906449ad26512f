"""Plans, what the search that found them measured, and their replay by product updates.

A plan is a sequence of actions. Replaying it from the initial model is one product update per
action (``product_update`` with the action's event model), each applicable first (the
disjunction of its designated events' preconditions holds at every designated world); for an
implicitly coordinated plan each update is applied to the model as the executing agent sees it
(:func:`~del_core.planning.states.perspective`). The plan achieves a goal when the goal holds at
every designated world of the last model.

>>> import numpy as np
>>> from del_core.models.event_builders import announcement_event
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> coin = KripkeModel(("a",), ("h", "t"), ("p",), np.array([[True], [False]]),
...                    {"a": Partition.total(2)}, (0,))
>>> look = Action("look", announcement_event("p", ("a",)), agent="a")
>>> replay(coin, [look]).check("K_a p")
True
>>> replay(coin, [look], coordinated=True)
Traceback (most recent call last):
    ...
del_core.errors.UpdateError: step 1 (look): a cannot know it is applicable: its precondition p ...
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

from del_core.budget import Budget
from del_core.errors import PlanningError, UpdateError
from del_core.messages import quoted, shortened
from del_core.models.kripke import KripkeModel
from del_core.planning.actions import Action
from del_core.planning.states import perspective
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update

__all__ = ["Plan", "SearchStatistics", "replay"]


@dataclass(frozen=True)
class SearchStatistics:
    """What a search did: nodes ``expanded`` (states whose actions were tried), successors
    ``generated`` (applicable actions tried), ``duplicates`` (successors bisimilar to a state
    seen before), distinct ``states`` seen, the ``depth`` of the deepest expanded node and the
    wall-clock ``seconds``."""

    expanded: int = 0
    generated: int = 0
    duplicates: int = 0
    states: int = 0
    depth: int = 0
    seconds: float = 0.0

    def to_dict(self) -> dict[str, float]:
        """The figures by name (as ``del-plan --json`` prints them)."""
        return {"expanded": self.expanded, "generated": self.generated,
                "duplicates": self.duplicates, "states": self.states, "depth": self.depth,
                "seconds": round(self.seconds, 6)}

    def __str__(self) -> str:
        return (f"{self.expanded:,} expanded, {self.generated:,} generated, "
                f"{self.duplicates:,} duplicates, {self.states:,} states, depth {self.depth}, "
                f"{self.seconds:.3f} s")


@dataclass(frozen=True)
class Plan:
    """A sequence of actions found by ``search`` (how, in ``search``), whether it is
    implicitly ``coordinated``, and the search's ``statistics``."""

    actions: tuple[Action, ...]
    search: str = "bfs"
    coordinated: bool = False
    statistics: SearchStatistics = field(default_factory=SearchStatistics)

    @property
    def names(self) -> tuple[str, ...]:
        """The actions' names, in order."""
        return tuple(action.name for action in self.actions)

    def __len__(self) -> int:
        return len(self.actions)

    def __iter__(self) -> Iterator[Action]:
        return iter(self.actions)

    def replay(self, initial: KripkeModel, *, budget: Budget | None = None) -> KripkeModel:
        """The model after the plan (see :func:`replay`)."""
        return replay(initial, self.actions, coordinated=self.coordinated, budget=budget)


def _executed_on(model: KripkeModel, action: Action, step: str, coordinated: bool
                 ) -> KripkeModel:
    """The model the action is applied to: the executing agent's view when coordinated."""
    if not coordinated:
        return model
    if action.agent is None:
        raise PlanningError(f"{step}: an implicitly coordinated plan needs the agent of every "
                            "action, and this one has none")
    seen = perspective(model, action.agent)
    if not seen.designated:
        raise UpdateError(f"{step}: {action.agent} considers no world possible")
    return seen


def replay(initial: KripkeModel, actions: Sequence[Action], *, coordinated: bool = False,
           budget: Budget | None = None) -> KripkeModel:
    """The model after executing ``actions`` in order from ``initial`` by product updates
    (from each executing agent's perspective when ``coordinated``), no contraction.

    Raises ``UpdateError`` naming the first step whose action is not applicable (or, when
    coordinated, not known by its agent to be applicable), ``BudgetError`` for a product over
    ``budget``."""
    model = initial
    for index, action in enumerate(actions, start=1):
        step = f"step {index} ({action.name})"
        model = _executed_on(model, action, step, coordinated)
        checker = Checker(model, budget=budget)
        if not checker.check(action.precondition):
            who = (f"{action.agent} cannot know it is applicable" if coordinated
                   else "not applicable")
            where = (f"at a world {action.agent} considers possible" if coordinated
                     else "at a designated world")
            raise UpdateError(f"{step}: {who}: its precondition "
                              f"{shortened(str(action.precondition))} is false {where}")
        event_model = action.event_model_at(checker)
        if event_model is None:
            raise UpdateError(f"{step}: not applicable: a condition of its observers or "
                              "effects holds at some designated worlds and not at others")
        model = product_update(model, event_model, budget=budget)
    return model


def check_actions(actions: Sequence[Action], agents: Sequence[str], coordinated: bool) -> None:
    """Raise ``PlanningError`` for two actions of one name, an action whose agents differ from
    the model's, or (when ``coordinated``) an action without an agent."""
    seen: set[str] = set()
    for action in actions:
        if action.name in seen:
            raise PlanningError(f"two actions are named {quoted(action.name)}")
        seen.add(action.name)
        difference = action.agents_difference(agents)
        if difference:
            raise PlanningError(f"action {quoted(action.name)}: {difference}")
        if coordinated and action.agent is None:
            raise PlanningError(f"action {quoted(action.name)} has no agent: an implicitly "
                                "coordinated plan needs the agent who executes each action")
