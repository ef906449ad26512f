"""Whether a scenario can run with a configuration: checked when the scenario is read, so a
mission that could only fail later (a team that starts out of range, a failure no particle
can follow) is refused before its first step, with the item named."""

from __future__ import annotations

from epiplan.config import WorldConfig
from epiplan.geometry.communication import communication_graph, is_connected
from epiplan.sim.scenarios import MissionScenario, ScenarioError

__all__ = ["check_scenario"]


def check_scenario(scenario: MissionScenario, config: WorldConfig,
                   where: str = "scenario") -> None:
    """Refuse a scenario that cannot run with ``config``, naming the item: a number of starts
    other than ``config.robots``, a team not connected at the communication range at the start
    (the planners' first contact), or a failure's speed cap below the slowest behaviour (no
    particle would be left for the robot to track)."""
    if len(scenario.starts) != config.robots:
        raise ScenarioError(f"{where}: starts: {len(scenario.starts)} robots, the "
                            f"configuration {config.robots}")
    graph = communication_graph(scenario.starts[:, :2], config.communication_range)
    if not is_connected(graph):
        raise ScenarioError(f"{where}: starts: the team must start connected at the "
                            f"communication range ({config.communication_range:g} m)")
    slowest = min(config.behaviour_speeds)
    for index, failure in enumerate(scenario.failures):
        if failure.speed_cap < slowest:
            raise ScenarioError(
                f"{where}: failures[{index}]: speed_cap: at least the slowest behaviour "
                f"({slowest:g} m/s), not {failure.speed_cap:g}")
