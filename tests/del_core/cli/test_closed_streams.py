"""del-check run with standard input or output closed (``<&-``, ``>&-``: Python then has no
``sys.stdin`` / ``sys.stdout``): a message and exit status 2, never an AttributeError
traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from del_core.cli import main
from del_core.errors import ModelError
from del_core.io import load_model

MUDDY = str(Path(__file__).resolve().parents[3] / "examples" / "muddy3.json")


def test_reading_a_closed_standard_input(monkeypatch):
    monkeypatch.setattr("sys.stdin", None)
    with pytest.raises(ModelError, match=r"<stdin>: cannot read the file: standard input is "
                                         "closed"):
        load_model("-")


def test_del_check_with_standard_input_closed(monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", None)
    assert main(["-", "p"]) == 2
    assert "<stdin>: cannot read the file: standard input is closed" in capsys.readouterr().err


@pytest.mark.parametrize("extra", [[], ["--save-model", "-"], ["--json"]])
def test_del_check_with_standard_output_closed(monkeypatch, capsys, extra):
    monkeypatch.setattr("sys.stdout", None)
    assert main([MUDDY, "m0", *extra]) == 2
    assert "standard output is closed" in capsys.readouterr().err
