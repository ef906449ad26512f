"""Loading and saving model files: the specification's examples, round trips, the written
form, atomic saving and large files."""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from reference_semantics import SPEC_EVENT_MODEL, SPEC_MODEL

from del_core.errors import ModelError
from del_core.io import (
    ModelFile,
    dumps_event_model,
    dumps_model,
    event_model_from_dict,
    event_model_to_dict,
    load_event_model,
    load_model,
    load_model_file,
    model_file_from_dict,
    model_from_dict,
    model_to_dict,
    save_event_model,
    save_model,
)
from del_core.models.builders import from_observations
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.syntax.formula import Atom, Bottom, Top
from del_core.testing import event_models, kripke_models

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def muddy(n: int) -> KripkeModel:
    atoms = [f"m{i}" for i in range(n)]
    sees = {f"c{i}": [m for j, m in enumerate(atoms) if j != i] for i in range(n)}
    return from_observations(sees, atoms, actual="w11" + "0" * (n - 2))


# -- the specification's examples ---------------------------------------------------------------


def test_spec_model_loads_as_written():
    model = model_from_dict(SPEC_MODEL)
    assert model.agents == ("a", "b")
    assert model.world_names == ("w0", "w1", "w2")
    assert model.worlds_where("track(A1, p11_1)") == ("w0",)
    assert model.atom_extension("p").tolist() == [True, True, False]
    assert model.knowledge["a"] == Partition.from_blocks([[0, 1], [2]], 3)
    assert isinstance(model.knowledge["a"], Partition)
    assert isinstance(model.knowledge["b"], SparseRelation)
    assert model.knowledge["b"].edges().tolist() == [[0, 0], [0, 2], [1, 1], [2, 2]]
    assert model.belief["a"].edges().tolist() == [[0, 1], [1, 1], [2, 2]]
    assert "b" not in model.belief and model.belief_relation("b") is model.knowledge["b"]
    assert model.designated == (0,)


def test_spec_event_model_loads_as_written():
    event_model = event_model_from_dict(SPEC_EVENT_MODEL)
    assert event_model.event_names == ("e0", "e1")
    assert event_model.preconditions == (Atom("p"), Top())
    assert dict(event_model.postconditions[0]) == {"q": Bottom()}
    assert dict(event_model.postconditions[1]) == {}
    assert event_model.knowledge["b"] == Partition.identity(2)
    assert event_model.designated == (0,)


def test_muddy3_example_file():
    model = load_model(EXAMPLES / "muddy3.json")
    assert model.agents == ("c0", "c1", "c2")
    assert model.world_names == tuple(f"w{i:03b}" for i in range(8))
    assert model.world_names[model.designated[0]] == "w110"
    assert model == muddy(3)
    assert all(isinstance(model.knowledge[agent], Partition) for agent in model.agents)


@pytest.mark.parametrize("name", ["anne_moves", "sally_leaves", "sally_put", "sally_returns"])
def test_event_model_example_files_round_trip(name, tmp_path):
    event_model = load_event_model(EXAMPLES / f"{name}.json")
    assert event_model.agents == ("S", "A")
    save_event_model(event_model, tmp_path / "out.json")
    assert load_event_model(tmp_path / "out.json") == event_model


@pytest.mark.parametrize("name", ["muddy3", "sally_start", "two_robots"])
def test_model_example_files_round_trip(name, tmp_path):
    model = load_model(EXAMPLES / f"{name}.json")
    save_model(model, tmp_path / "out.json")
    assert load_model(tmp_path / "out.json") == model


def test_two_robots_example_says_what_its_readme_says():
    model = load_model(EXAMPLES / "two_robots.json")
    assert model.agents == ("A1", "A2")
    assert model.world_names[model.designated[0]] == "fail"
    for formula in ("track(A2,p22_2)", "!K_A1 track(A2,p22_2)", "B_A1 track(A2,p22_1)",
                    "K_A2 B_A1 track(A2,p22_1)", "K_A1 !A1@A2"):
        assert model.check(formula), formula
    assert not model.check("B_A1 track(A2,p22_2)")
    assert model.worlds_where("A2 @ A1") == ("met",)


# -- atoms are stored by their valuation key ---------------------------------------------------


def test_atoms_are_normalised_to_valuation_keys():
    data = {**SPEC_MODEL, "worlds": {"w0": ["A2 @ A1", "track( A1 , p11_2 )", " q "],
                                     "w1": ["A1@A2"], "w2": ["anchor(A1,p11_1,p12_1)"]}}
    model = model_from_dict(data)
    assert model.atoms == ("A1@A2", "anchor(A1,p11_1,p12_1)", "q", "track(A1,p11_2)")
    assert model.worlds_where("A1 @ A2") == ("w0", "w1")
    assert model.worlds_where("track(A1, p11_2)") == ("w0",)
    assert model_to_dict(model)["worlds"]["w0"] == ["A1@A2", "q", "track(A1,p11_2)"]


