"""The planner inside IR-SIM, a simulator we did not write: ``epiplan simulate --simulator
irsim`` runs a scenario with IR-SIM doing the world, the lidar and the motion, and the planners
doing everything else through the contract (``epiplan.contract``).

Needs the ``irsim`` extra (``pip install 'epiplan[irsim]'``); ``import epiplan`` does not
import this package.
"""

from epiplan.irsim_bridge.mission import IrsimTeam, load_irsim, run_irsim_mission
from epiplan.irsim_bridge.world import irsim_world, reachable_target

__all__ = ["IrsimTeam", "irsim_world", "load_irsim", "reachable_target", "run_irsim_mission"]
