"""One mission with IR-SIM as the simulator: IR-SIM moves the robots, casts the lidar and reports
collisions; our planners do everything else, through the public planner API only.

:func:`run_irsim_mission` is :func:`epiplan.missions.run_mission` with IR-SIM standing where the
builtin simulator stands. Each step, :class:`IrsimTeam` reads every robot's pose and lidar
scan from IR-SIM and hands its planner an :class:`~epiplan.contract.Observation`; it carries
the planners' messages to the teammates of their connected component; it passes their
commands to IR-SIM. A scheduled failure becomes the robot's speed limit in IR-SIM (its
``vel_max``), which the robot's observation then reports. Coverage counts the cells the IR-SIM
scans saw among the reachable cells of IR-SIM's own obstacles; a task is found when a scan
sees its cell and done when a robot comes within the completion radius, as in the builtin
simulator. Nothing of the builtin simulator's world queries, lidar, motion or ground truth is
used (a test runs this module with them blocked).

Needs the ``irsim`` extra: ``pip install 'epiplan[irsim]'``.
"""

from __future__ import annotations

import contextlib
import io
import tempfile
import time as clock
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from epiplan.config import METHODS, ConfigError, TeamConfig
from epiplan.contract import Command, Message, Observation, SeenTask
from epiplan.errors import EpiplanError
from epiplan.extras import require
from epiplan.geometry.communication import (
    communication_graph,
    connected_components,
    is_connected,
)
from epiplan.geometry.grid import grid_shape, points_to_cells
from epiplan.geometry.raycast import scan_cells
from epiplan.irsim_bridge.world import irsim_world, reachable_target
from epiplan.missions.measures import RendezvousMeasures
from epiplan.missions.records import (
    MissionResult,
    StepRecord,
    planners_disagree,
    progress_bar,
    show_progress,
    step_record,
)
from epiplan.planner import ParticleCache, RobotPlanner
from epiplan.sim.feasibility import check_scenario
from epiplan.sim.scenarios import MissionScenario, mission_scenario
from epiplan.tasks import completed_tasks

__all__ = ["IrsimTeam", "load_irsim", "run_irsim_mission"]


def load_irsim() -> Any:
    """IR-SIM, imported quietly: on import it tries interactive matplotlib backends and prints
    each failure to standard output (which ``--json`` owns); the backend in use is restored."""
    matplotlib = require("matplotlib", "render", "epiplan.irsim_bridge")
    backend = matplotlib.get_backend()
    with contextlib.redirect_stdout(io.StringIO()):
        irsim = require("irsim", "irsim", "epiplan simulate --simulator irsim")
    matplotlib.use(backend)
    return irsim


