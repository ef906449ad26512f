"""Missions above the simulator and the planner, the one place that sees both:
:func:`run_mission` (the env driven by one planner per robot, measured), recordings and
pictures of a mission, and the paper's experiment with its extensions: sweeps of missions over
maps, methods, failure scenarios, team sizes and communication ranges
(:mod:`~epiplan.missions.grid`), run locally or on a Dask cluster
(:mod:`~epiplan.missions.runner`), and their summary and figures
(:mod:`~epiplan.missions.report`). ``epiplan simulate`` and ``epiplan sweep`` are the command
lines. Needs the ``planner`` extra.
"""

from epiplan.missions.mission import MissionResult, StepRecord, run_mission

__all__ = ["MissionResult", "StepRecord", "run_mission"]
