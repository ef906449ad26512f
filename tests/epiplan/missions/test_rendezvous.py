"""Rendezvous as planned, on small maps: the team parts, its anchor particles meet, and the
meeting reunites it with everyone there; without failures no advance happens that no failure
explains (``epiplan.missions.measures``)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from epiplan.config import TeamConfig
from epiplan.missions import run_mission
from epiplan.sim.scenarios import MapSettings, mission_scenario

SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)
# A 5 m range and a 10 s threshold make a 20 m map big enough to part and meet in.
CONFIG = TeamConfig(time_limit=300.0, rendezvous_threshold=10.0, communication_range=5.0)


def small_mission(seed: int) -> dict:
    scenario = mission_scenario(seed, 2, 0, settings=SMALL, window=(2.0, 12.0))
    return run_mission(CONFIG, scenario, "epistemic").to_dict()


def test_a_planned_meeting_reunites_the_team_with_everyone_there():
    """Map 1: the robots part, their anchor particles meet, both robots are within 2.5 m of
    their own anchor particle in the grace period and the team reunites there: no advance, no
    late reunion."""
    result = small_mission(1)
    assert result["complete"] and result["separations"] >= 1 and result["time_apart"] > 0.2
    assert result["meetings"] >= 1
    assert result["meetings_attended"] == result["meetings"]
    assert result["advances"] == 0 and result["reunions_late"] == 0


@settings(max_examples=3, deadline=None)
@given(st.integers(0, 10_000))
def test_missions_without_failures_have_no_advance_no_failure_explains(seed):
    """Whatever the small map, a mission without failures never moves its anchor for a robot
    judged absent that had not failed."""
    result = small_mission(seed)
    assert result["advances_unfailed"] == 0
