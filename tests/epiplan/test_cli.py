"""The ``epiplan`` command line."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys

import pytest

import del_core
import epiplan
from epiplan.cli import main


def test_version_is_the_distribution_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    version = importlib.metadata.version("epiplan")
    assert capsys.readouterr().out == f"epiplan {version}\n"
    assert epiplan.__version__ == del_core.__version__ == version


def test_without_a_command_it_prints_help_and_fails(capsys):
    assert main([]) == 2
    assert "usage: epiplan" in capsys.readouterr().err


def test_a_reader_that_goes_away_ends_the_command_quietly():
    """``epiplan sweep | head -1``: the broken pipe ends the command with status 141 (as a
    shell reports SIGPIPE) and no traceback, even at the interpreter's last flush."""
    script = ("import sys\nimport epiplan.cli as cli\n"
              "def demo():\n    print('first', flush=True)\n    raise BrokenPipeError\n"
              "cli._demo = demo\nsys.exit(cli.main(['demo']))\n")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=120, check=False)
    assert result.returncode == 141 and result.stderr == ""
