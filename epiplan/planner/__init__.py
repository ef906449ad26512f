"""The paper's planner: one :class:`RobotPlanner` per robot, built from a :class:`TeamConfig`,
joining the epistemic layer (what each robot knows) and the geometry (particles, frontiers, the
GAP, the potential field, tracking). Simulator-independent: observations in, commands and
messages out (:mod:`epiplan.contract`).
"""

from epiplan.config import METHODS, ConfigError, TeamConfig, load_config
from epiplan.contract import Command, Message, Observation, SeenTask
from epiplan.planner.particles import ParticleCache
from epiplan.planner.robot import RobotPlanner

__all__ = ["METHODS", "Command", "ConfigError", "Message", "Observation", "ParticleCache",
           "RobotPlanner", "SeenTask", "TeamConfig", "load_config"]
