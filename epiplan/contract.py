"""The contract between a robot's planner and the world it runs in: observations in, messages
between teammates, commands out. Data only: the simulator (``epiplan.sim``, or one of your
own) and the planner (``epiplan.planner``) both import this module and never each other.

A step has two phases, so that messages reach the whole connected component within the step
(the paper's assumption): ``RobotPlanner.observe`` takes the robot's own observation and
returns the message it broadcasts; the simulator (or the user's own loop) hands each planner
the messages of the teammates it can reach, and ``RobotPlanner.act`` returns the command. The
members of a connected component thus all act on the same messages, hence the same shared data.

>>> Command(1.0, 0.0).linear_speed
1.0
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Command", "Meeting", "Message", "Observation", "Report", "SeenTask"]


@dataclass(frozen=True)
class SeenTask:
    """A task the robot's sensor reports: its identifier and position."""

    identifier: int
    position: tuple[float, float]


@dataclass(frozen=True, eq=False)
class Observation:
    """What robot i senses at the start of a step.

    ``pose`` ``[x, y, theta]``; the lidar scan as beam ``endpoints`` ``(B, 2)`` and ``hits``
    ``(B,)`` from the robot's position; ``speed_cap``, the fastest the robot can now go (lower
    after a failure); ``tasks``, the tasks its sensor reports (in the simulator, those standing
    in a cell the scan saw); ``cells``, the map cells the scan saw, ``(miss_cells, hit_cells)``
    as ``epiplan.geometry.raycast.scan_cells`` gives them on the mission's grid, when the
    sensor has worked them out (the simulator does, for its coverage), so that a step traces
    each scan once; None, and the planner traces the beams itself.

    >>> seen = Observation(0.0, np.array([0.25, 0.25, 0.0]), np.array([[1.5, 0.25]]),
    ...                    np.array([True]), 2.0)
    >>> seen.speed_cap, seen.tasks, seen.cells
    (2.0, (), None)
    """

    time: float
    pose: np.ndarray
    endpoints: np.ndarray
    hits: np.ndarray
    speed_cap: float
    tasks: tuple[SeenTask, ...] = ()
    cells: tuple[np.ndarray, np.ndarray] | None = None


@dataclass(frozen=True, eq=False)
class Message:
    """What robot ``sender`` broadcasts in a step, read by the teammates it can reach.

    ``track``: the behaviour it tracks; ``failed_to``: the behaviour it moved to by a failure
    this step (None otherwise); ``present``: it is at its anchor particle; ``log_odds``: its map
    and ``obstacles`` the cells it knows were ever hit (both read-only); ``tasks``: the tasks it
    knows; ``done``: the tasks it knows are done."""

    sender: int
    time: float
    pose: np.ndarray
    speed_cap: float
    track: int
    failed_to: int | None
    present: bool
    log_odds: np.ndarray
    obstacles: np.ndarray
    tasks: tuple[SeenTask, ...]
    done: frozenset[int]


@dataclass(frozen=True)
class Command:
    """The unicycle command for the step: forward speed (m/s) and turn rate (rad/s)."""

    linear_speed: float
    turn_rate: float


@dataclass(frozen=True)
class Meeting:
    """A meeting of the anchor particles ``anchor`` of the contact at time ``contact``, which
    started (the particles within the meeting distance) at ``start``; ``present``: the robots
    the planner counted present when it judged the meeting (itself if it was at its particle,
    and the teammates it heard say so; everyone when the team reunited in the grace period,
    the paper's case iv); ``particle``: where the robot's own anchor particle stood when it
    judged the meeting (for measures: a reunion resets the particles at that very step)."""

    contact: float
    anchor: int
    start: float
    present: frozenset[int] = frozenset()
    particle: tuple[float, float] | None = field(default=None, compare=False)


@dataclass(frozen=True, eq=False)
class Report:
    """What a planner reports of its step for measures and pictures, never for teammates:
    the behaviour it tracks, its anchor, the time of the contact its particles come from, its
    own particles ``own_particles`` ``(B, 2)`` (p_ii,b for every behaviour b; None before the
    first contact), the meeting it judged this step (a_0, or a reunion in the grace period)
    and the meeting in its grace period, if any."""

    robot: int
    time: float
    track: int
    anchor: int | None
    contact: float | None
    own_particles: np.ndarray | None
    meeting: Meeting | None = None
    pending: Meeting | None = None
