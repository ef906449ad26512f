"""End-to-end missions on small maps: every method and failure scenario completes, with every
task done, a rendezvous, no collision and no consensus violation; runs are reproducible."""

from __future__ import annotations

import dataclasses
import functools
import json

import numpy as np
import pytest

from epiplan.missions.mission import StepRecord, run_mission
from epiplan.planner import RobotPlanner, TeamConfig
from epiplan.sim.scenarios import (
    MapSettings,
    MissionScenario,
    Scenario,
    load_scenario,
    mission_scenario,
    scenario_to_dict,
)
from epiplan.sim.world import World

SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)
CONFIG = TeamConfig(time_limit=300.0)


def small(seed: int, failures: int, robots: int = 2) -> MissionScenario:
    return mission_scenario(seed, robots, failures, settings=SMALL, window=(2.0, 12.0))


def run(scenario: MissionScenario, method: str, config: TeamConfig = CONFIG, **options):
    records: list[StepRecord] = []
    result = run_mission(config, scenario, method, on_step=records.append, **options)
    return result, tuple(records)


@functools.cache
def small_run(seed: int, failures: int, method: str, use_cache: bool = True):
    """One run of ``small(seed, failures)`` with CONFIG, shared by the tests that read it."""
    return run(small(seed, failures), method, use_cache=use_cache)


@pytest.mark.parametrize("failures", [0, 1, 2])
@pytest.mark.parametrize("method", ["epistemic", "connected", "ideal"])
def test_every_method_completes_the_mission(method, failures):
    # The epistemic team runs without the particle cache, as the tests of its particles below
    # do, so that they share these runs; with the cache the results are the same (tested
    # below) and the other tests run with it.
    result, records = small_run(0, failures, method, use_cache=method != "epistemic")
    assert result.complete, result
    assert result.tasks_done == result.tasks_total >= 1
    assert result.coverage >= CONFIG.coverage_goal
    assert result.collisions == 0
    assert result.consensus_violations == 0
    assert result.failures == failures
    if method == "epistemic":
        assert result.rendezvous >= 1  # the team left range on purpose and met again
    if method == "connected":
        assert all(record.connected for record in records)  # the filter never lets go


def test_three_robots_with_a_failure():
    config = dataclasses.replace(CONFIG, robots=3)
    result, _ = run(small(1, 1, robots=3), "epistemic", config)
    assert result.complete and result.collisions == 0 and result.consensus_violations == 0


def test_same_seed_same_result_with_or_without_the_particle_cache():
    first, records = small_run(1, 1, "epistemic")
    again, _ = run(small(1, 1), "epistemic")
    uncached, plain = small_run(1, 1, "epistemic", use_cache=False)
    strip = {"wall_seconds": 0.0}
    assert dataclasses.replace(first, **strip) == dataclasses.replace(again, **strip)
    assert dataclasses.replace(first, **strip) == dataclasses.replace(uncached, **strip)
    assert all(np.array_equal(a.poses, b.poses) for a, b in zip(records, plain, strict=True))


def test_every_robot_computes_the_same_particles_without_a_cache():
    _, records = small_run(0, 2, "epistemic", use_cache=False)
    for record in records:
        for copy in record.particles[1:]:
            assert np.abs(copy - record.particles[0]).max() <= 1e-9
        assert len(set(record.anchors)) == 1


def test_robots_stay_near_their_particle_except_on_detours():
    """The empathy guarantee, measured: each robot is near every teammate's copy of the
    particle it tracks (the copies agree) except during task detours and while it catches up
    after going round an obstacle the particles do not know."""
    distances = []
    for seed in (0, 1):
        _, records = small_run(seed, 1, "epistemic", use_cache=False)
        for record in records:
            for i, track in enumerate(record.tracks):
                if record.detouring[i]:
                    continue
                for copy in record.particles:
                    distances.append(np.linalg.norm(record.poses[i, :2] - copy[i, track - 1]))
    assert np.median(distances) <= 1.0
    assert np.percentile(distances, 90) <= CONFIG.presence_distance


def test_the_planner_never_holds_the_ground_truth():
    """A planner is built without the world and holds no reference to it (nor to a scenario),
    so it cannot consult the ground truth; what it sees is what its scans say (the two tests
    below)."""
    scenario = small(0, 0)
    planner = RobotPlanner(CONFIG, 1, scenario.starts[0], 20.0, 20.0)
    truths = (World, Scenario, MissionScenario)

    def reaches_truth(value, depth=0) -> bool:
        if isinstance(value, truths):
            return True
        if depth > 3:
            return False
        children = (value.values() if isinstance(value, dict) else value
                    if isinstance(value, list | tuple | set | frozenset) else
                    vars(value).values() if hasattr(value, "__dict__") else ())
        return any(reaches_truth(child, depth + 1) for child in children)

    assert not reaches_truth(planner)


WINDOW = 48  # steps (12 s), robot 2's failure of small(0, 1) at 10.32 s included
FAR = [2.0, 18.0, 1.0]  # a circle in the corner the robots do not come near in the window
NEAR = [5.0, 5.0, 0.5]  # a circle robot 1's lidar first reaches after a few steps


def with_circle(scenario: MissionScenario, circle: list[float], folder) -> MissionScenario:
    """The scenario with one circle obstacle more, through its file (``load_scenario``)."""
    data = scenario_to_dict(scenario)
    data["circles"] = [*data["circles"], circle]
    path = folder / "scenario.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return load_scenario(path)


