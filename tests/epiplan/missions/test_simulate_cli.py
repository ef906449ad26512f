"""The team configuration and scenario files, and ``epiplan simulate`` end to end."""

from __future__ import annotations

import json

import pytest

from del_core.cli import main as del_check
from epiplan.cli import main
from epiplan.config import ConfigError, TeamConfig, load_config
from epiplan.sim.scenarios import (
    MapSettings,
    ScenarioError,
    load_scenario,
    mission_scenario,
    save_scenario,
    scenario_to_dict,
)

SMALL = MapSettings(width=20.0, height=20.0, min_obstacles=2, max_obstacles=3, min_tasks=1,
                    max_tasks=2, max_obstacle_size=2.0, start_margin=3.0)
FIELDS = {"mission_time", "complete", "coverage", "tasks_total", "tasks_done", "collisions",
          "consensus_violations", "rendezvous", "steps", "wall_seconds"}


@pytest.fixture
def small_scenario(tmp_path):
    path = tmp_path / "small.json"
    save_scenario(mission_scenario(0, 2, 1, settings=SMALL, window=(2.0, 12.0)), path)
    return path


def test_a_configuration_file_in_toml_or_json(tmp_path):
    (tmp_path / "team.toml").write_text("robots = 3\nbehaviour_speeds = [2, 1]\n")
    (tmp_path / "team.json").write_text('{"communication_range": 15}')
    assert load_config(tmp_path / "team.toml").behaviour_speeds == (2.0, 1.0)
    assert load_config(tmp_path / "team.json").communication_range == 15.0
    assert TeamConfig().to_dict()["behaviour_speeds"] == [2.0, 1.0, 0.5]


@pytest.mark.parametrize(("text", "message"), [
    ('{"robot": 2}', "unknown key 'robot'"),
    ('{"robots": 0}', "robots: a whole number >= 1, not 0"),
    ('{"behaviour_speeds": [1, 2]}', "fastest (most likely) first"),
    ('{"gap_reading": "other"}', "gap_reading: 'paper' or 'behaviour'"),
    ('{"lidar_range": "far"}', "lidar_range: a finite number > 0"),
    ("[1]", "must be a table of keys"),
    ("{", "not valid JSON"),
])
def test_a_bad_configuration_is_named_with_its_file(tmp_path, text, message):
    path = tmp_path / "team.json"
    path.write_text(text)
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    assert str(path) in str(caught.value) and message in str(caught.value)


def test_a_scenario_file_round_trips(small_scenario):
    scenario = load_scenario(small_scenario)
    again = mission_scenario(0, 2, 1, settings=SMALL, window=(2.0, 12.0))
    assert scenario_to_dict(scenario) == json.loads(json.dumps(scenario_to_dict(again)))


def test_the_failure_schedule_depends_on_seed_robots_and_failures_only():
    first = mission_scenario(5, 2, 2)
    assert first.failures == mission_scenario(5, 2, 2).failures
    assert sorted(f.robot for f in first.failures) == [1, 2]
    assert all(10.0 <= f.time <= 150.0 and f.speed_cap in (1.0, 0.5) for f in first.failures)


@pytest.mark.parametrize(("change", "message"), [
    ({"starts": [[1, 2]]}, "starts: expected an array of N x 3"),
    ({"failures": [{"time": 1, "robot": 3, "speed_cap": 1}]}, "failures[0]: robot: 1 to 2"),
    ({"colour": 1}, "unknown key 'colour'"),
    ({"circles": [[1, 1, -1]]}, "radius must be positive"),
    ({"tasks": [[-1.0, 5.0]]}, "tasks[0]: [-1.0, 5.0] is outside the map or inside an obstacle"),
    ({"starts": [["1", "2", "0"], ["3", "2", "0"]]}, "starts: expected numbers"),
    ({"tasks": [[True, 5.0]]}, "tasks: expected numbers"),
    ({"tasks": [[5.0, 50.0]]}, "tasks[0]: [5.0, 50.0] is outside the map"),
    ({"circles": [[5, 5, 2]], "tasks": [[1, 1], [5.5, 5]]}, "tasks[1]: [5.5, 5.0] is outside"),
])
def test_a_bad_scenario_is_named_with_its_file_and_key(small_scenario, change, message):
    data = json.loads(small_scenario.read_text())
    data.update(change)
    small_scenario.write_text(json.dumps(data))
    with pytest.raises(ScenarioError) as caught:
        load_scenario(small_scenario)
    assert str(small_scenario) in str(caught.value) and message in str(caught.value)


