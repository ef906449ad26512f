"""Actions of a planning problem: a named event model, pointed at its designated events,
optionally the agent who executes it and an executability condition.

An action is *applicable* in a state (a pointed or multi-pointed Kripke model) when at every
designated world its ``executable`` formula holds and so does the precondition of some
designated event (Bolander and Andersen's applicability, with the executability condition of
the action language mA*): the formula :attr:`Action.precondition` holds at every designated
world. Executing it is the product update with its event model. The executability condition
is checked at the designated worlds only, where event preconditions act at every world: an
agent who believes the action impossible still sees it happen, rather than being left with
no belief at all.

>>> from del_core.models.event_builders import announcement_event
>>> share = Action("share_p", announcement_event("p", ("a", "b")), agent="a",
...                executable="B_a p")
>>> str(share.precondition), share.agent
('B_a p & p', 'a')
>>> Action("share p", share.event_model)
Traceback (most recent call last):
    ...
del_core.errors.PlanningError: invalid action name 'share p': a non-empty text without white space
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from del_core.errors import PlanningError
from del_core.messages import listed, quoted
from del_core.models.events import EventModel
from del_core.semantics.checker import Checker
from del_core.syntax.formula import And, Formula, Or, Top, as_formula

__all__ = ["Action"]


@dataclass(frozen=True, eq=False)
class Action:
    """``event_model`` executed as a whole, its designated events the ones that may actually
    happen; ``agent`` (one of its agents, or None) is who executes it, which implicitly
    coordinated plans need; ``executable`` (a formula or its text) must hold at the designated
    worlds for the action to be applicable. ``name`` is any non-empty text without white space
    (a plan prints one name a line)."""

    name: str
    event_model: EventModel
    agent: str | None = None
    executable: Formula = field(default_factory=Top)
    _precondition: Formula = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or any(c.isspace()
                                                                  for c in self.name):
            raise PlanningError(f"invalid action name {quoted(str(self.name))}: a non-empty "
                                "text without white space")
        if not isinstance(self.event_model, EventModel):
            raise PlanningError(f"action {quoted(self.name)}: expected an EventModel, not "
                                f"{type(self.event_model).__name__}")
        object.__setattr__(self, "executable", as_formula(self.executable))
        if self.agent is not None and self.agent not in self.event_model.agents:
            raise PlanningError(f"action {quoted(self.name)}: its agent {quoted(self.agent)} is "
                                f"not among the event model's agents "
                                f"({listed(self.event_model.agents)})")
        model = self.event_model
        pre = tuple(dict.fromkeys(model.preconditions[e] for e in model.designated))
        events = pre[0] if len(pre) == 1 else Or(pre)
        parts = [part for part in (self.executable, events) if not isinstance(part, Top)]
        object.__setattr__(self, "_precondition", Top() if not parts else parts[0]
                           if len(parts) == 1 else And(tuple(parts)))

    @property
    def precondition(self) -> Formula:
        """The executability condition and the disjunction of the designated events'
        preconditions: the action is applicable where this holds at every designated world
        (built once: the checkers' memos find it again by identity)."""
        return self._precondition

    def frames(self) -> tuple[tuple[Formula, EventModel], ...]:
        """Every event model the action may execute, with the condition at the designated
        worlds under which it does: here the one event model, always."""
        return ((Top(), self.event_model),)

    def event_model_at(self, checker: Checker) -> EventModel:
        """The event model executed in the state ``checker`` holds: always the same one (an
        :class:`~del_core.planning.observed.ObservedAction` builds its own per state)."""
        return self.event_model

    def agents_difference(self, agents: Sequence[str]) -> str:
        """How the event model's agents differ from a model's, in words ("" when they
        agree)."""
        return self.event_model.agents_difference(agents)

    def __repr__(self) -> str:
        by = f", agent={self.agent!r}" if self.agent is not None else ""
        if not isinstance(self.executable, Top):
            by += f", executable={str(self.executable)!r}"
        return f"Action({self.name!r}, {self.event_model!r}{by})"
