"""The connected baseline: the spanning-tree filter, and the tether that keeps it from
deadlocking at the edge of the connectivity disc."""

from __future__ import annotations

import numpy as np
import pytest

from epiplan.planner import RobotPlanner, TeamConfig
from epiplan.planner.connectivity import tree_neighbours, tree_parent, tree_violation
from epiplan.planner.messages import Observation

CONFIG = TeamConfig()


def test_the_spanning_tree_discs_keep_the_team_connected():
    positions = np.array([[0.0, 0.0], [9.0, 0.0], [18.0, 0.0]])
    assert tree_neighbours(1, positions) == [0, 2]
    violation = tree_violation(1, positions, 10.0, 0.5)
    assert violation(np.array([[9.0, 0.0, 0.0]]))[0] <= 0  # standing still is always allowed
    assert violation(np.array([[9.0, 3.0, 0.0]]))[0] > 0  # leaving both discs is not


def test_the_tree_hangs_from_the_first_robot():
    positions = np.array([[9.0, 0.0], [0.0, 0.0], [18.0, 0.0], [9.0, 5.0]])
    assert [tree_parent(robot, positions) for robot in range(4)] == [None, 0, 0, 0]
    chain = np.array([[0.0, 0.0], [18.0, 0.0], [9.0, 0.0]])
    assert [tree_parent(robot, chain) for robot in range(3)] == [None, 2, 0]


def first_targets(poses: list[list[float]]) -> list[np.ndarray]:
    """Each connected robot's steering target at the first step, the team at ``poses`` and
    every scan empty."""
    planners = [RobotPlanner(CONFIG, robot, np.array(pose), method="connected")
                for robot, pose in enumerate(poses, start=1)]
    nothing = np.zeros((0, 2))
    messages = [planner.observe(Observation(0.0, planner.pose, nothing, np.zeros(0, bool),
                                            CONFIG.max_speed)) for planner in planners]
    for planner in planners:
        planner.act(messages)
    return [planner.target for planner in planners]


@pytest.mark.parametrize("gap", [9.0, 9.5])
def test_a_robot_at_the_edge_of_its_parents_disc_follows_the_parent(gap):
    leader, follower = first_targets([[20.0, 25.0, 0.0], [20.0 + gap, 25.0, 0.0]])
    assert np.allclose(follower, [20.0, 25.0])  # steers to the first robot
    assert not np.allclose(leader, [20.0 + gap, 25.0])  # which goes its own way


def test_a_robot_well_inside_its_parents_disc_goes_its_own_way():
    _, follower = first_targets([[20.0, 25.0, 0.0], [25.0, 25.0, 0.0]])
    assert not np.allclose(follower, [20.0, 25.0])
