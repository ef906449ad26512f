"""The PettingZoo env over the mission simulator: the API, spaces, message delivery, and the
same poses as run_mission when RobotPlanners drive it."""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import parallel_api_test

from epiplan.config import TeamConfig
from epiplan.contract import Command
from epiplan.missions.mission import run_mission
from epiplan.planner.robot import RobotPlanner
from epiplan.sim.env import EnvError, EpiplanEnv
from epiplan.sim.scenarios import MissionScenario, Scenario, mission_scenario
from epiplan.sim.world import World

ROOT = Path(__file__).resolve().parents[3]


def planners_for(env: EpiplanEnv) -> dict[str, RobotPlanner]:
    world = env.scenario.world
    return {agent: RobotPlanner(env.config, i + 1, env.scenario.starts[i], world.width,
                                world.height, env.method)
            for i, agent in enumerate(env.possible_agents)}


def test_the_parallel_api():
    parallel_api_test(EpiplanEnv(TeamConfig(time_limit=20.0)), num_cycles=100)


def test_a_truncated_mission_ends_every_agent():
    env = EpiplanEnv(TeamConfig(time_limit=1.0))
    env.reset(seed=2)
    for step in range(4):
        _, rewards, terminations, truncations, infos = env.step(
            {agent: env.action_space(agent).sample() for agent in env.agents})
        assert truncations["robot_1"] == (step == 3) and not terminations["robot_1"]
        assert rewards["robot_1"] == rewards["robot_2"] >= 0.0
    assert env.agents == [] and infos["robot_1"]["time"] == 1.0
    assert env.step({}) == ({}, {}, {}, {}, {})


def test_the_same_seed_gives_the_same_observations_inside_the_spaces():
    env = EpiplanEnv(TeamConfig(robots=3), failures=1)
    first, _ = env.reset(seed=4)
    again, _ = env.reset(seed=4)
    other, _ = env.reset(seed=5)
    assert not np.array_equal(first["robot_1"]["pose"], other["robot_1"]["pose"])
    for agent in env.possible_agents:
        for key in first[agent]:
            assert np.array_equal(first[agent][key], again[agent][key])
    actions = {agent: np.array([2.0, 0.5]) for agent in env.agents}
    stepped, *_ = env.step(actions)
    for observations in (first, stepped):
        for agent, observation in observations.items():
            assert env.observation_space(agent).contains(observation), agent
            assert observation["neighbours"].tolist() == [1, 1, 1]
    assert env.action_space("robot_1").contains(env.action_space("robot_1").sample())


def test_actions_are_clipped_to_the_limits():
    config = TeamConfig()
    env = EpiplanEnv(config)
    observations, _ = env.reset(seed=0)
    start = observations["robot_1"]["pose"].astype(float)
    observations, *_ = env.step({"robot_1": Command(99.0, 0.0), "robot_2": (-3.0, 0.0)})
    moved = observations["robot_1"]["pose"] - start
    assert np.hypot(*moved[:2]) == pytest.approx(config.max_speed * config.time_step, rel=1e-6)
    assert np.array_equal(observations["robot_2"]["pose"], env.reset(seed=0)[0]["robot_2"]["pose"])


def far_apart() -> MissionScenario:
    starts = np.array([[5.0, 5.0, 0.0], [45.0, 45.0, 0.0]])
    return MissionScenario(Scenario(World(50.0, 50.0), starts, np.array([[25.0, 25.0]]), 0), ())


def exchange(env: EpiplanEnv, infos: dict) -> dict[str, list]:
    planners = planners_for(env)
    for agent in env.agents:
        env.send(agent, planners[agent].observe(infos[agent]["observation"]))
    return {agent: [m.sender for m in infos[agent]["messages"]] for agent in env.agents}


