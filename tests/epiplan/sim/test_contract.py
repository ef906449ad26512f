"""The env's contract with a planner of one's own: a planner that is not RobotPlanner, written
here against the env's public observations, infos, ``send`` and ``step`` only, can drive a
mission. The env runs it to truncation, clips its commands to the robot's limits and delivers its
messages to exactly the agents of the sender's connected component."""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from epiplan.planner import TeamConfig
from epiplan.sim.env import EpiplanEnv
from epiplan.sim.scenarios import MapSettings, mission_scenario

SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)
# A short range, so that robots turning different ways part within the mission.
CONFIG = TeamConfig(robots=3, time_limit=15.0, communication_range=3.0)
TOO_FAST, TOO_SHARP = 5.0, 3.0  # beyond every limit: the env must clip them


@dataclass(frozen=True)
class Hello:
    """The whole message of the bumper planner: who sent it, and when."""

    sender: str
    time: float


class Bumper:
    """Drive straight ahead; when the front of the lidar sees something near, stop and turn on
    the spot (each robot its own way). It asks for more than the robot can do, on purpose."""

    def __init__(self, agent: str, turn: float) -> None:
        self.agent = agent
        self.turn = turn
        self.heard: list[set[str]] = []

    def message(self, info: dict) -> Hello:
        return Hello(self.agent, info["time"])

    def command(self, observation: dict, info: dict) -> tuple[float, float]:
        self.heard.append({hello.sender for hello in info["messages"]})
        lidar = observation["lidar"]
        front = min(lidar[:15].min(), lidar[-15:].min())  # 30 degrees about the heading
        if front < 1.5:
            return -1.0, self.turn * TOO_SHARP
        return TOO_FAST, 0.0


def run(method: str):
    """The bumpers on a small map with a failure early on: the commands, the observations
    and infos of each step, and the last step's truncations and terminations."""
    env = EpiplanEnv(CONFIG, mission_scenario(2, 3, 1, settings=SMALL, window=(2.0, 4.0)),
                     method)
    observations, infos = env.reset()
    planners = {agent: Bumper(agent, turn) for agent, turn in
                zip(env.possible_agents, (1.0, -1.0, 1.0), strict=True)}
    steps = []
    while env.agents:
        for agent in env.agents:
            env.send(agent, planners[agent].message(infos[agent]))
        actions = {agent: planners[agent].command(observations[agent], infos[agent])
                   for agent in env.agents}
        steps.append((actions, observations, infos))
        observations, _, terminations, truncations, infos = env.step(actions)
    steps.append(({}, observations, infos))
    return env, planners, steps, truncations, terminations


@pytest.fixture(scope="module")
def epistemic_run():
    return run("epistemic")


def test_a_planner_of_ones_own_runs_to_truncation(epistemic_run):
    """The env needs nothing of RobotPlanner: a planner with its own message type runs the
    mission to its time limit, where every agent is truncated (not terminated) and removed."""
    env, _, steps, truncations, terminations = epistemic_run
    assert env.agents == []
    assert len(steps) - 1 == round(CONFIG.time_limit / CONFIG.time_step)
    assert all(truncations.values()) and not any(terminations.values())
    assert sorted(truncations) == env.possible_agents
    assert steps[-1][2]["robot_1"]["time"] == CONFIG.time_limit
    for _, observations, _ in steps:
        for agent, observation in observations.items():
            assert env.observation_space(agent).contains(observation)


def test_commands_beyond_the_limits_are_clipped(epistemic_run):
    """Asked for 5 m/s, -1 m/s or 3 rad/s, a robot goes at its speed cap (the lower one after
    its failure), never backwards, and turns at the turn-rate limit: the env, not the planner,
    keeps robots within their limits."""
    env, _, steps, _, _ = epistemic_run
    dt = CONFIG.time_step
    straight = turned = slowed = 0
    for (actions, before, _), (_, after, _) in pairwise(steps):
        for agent, (speed, rate) in actions.items():
            start = before[agent]["pose"].astype(float)
            end = after[agent]["pose"].astype(float)
            cap = min(CONFIG.max_speed, float(before[agent]["speed_cap"][0]))
            moved = np.hypot(*(end[:2] - start[:2]))
            heading = np.angle(np.exp(1j * (end[2] - start[2])))
            if rate == 0.0:
                assert speed == TOO_FAST and heading == pytest.approx(0.0, abs=1e-5)
                assert moved == pytest.approx(cap * dt, abs=1e-4)
                straight += 1
                slowed += cap < CONFIG.max_speed
            else:
                assert speed < 0.0 and moved == pytest.approx(0.0, abs=1e-5)
                assert abs(heading) == pytest.approx(CONFIG.max_turn_rate * dt, abs=1e-5)
                assert np.sign(heading) == np.sign(rate)
                turned += 1
    assert straight and turned and slowed  # every kind of clipping was exercised
    assert env.scenario.failures and env.scenario.failures[0].speed_cap < CONFIG.max_speed


def component_senders(observations: dict, agents: list[str]) -> dict[str, set[str]]:
    """Who each agent should hear: its ``neighbours`` (its component), itself left out."""
    return {agent: {agents[j] for j in np.flatnonzero(observations[agent]["neighbours"])}
            - {agent} for agent in observations}


@pytest.mark.parametrize("method", ["epistemic", "ideal"])
def test_messages_reach_exactly_the_senders_component(method, epistemic_run):
    """A message posted with ``send`` reaches every other agent of the sender's component and
    no one else (``ideal``: every agent), the same step; components come from the observations'
    ``neighbours``, which each agent sees about itself, so they must agree."""
    env, planners, steps, _, _ = epistemic_run if method == "epistemic" else run(method)
    agents = env.possible_agents
    sizes = set()
    for tick, (actions, observations, infos) in enumerate(steps[:-1]):
        expected = component_senders(observations, agents)
        for agent in actions:
            assert planners[agent].heard[tick] == expected[agent], (tick, agent)
            assert all(hello.time == infos[agent]["time"] for hello in infos[agent]["messages"])
            assert observations[agent]["neighbours"][agents.index(agent)] == 1
            for other in expected[agent]:  # a component is seen alike by its members
                assert (observations[other]["neighbours"]
                        == observations[agent]["neighbours"]).all()
        sizes |= {len(group) + 1 for group in expected.values()}
    if method == "ideal":
        assert sizes == {3}
    else:
        assert 3 in sizes and min(sizes) < 3  # the team was whole, then in parts
