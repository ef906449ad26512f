"""del-check on every file of the malformed-model corpus: exit 2, the corpus's message, no
output and nothing written."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from del_core.cli import main

MODELS = Path(__file__).resolve().parents[1] / "models"
BAD_MODELS = MODELS / "bad_models"
BAD_EVENTS = MODELS / "bad_event_models"
GOOD_START = Path(__file__).resolve().parents[3] / "examples" / "sally_start.json"


def corpus(folder: Path) -> list[tuple[str, str]]:
    expected = json.loads((folder / "expected.json").read_text())
    # A message may end in "{error}": the parser's own message, checked in the parser's tests.
    return sorted((name, entry["message"].split("{error}")[0]) for name, entry in expected.items())


@pytest.mark.parametrize(("name", "message"), corpus(BAD_MODELS))
def test_bad_model_file(name, message, tmp_path, capsys):
    model = tmp_path / name
    shutil.copy(BAD_MODELS / name, model)
    saved = tmp_path / "out.json"
    status = main([str(model), "true", "--save-model", str(saved)])
    captured = capsys.readouterr()
    assert status == 2 and captured.out == ""
    assert captured.err.startswith(f"del-check: {model}: ")
    assert message in captured.err
    assert "Traceback" not in captured.err
    assert not saved.exists()


@pytest.mark.parametrize(("name", "message"), corpus(BAD_EVENTS))
def test_bad_event_model_file(name, message, tmp_path, capsys):
    events = tmp_path / name
    shutil.copy(BAD_EVENTS / name, events)
    status = main([str(GOOD_START), "--update", str(events), "true"])
    captured = capsys.readouterr()
    assert status == 2 and captured.out == ""
    assert message in captured.err and str(events) in captured.err
