"""The simulator's ground truth for one mission: what is, what each robot senses, how it moves.

One object holds the truth (the world, the robots' poses and speed caps, the tasks, the failure
schedule, the cells any lidar has seen) for the PettingZoo environment of ``epiplan.sim.env``,
the one mission loop. A planner never sees this object: it gets the :class:`Observation` of
its robot.

>>> from epiplan.config import WorldConfig
>>> from epiplan.sim.scenarios import mission_scenario
>>> config = WorldConfig()
>>> truth = GroundTruth(config, mission_scenario(3, robots=2), "epistemic")
>>> events, scans, observations = truth.sense(0.0)
>>> len(observations), 0 < truth.coverage < 0.1
(2, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import ndimage

from epiplan.config import WorldConfig
from epiplan.contract import Observation, SeenTask
from epiplan.geometry.communication import communication_graph, is_connected
from epiplan.geometry.grid import cell_centers, grid_shape, points_to_cells
from epiplan.geometry.kinematics import unicycle_step
from epiplan.geometry.raycast import scan_cells
from epiplan.sim.lidar import LidarScan, LidarSettings, simulate_lidar
from epiplan.sim.scenarios import MissionScenario
from epiplan.tasks import completed_tasks

__all__ = ["GroundTruth", "collides", "reachable_cells"]


def reachable_cells(scenario: MissionScenario, config: WorldConfig) -> np.ndarray:
    """The cells to cover: centre at least a robot radius from every obstacle and the wall, in
    the 4-connected component of the robots' start cells."""
    world = scenario.world
    shape = grid_shape(world.width, world.height, config.map_resolution)
    cells = np.argwhere(np.ones(shape, dtype=bool))
    centres = cell_centers(cells, config.map_resolution)
    clear = (world.clearance(centres) >= config.robot_radius).reshape(shape)
    labels, _ = ndimage.label(clear)
    start_cells = np.floor(scenario.starts[:, 1::-1] / config.map_resolution).astype(int)
    start_labels = {int(labels[r, c]) for r, c in start_cells} - {0}
    return np.isin(labels, list(start_labels))


def collides(world: Any, poses: np.ndarray, radius: float) -> bool:
    """A robot's disc overlaps an obstacle (or the wall) or another robot's disc."""
    positions = poses[:, :2]
    if (world.clearance(positions) < radius).any():
        return True
    gaps = np.linalg.norm(positions[:, None] - positions[None, :], axis=2)
    np.fill_diagonal(gaps, np.inf)
    return bool((gaps < 2 * radius).any())


class GroundTruth:
    """The truth of a mission under ``method`` (``"ideal"``: communication reaches everywhere).

    Mutable on purpose, as the mission it simulates: :meth:`sense` applies the failures due,
    scans and counts what is seen and done; :meth:`move` applies one step of commands.
    Attributes read by the loops: ``poses`` ``(N, 3)``, ``caps``, ``tasks``, ``done``, ``seen``
    (cells any lidar has seen), ``coverage`` (share of the reachable cells seen).
    """

    def __init__(self, config: WorldConfig, scenario: MissionScenario, method: str) -> None:
        self.config = config
        self.scenario = scenario
        world = scenario.world
        self.world = world
        self.shape = grid_shape(world.width, world.height, config.map_resolution)
        self.target = reachable_cells(scenario, config)
        self._target_count = max(int(self.target.sum()), 1)
        self.seen = np.zeros(self.shape, dtype=bool)
        self.sight = world.line_of_sight if config.line_of_sight else None
        self.comm_range = np.inf if method == "ideal" else config.communication_range
        self.lidar = LidarSettings(max_range=config.lidar_range, beam_count=config.lidar_beams)
        self.poses = np.array(scenario.starts, dtype=float)
        self.caps = np.full(len(scenario.starts), config.max_speed)
        self.tasks = [SeenTask(i, (float(x), float(y))) for i, (x, y) in enumerate(scenario.tasks)]
        self._task_cells = [tuple(cell) for cell in np.clip(
            points_to_cells(np.array(scenario.tasks, dtype=float).reshape(-1, 2),
                            config.map_resolution), 0, np.array(self.shape) - 1)]
        self.done: set[int] = set()
        self._pending = list(scenario.failures)
        self.coverage = 0.0

    def sense(self, now: float) -> tuple[list[str], list[LidarScan], list[Observation]]:
        """Apply the failures due by ``now``, scan from every pose, and mark what the scans saw
        and the tasks reached: the step's events, every robot's scan and its observation.

        A robot finds a task when its scan sees the cell the task stands in, so the paper's
        observing radius r_o is the lidar's reach, walls hide tasks, and seeing every cell
        finds every task."""
        config = self.config
        events: list[str] = []
        while self._pending and self._pending[0].time <= now:
            failure = self._pending.pop(0)
            index = failure.robot - 1
            self.caps[index] = min(self.caps[index], failure.speed_cap)
            events.append(f"A{failure.robot} fails: at most {failure.speed_cap:g} m/s")
        scans, observations = [], []
        for i, pose in enumerate(self.poses):
            scan = simulate_lidar(self.world, pose, self.lidar)
            misses, hits = scan_cells(pose[:2], scan.endpoints, scan.hits, self.shape,
                                      config.map_resolution)
            seen_now = np.zeros(self.shape, dtype=bool)
            seen_now[tuple(misses.T)] = True
            seen_now[tuple(hits.T)] = True
            self.seen |= seen_now
            scans.append(scan)
            tasks = tuple(task for task, cell in zip(self.tasks, self._task_cells, strict=True)
                          if seen_now[cell])
            observations.append(Observation(now, pose.copy(), scan.endpoints, scan.hits,
                                            float(self.caps[i]), tasks, (misses, hits)))
        self.done.update(task.identifier for task in completed_tasks(
            self.tasks, self.poses[:, :2], config.task_completion_radius))
        self.coverage = float((self.seen & self.target).sum() / self._target_count)
        return events, scans, observations

    def graph(self) -> Any:
        """The communication graph now, at the method's range (a networkx graph)."""
        return communication_graph(self.poses[:, :2], self.comm_range, self.sight)

    def met(self) -> bool:
        """The team is connected at the nominal communication range (for every method)."""
        return is_connected(communication_graph(self.poses[:, :2],
                                                self.config.communication_range, self.sight))

    def finished(self) -> bool:
        """The mission's goal: coverage reached, every task done, and the team met."""
        return bool(self.coverage >= self.config.coverage_goal
                    and len(self.done) == len(self.tasks) and self.met())

    def move(self, commands: Sequence[tuple[float, float]]) -> bool:
        """Move robot i by ``commands[i]`` ``(v, omega)`` for one step, clipped to its limits;
        whether a robot now collides."""
        config = self.config
        for i, (speed, rate) in enumerate(commands):
            speed = float(np.clip(speed, 0.0, min(config.max_speed, self.caps[i])))
            rate = float(np.clip(rate, -config.max_turn_rate, config.max_turn_rate))
            self.poses[i] = unicycle_step(self.poses[i], speed, rate, config.time_step)
        return collides(self.world, self.poses, config.robot_radius)
