"""``del-check --save-model`` writes a model file that answers formulas as the command did: the
event models of MODEL's ``event_models`` entry and of ``--events`` are saved with the model
(a copy used to lose them, so ``[E:e]φ`` no longer worked on it)."""

from __future__ import annotations

import json

from del_core.cli import main

MODEL = {
    "agents": ["a"], "worlds": {"w": ["p"], "v": []},
    "relations": {"a": {"partition": [["w", "v"]]}}, "designated": ["w"],
    "event_models": {"E": {"agents": ["a"], "events": {"e": {"pre": "p"}},
                           "relations": {"a": {"partition": [["e"]]}}, "designated": ["e"]}},
}
FLIP = {"agents": ["a"], "events": {"f": {"pre": "true", "post": {"p": "!p"}}},
        "relations": {"a": {"partition": [["f"]]}}, "designated": ["f"]}


def test_a_saved_copy_keeps_the_files_event_models(tmp_path, capsys):
    source, copy = tmp_path / "model.json", tmp_path / "copy.json"
    source.write_text(json.dumps(MODEL))
    assert main([str(source), "--save-model", str(copy)]) == 0
    assert main([str(copy), "<E:e>K_a p"]) == 0
    assert capsys.readouterr().out == "true\n"


def test_saved_after_an_announcement_with_events_option(tmp_path, capsys):
    source, flip, saved = tmp_path / "model.json", tmp_path / "flip.json", tmp_path / "out.json"
    source.write_text(json.dumps(MODEL))
    flip.write_text(json.dumps(FLIP))
    assert main([str(source), "--events", f"F={flip}", "--announce", "p | !p",
                 "--world", "v", "--save-model", str(saved), "[F]p"]) == 0
    assert sorted(json.loads(saved.read_text())["event_models"]) == ["E", "F"]
    assert main([str(saved), "--world", "v", "[F]p", "<E>true"]) == 1
    assert capsys.readouterr().out == "true\ntrue\nfalse\n"  # first run, then the saved file


def test_events_with_other_agents_are_refused_before_anything_is_written(tmp_path, capsys):
    source, other, saved = tmp_path / "model.json", tmp_path / "other.json", tmp_path / "o.json"
    source.write_text(json.dumps(MODEL))
    other.write_text(json.dumps(FLIP).replace('"a"', '"b"'))
    assert main([str(source), "--events", f"F={other}", "--save-model", str(saved)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and not saved.exists()
    assert captured.err.startswith("del-check: --events 'F=")
    assert "missing agents 'a'; agents not in the model 'b'" in captured.err
