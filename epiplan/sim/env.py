"""The mission simulator as a PettingZoo ``ParallelEnv``: one agent per robot, the one loop.

:class:`EpiplanEnv` runs a mission one step at a time. It owns the ground truth and hands each
agent what its robot senses; it has no planners. Messages between teammates go through the
env: :meth:`EpiplanEnv.send` posts an agent's message for the current step, and it reaches the
agents of its connected component of the communication graph at once (``ideal``: every agent).
:func:`epiplan.missions.run_mission` drives it with one
:class:`~epiplan.planner.RobotPlanner` per robot; a loop of one's own (reinforcement learning,
other planners) drives it the same way.

Needs the ``planner`` extra (PettingZoo and Gymnasium); ``import epiplan.sim`` does not import
this module.

>>> EpiplanEnv().possible_agents
['robot_1', 'robot_2']
"""

from __future__ import annotations

from collections.abc import Mapping
from numbers import Real
from typing import Any

import numpy as np

from epiplan.config import METHODS, ConfigError, TeamConfig, WorldConfig
from epiplan.contract import Command, Message
from epiplan.errors import EpiplanError, shown
from epiplan.extras import require
from epiplan.geometry.communication import connected_components, is_connected
from epiplan.geometry.kinematics import wrap_angle
from epiplan.sim.scenarios import MissionScenario, mission_scenario
from epiplan.sim.truth import GroundTruth

ParallelEnv = require("pettingzoo", "planner", "epiplan.sim.env").ParallelEnv
spaces = require("gymnasium.spaces", "planner", "epiplan.sim.env")

__all__ = ["EnvError", "EpiplanEnv"]


class EnvError(EpiplanError):
    """A misuse of the env: an action, a seed or a message of the wrong kind, an unknown agent,
    a step before the first reset; the message names what and where."""


