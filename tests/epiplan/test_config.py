"""meeting_grace's range (0 to 10 s): refused out of it, by TeamConfig and by a configuration
file on ``epiplan simulate``'s command line (the fast refusal path: no mission runs)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from epiplan.config import ConfigError, TeamConfig, load_config

BAD = [11, 10.5, -1, -0.25, True, "x"]


@pytest.mark.parametrize("value", BAD)
def test_meeting_grace_out_of_range_is_refused_naming_the_key_and_range(value):
    with pytest.raises(ConfigError, match=r"meeting_grace: a number from 0 to 10 s, not "):
        TeamConfig(meeting_grace=value)


@pytest.mark.parametrize("value", [0, 0.0, 8.0, 10, 10.0])
def test_meeting_grace_in_range_is_accepted(value):
    assert TeamConfig(meeting_grace=value).meeting_grace == value


@pytest.mark.parametrize(("text", "suffix"), [("meeting_grace = 11", ".toml"),
                                                ("meeting_grace = -1", ".toml"),
                                                ("meeting_grace = true", ".toml"),
                                                ('meeting_grace = "x"', ".toml"),
                                                (json.dumps({"meeting_grace": 11}), ".json")])
def test_a_file_with_meeting_grace_out_of_range_names_the_file_and_key(tmp_path, text, suffix):
    path = tmp_path / f"team{suffix}"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    message = str(caught.value)
    assert str(path) in message and "meeting_grace" in message and "0 to 10" in message


@pytest.mark.parametrize("value", ["11", "-1", "true", '"x"'])
def test_simulate_refuses_meeting_grace_out_of_range_with_status_2(tmp_path, value):
    path = tmp_path / "team.toml"
    path.write_text(f"meeting_grace = {value}\n", encoding="utf-8")
    result = subprocess.run(
        [sys.executable, "-m", "epiplan", "simulate", "--config", str(path), "--no-plots",
         "--out", str(tmp_path / "out")],
        capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 2, result.stderr
    assert "meeting_grace" in result.stderr and "0 to 10" in result.stderr
    assert result.stdout == ""
    assert not (tmp_path / "out").exists()  # refused before anything ran or was written
