"""One robot's planner: observations in, a message out; messages in, a command out.

:class:`RobotPlanner` is the embedding API. It holds the robot's own map, its epistemic state (a
del_core pointed model, :class:`~epiplan.epistemic.EpistemicState`), the team's particles and
its task queue, and nothing else: it learns about the world only from its
:class:`~epiplan.contract.Observation` and about teammates only from their
:class:`~epiplan.contract.Message`. Each step (see ``messages`` for the two phases):

1. ``observe``: the scan enters the map; tasks seen or done are noted; a lower speed cap is the
   robot's own failure, fed to the epistemic state at once (it tracks the next particle it can
   follow); the message says what it tracks and whether it is at its anchor particle.
2. ``act``: from the messages it sees who is connected. The whole team connected is a contact:
   maps merged, particles reset, tasks auctioned, and the epistemic state reunited. Otherwise
   the state learns of the separation, of a group forming or parting and of failures seen in the
   group; when the anchor particles meet, a_0 (``EpistemicState.met``). Then the particles
   advance with the anchor the robot *knows* (``K_Ai anchor(...)``) and the robot tracks the
   particle it *knows* it tracks (``K_Ai track(Ai, p_ii,b)``): both are del_core queries on its
   own model. A queued task while apart takes the robot off its particle until it is done; a
   stuck robot takes an A* path on its own map.

>>> import numpy as np
>>> from epiplan.config import TeamConfig
>>> planner = RobotPlanner(TeamConfig(), 1, np.array([5.0, 5.0, 0.0]))
>>> planner.decisions().track, planner.decisions().anchor
(1, 1)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from epiplan.config import METHODS, ConfigError, TeamConfig
from epiplan.contract import Command, Meeting, Message, Observation, Report, SeenTask
from epiplan.epistemic import Decisions, EpistemicState, TeamShape
from epiplan.geometry.astar import (
    StagnationDetector,
    astar_path,
    next_waypoint,
    path_completed,
    traversable_mask,
)
from epiplan.geometry.occupancy import OccupancyGrid, OccupancySettings
from epiplan.geometry.raycast import scan_cells
from epiplan.geometry.tracking import TrackingSettings, track_particle
from epiplan.planner.connectivity import CONNECTIVITY_MARGIN, TeamTree, regrouped_goal
from epiplan.planner.contact import Contact
from epiplan.planner.meetings import PendingMeeting, catch_up_time, meeting_opens
from epiplan.planner.particles import ParticleCache, Particles, advance, reset
from epiplan.tasks import Task, completed_tasks, queue_by_cost

__all__ = ["RobotPlanner"]

_CELL_DISC = 0.5 * np.sqrt(2.0)  # a cell's centre blocks the disc of half its diagonal
_BODY_MARGIN = 0.1  # m kept between the robot's body and that disc
_PATH_STEPS = 40  # an A* detour is followed at most this many steps before replanning
_PATH_MARGIN = 0.05  # m: A* cells keep this beyond the controller's obstacle radius
_TETHER_BAND = 1.0  # m: within this of a tree edge's disc edge, connected robots regroup


class RobotPlanner:
    """The planner of robot ``robot`` (1..N) of a team built from ``config``.

    ``start_pose`` is the robot's own pose at the start, where the team stands connected;
    ``width`` and ``height`` size its map; ``method`` is ``"epistemic"``, ``"connected"`` (the
    baseline whose filter keeps the communication graph connected) or ``"ideal"`` (the same
    planner as epistemic, run where every message arrives). ``cache`` is an optional
    :class:`ParticleCache` shared by planners of one team. No globals: any number of planners
    may run side by side, and a planner is deterministic given its inputs."""

    def __init__(self, config: TeamConfig, robot: int, start_pose: np.ndarray,
                 width: float = 50.0, height: float = 50.0, method: str = "epistemic",
                 cache: ParticleCache | None = None) -> None:
        if method not in METHODS:
            raise ConfigError(f"method: one of {', '.join(METHODS)}, not {method!r}")
        if not 1 <= robot <= config.robots:
            raise ConfigError(f"robot: 1 to {config.robots}, not {robot}")
        self.config = config
        self.robot = robot
        self.method = method
        self.cache = cache
        self.shape = TeamShape(config.robots, len(config.behaviour_speeds))
        self.epistemic = EpistemicState.start(self.shape, robot, config.behaviour_speeds)
        settings = OccupancySettings(resolution=config.map_resolution)
        self.grid = OccupancyGrid(width, height, settings)
        self.hits = np.zeros(self.grid.shape, dtype=bool)
        self.pose = np.array(start_pose, dtype=float)
        self.time = 0.0
        self.tick = 0
        self.speed_cap = config.max_speed
        self.tasks: dict[int, SeenTask] = {}
        self.done: set[int] = set()
        self.queue: tuple[Task, ...] = ()
        self.log: list[str] = []  # what changed the robot's model this step, in words
        self._failed_to: int | None = None
        self._cap_dropped = False  # a lower cap seen while connected, not yet in the model
        self._sent: Message | None = None
        self._acted = False  # act has run since the last observe
        self._met: tuple[bytes, int] | None = None
        self._pending: PendingMeeting | None = None  # a meeting in its grace period
        self._earliest_meeting = 0.0  # no meeting starts before (after an advance)
        self._meeting: Meeting | None = None  # the a_0 applied this step, for the report
        self._stagnation = StagnationDetector(config.stagnation_window,
                                              config.stagnation_threshold)
        self._path: np.ndarray | None = None
        self._path_age = 0
        self._regrouping: frozenset[int] = frozenset()  # tree neighbours (0-based) regrouping
        self.particles: Particles | None = None
        self.contact: Contact | None = None
        self.target = self.pose[:2].copy()

    # -- reading ---------------------------------------------------------------------------

    def decisions(self) -> Decisions:
        """What the robot decides now, each the answer to a formula query on its own model."""
        return self.epistemic.decisions()

    @property
    def connected(self) -> bool:
        """Whether the robot last saw the whole team connected."""
        return self.epistemic.connected

    @property
    def detouring(self) -> bool:
        """Whether the robot is off its particle for a task (only while the team is apart)."""
        return bool(self.queue) and not self.connected

    def tracked_particle(self) -> np.ndarray:
        """The position of the particle the robot tracks, p_ii,b."""
        if self.particles is None:
            return self.pose[:2].copy()
        return self.particles.position(self.robot, self.decisions().track).copy()

    def report(self) -> Report:
        """What the planner decided this step, for the mission's measures (not a message)."""
        decisions = self.decisions()
        particles = self.particles
        own = None if particles is None else particles.positions[self.robot - 1]
        contact = None if particles is None else particles.contact.time
        pending = None if self._pending is None or contact is None else Meeting(
            contact, self._pending.anchor, self._pending.start)
        return Report(self.robot, self.time, decisions.track, decisions.anchor, contact, own,
                      self._meeting, pending)

    # -- phase 1 -------------------------------------------------------------------------------

    def observe(self, observation: Observation) -> Message:
        """Take in the robot's own observation; return the message it broadcasts."""
        self.time = float(observation.time)
        self.pose = np.array(observation.pose, dtype=float)
        misses, hits = observation.cells or scan_cells(
            self.pose[:2], observation.endpoints, observation.hits, self.grid.shape,
            self.grid.resolution)
        self.grid.integrate_cells(hits, misses)
        self.hits[tuple(hits.T)] = True
        for task in observation.tasks:
            self.tasks.setdefault(task.identifier, task)
        self._note_done(self.pose[:2])
        self._failed_to = None
        self._meeting = None
        self.log = []
        cap = float(observation.speed_cap)
        if cap < self.speed_cap:
            self.speed_cap = cap
            if self.epistemic.connected:  # the team learns it at this step's contact, or
                self._cap_dropped = True  # the robot fails apart if the team parts now (act)
                self.log.append(f"failure: at most {cap:g} m/s")
            else:
                before = self.decisions().track
                self.epistemic = self.epistemic.failed(cap)
                after = self.decisions().track
                self.log.append(f"failure: at most {cap:g} m/s, tracks particle {after}")
                if after != before:
                    self._failed_to = after
        decisions = self.decisions()
        present = bool(
            self.particles is not None and decisions.track == decisions.anchor
            and np.linalg.norm(self.pose[:2] - self.tracked_particle())
            <= self.config.presence_distance)
        if self._pending is not None and decisions.track == self._pending.anchor:
            present = present or self._pending.present  # at its particle once in the grace
        log_odds = self.grid.log_odds.copy()
        log_odds.setflags(write=False)
        obstacles = self.hits.copy()
        obstacles.setflags(write=False)
        self._sent = Message(self.robot, self.time, self.pose.copy(), self.speed_cap,
                             decisions.track, self._failed_to, present, log_odds, obstacles,
                             tuple(sorted(self.tasks.values(), key=lambda t: t.identifier)),
                             frozenset(self.done))
        self._acted = False
        return self._sent

    def _note_done(self, position: np.ndarray) -> None:
        """The known tasks within the completion radius of the robot are done."""
        reached = completed_tasks(tuple(self.tasks.values()), position[None, :],
                                  self.config.task_completion_radius)
        self.done.update(task.identifier for task in reached)

    # -- phase 2 -------------------------------------------------------------------------------

    def act(self, inbox: Sequence[Message]) -> Command:
        """Read the teammates' messages of this step; return the command. Once a step: a
        second ``act`` before the next ``observe`` would move the particles twice."""
        if self._sent is None or self._acted:
            raise ConfigError(f"robot A{self.robot}: act before observe" if self._sent is None
                              else f"robot A{self.robot}: act twice in one step (observe "
                              "first)")
        self._acted = True
        messages = [m for m in inbox if m.sender != self.robot]
        for message in messages:
            self.done |= message.done
            for task in message.tasks:
                self.tasks.setdefault(task.identifier, task)
        everyone = len({m.sender for m in messages}) == self.config.robots - 1
        if everyone:
            self._contact([self._sent, *messages])
        else:
            self._apart(messages)
        decisions = self.decisions()
        self.particles = advance(
            self.particles, anchor=decisions.anchor, time=self.time, tick=self.tick,
            speeds=np.array(self.epistemic.speeds), connected=everyone, config=self.config,
            together=self.method == "connected", cache=self.cache,
            hold=self._holding(decisions.anchor))
        self.tick += 1
        return self._command(messages, everyone)

    def _contact(self, messages: list[Message]) -> None:
        """The whole team is connected: share everything, reset particles and the model. A
        meeting in its grace period ends so, everyone there (the paper's case iv)."""
        if self.particles is not None and not self.epistemic.connected:
            anchor = self.decisions().anchor
            if self._pending is not None:
                self._meeting = self._judged(self._pending.anchor, self._pending.start,
                                             frozenset(range(1, self.config.robots + 1)))
            elif anchor is not None and self._met != (self.particles.contact.digest, anchor) \
                    and meeting_opens(self.particles, anchor, self.time, self._earliest_meeting,
                                      self.config, self.config.communication_range
                                      + 2 * self.config.presence_distance):
                self._meeting = self._judged(anchor, self.time,
                                             frozenset(range(1, self.config.robots + 1)))
        self._cap_dropped = False  # the contact shares the caps
        contact = Contact.from_messages(self.config, self.time, messages)
        caps = contact.speed_caps
        if not self.epistemic.connected or self.contact is None or (
                caps != self.contact.speed_caps):
            if not self.epistemic.connected:
                self.log.append("reunion: particles reset")
            self.epistemic = self.epistemic.reunited(caps)
        self.contact = contact
        self.particles = reset(contact, self.shape.n_behaviours)
        self.grid = OccupancyGrid(self.grid.width, self.grid.height, self.grid.settings,
                                  contact.log_odds)
        self.hits = contact.hits.copy()
        self.done |= contact.done
        self.queue = ()
        self._met, self._pending, self._earliest_meeting = None, None, 0.0

    def _apart(self, messages: list[Message]) -> None:
        """The team is apart: separation, groups, failures seen, meetings."""
        if self.particles is None or self.contact is None:
            raise ConfigError(f"robot A{self.robot}: the team must start connected (every "
                              "teammate's message at the first step)")
        state = self.epistemic
        if state.connected:
            state = state.separated()
            self.log.append("separation")
            if self._cap_dropped:  # failed at the step the team parted: a failure apart
                state = state.failed(self.speed_cap)
                self.log.append(f"failure apart: tracks particle {state.decisions().track}")
        self._cap_dropped = False
        group = frozenset(m.sender for m in messages) if self.config.uses_group_events else (
            frozenset())
        if group != state.group:
            if state.group:
                state = state.parted()
                self.log.append("parting")
            if group:
                tracks = {m.sender: m.track for m in messages}
                tracks[self.robot] = state.decisions().track
                state = state.communicated(group | {self.robot}, tracks)
                self.log.append("communication with " + ", ".join(f"A{j}" for j in sorted(group)))
        else:
            for message in messages:
                if message.sender in group and message.failed_to is not None:
                    state = state.saw_failure(message.sender, message.failed_to)
                    self.log.append(f"failure of A{message.sender} seen")
        for message in messages:  # a group shares maps for its own driving
            self.grid = self.grid.merged_with(OccupancyGrid(
                self.grid.width, self.grid.height, self.grid.settings, message.log_odds))
            self.hits |= message.obstacles
        self.epistemic = state
        self._meet(messages)
        self._queue_tasks()

    def _meet(self, messages: list[Message]) -> None:
        """a_0 for the anchor particles, once per anchor and contact: the meeting starts when they
        are pairwise within the meeting distance, once the particles seek each other
        (t_r >= tau) and no sooner than the robots could have reached them after an
        advance, and is judged when its grace period ends, with the robot present if it
        was at its particle at some step of it (and still tracks it) and the teammates
        whose latest word in it was that they are. Everything that times it comes from
        the shared particles, so every robot judges the same meeting at the same step; a
        whole-team contact in the grace reunites the team instead."""
        decisions = self.decisions()
        anchor = decisions.anchor
        if anchor is None or self.particles is None:
            return
        key = (self.particles.contact.digest, anchor)
        if self._met == key:
            return
        assert self._sent is not None
        pending = self._pending
        if pending is None or pending.key != key:
            if not meeting_opens(self.particles, anchor, self.time, self._earliest_meeting,
                                 self.config):
                return
            pending = PendingMeeting(key, anchor, self.time)
        present = self._sent.present or (pending.present and decisions.track == anchor)
        heard = dict(pending.heard) | {m.sender: m.present for m in messages}
        self._pending = pending = PendingMeeting(key, anchor, pending.start, present,
                                                  tuple(sorted(heard.items())))
        if self.time < pending.start + self.config.meeting_grace - 1e-9:
            return
        self._met, self._pending = key, None
        seen = {j for j, there in heard.items() if there} if present else set()
        self._meeting = self._judged(anchor, pending.start,
                                     frozenset(seen | ({self.robot} if present else set())))
        self.epistemic = self.epistemic.met(present, seen)
        after = self.decisions().anchor
        if after is not None and after > anchor:
            speeds = self.config.particle_speed_factor * np.asarray(self.epistemic.speeds)
            self._earliest_meeting = self.time + catch_up_time(self.particles.positions, speeds,
                                                               anchor, after)
        self.log.append(f"meeting of particles {anchor}: " + ("present" if present else "absent")
                        + ", anchor now " + str(after))

    def _holding(self, anchor: int | None) -> bool:
        """Whether the anchor particles wait for their robots: a meeting of theirs is in its
        grace period, so the robots behind them catch up at the meeting place (everything
        that decides it comes from the shared particles, so every robot holds alike)."""
        return self._pending is not None and self._pending.anchor == anchor

    def _judged(self, anchor: int, start: float, present: frozenset[int]) -> Meeting:
        """The report of a meeting judged now, with where the robot's anchor particle stands."""
        assert self.particles is not None
        x, y = self.particles.position(self.robot, anchor)
        return Meeting(self.particles.contact.time, anchor, start, present, (float(x), float(y)))

    def _queue_tasks(self) -> None:
        """While apart, the robot does the open tasks it knows that no teammate was given."""
        assert self.contact is not None
        others = {task.identifier for j, queue in enumerate(self.contact.queues)
                  if j != self.robot - 1 for task in queue}
        open_tasks = [Task(t.identifier, t.position) for t in self.tasks.values()
                      if t.identifier not in self.done and t.identifier not in others]
        self.queue = queue_by_cost((), open_tasks, self.pose[:2], self.speed_cap)

    # -- the command ---------------------------------------------------------------------------

    def _command(self, messages: list[Message], everyone: bool) -> Command:
        if self.detouring:
            goal = np.asarray(self.queue[0].position, dtype=float)
        elif everyone and (task := self._auctioned_task()) is not None:
            goal = np.asarray(task.position, dtype=float)  # where F4 pulls its particle
        elif everyone:
            goal = self._ahead(self.tracked_particle())
        else:
            goal = self.tracked_particle()
        tree = None
        if self.method == "connected" and everyone:
            ordered = sorted([self._sent, *messages], key=lambda m: m.sender)
            positions = np.array([m.pose[:2] for m in ordered])
            positions[self.robot - 1] = self.pose[:2]
            tree = TeamTree(positions)
            goal, self._regrouping = regrouped_goal(
                tree, self.robot - 1, goal, self._regrouping,
                self.config.communication_range - CONNECTIVITY_MARGIN - _TETHER_BAND,
                0.5 * self.config.communication_range)
        target = self._steer(goal)
        self.target = target
        obstacles = np.concatenate([self.grid.cell_centers(self._obstacle_mask()),
                                    self.grid.boundary_points()]
                                   + [m.pose[None, :2] for m in messages])
        settings = TrackingSettings(
            time_step=self.config.time_step, max_speed=min(self.config.max_speed,
                                                           self.speed_cap),
            max_turn_rate=self.config.max_turn_rate, horizon_steps=self.config.tracking_horizon,
            follow_turn_samples=self.config.tracking_follow_turns,
            obstacle_radius=self._keep_off)
        constraint = None
        if tree is not None:
            constraint = tree.violation(self.robot - 1, self.config.communication_range,
                                        CONNECTIVITY_MARGIN)
        command = track_particle(self.pose, target, obstacles, settings, constraint)
        return Command(command.linear_speed, command.turn_rate)

    def _auctioned_task(self) -> Task | None:
        """The first task the last contact's auction gave this robot that is not done."""
        if self.contact is None:
            return None
        queue = [t for t in self.contact.queues[self.robot - 1] if t.identifier not in self.done]
        return queue[0] if queue else None

    def _ahead(self, particle: np.ndarray) -> np.ndarray:
        """While connected the particle is reset to the robot at every step and stands one step
        ahead of it: steer to where the particle heads over the controller's horizon (down its
        frontier field, round the known obstacles), so the robot moves at the particle's speed
        instead of creeping after it."""
        if self.particles is None:
            return particle
        track = self.decisions().track
        step = self.config.particle_speed_factor * self.epistemic.speeds[self.robot - 1][
            track - 1] * self.config.time_step
        return self.particles.lookahead(self.robot, track, self.config.tracking_horizon, step,
                                        self.config.map_resolution)

    @property
    def _keep_off(self) -> float:
        """How far the robot's centre keeps from an obstacle cell's centre: the cell's disc,
        the body and a margin (the controller's obstacle radius)."""
        return _CELL_DISC * self.config.map_resolution + self.config.robot_radius + _BODY_MARGIN

    def _obstacle_mask(self) -> np.ndarray:
        """The cells the robot drives around: occupied on its map, or ever hit."""
        return self.grid.occupied_mask() | self.hits

    def _steer(self, goal: np.ndarray) -> np.ndarray:
        """The point to steer to: the goal, or a waypoint of an A* path once stuck."""
        if self._path is not None:
            self._path_age += 1
            if path_completed(self._path, self.pose[:2]) or self._path_age > _PATH_STEPS:
                self._path = None
                self._stagnation.reset()
            else:
                return next_waypoint(self._path, self.pose[:2])
        far = np.linalg.norm(goal - self.pose[:2]) > 1.0
        if self._stagnation.update(self.pose[:2]) and far:
            traversable = traversable_mask(  # the controller must be able to follow it
                self._obstacle_mask(), clearance=self._keep_off + _PATH_MARGIN,
                resolution=self.config.map_resolution)
            path = astar_path(traversable, self.pose[:2], goal,
                              resolution=self.config.map_resolution)
            self._stagnation.reset()
            if path is not None and len(path.points) > 1:
                self._path = path.points
                self._path_age = 0
                return next_waypoint(self._path, self.pose[:2])
        return goal
