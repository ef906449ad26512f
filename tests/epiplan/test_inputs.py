"""Hostile configuration and scenario files: one line naming the file, exit status 2, no
traceback and no hang, for ``simulate`` (``epiplan.inputs``)."""

from __future__ import annotations

import os
import sys

import pytest

from epiplan.cli import main
from epiplan.config import ConfigError
from epiplan.inputs import read_table


def _fifo(tmp_path):
    if not hasattr(os, "mkfifo"):
        pytest.skip("no named pipes on this system")
    path = tmp_path / "pipe.toml"
    os.mkfifo(path)
    return path


CASES = {
    "a 5,000-digit integer (JSON)": ("team.json", '{"robots": ' + "9" * 5000 + "}",
                                     "not valid JSON"),
    "a 5,000-digit integer (TOML)": ("team.toml", "robots = " + "9" * 5000 + "\n",
                                     "not valid TOML"),
    "100,000 nested brackets (JSON)": ("team.json", "[" * 100_000, "not valid JSON"),
    "100,000 nested brackets (TOML)": ("team.toml", "x = " + "[" * 100_000, "not valid TOML"),
    "invalid UTF-8": ("team.toml", b"robots = \xff\n", "not UTF-8 text"),
    "a JSON list": ("team.json", "[1]", "must be a table of keys"),
}


@pytest.mark.parametrize(("case", "option"), [
    (case, option) for case in sorted(CASES) for option in ("--config", "--scenario")
    if option == "--config" or CASES[case][0].endswith(".json")])  # a scenario file is JSON
def test_a_malformed_file_is_one_line_naming_it(tmp_path, capsys, case, option):
    name, text, message = CASES[case]
    path = tmp_path / name
    (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
    assert main(["simulate", option, str(path), "--json", "--no-plots"]) == 2
    error = capsys.readouterr().err
    assert error.startswith(f"epiplan simulate: {path}: ") and error.count("\n") == 1
    expected = "the scenario must be a JSON object" if (
        option == "--scenario" and case == "a JSON list") else message
    assert expected in error and len(error) < 400


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/null"])
def test_a_device_is_refused_at_once(device, capsys):
    if not os.path.exists(device) or sys.platform == "win32":
        pytest.skip(f"no {device} here")
    assert main(["simulate", "--config", device, "--json", "--no-plots"]) == 2
    assert "it is a character device, not a file or a pipe" in capsys.readouterr().err


def test_a_named_pipe_nobody_writes_to_is_refused_without_waiting(tmp_path, capsys):
    pipe = _fifo(tmp_path)
    assert main(["simulate", "--config", str(pipe), "--json", "--no-plots"]) == 2
    assert "it is a pipe and nothing writes to it" in capsys.readouterr().err


def test_a_file_over_the_limit_is_refused_naming_the_limit(tmp_path):
    path = tmp_path / "team.json"
    path.write_text('{"robots": 2}' + " " * 2000)
    with pytest.raises(ConfigError, match=r"more than the input size limit of 1(\.0)? KiB"):
        read_table(path, ConfigError, limit=1024)


def test_max_input_size_bounds_what_simulate_reads_and_says_how_to_raise_it(tmp_path, capsys):
    path = tmp_path / "team.toml"
    path.write_text("robots = 2\n" + "# padding\n" * 200)
    assert main(["simulate", "--config", str(path), "--max-input-size", "1K", "--json",
                 "--no-plots"]) == 2
    error = capsys.readouterr().err
    assert "more than the input size limit of 1 KiB (--max-input-size raises it)" in error
    with pytest.raises(SystemExit):
        main(["simulate", "--max-input-size", "lots"])
    assert "a size in bytes such as 64M, not 'lots'" in capsys.readouterr().err


@pytest.mark.parametrize(("text", "message"), [
    ('{"robots": 100000000000000000000}', "robots: at most 64 (epiplan.config.LIMITS)"),
    ('{"lidar_beams": 1000000000}', "lidar_beams: at most 4096"),
    ('{"lidar_range": 1e300}', "lidar_range: at most 1000"),
    ('{"map_resolution": 1e-6}', "map_resolution: from 0.05 to 5 m, not 1e-06"),
    ('{"map_resolution": 1000}', "map_resolution: from 0.05 to 5 m, not 1000"),
    ('{"time_step": 2000}', "time_step: at most time_limit (1200 s), not 2000"),
    ('{"time_step": 1e-9}', "time_limit / time_step is at most 1,000,000 steps"),
    ('{"robot": 2}', "unknown key 'robot' (did you mean 'robots'?)"),
    ('{"' + "k" * 1_000_000 + '": 1}', "unknown key 'kkkkkkkkk"),
    ('{"stagnation_window": "' + "x" * 1_000_000 + '"}', "a whole number >= 1, not 'xxxx"),
    ('{"map": {"width": 1e7}}', "map: MapSettings.width: a positive number of metres, at most"),
    ('{"map": {"start_center": [1000, 1000]}}', "MapSettings.start_center: inside the 50 x 50"),
    ('{"map": {"max_tasks": 100000}}', "MapSettings.max_tasks: at most 10,000"),
    ('{"map": {"tasks": 3}}',
     "map: unknown key 'tasks' (did you mean 'min_tasks' or 'max_tasks'?)"),
])
def test_values_beyond_a_missions_bounds_are_refused_in_one_short_line(tmp_path, capsys, text,
                                                                      message):
    path = tmp_path / "team.json"
    path.write_text(text)
    assert main(["simulate", "--config", str(path), "--json", "--no-plots"]) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1 and len(error) < 300


@pytest.mark.parametrize(("change", "message"), [
    ({"width": 1e6, "height": 1e6}, "width: a positive number of metres, at most 1000"),
    ({"tasks": [[1.0, 1.0]] * 10_001}, "tasks: at most 10,000 (MAX_ITEMS), not 10,001"),
    ({"circles": [[1.0, 1.0, 0.1]] * 10_001}, "circles: at most 10,000"),
])
def test_a_scenario_beyond_the_bounds_is_refused(tmp_path, capsys, change, message):
    import json

    data = {"starts": [[2.0, 2.0, 0.0], [3.0, 2.0, 0.0]], **change}
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(data))
    assert main(["simulate", "--scenario", str(path), "--json", "--no-plots"]) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1
