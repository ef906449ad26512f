"""Actions whose observers and effects depend on the state they are executed in: the
observability conditions of the action language mA* (``b observes open_a if looking_b``,
``c aware_of peek_a if looking_c``) and its conditional effects (``right causes at_2 if
at_1``).

Every condition is evaluated at the state's designated worlds, as the planner deep evaluates
it at the pointed world (its ``KripkeState::execute_ontic`` and ``execute_sensing``): the event
model is built for the truth values found there, once per combination of values (a cache), so
an action with n conditions never becomes 2^n actions. When a condition holds at some
designated worlds and not at others the event model is not determined, and the action is not
applicable there (as none of the one-action-per-combination encodings would be).

The event models, by kind (:data:`KINDS`), with F the fully observant agents, P the partially
observant ones and the rest oblivious:

- ``ontic`` (``causes``): one event, precondition true, the effects whose conditions hold as
  postconditions; F tell it apart from ``skip``, everyone else (P too, as in deep) relates it
  to ``skip`` (believes nothing happened);
- ``sensing`` (``determines``) and ``announcement`` (``announces``, which deep executes as a
  sensing action): two events, φ and ¬φ for φ the conjunction of the sensed literals whose
  conditions hold; F tell them apart, P relate them to each other (they learn that F learnt
  whether φ), the oblivious relate both to ``skip``. Both events are designated.

>>> from del_core.syntax.formula import Atom
>>> peek = ObservedAction("peek", ("a", "b"), SENSING, (Effect((("tail", True),)),),
...                       full={"a": Top()}, partial={"b": Atom("looking_b")})
>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> from del_core.semantics.checker import Checker
>>> box = KripkeModel(("a", "b"), ("w0", "w1"), ("tail", "looking_b"),
...                   np.array([[True, False], [False, False]]),
...                   {"a": Partition.total(2), "b": Partition.total(2)}, (0,))
>>> events = peek.event_model_at(Checker(box))
>>> events.event_names, [events.knowledge["b"].successors(0).tolist()]
(('yes', 'no', 'skip'), [[2]])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from itertools import product

from del_core.errors import PlanningError
from del_core.messages import agents_difference, listed, quoted
from del_core.models.events import EventModel
from del_core.models.relations import SparseRelation
from del_core.semantics.checker import Checker
from del_core.syntax.formula import And, Atom, Bottom, Formula, Not, Top, as_formula

__all__ = ["ANNOUNCEMENT", "FULL", "KINDS", "ONTIC", "PARTIAL", "SENSING", "Effect",
           "ObservedAction", "observed_action"]

FULL = "full"
"""The role of an agent who sees which event happens."""
PARTIAL = "partial"
"""The role of an agent who sees that the action happens, not which of its events."""
ONTIC = "ontic"
"""An action that changes fluents (mA*'s ``causes``)."""
SENSING = "sensing"
"""An action by which the full observers learn a formula's truth value (``determines``)."""
ANNOUNCEMENT = "announcement"
"""An announcement (``announces``), which deep executes as a sensing action."""
KINDS = (ONTIC, SENSING, ANNOUNCEMENT)
"""The kinds of action: mA*'s ``causes``, ``determines`` and ``announces``."""


def observed_action(agents: Sequence[str], outcomes: Sequence[tuple[str, Formula,
                                                                     Mapping[str, Formula]]],
                    roles: Mapping[str, str]) -> EventModel:
    """The event model of an mA* action under one frame: ``outcomes`` are its (name,
    precondition, postconditions) events, all designated; ``roles[a]`` is ``"full"`` (a tells
    the outcomes apart) or ``"partial"`` (a sees that the action happens, not which outcome);
    an agent not listed is oblivious (it relates every event to ``skip``).

    >>> from del_core.syntax.formula import Atom
    >>> peek = observed_action(("a", "b", "c"), [("t", Atom("t"), {}), ("f", ~Atom("t"), {})],
    ...                        {"a": "full", "b": "partial"})
    >>> peek.event_names, [peek.knowledge[x].successors(0).tolist() for x in "abc"]
    (('t', 'f', 'skip'), [[0], [0, 1], [2]])
    """
    skip = len(outcomes)
    relations = {}
    for agent in agents:
        role = roles.get(agent)
        if role == FULL:
            edges = [(e, e) for e in range(skip)]
        elif role == PARTIAL:
            edges = [(e, f) for e in range(skip) for f in range(skip)]
        else:
            edges = [(e, skip) for e in range(skip)]
        relations[agent] = SparseRelation.from_edges([*edges, (skip, skip)], skip + 1)
    return EventModel(tuple(agents), (*(name for name, _, _ in outcomes), "skip"),
                      (*(pre for _, pre, _ in outcomes), Top()),
                      (*(dict(post) for _, _, post in outcomes), {}), relations,
                      tuple(range(skip)))


@dataclass(frozen=True)
class Effect:
    """The ``literals`` (atom, value) an action makes true (ontic) or senses or announces,
    where its ``condition`` holds at the designated worlds."""

    literals: tuple[tuple[str, bool], ...]
    condition: Formula = field(default_factory=Top)


def _checked_name(name: object) -> str:
    if not isinstance(name, str) or not name or any(c.isspace() for c in name):
        raise PlanningError(f"invalid action name {quoted(str(name))}: a non-empty text "
                            "without white space")
    return name


@dataclass(frozen=True, eq=False)
class ObservedAction:
    """An action of ``kind`` (:data:`KINDS`) over ``agents`` with ``effects``; ``full[a]`` and
    ``partial[a]`` are the conditions under which agent a observes it fully or partially
    (partial wins where both hold, as in deep; an agent in neither is oblivious). ``agent``
    and ``executable`` are as for :class:`~del_core.planning.actions.Action`, whose interface
    (``precondition``, ``event_model_at``, ``agents_difference``) it shares, so the search,
    replay and validation take either."""

    name: str
    agents: tuple[str, ...]
    kind: str
    effects: tuple[Effect, ...]
    full: Mapping[str, Formula] = field(default_factory=dict)
    partial: Mapping[str, Formula] = field(default_factory=dict)
    agent: str | None = None
    executable: Formula = field(default_factory=Top)
    _conditions: tuple[tuple[Formula, Formula], ...] = field(init=False, repr=False)
    _cache: dict[tuple[bool, ...], EventModel] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        _checked_name(self.name)
        if self.kind not in KINDS:
            raise PlanningError(f"action {quoted(self.name)}: unknown kind {quoted(self.kind)} "
                                f"(kinds: {listed(KINDS)})")
        strangers = sorted({*self.full, *self.partial, self.agent or self.agents[0]}
                           - set(self.agents))
        if strangers:
            raise PlanningError(f"action {quoted(self.name)}: {listed(strangers)} not among its "
                                f"agents ({listed(self.agents)})")
        object.__setattr__(self, "executable", as_formula(self.executable))
        conditions = dict.fromkeys([*self.full.values(), *self.partial.values(),
                                    *(effect.condition for effect in self.effects)])
        object.__setattr__(self, "_conditions", tuple(
            (condition, Not(condition)) for condition in conditions
            if not isinstance(condition, Top)))
        object.__setattr__(self, "_cache", {})

    @property
    def precondition(self) -> Formula:
        """The executability condition (the events' preconditions are a tautology)."""
        return self.executable

    def agents_difference(self, agents: Sequence[str]) -> str:
        """How the action's agents differ from a model's, in words ("" when they agree)."""
        return agents_difference(self.agents, agents)

    def event_model_at(self, checker: Checker) -> EventModel | None:
        """The event model for the state ``checker`` holds, built for the truth values of the
        conditions at its designated worlds; None when some condition holds at some
        designated worlds and not at others."""
        values = []
        for condition, negation in self._conditions:
            if checker.check(condition):
                values.append(True)
            elif checker.check(negation):
                values.append(False)
            else:
                return None
        key = tuple(values)
        model = self._cache.get(key)
        if model is None:
            truth = {condition: value for (condition, _), value
                     in zip(self._conditions, key, strict=True)}
            model = self._cache[key] = self._event_model(truth)
        return model

    def frames(self) -> tuple[tuple[Formula, EventModel], ...]:
        """Every event model the action may execute, with the condition at the designated
        worlds under which it does (the conjunction of its conditions, each or its negation);
        combinations whose effects contradict each other are left out. One per combination
        of the conditions' values (at most 2^10, PlanningError beyond), built once and kept
        for :meth:`event_model_at`."""
        if len(self._conditions) > 10:
            raise PlanningError(f"action {quoted(self.name)}: {len(self._conditions)} "
                                "conditions are too many to list its event models")
        found = []
        for values in product((True, False), repeat=len(self._conditions)):
            parts = [pair[0] if value else pair[1]
                     for pair, value in zip(self._conditions, values, strict=True)]
            model = self._cache.get(values)  # shared with event_model_at
            if model is None:
                truth = {pair[0]: value for pair, value in zip(self._conditions, values,
                                                               strict=True)}
                try:
                    model = self._cache[values] = self._event_model(truth)
                except PlanningError:
                    continue  # the effects contradict each other: an error if executed
            found.append((Top() if not parts else parts[0] if len(parts) == 1
                          else And(tuple(parts)), model))
        return tuple(found)

    def _event_model(self, truth: Mapping[Formula, bool]) -> EventModel:
        """The event model for the conditions' values ``truth`` (true when not listed)."""
        def holds(condition: Formula) -> bool:
            return truth.get(condition, True)

        literals: dict[str, bool] = {}
        for effect in self.effects:
            if not holds(effect.condition):
                continue
            for atom, value in effect.literals:
                if literals.setdefault(atom, value) != value:
                    raise PlanningError(f"action {quoted(self.name)}: its effects make "
                                        f"{atom} both true and false here")
        roles = {agent: FULL for agent, condition in self.full.items() if holds(condition)}
        if self.kind != ONTIC:
            roles |= {agent: PARTIAL for agent, condition in self.partial.items()
                      if holds(condition)}
        if self.kind == ONTIC:
            post = {atom: Top() if value else Bottom() for atom, value in literals.items()}
            outcomes = [("e", Top(), post)]
        elif literals:
            parts = [Atom(atom) if value else Not(Atom(atom)) for atom, value in literals.items()]
            sensed = parts[0] if len(parts) == 1 else And(tuple(parts))
            outcomes = [("yes", sensed, {}), ("no", Not(sensed), {})]
        else:
            outcomes = [("e", Top(), {})]
        return observed_action(self.agents, outcomes, roles)
