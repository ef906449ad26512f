"""Tasks: discovery, the central auction, and the queues a robot works through.

Tasks are stationary and their positions unknown to the robots (section "Notation &
Communication"). A robot sees a task within the observation radius r_o and completes it by
coming within the completion radius r_t. While the team is connected the commonly known tasks
are centrally auctioned: each robot bids its estimated traversal time, each task goes to the
cheapest bidder, and each robot queues its tasks by increasing bid (section "Obstacle Avoidance
& Task Completion"). While disconnected, a robot that discovers tasks queues them by
monotonically increasing cost, does them, and then resumes tracking its particle (section
"Particle Tracking"). Tasks are frozen values and queues are tuples: every operation returns a
new queue.

>>> tasks = (Task(0, (10.0, 0.0)), Task(1, (0.0, 2.0)))
>>> queues = auction_tasks(tasks, np.array([[0.0, 0.0], [10.0, 1.0]]), np.array([1.0, 1.0]))
>>> [[task.identifier for task in queue] for queue in queues]
[[1], [0]]
>>> controller_goal(queues[0], np.array([5.0, 5.0])).tolist()
[0.0, 2.0]
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from epiplan.errors import EpiplanError
from epiplan.geometry.conventions import as_points, as_speeds
from epiplan.geometry.costs import DEFAULT_SPEED_FLOOR, traversal_time_costs

if TYPE_CHECKING:
    from epiplan.geometry.communication import LineOfSight

__all__ = [
    "DEFAULT_COMPLETION_RADIUS",
    "DEFAULT_OBSERVATION_RADIUS",
    "Task",
    "TaskError",
    "TaskQueue",
    "auction_tasks",
    "completed_tasks",
    "controller_goal",
    "first_task",
    "queue_by_cost",
    "remove_completed",
    "task_positions",
    "traversal_times",
    "visible_tasks",
]

DEFAULT_OBSERVATION_RADIUS = 5.0
"""r_o in metres: a task is seen within this distance (the lidar's range)."""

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


def visible_tasks(
    tasks: Sequence[Task],
    position: np.ndarray,
    observation_radius: float = DEFAULT_OBSERVATION_RADIUS,
    known: Iterable[int] = (),
    line_of_sight: LineOfSight | None = None,
) -> TaskQueue:
    """The tasks within ``observation_radius`` (r_o) of the robot, less the ``known`` ones.

    ``known`` holds identifiers the robot already has (queued or done), so a task is discovered
    once. With ``line_of_sight`` (as for the communication graph: ``World.line_of_sight`` or
    ``communication.grid_line_of_sight``) a task behind an obstacle is not seen.

    >>> tasks = (Task(0, (3.0, 4.0)), Task(1, (9.0, 0.0)))
    >>> [task.identifier for task in visible_tasks(tasks, np.zeros(2), 5.0)]
    [0]
    """
    _check_radius(observation_radius, "observation_radius")
    robot = _as_point(position, "position")
    skip = set(known)
    distances = _distances(tasks, robot)
    seen = distances <= observation_radius
    if line_of_sight is not None and seen.any():
        ends = task_positions(tasks)[seen]
        starts = np.broadcast_to(robot, ends.shape)
        seen[seen] = np.asarray(line_of_sight(starts, ends), dtype=bool)
    return tuple(
        task for task, visible in zip(tasks, seen, strict=True)
        if visible and task.identifier not in skip
    )


def completed_tasks(
    tasks: Sequence[Task],
    robot_positions: np.ndarray,
    completion_radius: float = DEFAULT_COMPLETION_RADIUS,
) -> TaskQueue:
    """The tasks some robot ``(R, 2)`` is within ``completion_radius`` (r_t) of: done.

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


def remove_completed(
    queue: Sequence[Task],
    position: np.ndarray,
    completion_radius: float = DEFAULT_COMPLETION_RADIUS,
) -> tuple[TaskQueue, TaskQueue]:
    """Split a queue into (remaining, done): done are the tasks within r_t of the robot.

    >>> remaining, done = remove_completed((Task(0, (0.5, 0.0)), Task(1, (5.0, 0.0))), np.zeros(2))
    >>> [t.identifier for t in remaining], [t.identifier for t in done]
    ([1], [0])
    """
    done = completed_tasks(queue, _as_point(position, "position")[None, :], completion_radius)
    finished = {task.identifier for task in done}
    return tuple(task for task in queue if task.identifier not in finished), done


def first_task(queue: Sequence[Task]) -> Task | None:
    """Q[1], the task to do now, or ``None`` for an empty queue.

    >>> first_task(()) is None
    True
    """
    return queue[0] if queue else None


def controller_goal(queue: Sequence[Task], particle_position: np.ndarray) -> np.ndarray:
    """The tracking controller's goal: the first queued task, else the tracked particle.

    >>> controller_goal((), np.array([1.0, 2.0])).tolist()
    [1.0, 2.0]
    """
    task = first_task(queue)
    if task is None:
        return _as_point(particle_position, "particle_position").copy()
    return np.array(task.position)


def _distances(tasks: Sequence[Task], point: np.ndarray) -> np.ndarray:
    offsets = task_positions(tasks) - point
    return np.hypot(offsets[:, 0], offsets[:, 1])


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