def test_postcondition_atoms_are_normalised():
    data = {**SPEC_EVENT_MODEL,
            "events": {"e0": {"post": {"A2@A1": "p", "track(A1, p1)": "!p"}}, "e1": {}}}
    event_model = event_model_from_dict(data)
    assert sorted(event_model.postconditions[0]) == ["A1@A2", "track(A1,p1)"]
    assert event_model.preconditions == (Top(), Top())


# -- round trips --------------------------------------------------------------------------------


def test_partitions_save_as_partition_and_relations_as_edges():
    data = model_to_dict(model_from_dict(SPEC_MODEL))
    assert data == SPEC_MODEL


def test_saved_text_is_the_dict():
    model = model_from_dict(SPEC_MODEL)
    assert json.loads(dumps_model(model)) == model_to_dict(model)
    event_model = event_model_from_dict(SPEC_EVENT_MODEL)
    assert json.loads(dumps_event_model(event_model)) == event_model_to_dict(event_model)
    assert event_model_to_dict(event_model) == SPEC_EVENT_MODEL


@given(kripke_models(frames="mixed", max_worlds=7), st.booleans())
def test_save_then_load_gives_an_equal_model(model, with_beliefs):
    if with_beliefs:
        model = KripkeModel(model.agents, model.world_names, model.atoms, model.valuation,
                            model.knowledge, model.designated,
                            belief={model.agents[0]: model.knowledge[model.agents[-1]]})
    text = dumps_model(model)
    loaded = load_model(io.StringIO(text))
    assert loaded == model
    assert set(loaded.belief) == set(model.belief)
    for agent in model.agents:
        assert type(loaded.knowledge[agent]) is type(model.knowledge[agent])
    assert dumps_model(loaded) == text


@given(kripke_models(frames="any", separate_beliefs=True, belief_frames="mixed",
                     atoms=("p", "track(A1,p11_2)", "A1@A2")))
def test_round_trip_with_beliefs_and_atom_forms(model):
    assert model_from_dict(json.loads(dumps_model(model))) == model


@given(event_models(max_events=4))
def test_event_model_save_then_load(event_model):
    text = dumps_event_model(event_model)
    assert event_model_from_dict(json.loads(text)) == event_model
    assert json.loads(text) == event_model_to_dict(event_model)


def test_equal_models_give_equal_text():
    model = model_from_dict(SPEC_MODEL)
    reordered = KripkeModel(model.agents, model.world_names, model.atoms[::-1],
                            model.valuation[:, ::-1], model.knowledge, model.designated,
                            model.belief)
    with_unused_atom = KripkeModel(model.agents, model.world_names, (*model.atoms, "never"),
                                   np.column_stack([model.valuation, np.zeros(3, bool)]),
                                   model.knowledge, model.designated, model.belief)
    assert reordered == model == with_unused_atom
    assert dumps_model(reordered) == dumps_model(model) == dumps_model(with_unused_atom)


def test_unusual_world_names_round_trip(tmp_path):
    names = ("w0.e1", 'say"hi"', "back\\slash", "ünïcode", "[x]", "a,b")
    model = KripkeModel(("a",), names, ("p",), np.eye(len(names), 1, dtype=bool),
                        {"a": Partition.total(len(names))}, (0, 3))
    save_model(model, tmp_path / "odd.json")
    assert load_model(tmp_path / "odd.json") == model
    assert "ünïcode" in (tmp_path / "odd.json").read_text(encoding="utf-8")


# -- model files with event models -------------------------------------------------------------


def test_model_file_with_event_models(tmp_path):
    data = {**SPEC_MODEL, "event_models": {"flip": SPEC_EVENT_MODEL, "tell": {
        **SPEC_EVENT_MODEL, "designated": ["e1"]}}}
    loaded = model_file_from_dict(data)
    assert isinstance(loaded, ModelFile)
    assert loaded.model == model_from_dict(SPEC_MODEL)
    assert list(loaded.event_models) == ["flip", "tell"]
    assert loaded.event_models["tell"].designated == (1,)
    with pytest.raises(TypeError):
        loaded.event_models["other"] = loaded.event_models["flip"]  # type: ignore[index]
    save_model(loaded.model, tmp_path / "m.json", event_models=loaded.event_models)
    again = load_model_file(tmp_path / "m.json")
    assert again == loaded
    assert json.loads((tmp_path / "m.json").read_text())["event_models"]["flip"] == \
        SPEC_EVENT_MODEL
    assert load_model(tmp_path / "m.json") == loaded.model


def test_saving_event_models_with_other_agents_is_refused():
    model = model_from_dict(SPEC_MODEL)
    other = event_model_from_dict({**SPEC_EVENT_MODEL, "agents": ["a"],
                                   "relations": {"a": {"partition": [["e0", "e1"]]}}})
    with pytest.raises(ModelError, match=r"event model 'E': the event model's agents must be "
                       r"the model's \(a, b\): missing agents 'b'"):
        dumps_model(model, event_models={"E": other})


