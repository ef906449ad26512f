"""The simulator's ground truth: a robot finds a task when its scan sees the task's cell."""

from __future__ import annotations

import numpy as np

from epiplan.planner import TeamConfig
from epiplan.sim.scenarios import MissionScenario, Scenario
from epiplan.sim.truth import GroundTruth
from epiplan.sim.world import World

CONFIG = TeamConfig()


def found(world: World, tasks: list[tuple[float, float]]) -> list[int]:
    """The tasks a robot at (2.25, 5.25) facing east finds at the first scan."""
    scenario = MissionScenario(Scenario(world, np.array([[2.25, 5.25, 0.0]]),
                                        np.array(tasks, dtype=float), 0))
    _, _, observations = GroundTruth(CONFIG, scenario, "epistemic").sense(0.0)
    return [task.identifier for task in observations[0].tasks]


def test_a_task_behind_a_wall_is_not_found():
    wall = World(20.0, 10.0, polygons=(np.array([[4.0, 3.0], [4.5, 3.0], [4.5, 8.0],
                                                 [4.0, 8.0]]),))
    assert found(wall, [(6.25, 5.25), (2.25, 7.25)]) == [1]


def test_a_task_in_a_cell_the_lidar_reaches_is_found():
    # 5.2 m away, in the cell whose near edge the 5 m beam crosses: seeing every cell finds
    # every task, so a mission that covers the map never misses one by a few centimetres
    assert found(World(20.0, 10.0), [(7.45, 5.25), (8.25, 5.25)]) == [0]