def drive(scenario: MissionScenario, steps: int = WINDOW):
    """RobotPlanners driving the env for ``steps`` steps: per step, every robot's command
    ``(v, omega)``, lidar distances, pose and Observation, and the coverage the simulator
    measures (on the ground truth)."""
    pytest.importorskip("pettingzoo")
    from epiplan.sim.env import EpiplanEnv  # needs the planner extra, as the env's tests

    env = EpiplanEnv(CONFIG, scenario, "epistemic")
    observations, infos = env.reset()
    world = env.scenario.world
    planners = {agent: RobotPlanner(CONFIG, i + 1, env.scenario.starts[i], world.width,
                                    world.height)
                for i, agent in enumerate(env.possible_agents)}
    commands, lidars, poses, sensed, coverage = [], [], [], [], []
    for _ in range(steps):
        for agent in env.agents:
            env.send(agent, planners[agent].observe(infos[agent]["observation"]))
        actions = {agent: planners[agent].act(infos[agent]["messages"]) for agent in env.agents}
        commands.append([(actions[a].linear_speed, actions[a].turn_rate) for a in env.agents])
        lidars.append(np.array([observations[a]["lidar"] for a in env.agents]))
        poses.append(np.array([infos[a]["observation"].pose for a in env.agents]))
        sensed.append([infos[a]["observation"] for a in env.agents])
        coverage.append(infos["robot_1"]["coverage"])
        observations, _, _, _, infos = env.step(actions)
    return commands, lidars, poses, sensed, coverage


@functools.cache
def plain_drive():
    """``drive`` on small(0, 1) itself, shared by the two tests below."""
    return drive(small(0, 1))


def test_an_obstacle_out_of_every_robots_reach_changes_no_command(tmp_path):
    """Two worlds differing in one obstacle that no robot's lidar reaches in the window: the
    planners get the same observations, so they must give the same commands to the last bit;
    a planner reading the ground truth (the world, the coverage, the tasks) would not."""
    plain = small(0, 1)
    walled = with_circle(plain, FAR, tmp_path)
    differences = {key for key, value in scenario_to_dict(plain).items()
                   if scenario_to_dict(walled)[key] != value}
    assert differences == {"circles"}
    assert scenario_to_dict(walled)["circles"] == [*scenario_to_dict(plain)["circles"], FAR]
    assert not np.array_equal(walled.world.occupied_cells(), plain.world.occupied_cells())
    commands, lidars, poses, sensed, coverage = plain_drive()
    walled_commands, walled_lidars, walled_poses, walled_sensed, walled_coverage = drive(walled)
    assert coverage[0] != walled_coverage[0]  # the truth differs where the simulator reads it
    # the premise: the circle stayed beyond every lidar's reach, so every scan was the same
    reach = min(np.linalg.norm(pose[:, :2] - FAR[:2], axis=1).min() for pose in poses)
    assert reach - FAR[2] > CONFIG.lidar_range
    for step in range(WINDOW):
        assert np.array_equal(lidars[step], walled_lidars[step]), step
        for one, other in zip(sensed[step], walled_sensed[step], strict=True):
            assert np.array_equal(one.endpoints, other.endpoints)
            assert np.array_equal(one.hits, other.hits) and one.tasks == other.tasks
    # the claim: the same commands at every step, exactly
    assert commands == walled_commands
    assert all(np.array_equal(a, b) for a, b in zip(poses, walled_poses, strict=True))
    assert len({v for step in commands for v, _ in step}) > 2  # the robots really drove


def test_an_obstacle_within_reach_changes_the_commands(tmp_path):
    """The comparison above can fail: an obstacle that robot 1's lidar reaches during the
    window gives other commands, and not before the first step some scan differs (what a
    planner does follows its scans, and nothing else)."""
    commands, lidars, *_ = plain_drive()
    near_commands, near_lidars, *_ = drive(with_circle(small(0, 1), NEAR, tmp_path))
    seen = [step for step in range(WINDOW) if not np.array_equal(lidars[step], near_lidars[step])]
    assert seen and seen[0] > 0  # out of reach at the start, within reach later
    assert commands[:seen[0]] == near_commands[:seen[0]]
    assert commands[seen[0]:] != near_commands[seen[0]:]


def test_a_mission_that_cannot_finish_is_incomplete_at_the_time_limit():
    result, _ = run(small(0, 0), "epistemic", dataclasses.replace(CONFIG, time_limit=5.0))
    assert not result.complete and result.mission_time == 5.0 and result.coverage < 0.99


def test_particles_do_not_meet_where_their_robots_cannot_hear_each_other():
    """At a 5 m range the authors' 7.5 m meeting distance fired at the very separation, robots
    present but out of range: the team concluded failures that never happened and spent every
    anchor within a second. Meetings are now within 3/4 of the range."""
    config = dataclasses.replace(CONFIG, communication_range=5.0, time_limit=8.0)
    _, records = run(small(0, 1), "epistemic", config)
    separated = [r.time for r in records if any("separation" in e for e in r.events)]
    meetings = [r.time for r in records if any("meeting" in e for e in r.events)]
    assert separated and meetings == []
    assert config.meeting_distance == 3.75 and CONFIG.meeting_distance == 7.5