class EpiplanEnv(ParallelEnv):
    """A team of ``config.robots`` robots (agents ``"robot_1"`` ... ``"robot_N"``) on a mission.

    ``scenario`` fixes the map, starts, tasks and failures for every reset; without it each
    ``reset(seed)`` draws ``mission_scenario(seed, config.robots, failures,
    config.behaviour_speeds)`` (``seed=None``: the previous reset's seed, 0 at first).
    ``method`` is one of ``epiplan.config.METHODS``; with ``"ideal"`` every message
    reaches every agent. Only ``render_mode=None`` is supported (:meth:`render` returns None;
    ``epiplan.missions.plots`` draws missions from ``run_mission``'s step records).

    Each agent's observation (float32 arrays, :meth:`observation_space`): ``"pose"`` ``[x, y,
    theta]``; ``"lidar"``, the distance along every beam (``config.lidar_range`` when nothing is
    hit); ``"speed_cap"``, the fastest it can now go (lower after a failure); ``"neighbours"``,
    which robots its messages reach this step (its connected component, itself included). Its
    action (:meth:`action_space`) is ``(v, omega)``, forward speed and turn rate; the env clips
    it to ``[0, min(max_speed, speed_cap)]`` and ``[-max_turn_rate, max_turn_rate]``. A
    :class:`~epiplan.contract.Command` is accepted too, and any array-like (float64
    arrays keep a planner's commands exact). An agent without an action stands still.

    ``infos[agent]`` holds ``"observation"``, the planner
    :class:`~epiplan.contract.Observation` (time, pose, beam endpoints and hits, speed
    cap, the tasks standing in a cell its scan saw); ``"messages"``, the list of the
    messages the other agents of its component have sent for this step (filled in by
    :meth:`send`, so read it after everyone has sent); ``"time"``, ``"coverage"`` (fraction of
    the reachable free cells any lidar has seen), ``"tasks_done"`` and ``"collision"`` (a
    robot's disc in an obstacle or the wall, or in another robot's disc, after the step).

    The reward, shared by all agents, is the step's increase in coverage. The mission terminates
    when coverage reaches ``config.coverage_goal``, every task is done and the team is connected
    at the nominal communication range; it is truncated at ``config.time_limit``. Either way
    ``agents`` becomes empty.

    Driving ``RobotPlanner`` s with the env (the two phases of ``epiplan.contract``)::

        env = EpiplanEnv(config)
        observations, infos = env.reset(seed=3)
        width, height = env.scenario.world.width, env.scenario.world.height
        planners = {agent: RobotPlanner(config, i + 1, env.scenario.starts[i], width, height)
                    for i, agent in enumerate(env.possible_agents)}
        while env.agents:
            for agent in env.agents:
                env.send(agent, planners[agent].observe(infos[agent]["observation"]))
            actions = {agent: planners[agent].act(infos[agent]["messages"])
                       for agent in env.agents}
            observations, rewards, terminations, truncations, infos = env.step(actions)
    """

    metadata = {"name": "epiplan_v0", "render_modes": []}  # noqa: RUF012 (PettingZoo's API)

    def __init__(self, config: WorldConfig | None = None, scenario: MissionScenario | None = None,
                 method: str = "epistemic", failures: int = 0,
                 render_mode: str | None = None) -> None:
        config = TeamConfig() if config is None else config  # the paper's defaults
        if method not in METHODS:
            raise ConfigError(f"method: one of {', '.join(METHODS)}, not {method!r}")
        if render_mode is not None:
            raise ConfigError(f"render_mode: only None is supported, not {render_mode!r}")
        if scenario is not None and len(scenario.starts) != config.robots:
            raise ConfigError(f"the scenario has {len(scenario.starts)} robots, the "
                              f"configuration {config.robots}")
        self.config = config
        self.fixed_scenario = scenario
        self.method = method
        self.failures = failures
        self.render_mode = render_mode
        self.possible_agents = [f"robot_{i + 1}" for i in range(config.robots)]
        self.agents: list[str] = []
        self.scenario: MissionScenario | None = None
        self._seed = 0
        count = config.robots
        self._observation_spaces = {agent: spaces.Dict({
            "pose": spaces.Box(_float32(-np.inf, -np.inf, -np.pi),
                               _float32(np.inf, np.inf, np.pi), dtype=np.float32),
            "lidar": spaces.Box(0.0, config.lidar_range, (config.lidar_beams,),
                                dtype=np.float32),
            "speed_cap": spaces.Box(0.0, config.max_speed, (1,), dtype=np.float32),
            "neighbours": spaces.MultiBinary(count),
        }) for agent in self.possible_agents}
        self._action_spaces = {agent: spaces.Box(
            _float32(0.0, -config.max_turn_rate),
            _float32(config.max_speed, config.max_turn_rate), dtype=np.float32)
            for agent in self.possible_agents}

    # -- spaces (the same object on every call, as PettingZoo requires) ------------------------

    def observation_space(self, agent: str) -> Any:
        """The observation space of ``agent`` (a ``gymnasium.spaces.Dict``)."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> Any:
        """The action space of ``agent``: ``Box([0, -max_turn_rate], [max_speed,
        max_turn_rate])``, ``(v, omega)``."""
        return self._action_spaces[agent]

    # -- the loop --------------------------------------------------------------------------------

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[
            dict[str, dict[str, np.ndarray]], dict[str, dict[str, Any]]]:
        """Start a mission; the observations and infos at time 0."""
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise EnvError(f"reset: seed is a whole number >= 0, not {shown(seed)}")
            self._seed = int(seed)
        config = self.config
        scenario = self.fixed_scenario or mission_scenario(
            self._seed, config.robots, self.failures, config.behaviour_speeds)
        self.scenario = scenario
        self._truth = GroundTruth(config, scenario, self.method)
        self._step = 0
        self._collision = False
        self.agents = list(self.possible_agents)
        observations, infos, _ = self._sense()
        return observations, infos

    def send(self, agent: str, message: Message | Any | None) -> None:
        """Post ``agent``'s message for this step (None withdraws it); it reaches the other
        agents of its component, in their ``infos[...]["messages"]``, at once. The env never
        reads a message: a planner of one's own may send any value."""
        if self.scenario is None:
            raise EnvError("send before reset: call reset() first")
        if agent not in self._outbox:
            raise EnvError(f"send: {shown(agent)} is not an agent of this step")

        self._outbox[agent] = message
        for other in self._components[agent]:
            self._inboxes[other][:] = [
                self._outbox[a] for a in self._components[other]
                if a != other and self._outbox[a] is not None]

    def inbox(self, agent: str) -> list[Message]:
        """The messages the other agents of ``agent``'s component have sent for this step."""
        return list(self._inboxes[agent])

    @property
    def truth(self) -> GroundTruth:
        """The mission's ground truth, for measures and pictures (``epiplan.missions``); a
        planner never reads it, only its observations and messages."""
        return self._truth

    @property
    def time(self) -> float:
        """The mission time of the current step, in seconds."""
        return self._step * self.config.time_step

    @property
    def events(self) -> tuple[str, ...]:
        """What happened in the world at this step (the failures applied), in words."""
        return self._events

    @property
    def connected(self) -> bool:
        """Whether the communication graph (at the method's range) is connected this step."""
        return self._connected

    @property
    def complete(self) -> bool:
        """Whether the mission's goal is reached at this step (see the class docstring)."""
        return self._complete

    def step(self, actions: dict[str, Any]) -> tuple[
            dict[str, dict[str, np.ndarray]], dict[str, float], dict[str, bool],
            dict[str, bool], dict[str, dict[str, Any]]]:
        """Move every robot by its action for one time step, then sense."""
        if self.scenario is None:
            raise EnvError("step before reset: call reset() first")
        if not isinstance(actions, Mapping):
            raise EnvError(f"step: actions are a dict from agent to action, not "
                           f"{type(actions).__name__}")
        unknown = [agent for agent in actions if agent not in self.possible_agents]
        if unknown:
            raise EnvError(f"step: no agent {shown(unknown[0])} (agents: "
                           f"{', '.join(self.possible_agents)})")
        if not self.agents:
            return {}, {}, {}, {}, {}
        config = self.config
        before = self._truth.coverage
        self._collision = self._truth.move(
            [_command(actions.get(agent), agent) for agent in self.possible_agents])
        self._step += 1
        observations, infos, complete = self._sense()
        reward = self._truth.coverage - before
        truncated = not complete and self._step >= round(config.time_limit / config.time_step)
        agents = self.agents
        if complete or truncated:
            self.agents = []
        return (observations, dict.fromkeys(agents, reward), dict.fromkeys(agents, complete),
                dict.fromkeys(agents, truncated), infos)

    def render(self) -> None:
        """Nothing to render (only ``render_mode=None`` is supported)."""
        return None

    def close(self) -> None:
        """Nothing to release."""

    # -- the simulator -------------------------------------------------------------------------

    def _sense(self) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, dict[str, Any]],
                              bool]:
        """Failures due by now, scans, tasks done, coverage and the graph of this step."""
        config, truth = self.config, self._truth
        now = self.time
        events, scans, sensed = truth.sense(now)
        complete = truth.finished()
        graph = truth.graph()
        self._events = tuple(events)
        self._connected = is_connected(graph)
        self._complete = complete
        agents = self.possible_agents
        self._components = {}
        for component in connected_components(graph):
            members = [agents[j] for j in sorted(component)]
            for j in component:
                self._components[agents[j]] = members
        self._outbox: dict[str, Message | None] = dict.fromkeys(agents)
        self._inboxes: dict[str, list[Message]] = {agent: [] for agent in agents}
        observations, infos = {}, {}
        for i, agent in enumerate(agents):
            pose, scan = truth.poses[i], scans[i]
            neighbours = np.zeros(config.robots, dtype=np.int8)
            neighbours[[agents.index(a) for a in self._components[agent]]] = 1
            observations[agent] = {
                "pose": np.array([pose[0], pose[1], wrap_angle(pose[2])], dtype=np.float32),
                "lidar": np.clip(scan.distances, 0.0, config.lidar_range).astype(np.float32),
                "speed_cap": np.array([truth.caps[i]], dtype=np.float32),
                "neighbours": neighbours,
            }
            infos[agent] = {
                "observation": sensed[i],
                "messages": self._inboxes[agent], "time": now, "coverage": truth.coverage,
                "tasks_done": frozenset(truth.done), "collision": self._collision,
            }
        return observations, infos, complete


def _float32(*values: float) -> np.ndarray:
    return np.array(values, dtype=np.float32)


def _command(action: Any, agent: str) -> tuple[float, float]:
    """(v, omega) of ``agent``'s action: a ``Command``, a pair of real numbers, or nothing
    (stand still); anything else is refused with the agent named."""
    if action is None:
        return 0.0, 0.0
    if isinstance(action, Command):
        values = [action.linear_speed, action.turn_rate]
    elif isinstance(action, (str, bytes, Mapping)):
        raise EnvError(f"step: {agent}'s action is (v, omega), not {type(action).__name__} "
                       f"{shown(action)}")
    else:
        values = list(np.asarray(action, dtype=object).reshape(-1))
    if len(values) != 2 or not all(isinstance(v, (Real, np.floating, np.integer))
                                   and not isinstance(v, (bool, np.bool_)) for v in values):
        raise EnvError(f"step: {agent}'s action is (v, omega), two real numbers, not "
                       f"{shown(action)}")
    v, omega = float(values[0]), float(values[1])
    if not (np.isfinite(v) and np.isfinite(omega)):
        raise EnvError(f"step: {agent}'s action must be finite, not ({v}, {omega})")
    return v, omega