# -- sources and targets ------------------------------------------------------------------------


def test_sources_path_text_stream_binary_stream_and_stdin(monkeypatch):
    text = json.dumps(SPEC_MODEL)
    expected = model_from_dict(SPEC_MODEL)
    path = EXAMPLES / "muddy3.json"
    assert load_model(str(path)) == load_model(path)
    assert load_model(io.StringIO(text)) == expected
    assert load_model(io.BytesIO(text.encode())) == expected
    monkeypatch.setattr("sys.stdin", io.StringIO(text))
    assert load_model("-") == expected
    with path.open("rb") as stream:
        assert load_model(stream) == muddy(3)


def test_save_to_stream_and_stdout(capsys):
    model = model_from_dict(SPEC_MODEL)
    stream = io.StringIO()
    save_model(model, stream)
    assert stream.getvalue() == dumps_model(model)
    save_model(model, "-")
    assert capsys.readouterr().out == dumps_model(model)


def test_written_layout_is_one_world_block_or_edge_per_line():
    text = dumps_model(model_from_dict(SPEC_MODEL))
    assert text.endswith("}\n")
    assert '  "w0": ["p", "track(A1,p11_1)"],\n' in text
    assert '    ["w0", "w1"],\n    ["w2"]\n' in text
    assert '    ["w0", "w2"],\n' in text
    event_text = dumps_event_model(event_model_from_dict(SPEC_EVENT_MODEL))
    assert '  "e0": {"pre": "p", "post": {"q": "false"}},\n  "e1": {"pre": "true"}\n' in event_text


# -- saving safely ------------------------------------------------------------------------------


def unsavable_models() -> dict[str, tuple[KripkeModel, str]]:
    one = {"a": Partition.total(1)}
    return {
        "unpointed": (KripkeModel(("a",), ("w",), (), np.zeros((1, 0)), one, ()),
                      "no designated world"),
        "bad atom": (KripkeModel(("a",), ("w",), ("p q",), np.ones((1, 1)), one, (0,)),
                     "'p q' is not the valuation key of an atom"),
        "unnormalised atom": (KripkeModel(("a",), ("w",), ("A2@A1",), np.ones((1, 1)), one,
                                          (0,)), "'A2@A1' is not the valuation key"),
        "white space": (KripkeModel(("a",), ("w 0",), (), np.zeros((1, 0)), one, (0,)),
                        "invalid world name 'w 0'"),
        "bad agent": (KripkeModel(("K_a",), ("w",), (), np.zeros((1, 0)), {"K_a": one["a"]},
                                  (0,)), "invalid agent name 'K_a'"),
    }


@pytest.mark.parametrize("case", sorted(unsavable_models()))
def test_unsavable_models_are_refused_and_nothing_is_written(case, tmp_path):
    model, message = unsavable_models()[case]
    target = tmp_path / "out.json"
    target.write_text("previous contents")
    with pytest.raises(ModelError, match=message):
        save_model(model, target)
    assert target.read_text() == "previous contents"
    assert sorted(os.listdir(tmp_path)) == ["out.json"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    target.write_text("previous contents")

    def failing_replace(source, destination):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", failing_replace)
    with pytest.raises(ModelError, match=r"out\.json: cannot write the file: No space left"):
        save_model(model_from_dict(SPEC_MODEL), target)
    assert target.read_text() == "previous contents"
    assert sorted(os.listdir(tmp_path)) == ["out.json"]


def test_saving_into_a_missing_folder_is_a_model_error(tmp_path):
    with pytest.raises(ModelError, match="cannot write the file: No such file or directory"):
        save_model(model_from_dict(SPEC_MODEL), tmp_path / "missing" / "out.json")


def test_saved_file_gets_ordinary_permissions(tmp_path):
    umask = os.umask(0o022)
    try:
        save_model(model_from_dict(SPEC_MODEL), tmp_path / "out.json")
    finally:
        os.umask(umask)
    assert (tmp_path / "out.json").stat().st_mode & 0o777 == 0o644


# -- large models -------------------------------------------------------------------------------


def test_a_4096_world_model_round_trips_through_text():
    model = muddy(12)
    text = dumps_model(model)
    loaded = load_model(io.StringIO(text))
    assert loaded == model
    assert all(isinstance(loaded.knowledge[agent], Partition) for agent in loaded.agents)
    assert loaded.knowledge["c0"].n_blocks == 2 ** 11
    assert text.count("\n") == 2 ** 12 + 12 * (2 ** 11 + 4) + 8


@pytest.mark.slow
def test_a_65536_world_model_round_trips_through_a_file(tmp_path):
    model = muddy(16)
    save_model(model, tmp_path / "muddy16.json")
    assert load_model(tmp_path / "muddy16.json") == model
