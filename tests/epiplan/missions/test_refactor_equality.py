"""Missions are a function of (configuration, scenario, method, seed): the fixture holds what
`epiplan simulate --json` printed (less ``wall_seconds``) for seeds 0-5, every method, 0 and 2
failures, with a 50 s time limit, recorded before the planner and the simulator were put behind
one contract, and again when the rendezvous measures were added (the other fields unchanged).
Any change to what a mission does shows here, field by field; a change meant to alter missions
re-records the fixture and says why."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from epiplan.config import TeamConfig
from epiplan.missions import run_mission
from epiplan.sim.scenarios import mission_scenario

FIXTURE = Path(__file__).parent / "fixtures" / "simulate_50s.jsonl"
CONFIG = TeamConfig(time_limit=50.0)
ROWS = [json.loads(line) for line in FIXTURE.read_text().splitlines()]
CASES = [pytest.param(row, id=f"{row['method']}-seed{row['seed']}-{row['failures']}f",
                      marks=[pytest.mark.slow] if row["failures"] or row["seed"] > 1 else [])
         for row in ROWS]
"""Seeds 0 and 1 without failures, every method, in every run of the suite; the rest (seeds
2-5, and two failures) behind the ``slow`` marker."""


@pytest.mark.parametrize("row", CASES)
def test_a_mission_measures_what_it_measured_before(row):
    scenario = mission_scenario(row["seed"], CONFIG.robots, row["failures"],
                                CONFIG.behaviour_speeds)
    measured = run_mission(CONFIG, scenario, row["method"], scenario.seed).to_dict()
    expected = {key: value for key, value in row.items() if key != "wall_seconds"}
    assert {key: measured[key] for key in expected} == expected
