"""Tasks: completion within r_t, the auction, the disconnected queue.

Tasks are found by the simulator's sensor (tests/epiplan/sim/test_truth.py); a disconnected
robot's detour to the tasks it sees is the planner's (tests/epiplan/planner/test_robot.py)."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from epiplan.contract import SeenTask
from epiplan.geometry.assignment import traversal_time_costs
from epiplan.tasks import (
    DEFAULT_COMPLETION_RADIUS,
    Task,
    TaskError,
    auction_tasks,
    completed_tasks,
    queue_by_cost,
    task_positions,
    traversal_times,
)


def _ids(queue):
    return [task.identifier for task in queue]


# --- the value -------------------------------------------------------------------------------


def test_task_is_a_frozen_value():
    task = Task(2, np.array([1, 2]))
    assert task == Task(2, (1.0, 2.0)) and hash(task) == hash(Task(2, (1.0, 2.0)))
    with pytest.raises(dataclasses.FrozenInstanceError):
        task.identifier = 3
    with pytest.raises(TaskError, match="Task 5"):
        Task(5, (np.nan, 0.0))
    assert task_positions(()).shape == (0, 2)


# --- completion -----------------------------------------------------------------------------


def test_tasks_are_done_within_the_completion_radius_of_any_robot():
    tasks = (Task(0, (1.0, 0.0)), Task(1, (10.0, 0.0)), Task(2, (20.0, 0.0)))
    robots = np.array([[0.0, 0.0], [10.5, 0.0]])
    assert _ids(completed_tasks(tasks, robots, 1.0)) == [0, 1]  # 1.0 exactly is done
    assert completed_tasks(tasks, np.zeros((0, 2)), 1.0) == ()
    assert completed_tasks((), robots, 1.0) == ()
    assert _ids(completed_tasks(tasks, robots, 0.6)) == [1]
    assert _ids(completed_tasks(tasks, np.array([[0.0, 0.5]]))) == []  # r_t = 1 m: 1.118 m off
    assert DEFAULT_COMPLETION_RADIUS == 1.0


def test_completion_keeps_the_tasks_order_and_values():
    queue = (Task(0, (5.0, 0.0)), Task(1, (0.2, 0.0)), Task(2, (0.0, 0.9)))
    done = completed_tasks(queue, np.zeros((1, 2)), 1.0)
    assert done == (queue[1], queue[2])  # the same values, in queue order
    assert [task for task in queue if task not in done] == [queue[0]]  # what is left to do


def test_completion_accepts_the_sensors_seen_tasks():
    seen = (SeenTask(7, (3.0, 4.0)), SeenTask(8, (0.5, 0.5)))
    done = completed_tasks(seen, np.array([[3.5, 4.0]]), 1.0)
    assert done == (seen[0],) and isinstance(done[0], SeenTask)


def test_completion_radius_is_checked():
    with pytest.raises(TaskError, match="completion_radius"):
        completed_tasks((Task(0, (0.0, 0.0)),), np.zeros((1, 2)), -1.0)
    with pytest.raises(TaskError, match="completion_radius"):
        completed_tasks((Task(0, (0.0, 0.0)),), np.zeros((1, 2)), np.nan)


# --- the auction -----------------------------------------------------------------------------


def test_auction_assigns_each_task_to_the_cheapest_bidder():
    tasks = (Task(0, (2.0, 0.0)), Task(1, (9.0, 0.0)), Task(2, (5.0, 5.0)), Task(3, (0.0, 1.0)))
    robots = np.array([[0.0, 0.0], [10.0, 0.0]])
    # robot 1 is twice as fast: task 2 (7.07 m for both) is cheaper for it
    queues = auction_tasks(tasks, robots, np.array([1.0, 2.0]))
    assert _ids(queues[0]) == [3, 0]  # by increasing bid: 1 s, then 2 s
    assert _ids(queues[1]) == [1, 2]  # 0.5 s, then 3.54 s


def test_bids_are_traversal_times():
    bids = traversal_times((Task(0, (3.0, 4.0)),), np.array([[0.0, 0.0], [3.0, 0.0]]), [0.5, 0.0])
    assert bids[0, 0] == 10.0
    assert bids[1, 0] == 4.0 / 1e-3  # a stopped robot bids large, but finitely


def test_bids_are_the_frontier_assignment_traversal_times():
    # one definition of traversal time (and of its speed floor) for tasks and frontiers
    tasks = (Task(0, (3.0, 4.0)), Task(1, (-1.0, 2.0)))
    robots = np.array([[0.0, 0.0], [1.0, 1.0], [5.0, 5.0]])
    speeds = np.array([1.0, 0.0, 2.5])
    expected = traversal_time_costs(task_positions(tasks), robots, speeds).T
    np.testing.assert_array_equal(traversal_times(tasks, robots, speeds), expected)


def test_auction_with_given_bids_and_ties():
    tasks = (Task(0, (0.0, 0.0)), Task(1, (1.0, 1.0)))
    bids = np.array([[3.0, 1.0], [3.0, 0.5]])
    queues = auction_tasks(tasks, np.zeros((2, 2)), 1.0, bids=bids)
    assert _ids(queues[0]) == [0] and _ids(queues[1]) == [1]  # tie to the lower index
    with pytest.raises(TaskError, match="bids"):
        auction_tasks(tasks, np.zeros((2, 2)), 1.0, bids=np.ones((3, 2)))
    assert auction_tasks((), np.zeros((3, 2)), 1.0) == ((), (), ())


@given(
    arrays(float, (6, 2), elements=st.floats(0.0, 50.0)),
    arrays(float, (3, 2), elements=st.floats(0.0, 50.0)),
    arrays(float, 3, elements=st.floats(0.1, 2.0)),
)
def test_auction_properties(task_points, robots, speeds):
    tasks = tuple(Task(index, point) for index, point in enumerate(task_points))
    bids = traversal_times(tasks, robots, speeds)
    queues = auction_tasks(tasks, robots, speeds)
    assigned = sorted(identifier for queue in queues for identifier in _ids(queue))
    assert assigned == list(range(6))  # every task exactly once
    for robot, queue in enumerate(queues):
        costs = [bids[robot, task.identifier] for task in queue]
        assert costs == sorted(costs)  # queue by increasing cost
        for task in queue:
            assert bids[robot, task.identifier] == bids[:, task.identifier].min()


# --- disconnected: the finder's queue ----------------------------------------------------------


def test_discovered_tasks_are_queued_by_increasing_cost():
    queue = (Task(0, (8.0, 0.0)), Task(1, (3.0, 0.0)))
    found = (Task(2, (1.0, 0.0)), Task(0, (8.0, 0.0)), Task(3, (5.0, 0.0)))
    merged = queue_by_cost(queue, found, np.zeros(2), 1.0)
    assert _ids(merged) == [2, 1, 3, 0]  # each once, nearest first
    assert queue_by_cost((), (), np.zeros(2), 1.0) == ()
