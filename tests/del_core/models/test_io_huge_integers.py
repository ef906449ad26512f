"""Integers longer than Python converts (4300 digits) in a model file: a located ModelError
(del-check: exit 2, nothing printed), never a traceback."""

from __future__ import annotations

import json

import pytest

from del_core.cli import main
from del_core.errors import ModelError
from del_core.io import load_model

SMALL = {"agents": ["a"], "worlds": {"w": ["p"]}, "relations": {"a": {"partition": [["w"]]}},
         "designated": ["w"]}


def test_an_integer_too_long_to_convert_is_a_located_error(tmp_path):
    # Python refuses to convert integers of more than 4300 digits: the decoder must not leak
    # that ValueError; the format has no numbers, so it is "a number" where a name belongs.
    model = tmp_path / "long.json"
    model.write_text(json.dumps(SMALL).replace('"agents": ["a"]', '"agents": [' + "7" * 5000
                                               + "]"))
    with pytest.raises(ModelError, match=r"long\.json: agents\[0\]: expected a string .*a number"):
        load_model(model)



def test_an_integer_too_long_through_del_check(tmp_path, capsys):
    model = tmp_path / "long.json"
    model.write_text(json.dumps(SMALL).replace('"designated": ["w"]',
                                               '"designated": [' + "1" * 10000 + "]"))
    status = main([str(model), "p"])
    captured = capsys.readouterr()
    assert (status, captured.out) == (2, "")
    assert captured.err.startswith(f"del-check: {model}: designated[0]: expected a string")
