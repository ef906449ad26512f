"""Symbolic event-model files: read, validated, written, and read back equal."""

import json

import pytest
from hypothesis import given

from del_core.errors import ModelError
from del_core.io.symbolic_events import (
    dumps_symbolic_event_model,
    load_symbolic_event_model,
    save_symbolic_event_model,
    symbolic_event_model_from_dict,
)
from del_core.testing.symbolic_events import symbolic_event_models

TOLD = {"format": "knowledge-transformer", "agents": ["a", "b"], "event_vocabulary": ["x"],
        "law": "x <-> p", "observables": {"a": ["x"], "b": []}}


def same(first, second):
    return (type(first) is type(second)
            and dumps_symbolic_event_model(first) == dumps_symbolic_event_model(second)
            and first.to_event_model() == second.to_event_model())


@given(symbolic_event_models())
def test_written_files_read_back_equal(transformer):
    text = dumps_symbolic_event_model(transformer)
    back = symbolic_event_model_from_dict(json.loads(text))
    assert dumps_symbolic_event_model(back) == text
    try:
        listed = transformer.to_event_model()
    except ModelError:
        return
    assert back.to_event_model() == listed


def test_save_and_load(tmp_path):
    target = tmp_path / "told.json"
    told = symbolic_event_model_from_dict(TOLD)
    save_symbolic_event_model(told, target)
    assert same(load_symbolic_event_model(target), told)


@pytest.mark.parametrize(("change", "message"), [
    ({"format": "transformer"}, "format: expected one of 'knowledge-transformer'"),
    ({"law": "K_a x"}, "law: event atom 'x' inside K_a x"),
    ({"law": "x &"}, "law: formula 'x &' does not parse"),
    ({"observables": {"a": ["x"]}}, "observables: agent 'b' has none"),
    ({"observables": {"a": ["x"], "b": [], "c": []}}, "observables: unknown agent 'c'"),
    ({"designated": "p"}, "designated: 'p' is not an event atom"),
    ({"actual": ["y"]}, "actual: 'y' is not an event atom"),
    ({"postconditions": {"x": "p"}}, "postconditions: 'x' is an event atom"),
    ({"relations": {}}, "relations: unknown key"),
])
def test_bad_files_name_the_place(change, message):
    with pytest.raises(ModelError) as raised:
        symbolic_event_model_from_dict(TOLD | change, source="t.json")
    assert str(raised.value).startswith("t.json: " + message), str(raised.value)
