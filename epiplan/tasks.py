"""Tasks: completion, the central auction, and the queues a robot works through.

Tasks are stationary and their positions unknown to the robots (section "Notation &
Communication"). A robot sees a task when its scan sees the task's cell (the sensor's work: the
observing radius r_o is the lidar's reach) and completes it by coming within the completion
radius r_t (:func:`completed_tasks`, the one rule the simulator and the planners apply). While
the team is connected the commonly known tasks are centrally auctioned: each robot bids its
estimated traversal time, each task goes to the cheapest bidder, and each robot queues its tasks
by increasing bid (section "Obstacle Avoidance & Task Completion"). While disconnected, a robot
that discovers tasks queues them by monotonically increasing cost, does them, and then resumes
tracking its particle (section "Particle Tracking"). Tasks are frozen values and queues are
tuples: every operation returns a new queue.

>>> tasks = (Task(0, (10.0, 0.0)), Task(1, (0.0, 2.0)))
>>> queues = auction_tasks(tasks, np.array([[0.0, 0.0], [10.0, 1.0]]), np.array([1.0, 1.0]))
>>> [[task.identifier for task in queue] for queue in queues]
[[1], [0]]
>>> [task.identifier for task in completed_tasks(tasks, np.array([[0.5, 2.0]]), 1.0)]
[1]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points, as_speeds
from epiplan.geometry.costs import DEFAULT_SPEED_FLOOR, traversal_time_costs

__all__ = [
    "DEFAULT_COMPLETION_RADIUS",
    "Task",
    "TaskError",
    "TaskQueue",
    "auction_tasks",
    "completed_tasks",
    "queue_by_cost",
    "task_positions",
    "traversal_times",
]

DEFAULT_COMPLETION_RADIUS = 1.0
"""r_t in metres: a task is done once a robot comes this close."""


class TaskError(EpiplanError):
    """Bad input to a task function: a position, a radius, a speed or a cost matrix."""


@dataclass(frozen=True)
class Task:
    """A stationary task: an identifier and a position ``(x, y)`` in metres.

    >>> Task(3, (1, 2))
    Task(identifier=3, position=(1.0, 2.0))
    """

    identifier: int
    position: tuple[float, float]

    def __post_init__(self) -> None:
        point = tuple(float(value) for value in self.position)
        if len(point) != 2 or not all(np.isfinite(point)):
            raise TaskError(f"Task {self.identifier}: position must be a finite (x, y), "
                            f"got {self.position!r}")
        object.__setattr__(self, "position", point)


TaskQueue = tuple[Task, ...]
"""A robot's (or a particle's) queue Q_i: the tasks in the order they are to be done."""


def task_positions(tasks: Sequence[Task]) -> np.ndarray:
    """Positions ``(T, 2)`` of the tasks, in order.

    >>> task_positions((Task(0, (1.0, 2.0)),)).tolist()
    [[1.0, 2.0]]
    """
    return np.array([task.position for task in tasks], dtype=float).reshape(-1, 2)


def completed_tasks(
    tasks: Sequence[Task],
    robot_positions: np.ndarray,
    completion_radius: float = DEFAULT_COMPLETION_RADIUS,
) -> TaskQueue:
    """The tasks some robot ``(R, 2)`` is within ``completion_radius`` (r_t) of: done. Any
    values with an ``identifier`` and a ``position`` serve as tasks (the contract's
    ``SeenTask`` too).

    >>> tasks = (Task(0, (0.5, 0.0)), Task(1, (9.0, 0.0)))
    >>> [task.identifier for task in completed_tasks(tasks, np.zeros((1, 2)), 1.0)]
    [0]
    """
    _check_radius(completion_radius, "completion_radius")
    robots = _as_points(robot_positions, "robot_positions")
    if not tasks or robots.shape[0] == 0:
        return ()
    offsets = task_positions(tasks)[:, None, :] - robots[None, :, :]
    reached = (np.hypot(offsets[..., 0], offsets[..., 1]) <= completion_radius).any(axis=1)
    return tuple(task for task, done in zip(tasks, reached, strict=True) if done)


def traversal_times(
    tasks: Sequence[Task], robot_positions: np.ndarray, robot_speeds: np.ndarray | float
) -> np.ndarray:
    """Bids ``(R, T)``: each robot's estimated traversal time to each task (distance / speed).

    The same traversal time as the frontier costs of ``geometry.assignment`` (transposed):
    a speed below its floor (1e-3 m/s) bids as that speed, so a stopped robot's bids are large
    but finite.

    >>> traversal_times((Task(0, (3.0, 4.0)),), np.zeros((2, 2)), np.array([1.0, 5.0])).tolist()
    [[5.0], [1.0]]
    """
    robots = _as_points(robot_positions, "traversal_times: robot_positions")
    speeds = as_speeds(robot_speeds, robots.shape[0], "traversal_times", TaskError)
    return traversal_time_costs(task_positions(tasks), robots, speeds, DEFAULT_SPEED_FLOOR).T


def auction_tasks(
    tasks: Sequence[Task],
    robot_positions: np.ndarray,
    robot_speeds: np.ndarray | float,
    bids: np.ndarray | None = None,
) -> tuple[TaskQueue, ...]:
    """The central auction: each task to its cheapest bidder, queues by increasing bid.

    ``bids`` ``(R, T)`` defaults to :func:`traversal_times` (a grid path length over speed may be
    passed instead). Ties go to the lower robot index; equal bids within a queue keep the
    tasks' order. Returns one queue per robot.

    >>> tasks = (Task(0, (4.0, 0.0)), Task(1, (1.0, 0.0)), Task(2, (9.0, 0.0)))
    >>> queues = auction_tasks(tasks, np.array([[0.0, 0.0], [10.0, 0.0]]), 1.0)
    >>> [[task.identifier for task in queue] for queue in queues]
    [[1, 0], [2]]
    """
    robots = _as_points(robot_positions, "robot_positions")
    robot_count = robots.shape[0]
    if robot_count == 0:
        raise TaskError("auction_tasks: an auction needs at least one robot")
    if bids is None:
        bid_matrix = traversal_times(tasks, robots, robot_speeds)
    else:
        bid_matrix = np.asarray(bids, dtype=float)
        if bid_matrix.shape != (robot_count, len(tasks)) or not np.all(np.isfinite(bid_matrix)):
            raise TaskError(f"auction_tasks: bids must be finite with shape "
                            f"{(robot_count, len(tasks))}, got {bid_matrix.shape}")
    if not tasks:
        return ((),) * robot_count
    winners = np.argmin(bid_matrix, axis=0)
    queues = []
    for robot in range(robot_count):
        won = np.flatnonzero(winners == robot)
        order = won[np.argsort(bid_matrix[robot, won], kind="stable")]
        queues.append(tuple(tasks[index] for index in order))
    return tuple(queues)


def queue_by_cost(
    queue: Sequence[Task],
    discovered: Sequence[Task],
    position: np.ndarray,
    speed: float,
) -> TaskQueue:
    """A disconnected robot's queue after discovering tasks: all re-indexed by increasing cost.

    The queued and the newly discovered tasks (each identifier once) are ordered by traversal
    time from the robot's position (section "Particle Tracking"); ties keep queue order first.

    >>> queue = (Task(0, (8.0, 0.0)),)
    >>> [t.identifier for t in queue_by_cost(queue, (Task(1, (2.0, 0.0)),), np.zeros(2), 1.0)]
    [1, 0]
    """
    merged: dict[int, Task] = {}
    for task in (*queue, *discovered):
        merged.setdefault(task.identifier, task)
    candidates = tuple(merged.values())
    if not candidates:
        return ()
    robot = _as_point(position, "position")
    costs = traversal_times(candidates, robot[None, :], speed)[0]
    return tuple(candidates[index] for index in np.argsort(costs, kind="stable"))


def _check_radius(radius: float, name: str) -> None:
    if not (np.isfinite(radius) and radius >= 0):
        raise TaskError(f"{name}: must be finite and >= 0, got {radius}")


def _as_point(point: np.ndarray, name: str) -> np.ndarray:
    array = np.asarray(point, dtype=float)
    if array.shape != (2,) or not np.all(np.isfinite(array)):
        raise TaskError(f"{name}: expected a finite point (2,), got {point!r}")
    return array


def _as_points(points: np.ndarray, name: str) -> np.ndarray:
    return as_points(points, name, TaskError)
