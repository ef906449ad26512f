"""The mission's progress bar: coverage toward the goal with the mission time, on a terminal
only (a log or a pipe gets nothing)."""

from __future__ import annotations

import io

from epiplan.config import TeamConfig
from epiplan.missions import run_mission
from epiplan.sim.scenarios import MapSettings, mission_scenario

SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def _stderr_of_a_mission(monkeypatch, stream: io.StringIO) -> str:
    monkeypatch.setattr("sys.stderr", stream)
    run_mission(TeamConfig(time_limit=20.0), mission_scenario(1, 2, 0, settings=SMALL),
                "epistemic", progress=True)
    return stream.getvalue()


def test_on_a_terminal_the_bar_shows_coverage_toward_the_goal_and_mission_time(monkeypatch):
    shown = _stderr_of_a_mission(monkeypatch, _Terminal()).replace("\r", "\n")
    lines = [line for line in shown.split("\n") if "of the coverage goal" in line]
    assert lines and "mission time " in lines[-1] and "coverage " in lines[-1]


def test_without_a_terminal_there_is_no_bar(monkeypatch):
    assert _stderr_of_a_mission(monkeypatch, io.StringIO()) == ""
