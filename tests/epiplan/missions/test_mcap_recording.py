"""Recordings for Foxglove: an MCAP file read back with the mcap package's own reader, every
message valid against the JSON Schema its channel declares."""

from __future__ import annotations

import base64
import json
import sys
from collections import Counter

import jsonschema
import pytest
from mcap.reader import make_reader

from epiplan.cli import main
from epiplan.config import TeamConfig
from epiplan.errors import MissingExtraError
from epiplan.missions.foxglove import SCHEMAS
from epiplan.missions.recording import MissionRecorder
from epiplan.sim.scenarios import MapSettings, mission_scenario, save_scenario

SMALL = MapSettings(width=20.0, height=20.0, max_obstacles=6)
TOPICS = {"/obstacles": "foxglove.SceneUpdate", "/map": "foxglove.Grid",
          "/robots": "foxglove.SceneUpdate", "/paths": "foxglove.SceneUpdate",
          "/communication": "foxglove.SceneUpdate", "/tasks": "foxglove.SceneUpdate",
          "/events": "foxglove.Log",
          **{f"/A{i}/{what}": schema for i in (1, 2) for what, schema in (
              ("pose", "foxglove.PoseInFrame"), ("particles", "foxglove.SceneUpdate"),
              ("decisions", "epiplan.Decisions"))}}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    scenario = mission_scenario(2, 2, 1, (2.0, 1.0, 0.5), SMALL, window=(5.0, 15.0))
    path = tmp_path_factory.mktemp("record") / "mission.mcap"
    recorder = MissionRecorder(scenario, TeamConfig(time_limit=20.0), record=path)
    result = recorder.run("epistemic")
    with path.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        messages = [(channel.topic, schema.name, message.log_time, json.loads(message.data))
                    for schema, channel, message in reader.iter_messages()]
    return scenario, result, recorder, summary, messages


def test_the_channels_schemas_and_encodings(recorded):
    _, _, recorder, summary, _ = recorded
    channels = {c.topic: c for c in summary.channels.values()}
    assert {topic: summary.schemas[c.schema_id].name for topic, c in channels.items()} == TOPICS
    assert {c.message_encoding for c in channels.values()} == {"json"}
    assert {s.encoding for s in summary.schemas.values()} == {"jsonschema"}
    assert recorder.written[-1].name == "mission.mcap"


def test_counts_and_times_follow_the_mission(recorded):
    scenario, result, _, summary, messages = recorded
    counts = Counter(topic for topic, *_ in messages)
    assert counts["/A1/pose"] == counts["/robots"] == result.steps == 80
    assert counts["/obstacles"] == 1 and counts["/map"] == counts["/paths"] == 20
    stats = summary.statistics
    assert stats.message_count == len(messages)
    assert stats.message_end_time == round(result.mission_time * 1e9) == 20_000_000_000
    for topic in TOPICS:
        times = [stamp for name, _, stamp, _ in messages if name == topic]
        assert times == sorted(times), topic
    poses = [m for topic, _, stamp, m in messages if topic == "/A1/pose"]
    first = poses[0]["pose"]["position"]
    assert abs(first["x"] - scenario.starts[0][0]) < 0.6 and poses[-1]["timestamp"] == {
        "sec": 20, "nsec": 0}


def test_every_message_is_valid_against_its_declared_schema(recorded):
    *_, messages = recorded
    validators = {name: jsonschema.Draft202012Validator(schema)
                  for name, schema in SCHEMAS.items()}
    for schema in SCHEMAS.values():
        jsonschema.Draft202012Validator.check_schema(schema)
    for topic, schema, _, message in messages:
        errors = list(validators[schema].iter_errors(message))
        assert not errors, (topic, errors[0].message)


def test_the_messages_say_what_happened(recorded):
    scenario, _, _, _, messages = recorded
    grid = next(m for topic, _, _, m in messages if topic == "/map")
    data = base64.b64decode(grid["data"])
    rows = len(data) // grid["row_stride"]
    assert (rows, grid["column_count"]) == (40, 40) and grid["cell_stride"] == 4
    failure = scenario.failures[0]
    logs = [m for topic, _, _, m in messages if topic == "/events"]
    assert any(log["level"] == 3 and f"A{failure.robot} fails" in log["message"]
               for log in logs)
    particles = [m for topic, _, _, m in messages if topic == "/A1/particles"][-1]
    assert len(particles["entities"][0]["spheres"]) == 2 * 3  # robots x behaviours
    decisions = [m for topic, _, _, m in messages if topic == "/A2/decisions"][-1]
    assert decisions["robot"] == 2 and decisions["model_worlds"] >= 1


def test_simulate_records_from_the_command_line(tmp_path, capsys):
    scenario = tmp_path / "small.json"
    save_scenario(mission_scenario(2, 2, 0, (2.0, 1.0, 0.5), SMALL), scenario)
    config = tmp_path / "short.toml"
    config.write_text("time_limit = 5.0\n")
    path = tmp_path / "out.mcap"
    assert main(["simulate", "--scenario", str(scenario), "--config", str(config), "--record",
                 str(path), "--no-plots"]) == 0
    assert f"wrote {path}" in capsys.readouterr().out
    with path.open("rb") as stream:
        assert make_reader(stream).get_summary().statistics.message_count > 100


def test_mcap_missing_names_the_record_extra_and_writes_nothing(monkeypatch, tmp_path,
                                                                  capsys):
    monkeypatch.setitem(sys.modules, "mcap", None)
    scenario = mission_scenario(2, 2, 0, (2.0, 1.0, 0.5), SMALL)
    with pytest.raises(MissingExtraError, match=r"pip install 'epiplan\[record\]'"):
        MissionRecorder(scenario, TeamConfig(), record=tmp_path / "x.mcap")
    out = tmp_path / "out"
    assert main(["simulate", "--record", str(tmp_path / "x.mcap"), "--out", str(out)]) == 2
    assert "epiplan[record]" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "x.mcap").exists()
