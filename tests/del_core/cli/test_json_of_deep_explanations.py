"""``del-check --json --explain`` on a deeply nested false formula prints its witness, as
``--explain`` without ``--json`` does, instead of failing with "nested too deeply" (the JSON
of an explanation nests two levels per step)."""

from __future__ import annotations

import json
from pathlib import Path

from del_core.cli import main
from del_core.io.writing import json_text as _json_text

MUDDY = str(Path(__file__).resolve().parents[3] / "examples" / "muddy3.json")


def test_deep_explanation_in_json(capsys):
    depth = 800  # 1,600 levels of JSON: beyond what json.dumps can nest
    status = main([MUDDY, "--json", "--explain", "K_c0 " * depth + "m0", "m0"])
    captured = capsys.readouterr()
    assert (status, captured.err) == (1, "")
    out = captured.out
    assert out.startswith("[\n {\n") and out.endswith("]\n")
    # The record and each of the depth + 1 explanation nodes say "holds": false.
    assert out.count('"holds": false') == depth + 2
    assert out.count('"formula": ') == depth + 3


def test_json_text_is_what_json_dumps_prints():
    records = [
        {"formula": "K_c0 m0", "holds": False, "worlds": [],
         "explanation": {"world": "w110", "path": [{"label": "c0", "world": "w010"}],
                         "after": None, "reason": "é \"quoted\"\n", "children": [{}]}},
        {"formula": "m0", "holds": True, "worlds": ["w100", "w1\t01"], "explanation": None},
    ]
    assert _json_text(records) == json.dumps(records, indent=1, ensure_ascii=False)
    assert _json_text([]) == "[]"


def test_shallow_json_output_unchanged(capsys):
    main([MUDDY, "--json", "--explain", "K_c0 m0", "m0"])
    out = capsys.readouterr().out
    assert out == json.dumps(json.loads(out), indent=1, ensure_ascii=False) + "\n"
