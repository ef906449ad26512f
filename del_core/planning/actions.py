"""Actions of a planning problem: a named event model, pointed at its designated events, and
optionally the agent who executes it.

An action is *applicable* in a state (a pointed or multi-pointed Kripke model) when at every
designated world the precondition of some designated event holds (Bolander and Andersen's
applicability): the formula :attr:`Action.precondition`, the disjunction of those
preconditions, holds at every designated world. Executing it is the product update with its
event model.

>>> from del_core.models.event_builders import announcement_event
>>> share = Action("share_p", announcement_event("p & B_a p", ("a", "b")), agent="a")
>>> str(share.precondition), share.agent
('p & B_a p', 'a')
>>> Action("share p", share.event_model)
Traceback (most recent call last):
    ...
del_core.errors.PlanningError: invalid action name 'share p': a non-empty text without white space
"""

from __future__ import annotations

from dataclasses import dataclass

from del_core.errors import PlanningError
from del_core.messages import listed, quoted
from del_core.models.events import EventModel
from del_core.syntax.formula import Formula, Or

__all__ = ["Action"]


@dataclass(frozen=True, eq=False)
class Action:
    """``event_model`` executed as a whole, its designated events the ones that may actually
    happen; ``agent`` (one of its agents, or None) is who executes it, which implicitly
    coordinated plans need. ``name`` is any non-empty text without white space (a plan prints
    one name a line)."""

    name: str
    event_model: EventModel
    agent: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or any(c.isspace()
                                                                  for c in self.name):
            raise PlanningError(f"invalid action name {quoted(str(self.name))}: a non-empty "
                                "text without white space")
        if not isinstance(self.event_model, EventModel):
            raise PlanningError(f"action {quoted(self.name)}: expected an EventModel, not "
                                f"{type(self.event_model).__name__}")
        if self.agent is not None and self.agent not in self.event_model.agents:
            raise PlanningError(f"action {quoted(self.name)}: its agent {quoted(self.agent)} is "
                                f"not among the event model's agents "
                                f"({listed(self.event_model.agents)})")

    @property
    def precondition(self) -> Formula:
        """The disjunction of the designated events' preconditions: the action is applicable
        where it holds at every designated world."""
        model = self.event_model
        pre = tuple(dict.fromkeys(model.preconditions[e] for e in model.designated))
        return pre[0] if len(pre) == 1 else Or(pre)

    def __repr__(self) -> str:
        by = f", agent={self.agent!r}" if self.agent is not None else ""
        return f"Action({self.name!r}, {self.event_model!r}{by})"
