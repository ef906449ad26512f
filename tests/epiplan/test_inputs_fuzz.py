"""A mutation fuzz of the configuration and scenario readers, in-process: a valid file's bytes
flipped, cut, repeated or spliced, and its JSON values replaced by other JSON values; every
outcome is a value or an ``EpiplanError`` (0 tracebacks), and no case hangs (each reads one
small file)."""

from __future__ import annotations

import contextlib
import json

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from epiplan.config import TeamConfig
from epiplan.errors import EpiplanError
from epiplan.sim.feasibility import check_scenario
from epiplan.sim.scenarios import MapSettings, load_scenario, mission_scenario, scenario_to_dict
from epiplan.sim.settings import load_settings

CONFIG_TOML = b"""time_limit = 120.0
rendezvous_threshold = 30.0
behaviour_speeds = [2.0, 1.0, 0.5]
meeting_grace = 8.0
[map]
width = 14.0
height = 14.0
max_obstacles = 2
start_center = [7.0, 7.0]
"""
SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)
SCENARIO = scenario_to_dict(mission_scenario(0, 2, 1, settings=SMALL, window=(2.0, 12.0)))

_JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
                     lambda inner: st.lists(inner, max_size=4)
                     | st.dictionaries(st.text(max_size=8), inner, max_size=4), max_leaves=12)


@st.composite
def mutated_bytes(draw, original: bytes) -> bytes:
    """``original`` with a few byte-level edits: a flip, a cut, a repeat or a splice."""
    data = bytearray(original)
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, max(len(data) - 1, 0)))
        edit = draw(st.sampled_from(["flip", "cut", "repeat", "insert", "truncate"]))
        if edit == "flip" and data:
            data[at] = draw(st.integers(0, 255))
        elif edit == "cut":
            del data[at:at + draw(st.integers(1, 16))]
        elif edit == "repeat":
            data[at:at] = data[at:at + draw(st.integers(1, 32))] * draw(st.integers(1, 50))
        elif edit == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=16))
        else:
            del data[at:]
    return bytes(data)


@st.composite
def mutated_scenario(draw) -> bytes:
    """The scenario's JSON with some of its values (or keys) replaced by arbitrary JSON."""
    data = json.loads(json.dumps(SCENARIO))
    for _ in range(draw(st.integers(1, 3))):
        key = draw(st.sampled_from([*sorted(data), "extra"]))
        data[key] = draw(_JSON)
    return json.dumps(data).encode()


def _only_epiplan_errors(call) -> None:
    with contextlib.suppress(EpiplanError):
        call()


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(text=mutated_bytes(CONFIG_TOML))
def test_a_mutated_configuration_is_read_or_refused_with_an_epiplan_error(tmp_path, text):
    path = tmp_path / "team.toml"
    path.write_bytes(text)
    _only_epiplan_errors(lambda: load_settings(path))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(text=st.one_of(mutated_bytes(json.dumps(SCENARIO).encode()), mutated_scenario()))
def test_a_mutated_scenario_is_read_or_refused_with_an_epiplan_error(tmp_path, text):
    path = tmp_path / "scenario.json"
    path.write_bytes(text)

    def read_and_check() -> None:
        check_scenario(load_scenario(path), TeamConfig())

    _only_epiplan_errors(read_and_check)
