"""Missions above the simulator and the planner, the one place that sees both:
:func:`run_mission` (the env driven by one planner per robot, measured), recordings and
pictures of a mission, and the paper's experiment with its extensions: sweeps of missions over
maps, methods, failure scenarios, team sizes and communication ranges
(:mod:`~epiplan.missions.grid`), run locally or on a Dask cluster
(:mod:`~epiplan.missions.runner`), and their summary and figures
(:mod:`~epiplan.missions.report`). ``epiplan simulate`` and ``epiplan sweep`` are the command
lines. Needs the ``planner`` extra.

The names below are imported when first asked for, so that a driver of another simulator
(``epiplan.irsim_bridge``) can use ``epiplan.missions.records`` and ``measures`` without the
builtin simulator.
"""

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from epiplan.missions.mission import MissionResult, StepRecord, run_mission

__all__ = ["MissionResult", "StepRecord", "run_mission"]


def __getattr__(name: str) -> Any:
    """``run_mission``, ``MissionResult`` and ``StepRecord`` on first use."""
    if name in __all__:
        from epiplan.missions import mission

        return getattr(mission, name)
    raise AttributeError(f"module 'epiplan.missions' has no attribute {name!r}")
