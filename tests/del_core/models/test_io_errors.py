"""Every validation rule of the model-file format, one malformed file each, with its message.

The corpus lives in ``bad_models/`` (Kripke model files) and ``bad_event_models/`` (event-model
files); each folder's ``expected.json`` gives, per file, the message after ``FILE: `` exactly.
Where the fault is a formula or atom that does not parse, ``{error}`` in the message stands for
the parser's own message about the text in ``syntax_error_of`` (line, column, caret).
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from reference_semantics import SPEC_EVENT_MODEL, SPEC_MODEL

from del_core.errors import DelError, FormulaSyntaxError, ModelError
from del_core.io import (
    event_model_from_dict,
    load_event_model,
    load_model,
    load_model_file,
    model_from_dict,
)
from del_core.syntax.parser import parse

HERE = Path(__file__).resolve().parent
BAD_MODELS = HERE / "bad_models"
BAD_EVENT_MODELS = HERE / "bad_event_models"

# The valid files every corpus entry is a one-fault variation of.


def syntax_error_text(text: str) -> str:
    with pytest.raises(FormulaSyntaxError) as caught:
        parse(text)
    return str(caught.value)


def expected_messages(folder: Path) -> list[tuple[str, str]]:
    table = json.loads((folder / "expected.json").read_text(encoding="utf-8"))
    cases = []
    for name, entry in sorted(table.items()):
        message = entry["message"]
        if "syntax_error_of" in entry:
            message = message.replace("{error}", syntax_error_text(entry["syntax_error_of"]))
        cases.append((name, message))
    return cases


MODEL_CASES = expected_messages(BAD_MODELS)
EVENT_MODEL_CASES = expected_messages(BAD_EVENT_MODELS)


def test_the_good_files_load():
    model = model_from_dict(SPEC_MODEL)
    assert model.world_names == ("w0", "w1", "w2")
    event_model = event_model_from_dict(SPEC_EVENT_MODEL)
    assert event_model.event_names == ("e0", "e1")
    with_events = model_from_dict({**SPEC_MODEL, "event_models": {"E": SPEC_EVENT_MODEL}})
    assert with_events == model


def test_the_corpus_is_complete():
    on_disk = {path.name for path in BAD_MODELS.glob("*.json")} - {"expected.json"}
    assert on_disk == {name for name, _ in MODEL_CASES}
    on_disk = {path.name for path in BAD_EVENT_MODELS.glob("*.json")} - {"expected.json"}
    assert on_disk == {name for name, _ in EVENT_MODEL_CASES}
    assert len(MODEL_CASES) >= 60 and len(EVENT_MODEL_CASES) >= 25


@pytest.mark.parametrize(("name", "message"), MODEL_CASES, ids=[n for n, _ in MODEL_CASES])
def test_bad_model_file(name: str, message: str):
    path = BAD_MODELS / name
    with pytest.raises(ModelError) as caught:
        load_model_file(path)
    assert str(caught.value) == f"{path}: {message}"


@pytest.mark.parametrize(("name", "message"), EVENT_MODEL_CASES,
                         ids=[n for n, _ in EVENT_MODEL_CASES])
def test_bad_event_model_file(name: str, message: str):
    path = BAD_EVENT_MODELS / name
    with pytest.raises(ModelError) as caught:
        load_event_model(path)
    assert str(caught.value) == f"{path}: {message}"


def test_errors_name_the_file_as_given(monkeypatch):
    text = (BAD_MODELS / "relation_for_unknown_agent.json").read_text()
    with pytest.raises(ModelError, match=r"^muddy\.json: relations\.bob: unknown agent 'bob'$"):
        load_model(io.StringIO(text), name="muddy.json")
    monkeypatch.setattr("sys.stdin", io.StringIO(text))
    with pytest.raises(ModelError, match=r"^<stdin>: relations\.bob: unknown agent 'bob'$"):
        load_model("-")
    with pytest.raises(ModelError, match=r"^<stream>: relations\.bob"):
        load_model(io.StringIO(text))
    with pytest.raises(ModelError, match=r"^<dict>: relations\.bob"):
        model_from_dict(json.loads(text))


def test_stdin_bytes_are_checked_for_utf8(monkeypatch):
    class Stdin:
        buffer = io.BytesIO((BAD_MODELS / "not_utf8.json").read_bytes())

    monkeypatch.setattr("sys.stdin", Stdin())
    with pytest.raises(ModelError, match=r"^<stdin>: line 3, column \d+: not UTF-8 text"):
        load_model("-")


def test_a_text_stream_that_is_not_utf8():
    path = BAD_MODELS / "not_utf8.json"
    with path.open(encoding="utf-8") as stream, pytest.raises(ModelError) as caught:
        load_model(stream)
    assert str(caught.value) == f"{path}: not UTF-8 text (invalid start byte)"


def test_a_file_that_cannot_be_read(tmp_path):
    missing = tmp_path / "absent.json"
    with pytest.raises(ModelError) as caught:
        load_model(missing)
    assert str(caught.value) == f"{missing}: cannot read the file: No such file or directory"
    with pytest.raises(ModelError) as caught:
        load_event_model(tmp_path)
    assert str(caught.value) == f"{tmp_path}: cannot read the file: Is a directory"


def test_a_byte_order_mark_is_allowed(tmp_path):
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + json.dumps(SPEC_MODEL).encode())
    assert load_model(path) == model_from_dict(SPEC_MODEL)


def test_dict_input_with_python_types():
    data = {**SPEC_MODEL, "worlds": {**SPEC_MODEL["worlds"], 3: []}}
    with pytest.raises(ModelError, match=r"^<dict>: worlds: key 3 is not a string$"):
        model_from_dict(data)
    data = {**SPEC_MODEL, "designated": ("w0",), "agents": ("a", "b")}
    assert model_from_dict(data) == model_from_dict(SPEC_MODEL)
    with pytest.raises(ModelError, match=r"designated: expected an array of world names, got "
                                         r"a Python set"):
        model_from_dict({**SPEC_MODEL, "designated": {"w0"}})


def test_long_formulas_are_shortened_around_the_error_in_messages():
    long = "p & " * 40 + "("
    data = {**SPEC_EVENT_MODEL, "events": {"e0": {"pre": long}, "e1": {}}}
    with pytest.raises(ModelError) as caught:
        event_model_from_dict(data)
    first_line = str(caught.value).splitlines()[0]
    assert first_line.startswith(f"<dict>: events.e0.pre: formula '...{long[-60:]}' does not "
                                 "parse: line 1, column 162:")


def test_the_first_fault_in_file_order_is_reported():
    worlds = {"w0": ["p", "p"], "w1": ["K_a p"]}
    with pytest.raises(ModelError, match=r"worlds\.w1\[0\]: 'K_a p' is not an atom"):
        model_from_dict({**SPEC_MODEL, "worlds": worlds})
    partition = [["w0", "w9"], ["w1", "w1"]]
    data = {**SPEC_MODEL, "relations": {**SPEC_MODEL["relations"], "a": {"partition": partition}}}
    with pytest.raises(ModelError, match=r"relations\.a\.partition\[0\]\[1\]: unknown world"):
        model_from_dict(data)


def test_model_errors_are_del_errors():
    with pytest.raises(DelError):
        model_from_dict({})
