"""World names that are not Unicode text (a lone surrogate from a JSON escape such as
"\\udcff"): refused at load with the file and the place, and never saved."""

from __future__ import annotations

import json

import pytest

from del_core.cli import main
from del_core.errors import ModelError
from del_core.io import dumps_model, load_model, model_from_dict

SMALL = {"agents": ["a"], "worlds": {"w": ["p"]}, "relations": {"a": {"partition": [["w"]]}},
         "designated": ["w"]}


def test_a_world_name_with_a_lone_surrogate_is_refused_at_load(tmp_path):
    # "\udcff" is a valid JSON escape but no Unicode character: such a name could never be
    # written back (UTF-8 has no encoding for it).
    model = tmp_path / "surrogate.json"
    model.write_text(json.dumps(SMALL).replace('"w"', '"w\\udcff"'))
    with pytest.raises(ModelError, match=r"surrogate\.json: worlds: world name .* not valid "
                                         r"Unicode"):
        load_model(model)



def test_a_lone_surrogate_through_del_check_writes_nothing(tmp_path, capsys):
    model = tmp_path / "surrogate.json"
    model.write_text(json.dumps(SMALL).replace('"w"', '"w\\udcff"'))
    saved = tmp_path / "saved.json"
    status = main([str(model), "p", "--save-model", str(saved)])
    captured = capsys.readouterr()
    assert (status, captured.out) == (2, "")
    assert "Traceback" not in captured.err and "not valid Unicode" in captured.err
    assert not saved.exists()



def test_saving_a_model_with_a_lone_surrogate_in_a_world_name_is_a_model_error():
    model = model_from_dict(SMALL)
    from del_core.models.kripke import KripkeModel

    odd = KripkeModel(model.agents, ("w\udcff",), model.atoms, model.valuation,
                      model.knowledge, model.designated)
    with pytest.raises(ModelError, match="cannot save"):
        dumps_model(odd)
