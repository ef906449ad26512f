"""A geometry-free driver: a team of epistemic states run through a timeline of abstract
events, with an observer model that knows the truth, for tests and docs.

The timeline's events say what really happens (:class:`Failure`, :class:`Separation`,
:class:`Meeting`, :class:`Communication`, :class:`Reunion`). The team turns each into what
every robot observes of it and hands each robot only that: a robot's failure reaches that robot
alone; a meeting tells each robot whether it was there and whom it saw; a communication reaches
the group's members. This is what a planner does each step, and what the tests drive directly.

The observer model applies every event with the actual event designated. After every event,
each robot's model agrees with the observer model re-pointed at that robot's knowledge cell
of the true world (:meth:`Team.observer_view`) on every formula its decisions could read
(bisimilar, with whole models) for timelines of failures, separations, meetings and reunions:
the robots' models are exact views of one truth. A communication within
a group is invisible to the others: their models do not represent that the members now know
each other's particles (representing every communication one might have missed would take an
event per group of teammates), so outsiders' views of the members' knowledge can lag behind it.

>>> team = Team.start(3)
>>> for event in (Separation(), Failure(3, speed_cap=1.0), Meeting()):
...     team = team.apply(event)
>>> [team.state(i).decisions().anchor for i in (1, 2, 3)], team.true_tracks()
([2, 2, 2], {1: 2, 2: 2, 3: 2})
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from del_core import KripkeModel
from epiplan.epistemic.events import (
    communication_event,
    failure_event,
    meeting_name,
    outcome_name,
    reset_event,
    sharing_name,
)
from epiplan.epistemic.names import PAPER_SPEEDS, TeamShape
from epiplan.epistemic.state import (
    EpistemicState,
    Step,
    apply_event,
    apply_events,
    initial_model,
    may_fail_unseen,
)
from epiplan.epistemic.strategy import PAPER_STRATEGY, Strategy, tracked_behaviours
from epiplan.errors import EpiplanError

__all__ = ["Failure", "Separation", "Meeting", "Communication", "Parting", "Reunion",
           "TimelineEvent", "Team"]


def _robots(indices: Iterable[int]) -> str:
    return ", ".join(f"A{i}" for i in sorted(indices))


@dataclass(frozen=True)
class Failure:
    """Robot ``robot`` can no longer go faster than ``speed_cap`` m/s."""

    robot: int
    speed_cap: float

    def __str__(self) -> str:
        return f"failure of A{self.robot} (speed cap {self.speed_cap:g} m/s)"


@dataclass(frozen=True)
class Separation:
    """The whole team stops being connected."""

    def __str__(self) -> str:
        return "separation"


@dataclass(frozen=True)
class Meeting:
    """The anchor particles meet; robots in ``absent`` are not at their particle (they lagged,
    detoured or were elsewhere). Only robots tracking the anchor particle can be there."""

    absent: frozenset[int] = field(default_factory=frozenset)

    def __post_init__(self) -> None:
        object.__setattr__(self, "absent", frozenset(self.absent))

    def __str__(self) -> str:
        return f"meeting ({_robots(self.absent)} absent)" if self.absent else "meeting"


@dataclass(frozen=True)
class _GroupEvent:
    """An event of a connected group of robots (given as any collection of indices)."""

    group: frozenset[int]

    def __post_init__(self) -> None:
        object.__setattr__(self, "group", frozenset(self.group))


@dataclass(frozen=True)
class Communication(_GroupEvent):
    """The connected ``group`` of robots shares what each tracks."""

    def __str__(self) -> str:
        return f"communication in {{{_robots(self.group)}}}"


@dataclass(frozen=True)
class Parting(_GroupEvent):
    """The connected ``group`` parts: its members are out of range of each other again."""

    def __str__(self) -> str:
        return f"parting of {{{_robots(self.group)}}}"


@dataclass(frozen=True)
class Reunion:
    """The whole team is connected again: particles reset."""

    def __str__(self) -> str:
        return "reunion"


TimelineEvent = Failure | Separation | Meeting | Communication | Parting | Reunion


@dataclass(frozen=True, eq=False)
class Team:
    """Every robot's epistemic state, the observer model, the robots' true speed caps, whether
    the team is connected, its connected groups while apart, and how many reunions it has had.
    Immutable: :meth:`apply` returns the team after an event."""

    shape: TeamShape
    states: tuple[EpistemicState, ...]
    observer: KripkeModel
    caps: tuple[float, ...]
    strategy: Strategy = PAPER_STRATEGY
    connected: bool = True
    groups: tuple[frozenset[int], ...] = ()
    reunions: int = 0

    @classmethod
    def start(cls, n_robots: int, speeds: Sequence[float] = PAPER_SPEEDS,
              strategy: Strategy = PAPER_STRATEGY) -> Team:
        """A connected team of ``n_robots`` robots with behaviours ``speeds`` (most likely
        first), at f_0."""
        shape = TeamShape(n_robots, len(tuple(speeds)))
        states = tuple(EpistemicState.start(shape, i, speeds, strategy) for i in shape.robots)
        return cls(shape, states, initial_model(shape), (float(max(speeds)),) * n_robots,
                   strategy)

    def state(self, robot: int) -> EpistemicState:
        """Robot ``robot``'s epistemic state."""
        return self.states[self.shape.check_robot(robot) - 1]

    def true_tracks(self) -> dict[int, int]:
        """The particle each robot really tracks (read off the observer's true world)."""
        row = tracked_behaviours(self.shape, self.observer)[self.observer.designated[0]]
        return {j: int(b) for j, b in zip(self.shape.robots, row, strict=True)}

    def true_anchor(self) -> int:
        """The anchor index, read off the observer's true world."""
        world = self.observer.designated[0]
        return next(b for b in self.shape.behaviours
                    if self.observer.atom_extension(self.shape.anchor(1, b).key)[world])

    def model_sizes(self) -> dict[str, int]:
        """The size of every model of the team: each robot's (by agent name) and the
        observer's (``"observer"``)."""
        sizes = {state.name: state.model.size for state in self.states}
        sizes["observer"] = self.observer.size
        return sizes

    def observer_view(self, robot: int) -> KripkeModel:
        """The observer model re-pointed at the worlds robot ``robot`` cannot tell from the
        true one: what its own model must agree with
        (:func:`epiplan.testing.privacy_violations`)."""
        relation = self.observer.knowledge[self.shape.robot(self.shape.check_robot(robot))]
        cell = relation.successors(self.observer.designated[0])
        return self.observer.with_designated(cell.tolist())

    # -- events ----------------------------------------------------------------------------

    def run(self, timeline: Iterable[TimelineEvent]) -> list[Team]:
        """The team after each event of ``timeline``, in order."""
        teams, team = [], self
        for event in timeline:
            team = team.apply(event)
            teams.append(team)
        return teams

    def apply(self, event: TimelineEvent) -> Team:
        """The team after ``event``; an ``EpiplanError`` naming the event and the robot when the
        event cannot happen now."""
        try:
            if isinstance(event, Failure):
                return self._failure(event)
            if isinstance(event, Separation):
                return self._separation()
            if isinstance(event, Meeting):
                return self._meeting(event)
            if isinstance(event, Communication):
                return self._communication(event)
            if isinstance(event, Parting):
                return self._parting(event.group)
            if isinstance(event, Reunion):
                return self._reunion()
        except EpiplanError as error:
            raise EpiplanError(f"{event}: {error}") from None
        raise EpiplanError(f"not a timeline event: {event!r} (use Failure, Separation, "
                           "Meeting, Communication, Parting or Reunion)")

    def _observe(self, event_model, designated, what: str) -> KripkeModel:
        return apply_event(self.observer, event_model, designated, self.shape, self.strategy,
                           what=f"observer: {what}")

    def _failure(self, event: Failure) -> Team:
        robot = self.shape.check_robot(event.robot, "failure")
        if not np.isfinite(event.speed_cap) or event.speed_cap < 0:
            raise EpiplanError(f"a speed cap is a speed, not {event.speed_cap}")
        caps = list(self.caps)
        caps[robot - 1] = min(caps[robot - 1], float(event.speed_cap))
        before = self.state(robot)
        after = before.failed(event.speed_cap)
        states = list(self.states)
        states[robot - 1] = after
        observer = self.observer
        if self.connected:
            states = [s.reunited(caps) for s in states]
        elif after.tracked != before.tracked:
            for j in before.group:
                states[j - 1] = states[j - 1].saw_failure(robot, after.tracked)
            observer = self._observe(failure_event(self.shape, robot, observers=before.group),
                                     [outcome_name(after.tracked)], str(event))
        return replace(self, states=tuple(states), observer=observer, caps=tuple(caps))

    def group_of(self, robot: int) -> frozenset[int]:
        """The connected group robot ``robot`` belongs to while the team is apart (empty when
        it is alone)."""
        return next((g for g in self.groups if robot in g), frozenset())

    def _parting(self, group: frozenset[int]) -> Team:
        if group not in self.groups:
            raise EpiplanError(f"no connected group {{{_robots(group)}}} to part (groups: "
                               f"{', '.join('{' + _robots(g) + '}' for g in self.groups)})")
        states = tuple(s.parted() if s.robot in group else s for s in self.states)
        return replace(self, states=states, observer=self._anyone_may_fail("parting",
                                                                           sorted(group)),
                       groups=tuple(g for g in self.groups if g != group))

    def _separation(self) -> Team:
        if not self.connected:
            raise EpiplanError("the team is already apart")
        states = tuple(s.separated() for s in self.states)
        return replace(self, states=states, observer=self._anyone_may_fail("separation"),
                       connected=False)

    def _anyone_may_fail(self, what: str, robots: Iterable[int] | None = None) -> KripkeModel:
        chosen = self.shape.robots if robots is None else robots
        steps = may_fail_unseen(chosen, None, self.shape, f"observer: {what}")
        return apply_events(self.observer, steps, self.shape, self.strategy)

    def _meeting(self, event: Meeting) -> Team:
        if self.connected:
            raise EpiplanError("the team is connected; meetings happen only while it is apart")
        for j in event.absent:
            self.shape.check_robot(j, "absent")
        if self.groups:
            return self._parting(self.groups[0])._meeting(event)
        anchor, tracks = self.true_anchor(), self.true_tracks()
        present = frozenset(j for j in self.shape.robots
                            if tracks[j] == anchor and j not in event.absent)
        states = tuple(s.met(True, present - {s.robot}) if s.robot in present else s.met(False)
                       for s in self.states)
        everyone = len(present) == self.shape.n_robots
        if anchor == self.shape.n_behaviours and not everyone:
            return replace(self, states=states)
        observer = self.observer
        for j in sorted(event.absent):
            if tracks[j] == anchor:
                observer = apply_event(observer, failure_event(self.shape, j),
                                       [outcome_name(anchor + 1)], self.shape, self.strategy,
                                       what=f"observer: A{j} lagging")
        meeting = self.strategy.meeting_event(self.shape, anchor, observer)
        steps: list[Step] = [(meeting, (meeting_name(present),), "observer: meeting")]
        if everyone:
            steps.append((reset_event(self.shape), (0,), "observer: reset"))
        else:
            steps.append((self.strategy.advance_event(self.shape, anchor), (0,),
                          "observer: advance"))
            steps += may_fail_unseen(self.shape.robots, None, self.shape,
                                     "observer: after the advance")
        observer = apply_events(observer, steps, self.shape, self.strategy)
        if everyone:  # a reunion: the caps are shared, as at any contact
            states = tuple(s.reunited(self.caps) for s in states)
        return replace(self, states=states, observer=observer, connected=everyone,
                       reunions=self.reunions + everyone)

    def _reset(self) -> Team:
        return replace(self, observer=self._observe(reset_event(self.shape), [0], "reset"))

    def _communication(self, event: Communication) -> Team:
        members = frozenset(self.shape.check_robot(j, "communication") for j in event.group)
        if len(members) == self.shape.n_robots:
            return self._reunion()
        if self.connected:
            raise EpiplanError("the whole team is connected; a group cannot talk apart")
        if len(members) < 2:
            raise EpiplanError("a group has at least two robots")
        for group in self.groups:
            if group & members and group != members:
                raise EpiplanError(f"{{{_robots(group)}}} is connected already and parts "
                                   "before another group forms")
        tracks = {j: self.state(j).tracked for j in members}
        states = tuple(s.communicated(members, tracks) if s.robot in members else s
                       for s in self.states)
        talk = communication_event(self.shape, members, self.observer)
        groups = self.groups if members in self.groups else (*self.groups, members)
        return replace(self, states=states, groups=groups,
                       observer=self._observe(talk, [sharing_name(tracks)], str(event)))

    def _reunion(self) -> Team:
        if self.connected:
            raise EpiplanError("the team is already connected")
        states = tuple(s.reunited(self.caps) for s in self.states)
        return replace(self._reset(), states=states, connected=True, groups=(),
                       reunions=self.reunions + 1)
