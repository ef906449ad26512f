"""The connected baseline: the spanning-tree filter, and the regrouping that keeps it from
deadlocking on the rim of the connectivity disc."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from epiplan.contract import Observation
from epiplan.planner import RobotPlanner, TeamConfig
from epiplan.planner.connectivity import TeamTree

CONFIG = TeamConfig()


def test_the_spanning_tree_discs_keep_the_team_connected():
    positions = np.array([[0.0, 0.0], [9.0, 0.0], [18.0, 0.0]])
    assert TeamTree(positions).neighbours(1) == [0, 2]
    violation = TeamTree(positions).violation(1, 10.0, 0.5)
    assert violation(np.array([[9.0, 0.0, 0.0]]))[0] <= 0  # standing still is always allowed
    assert violation(np.array([[9.0, 3.0, 0.0]]))[0] > 0  # leaving both discs is not


def test_the_tree_hangs_from_the_first_robot():
    positions = np.array([[9.0, 0.0], [0.0, 0.0], [18.0, 0.0], [9.0, 5.0]])
    assert [TeamTree(positions).parent(robot) for robot in range(4)] == [None, 0, 0, 0]
    chain = np.array([[0.0, 0.0], [18.0, 0.0], [9.0, 0.0]])
    assert [TeamTree(chain).parent(robot) for robot in range(3)] == [None, 2, 0]


def targets(steps: list[list[list[float]]]) -> list[np.ndarray]:
    """Each connected robot's steering target after the last of ``steps``, the team standing
    at each step's poses in turn with every scan empty."""
    config = dataclasses.replace(CONFIG, robots=len(steps[0]))
    planners = [RobotPlanner(config, robot, np.array(pose), method="connected")
                for robot, pose in enumerate(steps[0], start=1)]
    nothing = np.zeros((0, 2))
    for tick, poses in enumerate(steps):
        messages = [planner.observe(Observation(tick * CONFIG.time_step, np.array(pose), nothing,
                                                np.zeros(0, bool), CONFIG.max_speed))
                    for planner, pose in zip(planners, poses, strict=True)]
        for planner in planners:
            planner.act(messages)
    return [planner.target for planner in planners]


@pytest.mark.parametrize("gap", [9.0, 9.5])
def test_robots_near_the_edge_of_their_disc_regroup(gap):
    leader, follower = targets([[[20.0, 25.0, 0.0], [20.0 + gap, 25.0, 0.0]]])
    assert np.allclose(follower, [20.0, 25.0]) and np.allclose(leader, [20.0 + gap, 25.0])


def test_regrouping_goes_on_until_half_the_range():
    apart, closer = [[20.0, 25.0, 0.0], [29.0, 25.0, 0.0]], [[21.0, 25.0, 0.0], [28.0, 25.0, 0.0]]
    leader, follower = targets([apart, closer])  # 7 m apart, but regrouping since 9 m
    assert np.allclose(follower, [21.0, 25.0]) and np.allclose(leader, [28.0, 25.0])
    leader, follower = targets([closer])  # 7 m apart from the start: each its own way
    assert not np.allclose(follower, [21.0, 25.0]) and not np.allclose(leader, [28.0, 25.0])


def test_a_chain_contracts_toward_the_first_robot():
    chain = [[10.0, 25.0, 0.0], [19.0, 25.0, 0.0], [28.0, 25.0, 0.0]]
    first, middle, last = targets([chain])
    assert np.allclose(middle, [10.0, 25.0])  # to its parent before its child
    assert np.allclose(first, [19.0, 25.0]) and np.allclose(last, [19.0, 25.0])
