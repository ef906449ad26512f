"""The ``epiplan`` command line."""

from __future__ import annotations

import importlib.metadata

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