def test_messages_reach_the_connected_teammates_only():
    env = EpiplanEnv()
    _, infos = env.reset(seed=0)
    assert exchange(env, infos) == {"robot_1": [2], "robot_2": [1]}
    assert env.inbox("robot_1")[0] is infos["robot_1"]["messages"][0]
    _, infos = env.reset(seed=0)
    env.send("robot_1", None)
    assert infos["robot_2"]["messages"] == []

    env = EpiplanEnv(scenario=far_apart())
    observations, infos = env.reset()
    assert observations["robot_1"]["neighbours"].tolist() == [1, 0]
    assert exchange(env, infos) == {"robot_1": [], "robot_2": []}
    _, _, _, _, infos = env.step({})
    assert infos["robot_1"]["messages"] == []  # a new step's inbox starts empty

    env = EpiplanEnv(scenario=far_apart(), method="ideal")
    observations, infos = env.reset()
    assert observations["robot_1"]["neighbours"].tolist() == [1, 1]
    assert exchange(env, infos) == {"robot_1": [2], "robot_2": [1]}


@pytest.mark.parametrize("method", ["epistemic", "connected"])
def test_planners_driven_through_the_env_move_as_in_run_mission(method):
    config = TeamConfig(time_limit=10.0)
    scenario = mission_scenario(3, 2, 1, window=(1.0, 4.0))  # a failure in the 40 steps
    records = []
    run_mission(config, scenario, method, on_step=records.append)
    env = EpiplanEnv(config, scenario, method)
    _, infos = env.reset()
    planners = planners_for(env)
    poses = []
    while env.agents:
        for agent in env.agents:
            env.send(agent, planners[agent].observe(infos[agent]["observation"]))
        actions = {agent: planners[agent].act(infos[agent]["messages"]) for agent in env.agents}
        _, _, _, _, infos = env.step(actions)
        poses.append(np.array([infos[agent]["observation"].pose for agent in env.possible_agents]))
    assert len(poses) == len(records) == 40
    # the epistemic team parts on the way; the connected baseline's stays together
    assert all(record.connected for record in records) == (method == "connected")
    for record, pose in zip(records, poses, strict=True):
        assert np.array_equal(record.poses, pose), record.time


def test_the_embedding_example_runs(capsys):
    runpy.run_path(str(ROOT / "examples" / "embed_planner.py"), run_name="__main__")
    printed = capsys.readouterr().out
    assert "coverage" in printed and "complete: False" in printed


@pytest.mark.parametrize(("action", "message"), [
    ("fast", r"robot_1's action is \(v, omega\), not str 'fast'"),
    ({"v": 1.0}, r"robot_1's action is \(v, omega\), not dict"),
    (1 + 2j, r"two real numbers, not \(1\+2j\)"),
    (("1", "0"), r"two real numbers, not \('1', '0'\)"),
    ((True, False), r"two real numbers, not \(True, False\)"),
    (object(), r"two real numbers, not <object object"),
    ((1.0, 2.0, 3.0), r"two real numbers, not \(1.0, 2.0, 3.0\)"),
    ((float("nan"), 0.0), r"must be finite, not \(nan, 0.0\)"),
])
def test_a_malformed_action_is_refused_naming_the_agent(action, message):
    env = EpiplanEnv(TeamConfig())
    env.reset(seed=0)
    with pytest.raises(EnvError, match=message):
        env.step({"robot_1": action})


@pytest.mark.parametrize(("call", "message"), [
    (lambda env: env.step([(1.0, 0.0)]), r"actions are a dict from agent to action, not list"),
    (lambda env: env.step({"robot_9": (1.0, 0.0)}), r"no agent 'robot_9' \(agents: robot_1, "),
    (lambda env: env.reset(seed=-1), r"seed is a whole number >= 0, not -1"),
    (lambda env: env.reset(seed="a"), r"seed is a whole number >= 0, not 'a'"),
    (lambda env: env.reset(seed=1.5), r"seed is a whole number >= 0, not 1.5"),
    (lambda env: env.reset(seed=True), r"seed is a whole number >= 0, not True"),
    (lambda env: env.send("robot_" + "9" * 100, None), r"send: 'robot_9{20,}\.\.\. is not"),
])
def test_misuse_of_the_env_is_an_env_error_naming_it(call, message):
    env = EpiplanEnv(TeamConfig())
    env.reset(seed=0)
    with pytest.raises(EnvError, match=message):
        call(env)


@pytest.mark.parametrize("call", [lambda env: env.step({}), lambda env: env.send("robot_1", None)])
def test_the_env_refuses_to_step_or_send_before_its_first_reset(call):
    with pytest.raises(EnvError, match=r"before reset: call reset\(\) first"):
        call(EpiplanEnv(TeamConfig()))