def test_simulate_json_prints_the_metrics(small_scenario, capsys):
    assert main(["simulate", "--scenario", str(small_scenario), "--json", "--no-plots"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) >= FIELDS and result["complete"] and result["failures"] == 1


def test_simulate_writes_pictures_trace_and_models(small_scenario, tmp_path, capsys):
    out, models, trace = tmp_path / "out", tmp_path / "models", tmp_path / "trace.jsonl"
    assert main(["simulate", "--scenario", str(small_scenario), "--out", str(out),
                 "--trace", str(trace), "--dump-models", str(models)]) == 0
    printed = capsys.readouterr().out
    assert "complete at" in printed and "wrote" in printed
    assert {p.name for p in out.iterdir()} >= {"snapshots.png", "coverage.png", "scenario.json"}
    lines = trace.read_text().splitlines()
    assert {"time", "poses", "particles", "anchors", "events"} <= set(json.loads(lines[0]))
    index = (models / "index.tsv").read_text().splitlines()
    assert any("separation" in line for line in index)
    first = models / index[1].split("\t")[0]
    assert del_check([str(first), "K_A1 anchor(A1, p11_1, p12_1)"]) == 0
    assert capsys.readouterr().out == "true\n"


@pytest.mark.parametrize(("arguments", "message"), [
    (["simulate", "--scenario", "/nonexistent.json"], "/nonexistent.json: cannot read the file"),
    (["simulate", "--config", "/nonexistent.toml"], "/nonexistent.toml: cannot read the file"),
    (["simulate", "--robots", "0"], "must be >= 1"),
    (["simulate", "--method", "magic"], "invalid choice"),
])
def test_bad_input_is_one_line_and_exit_status_2(arguments, message, capsys):
    try:
        status = main(arguments)
    except SystemExit as exit_:  # argparse's own usage errors
        status = exit_.code
    error = capsys.readouterr().err
    assert status == 2
    assert message in error and "Traceback" not in error and error.count("\n") == 1


@pytest.mark.parametrize(("change", "message"), [
    ({"starts": [[2, 2, 0], [18, 18, 0]]}, "starts: the team must start connected at the "
                                           "communication range (10 m)"),
    ({"failures": [{"time": 1, "robot": 1, "speed_cap": 0.2}]},
     "failures[0]: speed_cap: at least the slowest behaviour (0.5 m/s), not 0.2"),
    ({"failures": [{"time": 0, "robot": 2, "speed_cap": 0}]},
     "failures[0]: speed_cap: at least the slowest behaviour (0.5 m/s), not 0"),
])
def test_simulate_refuses_a_scenario_the_team_cannot_run_before_any_step(small_scenario, change,
                                                                       message, capsys):
    """Checked against the configuration when the scenario is read: exit 2, one line naming
    the file and the item, no traceback and no mission started."""
    data = json.loads(small_scenario.read_text())
    data.update(change)
    small_scenario.write_text(json.dumps(data))
    assert main(["simulate", "--scenario", str(small_scenario), "--json", "--no-plots"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert f"{small_scenario}: {message}" in captured.err and "Traceback" not in captured.err


def test_a_mission_that_fails_leaves_a_previous_trace_and_index_intact(small_scenario, tmp_path,
                                                                      monkeypatch, capsys):
    """The trace and the models' index are written whole or not at all: when the mission
    stops with an error, the good files of an earlier run are still there, unchanged, and no
    temporary file is left beside them."""
    from epiplan.missions import recording

    trace, models = tmp_path / "trace.jsonl", tmp_path / "models"
    arguments = ["simulate", "--scenario", str(small_scenario), "--json", "--no-plots",
                 "--trace", str(trace), "--dump-models", str(models)]
    assert main(arguments) == 0
    before = trace.read_text(), (models / "index.tsv").read_text()

    def failing(*_args, **_kwargs):
        raise recording.EpiplanError("the mission stopped")

    monkeypatch.setattr(recording, "run_mission", failing)
    capsys.readouterr()
    assert main(arguments) == 2
    assert "the mission stopped" in capsys.readouterr().err
    assert (trace.read_text(), (models / "index.tsv").read_text()) == before
    assert not [p for p in tmp_path.rglob(".*") if p.is_file()]


def test_a_trace_onto_a_device_is_refused_and_a_link_is_followed(small_scenario, tmp_path,
                                                                 capsys):
    import os

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full here")
    assert main(["simulate", "--scenario", str(small_scenario), "--json", "--no-plots",
                 "--trace", "/dev/full"]) == 2
    assert "/dev/full: cannot write the file: it is a character device, not a regular file" in (
        capsys.readouterr().err)
    real = tmp_path / "real.jsonl"
    real.write_text("old\n")
    link = tmp_path / "link.jsonl"
    link.symlink_to(real)
    assert main(["simulate", "--scenario", str(small_scenario), "--json", "--no-plots",
                 "--trace", str(link)]) == 0
    assert link.is_symlink() and real.read_text().startswith('{"time"')


def test_the_scenario_file_written_follows_a_link_and_refuses_a_device(small_scenario, tmp_path,
                                                                       capsys):
    import os

    out = tmp_path / "out"
    out.mkdir()
    real = tmp_path / "kept.json"
    real.write_text("{}")
    (out / "scenario.json").symlink_to(real)
    assert main(["simulate", "--scenario", str(small_scenario), "--json", "--out",
                 str(out)]) == 0
    assert (out / "scenario.json").is_symlink() and '"starts"' in real.read_text()
    if os.path.exists("/dev/full"):
        (out / "scenario.json").unlink()
        (out / "scenario.json").symlink_to("/dev/full")
        capsys.readouterr()
        assert main(["simulate", "--scenario", str(small_scenario), "--json", "--out",
                     str(out)]) == 2
        assert "scenario.json: cannot write the file: it is a character device" in (
            capsys.readouterr().err)
