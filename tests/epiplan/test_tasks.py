"""Tasks: discovery within r_o, completion within r_t, the auction, the disconnected queue."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from epiplan.geometry.assignment import traversal_time_costs
from epiplan.geometry.kinematics import unicycle_step
from epiplan.geometry.tracking import TrackingSettings, track_particle
from epiplan.sim.world import World
from epiplan.tasks import (
    Task,
    TaskError,
    auction_tasks,
    completed_tasks,
    controller_goal,
    first_task,
    queue_by_cost,
    remove_completed,
    task_positions,
    traversal_times,
    visible_tasks,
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


# --- discovery and completion ----------------------------------------------------------------


def test_tasks_are_seen_within_the_observation_radius():
    tasks = (Task(0, (3.0, 4.0)), Task(1, (0.0, 5.1)), Task(2, (1.0, 0.0)))
    assert _ids(visible_tasks(tasks, np.zeros(2), 5.0)) == [0, 2]  # 5.0 exactly is seen
    assert _ids(visible_tasks(tasks, np.zeros(2), 5.0, known={2})) == [0]
    assert visible_tasks((), np.zeros(2)) == ()
    with pytest.raises(TaskError, match="observation_radius"):
        visible_tasks(tasks, np.zeros(2), -1.0)


def test_tasks_behind_walls_are_not_seen_with_a_line_of_sight_test():
    world = World(20.0, 20.0, (np.array([[4.0, 0.0], [5.0, 0.0], [5.0, 3.0], [4.0, 3.0]]),))
    tasks = (Task(0, (7.0, 1.0)), Task(1, (2.0, 4.0)))  # behind the wall; in the open
    robot = np.array([2.0, 1.0])
    assert _ids(visible_tasks(tasks, robot, 5.0)) == [0, 1]
    assert _ids(visible_tasks(tasks, robot, 5.0, line_of_sight=world.line_of_sight)) == [1]
    assert visible_tasks((), robot, 5.0, line_of_sight=world.line_of_sight) == ()


def test_tasks_are_done_within_the_completion_radius_of_any_robot():
    tasks = (Task(0, (1.0, 0.0)), Task(1, (10.0, 0.0)), Task(2, (20.0, 0.0)))
    robots = np.array([[0.0, 0.0], [10.5, 0.0]])
    assert _ids(completed_tasks(tasks, robots, 1.0)) == [0, 1]
    assert completed_tasks(tasks, np.zeros((0, 2)), 1.0) == ()


def test_remove_completed_splits_the_queue():
    queue = (Task(0, (5.0, 0.0)), Task(1, (0.2, 0.0)), Task(2, (0.0, 0.9)))
    remaining, done = remove_completed(queue, np.zeros(2), 1.0)
    assert _ids(remaining) == [0] and _ids(done) == [1, 2]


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


def test_goal_is_the_first_task_then_the_particle():
    particle = np.array([9.0, 9.0])
    assert controller_goal((Task(0, (1.0, 2.0)),), particle).tolist() == [1.0, 2.0]
    assert controller_goal((), particle).tolist() == [9.0, 9.0]
    assert first_task(()) is None


def test_disconnected_robot_does_the_tasks_it_finds_then_resumes_tracking():
    settings = TrackingSettings()
    world_tasks = (Task(0, (4.0, 1.0)), Task(1, (2.0, -1.0)), Task(2, (30.0, 30.0)))
    particle = np.array([6.0, 0.0])
    pose = np.array([0.0, 0.0, 0.0])
    queue, done = (), []
    for _ in range(200):
        known = {task.identifier for task in (*queue, *done)}
        found = visible_tasks(world_tasks, pose[:2], 5.0, known)
        if found:
            queue = queue_by_cost(queue, found, pose[:2], settings.max_speed)
        goal = controller_goal(queue, particle)
        command = track_particle(pose, goal, np.zeros((0, 2)), settings)
        pose = unicycle_step(pose, command.linear_speed, command.turn_rate, settings.time_step)
        queue, finished = remove_completed(queue, pose[:2], 1.0)
        done.extend(finished)
    assert _ids(done) == [1, 0]  # the nearer task first; the far one was never seen
    assert queue == ()
    assert np.linalg.norm(pose[:2] - particle) < 0.3  # back on its particle
