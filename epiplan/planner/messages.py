"""What crosses the boundary between a robot's planner and the world: observations in,
messages between teammates, commands out.

A step has two phases, so that messages reach the whole connected component within the step
(the paper's assumption): :meth:`RobotPlanner.observe` takes the robot's own observation and
returns the message it broadcasts; the simulator (or the user's own loop) hands each planner the
messages of the teammates it can reach, and :meth:`RobotPlanner.act` returns the command. The
members of a connected component thus all act on the same messages, hence the same shared data.

>>> Command(1.0, 0.0).linear_speed
1.0
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace

import numpy as np

from epiplan.geometry.raycast import scan_cells

__all__ = ["Command", "Message", "Observation", "SeenTask"]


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
    in a cell the scan saw).

    >>> seen = Observation(0.0, np.array([0.25, 0.25, 0.0]), np.array([[1.5, 0.25]]),
    ...                    np.array([True]), 2.0)
    >>> [cells.tolist() for cells in seen.observed_cells((1, 4), 0.5)]
    [[[0, 0], [0, 1], [0, 2]], [[0, 3]]]
    """

    time: float
    pose: np.ndarray
    endpoints: np.ndarray
    hits: np.ndarray
    speed_cap: float
    tasks: tuple[SeenTask, ...] = ()
    _cells: dict[tuple[tuple[int, int], float], tuple[np.ndarray, np.ndarray]] = field(
        default_factory=dict, init=False, repr=False, compare=False)

    def observed_cells(self, shape: tuple[int, int], resolution: float
                       ) -> tuple[np.ndarray, np.ndarray]:
        """The cells the scan saw, ``(miss_cells, hit_cells)`` (``raycast.scan_cells``), worked
        out once per observation: the simulator's coverage and the planner's map read the same
        cells, so a step traverses each scan once."""
        key = (tuple(shape), float(resolution))
        if key not in self._cells:
            self._cells[key] = scan_cells(np.asarray(self.pose)[:2], self.endpoints, self.hits,
                                          shape, resolution)
        return self._cells[key]

    def with_tasks(self, tasks: Iterable[SeenTask]) -> Observation:
        """The same observation reporting ``tasks``, sharing the cells already worked out (the
        simulator finds the tasks in the cells the scan saw)."""
        copy = replace(self, tasks=tuple(tasks))
        copy._cells.update(self._cells)
        return copy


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
