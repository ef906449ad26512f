"""One mission of the paper's Simulations: the simulator's env driven by one planner per robot.

The simulator (:class:`~epiplan.sim.env.EpiplanEnv`) owns the truth (the world, the robots'
poses and speed caps, the tasks) and hands each planner only what its robot senses: its pose,
its lidar scan, the tasks in the cells its scan saw, its speed cap, and the messages of the
teammates in its connected component of the communication graph (``ideal``: every teammate).
It applies the commands by the unicycle model, clipped to each robot's limits. This driver,
the one place that sees both the planners and the truth, measures: coverage of the
reachable free cells (cells whose centre is at least a robot radius from every obstacle and
connected to the start, computed once from the ground truth), tasks done, collisions (steps with
a robot's disc in an obstacle or in another robot's disc), consensus violations (steps where two
robots' copies of a particle differ by more than 1e-9 m, or their anchors differ), and
rendezvous (whole-team reconnections after a disconnection), and the rendezvous measures of
:mod:`epiplan.missions.measures` from the truth and each planner's report.

A mission ends when the coverage goal is reached, every task is done and the team has met (the
communication graph at the nominal range is connected, for every method), or at the time limit.
"""

from __future__ import annotations

import time as clock
from collections.abc import Callable

from epiplan.config import METHODS, ConfigError, TeamConfig
from epiplan.missions.measures import RendezvousMeasures
from epiplan.missions.records import (
    MissionResult,
    StepRecord,
    planners_disagree,
    progress_bar,
    show_progress,
    step_record,
)
from epiplan.planner.particles import ParticleCache
from epiplan.planner.robot import RobotPlanner
from epiplan.sim.env import EpiplanEnv
from epiplan.sim.feasibility import check_scenario
from epiplan.sim.scenarios import MissionScenario, mission_scenario

__all__ = ["MissionResult", "StepRecord", "run_mission"]


def run_mission(config: TeamConfig, scenario: MissionScenario | None = None,
                method: str = "epistemic", seed: int = 0, *, failures: int = 0,
                use_cache: bool = True,
                on_step: Callable[[StepRecord], None] | None = None,
                progress: bool = False) -> MissionResult:
    """Run one mission and measure it. Without ``scenario`` the mission's scenario is
    ``mission_scenario(seed, config.robots, failures)``. ``use_cache`` hands every planner one
    :class:`ParticleCache` (the results are the same without it); ``on_step`` sees every
    step's :class:`StepRecord`; ``progress`` shows a bar on standard error."""
    if method not in METHODS:
        raise ConfigError(f"method: one of {', '.join(METHODS)}, not {method!r}")
    if scenario is None:
        scenario = mission_scenario(seed, config.robots, failures, config.behaviour_speeds)
    check_scenario(scenario, config)  # before any step: the planners' own preconditions
    robots = len(scenario.starts)
    started = clock.perf_counter()
    world = scenario.world
    cache = ParticleCache() if use_cache else None
    planners = [RobotPlanner(config, i + 1, scenario.starts[i], world.width, world.height,
                             method, cache) for i in range(robots)]
    env = EpiplanEnv(config, scenario, method)
    _, infos = env.reset()
    agents = env.possible_agents
    counts = {"collisions": 0, "consensus": 0, "rendezvous": 0}
    measures = RendezvousMeasures(robots, config.max_speed, config.meeting_grace)
    was_connected = True
    curve: list[tuple[float, float]] = []
    steps = round(config.time_limit / config.time_step)
    bar = progress_bar() if progress else None
    mission_time, complete, step = config.time_limit, False, 0
    for step in range(steps + 1):
        now, truth = env.time, env.truth
        for agent, planner in zip(agents, planners, strict=True):
            env.send(agent, planner.observe(infos[agent]["observation"]))
        if step % round(1.0 / config.time_step) == 0:
            curve.append((now, truth.coverage))
        if env.complete:
            mission_time, complete = now, True
            break
        if step == steps:
            break
        events = list(env.events)
        team_connected = env.connected
        if team_connected and not was_connected:
            counts["rendezvous"] += 1
            events.append("rendezvous")
        was_connected = team_connected
        actions = {agent: planner.act(infos[agent]["messages"])
                   for agent, planner in zip(agents, planners, strict=True)}
        _, _, _, _, infos = env.step(actions)
        counts["collisions"] += int(infos[agents[0]]["collision"])
        counts["consensus"] += int(planners_disagree(planners))
        measures.step(now + config.time_step, truth.poses, truth.caps, team_connected,
                      [planner.report() for planner in planners])
        if on_step is not None:
            on_step(step_record(now + config.time_step, truth.poses, planners, team_connected,
                                truth.seen, truth.done, events, tuple(truth.graph().edges)))
        if bar is not None:  # coverage toward the goal, which ends the mission
            show_progress(bar, now, truth.coverage, config.coverage_goal)
    if bar is not None:
        bar.close()
    truth = env.truth
    return MissionResult(
        method=method, robots=robots, failures=len(scenario.failures),
        comm_range=config.communication_range, seed=scenario.seed,
        mission_time=round(mission_time, 6), complete=complete,
        coverage=round(truth.coverage, 6), tasks_total=len(truth.tasks),
        tasks_done=len(truth.done), collisions=counts["collisions"],
        consensus_violations=counts["consensus"], rendezvous=counts["rendezvous"], steps=step,
        wall_seconds=round(clock.perf_counter() - started, 3), **measures.values(),
        coverage_curve=tuple(curve))
