"""Structure files written and read back: every structure, updated ones with hidden variables
included, reads back as the same structure, whether its functions are written as formulas or as
rows of the node table."""

import io
import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import del_core.symbolic.function_json as function_json
from del_core.errors import ModelError, UpdateError
from del_core.examples import muddy_children
from del_core.io import dumps_structure, load_structure, save_structure, structure_file_from_dict
from del_core.symbolic import same_structure
from del_core.symbolic.transformers import update
from del_core.symbolic.translation import to_symbolic
from del_core.testing.events import event_models
from del_core.testing.models import kripke_models
from del_core.testing.symbolic_events import symbolic_event_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")


def read_back(structure, **options):
    text = dumps_structure(structure, **options)
    return structure_file_from_dict(json.loads(text), source="back.json")


def updated(model, change):
    try:
        return update(to_symbolic(model), change)
    except UpdateError:
        return to_symbolic(model)


@settings(max_examples=80)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True),
       st.one_of(event_models(agents=AGENTS, atoms=ATOMS, max_events=3),
                 symbolic_event_models(agents=AGENTS, atoms=ATOMS)),
       st.sampled_from([0, 40, 400]))
def test_every_structure_reads_back_the_same(model, change, limit):
    structure = updated(model, change)
    original = function_json.TEXT_LIMIT
    function_json.TEXT_LIMIT = limit
    try:
        back = read_back(structure).structure
    finally:
        function_json.TEXT_LIMIT = original
    assert same_structure(structure, back)


def test_save_and_load_a_file(tmp_path):
    structure = muddy_children.knowledge_structure(4)
    target = tmp_path / "muddy4.json"
    save_structure(structure, target)
    assert same_structure(structure, load_structure(target))
    stream = io.StringIO()
    save_structure(structure, stream)
    assert stream.getvalue() == target.read_text()


def test_event_models_are_kept():
    from del_core.models.event_builders import announcement_event

    structure = muddy_children.knowledge_structure(2)
    public = announcement_event("m0 | m1", structure.agents)
    back = read_back(structure, event_models={"father": public})
    assert back.event_models["father"] == public


def test_a_large_law_is_a_node_table_of_its_bdd():
    structure = list(muddy_children.symbolic_protocol(12))[3]
    data = json.loads(dumps_structure(structure))
    assert structure.n_worlds > 3000
    assert data["law"] == {"bdd": len(data["bdd"]) - 1}  # the root is written last
    assert len(data["bdd"]) < 100  # rows of the BDD, not one per world
    assert same_structure(structure, structure_file_from_dict(data).structure)


@pytest.mark.parametrize(("change", "message"), [
    ({"hidden": ["p"]}, "hidden[0]: 'p' is an atom of the vocabulary"),
    ({"hidden": ["h0"], "law": "h1"}, "law: atom 'h1' is not in the vocabulary"),
    ({"law": {"bdd": 3}, "bdd": [["p", False, True]]}, "law: no row 3 in bdd (it has 1)"),
    ({"law": {"bdd": 0}, "bdd": [["r", False, True]]}, "bdd[0]: 'r' is not a variable"),
    ({"law": {"bdd": 0}, "bdd": [["p", 0, True]]},
     "bdd[0][1]: expected true, false or the index of an earlier row"),
    ({"designated": "p", "actual": ["p"]}, "designated: give actual or designated, not both"),
    ({"designated": "!p & p"}, "designated: no state of the law is designated"),
])
def test_bad_structure_files_name_the_place(change, message):
    data = {"format": "knowledge-structure", "agents": ["a"], "vocabulary": ["p"],
            "law": "true", "observables": {"a": ["p"]}} | change
    with pytest.raises(ModelError, match="^s.json: " + message.replace("[", r"\[")
                       .replace("]", r"\]").replace("(", r"\(").replace(")", r"\)")):
        structure_file_from_dict(data, source="s.json")


def test_hidden_variables_are_placed_back_where_they_were():
    from del_core.models.symbolic_events import KnowledgeTransformer

    children = muddy_children.knowledge_structure(16)
    told = KnowledgeTransformer(children.agents, [f"b{i}" for i in range(8)],
                                " & ".join(f"(b{i} <-> m{i})" for i in range(8)),
                                observables={f"c{i}": [f"b{i}"] if i < 8 else []
                                             for i in range(16)})
    after = update(children, told)
    back = read_back(after).structure
    assert same_structure(after, back)
    assert back.law.dag_size == after.law.dag_size  # 2^8 times larger with the bits last


def test_order_must_list_every_variable():
    data = {"format": "knowledge-structure", "agents": ["a"], "vocabulary": ["p", "q"],
            "hidden": ["h0"], "order": ["p", "h0"], "law": "p | h0",
            "observables": {"a": ["p"]}}
    with pytest.raises(ModelError, match="order: must list every atom of the vocabulary"):
        structure_file_from_dict(data)
