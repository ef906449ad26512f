"""Loading under limits: every input is read with a size limit (paths, streams, standard
input), devices are refused before they are read, and a model over the size budget is refused
before it is built, whichever part (worlds, valuation, relations) is too large."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from reference_semantics import SPEC_EVENT_MODEL, SPEC_MODEL

from del_core.budget import Budget
from del_core.errors import BudgetError, InputTooLargeError, ModelError
from del_core.io import (
    MAX_INPUT_SIZE,
    load_event_model,
    load_model,
    load_model_file,
    model_from_dict,
)


@pytest.fixture
def spec_file(tmp_path: Path) -> Path:
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(SPEC_MODEL))
    return path


def test_the_default_limit_lets_ordinary_files_through(spec_file):
    assert MAX_INPUT_SIZE == 256 * 2**20
    assert load_model(spec_file) == model_from_dict(SPEC_MODEL)


def test_a_file_over_the_limit_is_refused_by_its_size(spec_file):
    size = spec_file.stat().st_size
    assert load_model(spec_file, max_input_size=size) == model_from_dict(SPEC_MODEL)
    with pytest.raises(InputTooLargeError) as caught:
        load_model(spec_file, max_input_size=size - 1)
    assert str(caught.value) == (f"{spec_file}: cannot read the file: {size} bytes, more than "
                                 f"the input size limit of {size - 1} bytes")
    assert caught.value.limit == size - 1 and isinstance(caught.value, ModelError)


@pytest.mark.parametrize("kind", ["bytes", "text"])
def test_a_stream_is_read_no_further_than_the_limit(kind):
    class Endless:
        """A stream that never ends, counting what it gives."""

        given = 0

        def read(self, size: int) -> bytes | str:
            Endless.given += size
            return b"[" * size if kind == "bytes" else "[" * size

    with pytest.raises(InputTooLargeError, match=r"^<stream>: cannot read the file: more than "
                                                 r"the input size limit of 1 KiB$"):
        load_model(Endless(), max_input_size=1024)
    assert Endless.given == 1025


def test_event_models_are_read_with_the_limit(tmp_path):
    path = tmp_path / "events.json"
    path.write_text(json.dumps(SPEC_EVENT_MODEL))
    with pytest.raises(InputTooLargeError, match="input size limit of 10 bytes"):
        load_event_model(path, max_input_size=10)
    with pytest.raises(InputTooLargeError, match="input size limit of 10 bytes"):
        load_event_model(io.BytesIO(path.read_bytes()), max_input_size=10)


def test_standard_input_is_read_with_the_limit(monkeypatch):
    class Stdin:
        buffer = io.BytesIO(json.dumps(SPEC_MODEL).encode())

    monkeypatch.setattr("sys.stdin", Stdin())
    with pytest.raises(InputTooLargeError, match=r"^<stdin>: .* limit of 100 bytes$"):
        load_model("-", max_input_size=100)


def test_a_device_is_refused_before_it_is_read(tmp_path):
    link = tmp_path / "zero.json"
    link.symlink_to("/dev/zero")
    with pytest.raises(ModelError, match=r"zero\.json: cannot read the file: it is a character "
                                         r"device, not a file or a pipe$"):
        load_model(link)
    with pytest.raises(ModelError, match="it is a character device"):
        load_event_model("/dev/zero")


# -- the size budget at load time --------------------------------------------------------------


def test_too_many_worlds():
    with pytest.raises(BudgetError) as caught:
        model_from_dict(SPEC_MODEL, budget=Budget(max_worlds=2))
    assert str(caught.value) == ("<dict>: worlds: the model would have 3 worlds: over the size "
                                 "budget of 2 worlds")
    assert (caught.value.measure, caught.value.size, caught.value.limit) == ("worlds", 3, 2)


def test_a_valuation_too_large():
    budget = Budget(max_worlds=10, max_valuation_entries=5)  # 3 worlds x 2 atoms = 6
    with pytest.raises(BudgetError, match=r"^<dict>: worlds: the model would have 3 worlds x 2 "
                                          r"atoms = 6 valuation entries \(0\.0 GB as a dense "
                                          r"matrix\): over the size budget of 5 valuation "
                                          r"entries$"):
        model_from_dict(SPEC_MODEL, budget=budget)
    assert model_from_dict(SPEC_MODEL, budget=Budget(max_worlds=10, max_valuation_entries=6))


def test_relations_too_large():
    # SPEC_MODEL stores 3 labels (a's partition), 4 edges (b) and 3 belief edges (a): 10.
    assert model_from_dict(SPEC_MODEL, budget=Budget(max_worlds=3, max_relation_entries=10))
    with pytest.raises(BudgetError, match=r"^<dict>: relations: the model would have 3 worlds "
                                          r"and 10 relation entries: over the size budget of 9 "
                                          r"relation entries$"):
        model_from_dict(SPEC_MODEL, budget=Budget(max_worlds=3, max_relation_entries=9))


def test_the_budget_applies_to_files(spec_file):
    with pytest.raises(BudgetError, match=r"^.*spec\.json: worlds: the model would have 3"):
        load_model_file(spec_file, budget=Budget(max_worlds=1))


def test_a_hundred_thousand_distinct_atoms_load_each_in_its_world():
    count = 100_000
    worlds = {f"w{i}": [f"p{j}" for j in range(i, count, 100)] for i in range(100)}
    data = {"agents": ["a"], "worlds": worlds, "relations": {"a": {"partition": [list(worlds)]}},
            "designated": ["w0"]}
    model = model_from_dict(data)
    assert len(model.atoms) == count
    assert model.valuation.sum() == count
    assert model.true_atoms(model.world("w42")) == tuple(sorted(f"p{j}" for j in
                                                                range(42, count, 100)))


def test_the_first_atom_that_does_not_parse_is_named_at_its_place():
    worlds = {f"w{i}": [f"p{i}", f"q{i}"] for i in range(1000)}
    worlds["w700"][1] = "K_a p"
    data = {"agents": ["a"], "worlds": worlds, "relations": {"a": {"partition": [list(worlds)]}},
            "designated": ["w0"]}
    with pytest.raises(ModelError, match=r"^<dict>: worlds\.w700\[1\]: 'K_a p' is not an atom"):
        model_from_dict(data)
