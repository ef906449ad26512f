"""epiplan: epistemic prediction and planning with implicit coordination for multi-robot teams.

``epiplan.run_mission`` is :func:`epiplan.missions.run_mission`, imported when first asked
for (it needs the ``planner`` extra).
"""

from typing import Any

__version__ = "0.1.0"
__all__ = ["__version__", "run_mission"]


def __getattr__(name: str) -> Any:
    """``run_mission`` on first use, so that ``import epiplan`` stays light."""
    if name == "run_mission":
        from epiplan.missions import run_mission

        return run_mission
    raise AttributeError(f"module 'epiplan' has no attribute {name!r}")