class IrsimTeam:
    """The team's robots inside an IR-SIM environment built from ``scenario`` (mutable, as the
    mission it runs): :meth:`sense` applies the failures due and reads the robots' scans,
    :meth:`move` steps IR-SIM with the commands, :meth:`inboxes` routes the messages.
    ``poses`` ``(N, 3)``, ``caps``, ``seen``, ``coverage``, ``done`` and ``tasks`` are read
    by the mission loop for its measures."""

    def __init__(self, config: TeamConfig, scenario: MissionScenario, method: str) -> None:
        yaml = require("yaml", "irsim", "epiplan.irsim_bridge")
        irsim = load_irsim()
        self.config, self.scenario = config, scenario
        with tempfile.TemporaryDirectory(prefix="epiplan-irsim-") as folder:
            path = Path(folder) / "world.yaml"
            path.write_text(yaml.safe_dump(irsim_world(scenario, config)))
            self.env = irsim.make(str(path), headless=True, display=False, log_level="ERROR")
        self.robots = self.env.robot_list
        for robot in self.robots:  # IR-SIM scans in its steps: the first scan, at time 0
            robot.sensor_step()
        if len(self.robots) != len(scenario.starts):
            raise EpiplanError(f"IR-SIM built {len(self.robots)} robots for "
                               f"{len(scenario.starts)} starts")
        world = scenario.world
        self.shape = grid_shape(world.width, world.height, config.map_resolution)
        self.target = reachable_target([o.geometry for o in self.env.obstacle_list],
                                       scenario, config)
        self._target_count = max(int(self.target.sum()), 1)
        self.seen = np.zeros(self.shape, dtype=bool)
        self.comm_range = np.inf if method == "ideal" else config.communication_range
        self.tasks = [SeenTask(i, (float(x), float(y))) for i, (x, y) in enumerate(scenario.tasks)]
        self._task_cells = [tuple(cell) for cell in np.clip(points_to_cells(
            np.array(scenario.tasks, dtype=float).reshape(-1, 2), config.map_resolution),
            0, np.array(self.shape) - 1)]
        self.done: set[int] = set()
        self.coverage = 0.0
        self._pending = sorted(scenario.failures, key=lambda failure: failure.time)
        if config.line_of_sight:
            raise ConfigError("line_of_sight: the IR-SIM bridge supports range-only "
                              "communication (line_of_sight = false)")

    @property
    def poses(self) -> np.ndarray:
        """The robots' poses ``(N, 3)`` as IR-SIM holds them."""
        return np.array([robot.state[:3, 0] for robot in self.robots], dtype=float)

    @property
    def caps(self) -> np.ndarray:
        """Each robot's speed limit in IR-SIM (lowered by its failure)."""
        return np.array([float(robot.vel_max[0, 0]) for robot in self.robots])

    def sense(self, now: float) -> tuple[list[str], list[Observation]]:
        """Apply the failures due by ``now`` as IR-SIM speed limits, then read every robot's
        pose and scan: the step's events and each robot's observation."""
        events: list[str] = []
        while self._pending and self._pending[0].time <= now:
            failure = self._pending.pop(0)
            robot = self.robots[failure.robot - 1]
            robot.vel_max[0, 0] = min(float(robot.vel_max[0, 0]), failure.speed_cap)
            events.append(f"A{failure.robot} fails: at most {failure.speed_cap:g} m/s")
        observations = []
        poses, caps = self.poses, self.caps
        resolution = self.config.map_resolution
        for i, robot in enumerate(self.robots):
            endpoints, hits = _scan(robot, poses[i])
            misses, hit_cells = scan_cells(poses[i, :2], endpoints, hits, self.shape, resolution)
            seen_now = np.zeros(self.shape, dtype=bool)
            seen_now[tuple(misses.T)] = True
            seen_now[tuple(hit_cells.T)] = True
            self.seen |= seen_now
            tasks = tuple(task for task, cell in zip(self.tasks, self._task_cells, strict=True)
                          if seen_now[cell])
            observations.append(Observation(now, poses[i].copy(), endpoints, hits,
                                            float(caps[i]), tasks, (misses, hit_cells)))
        self.done.update(task.identifier for task in completed_tasks(
            self.tasks, poses[:, :2], self.config.task_completion_radius))
        self.coverage = float((self.seen & self.target).sum() / self._target_count)
        return events, observations

    def graph(self, comm_range: float | None = None) -> Any:
        """The communication graph at the method's range (or ``comm_range``)."""
        reach = self.comm_range if comm_range is None else comm_range
        return communication_graph(self.poses[:, :2], reach)

    def finished(self) -> bool:
        """Coverage reached, every task done, and the team met at the nominal range."""
        return bool(self.coverage >= self.config.coverage_goal
                    and len(self.done) == len(self.tasks)
                    and is_connected(self.graph(self.config.communication_range)))

    def inboxes(self, messages: Sequence[Message]) -> list[list[Message]]:
        """Each robot's inbox: the messages of the other members of its component."""
        inboxes: list[list[Message]] = [[] for _ in messages]
        for component in connected_components(self.graph()):
            for j in component:
                inboxes[j] = [messages[k] for k in sorted(component) if k != j]
        return inboxes

    def move(self, commands: Sequence[Command]) -> bool:
        """Step IR-SIM with every robot's ``(v, omega)``; whether a robot now collides (IR-SIM's
        collision with an obstacle or a wall, or two robots' discs overlapping)."""
        self.env.step([np.array([[c.linear_speed], [c.turn_rate]]) for c in commands],
                      action_id=list(range(len(commands))))
        if any(robot.collision_flag for robot in self.robots):
            return True
        positions = self.poses[:, :2]
        gaps = np.linalg.norm(positions[:, None] - positions[None, :], axis=2)
        np.fill_diagonal(gaps, np.inf)
        return bool((gaps < 2 * self.config.robot_radius).any())


def _scan(robot: Any, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The robot's IR-SIM scan as beam end points ``(B, 2)`` and hits ``(B,)``."""
    lidar = robot.sensors[0]
    scan = lidar.get_scan()
    angles = pose[2] + np.asarray(lidar.angle_list, dtype=float)
    ranges = np.asarray(scan["ranges"], dtype=float)
    endpoints = pose[:2] + ranges[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return endpoints, np.asarray(scan["valid"], dtype=bool).copy()


def run_irsim_mission(config: TeamConfig, scenario: MissionScenario | None = None,
                      method: str = "epistemic", seed: int = 0, *, failures: int = 0,
                      use_cache: bool = True,
                      on_step: Callable[[StepRecord], None] | None = None,
                      progress: bool = False) -> MissionResult:
    """Run one mission inside IR-SIM and measure it, with the arguments and the result of
    :func:`epiplan.missions.run_mission` (module docstring)."""
    if method not in METHODS:
        raise ConfigError(f"method: one of {', '.join(METHODS)}, not {method!r}")
    if scenario is None:
        scenario = mission_scenario(seed, config.robots, failures, config.behaviour_speeds)
    check_scenario(scenario, config)
    started = clock.perf_counter()
    world = scenario.world
    team = IrsimTeam(config, scenario, method)
    cache = ParticleCache() if use_cache else None
    planners = [RobotPlanner(config, i + 1, scenario.starts[i], world.width, world.height,
                             method, cache) for i in range(len(scenario.starts))]
    counts = {"collisions": 0, "consensus": 0, "rendezvous": 0}
    measures = RendezvousMeasures(len(planners), config.max_speed, config.meeting_grace)
    was_connected, curve = True, []
    steps = round(config.time_limit / config.time_step)
    bar = progress_bar() if progress else None
    mission_time, complete, step = config.time_limit, False, 0
    for step in range(steps + 1):
        now = step * config.time_step
        events, observations = team.sense(now)
        messages = [planner.observe(seen) for planner, seen in zip(planners, observations,
                                                                   strict=True)]
        if step % round(1.0 / config.time_step) == 0:
            curve.append((now, team.coverage))
        if team.finished():
            mission_time, complete = now, True
            break
        if step == steps:
            break
        connected = is_connected(team.graph())
        if connected and not was_connected:
            counts["rendezvous"] += 1
            events.append("rendezvous")
        was_connected = connected
        commands = [planner.act(inbox) for planner, inbox in zip(
            planners, team.inboxes(messages), strict=True)]
        counts["collisions"] += int(team.move(commands))
        counts["consensus"] += int(planners_disagree(planners))
        later = now + config.time_step
        measures.step(later, team.poses, team.caps, connected,
                      [planner.report() for planner in planners])
        if on_step is not None:
            on_step(step_record(later, team.poses, planners, connected, team.seen,
                                team.done, events, tuple(team.graph().edges)))
        if bar is not None:  # coverage toward the goal, which ends the mission
            show_progress(bar, now, team.coverage, config.coverage_goal)
    if bar is not None:
        bar.close()
    return MissionResult(
        method=method, robots=len(planners), failures=len(scenario.failures),
        comm_range=config.communication_range, seed=scenario.seed,
        mission_time=round(mission_time, 6), complete=complete,
        coverage=round(team.coverage, 6), tasks_total=len(team.tasks),
        tasks_done=len(team.done), collisions=counts["collisions"],
        consensus_violations=counts["consensus"], rendezvous=counts["rendezvous"], steps=step,
        wall_seconds=round(clock.perf_counter() - started, 3), **measures.values(),
        coverage_curve=tuple(curve))
