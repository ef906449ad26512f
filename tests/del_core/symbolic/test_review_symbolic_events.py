"""Review tests: symbolic event models against the explicit product (new atoms, chains of
updates), structure files written and read back (predicate atoms, a fresh process), and
malformed structure and transformer files (a ModelError naming the place)."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from del_core.errors import ModelError, UpdateError
from del_core.examples import muddy_children
from del_core.io.structure_writing import dumps_structure
from del_core.io.structures import structure_file_from_dict
from del_core.io.symbolic_events import symbolic_event_model_from_dict
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.models.symbolic_events import BeliefTransformer, KnowledgeTransformer
from del_core.semantics.bisimilarity import bisimilar_models
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update
from del_core.symbolic import same_structure
from del_core.symbolic.checker import SymbolicChecker
from del_core.symbolic.manager import manager, primed
from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure
from del_core.symbolic.transformers import announce, update
from del_core.symbolic.translation import to_explicit, to_symbolic
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models
from del_core.testing.symbolic_events import symbolic_event_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")
WITH_NEW = ("p", "q", "r")  # r: an atom the model does not have, assigned by postconditions


def read_back(structure):
    return structure_file_from_dict(json.loads(dumps_structure(structure)),
                                    source="back.json").structure


def both_steps(model, structure, transformer):
    """The explicit and the symbolic update, or None when the transformer lists no
    designated event or no designated world survives (checked to agree)."""
    try:
        listed = transformer.to_event_model()
    except ModelError:
        return None
    try:
        explicit = product_update(model, listed)
    except UpdateError:
        explicit = None
    try:
        symbolic = update(structure, transformer)
    except UpdateError:
        symbolic = None
    assert (explicit is None) == (symbolic is None)
    return None if explicit is None else (explicit, symbolic)


# -- products against the explicit product -------------------------------------------------


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                     belief_frames="mixed"),
       st.lists(symbolic_event_models(agents=AGENTS, atoms=WITH_NEW), min_size=1, max_size=3),
       st.lists(formulas(agents=AGENTS, atoms=WITH_NEW, max_depth=2), max_size=2))
def test_chains_with_new_atoms_equal_the_explicit_product_and_read_back(model, chain, checked):
    structure = to_symbolic(model)
    for transformer in chain:
        step = both_steps(model, structure, transformer)
        if step is None:
            return
        model, structure = step
        assert bisimilar_models(model, to_explicit(structure))
        for formula in checked:
            assert Checker(model).check(formula) == SymbolicChecker(structure).check(formula)
        assert same_structure(structure, read_back(structure))


def coin():
    return KripkeModel(agents=AGENTS, world_names=("h", "t"), atoms=("p",),
                       valuation=np.array([[True], [False]]),
                       knowledge={"a": Partition.total(2), "b": Partition.total(2)},
                       designated=(0,))


def test_a_new_atom_assigned_from_itself_starts_false():
    toss = KnowledgeTransformer(AGENTS, ["x"], "true", observables={"a": ["x"], "b": []},
                                postconditions={"r": "!r & x", "p": "!p"})
    explicit = product_update(coin(), toss.to_event_model())
    symbolic = update(to_symbolic(coin()), toss)
    assert symbolic.vocabulary == ("p", "r")
    assert bisimilar_models(explicit, to_explicit(symbolic))
    for formula in ("Kw_a r", "!Kw_b r", "!p", "!K_b r & !K_b !r"):
        assert Checker(explicit).check(formula) and symbolic.check(formula), formula


def test_the_same_transformer_applied_twice_gets_fresh_event_variables():
    peek = BeliefTransformer(AGENTS, ["x"], "x <-> p", relations={"a": "x <-> x'", "b": "!x'"},
                             belief={"b": "x'"}, postconditions={"q": "x & p"})
    model, structure = coin(), to_symbolic(coin())
    for _ in range(2):
        model, structure = both_steps(model, structure, peek)
        assert bisimilar_models(model, to_explicit(structure))
    assert len(set(structure.hidden)) == len(structure.hidden) == 3  # x, x again, old q
    assert structure.check("K_a p & B_b q & !K_b q")


# -- structure files written and read back ---------------------------------------------------


PREDICATES = ["track(A1,p11_2)", "A1@A2", "q"]


def predicate_structures():
    told = KnowledgeTransformer(AGENTS, ["x"], "x <-> track(A1,p11_2)",
                                observables={"a": ["x"], "b": []},
                                postconditions={"A1@A2": "!A1@A2 & x", "new(1)": "x"})
    knowledge = KnowledgeStructure(PREDICATES, "track(A1,p11_2) | A1@A2",
                                   {"a": ["q"], "b": ["A1@A2"]}, actual=["A1@A2"])
    belief = BeliefStructure(PREDICATES, "true", {"a": "q <-> q'", "b": "A1@A2'"},
                             actual=["q"])
    return [knowledge, update(knowledge, told), belief, update(belief, told)]


@pytest.mark.parametrize("index", range(4))
def test_predicate_atoms_are_written_and_read_back_the_same(index):
    structure = predicate_structures()[index]
    assert same_structure(structure, read_back(structure))


def test_hidden_labels_keep_clear_of_atoms_starting_with_h():
    vocabulary = ["h", "h_", "h_0", "h0"]
    structure = KnowledgeStructure(vocabulary, "h | h_0", {"a": ["h"], "b": []})
    told = KnowledgeTransformer(AGENTS, ["x"], "x <-> h_", observables={"a": ["x"], "b": []},
                                postconditions={"h0": "x"})
    after = update(structure, told)
    data = json.loads(dumps_structure(after))
    assert not set(data["hidden"]) & set(vocabulary)
    assert same_structure(after, read_back(after))


FRESH_PROCESS = r"""
import json, sys
from del_core.io.structure_writing import dumps_structure
from del_core.io.structures import structure_file_from_dict
structure = structure_file_from_dict(json.loads(sys.stdin.read())).structure
sys.stdout.write(dumps_structure(structure))
"""


def test_several_updates_written_read_in_a_fresh_process_and_written_again():
    children = muddy_children.knowledge_structure(4)
    agents = children.agents
    peek = KnowledgeTransformer(agents, ["x"], "x <-> m1",
                                observables={a: ["x"] if a == "c1" else [] for a in agents})
    flip = KnowledgeTransformer(agents, ["y", "z"], "y -> K_c0 m1",
                                observables={a: ["y"] for a in agents},
                                postconditions={"m0": "z | m0", "new(1)": "y & !m2"},
                                designated="y")
    lie = BeliefTransformer(agents, ["w"], "true",
                            relations={a: "w <-> w'" if a == "c2" else "!w'" for a in agents},
                            postconditions={"A1@A2": "w"}, belief={"c0": "w'"})
    structure = update(update(children, peek), flip)
    structure = update(update(announce(structure, "m0 | m1"), lie), peek)
    text = dumps_structure(structure)
    again = subprocess.run([sys.executable, "-c", FRESH_PROCESS], input=text,
                           capture_output=True, text=True, check=True).stdout
    back = structure_file_from_dict(json.loads(again)).structure
    assert same_structure(structure, back)
    for formula in ("K_c1 m1", "B_c0 A1@A2", "K_c2 A1@A2", "C_{c0,c1} (m0 | m1)"):
        assert back.check(formula) == structure.check(formula)
    assert back.check("K_c1 m1 & B_c0 A1@A2")


# -- malformed structure files ----------------------------------------------------------------


BASE = {"format": "knowledge-structure", "agents": ["a"], "vocabulary": ["p", "q"],
        "hidden": ["h0"], "order": ["p", "h0", "q"], "law": "p & h0 | !p & !h0",
        "observables": {"a": ["h0"]}, "designated": "p"}


@pytest.mark.parametrize(("change", "place"), [
    ({"order": "p"}, "order"),
    ({"order": ["p", "p", "q"]}, "order[1]"),
    ({"order": ["p", "q"]}, "order"),
    ({"order": ["p", "h0", "r"]}, "order[2]"),
    ({"order": ["p", 1, "q"]}, "order[1]"),
    ({"order": ["p", "h0'", "q"]}, "order[1]"),
    ({"bdd": {}, "law": {"bdd": 0}}, "bdd"),
    ({"bdd": [["p", True]], "law": {"bdd": 0}}, "bdd[0]"),
    ({"bdd": [["r", False, True]], "law": {"bdd": 0}}, "bdd[0]"),
    ({"bdd": [["p", 1, True], ["q", False, True]], "law": {"bdd": 0}}, "bdd[0][1]"),
    ({"bdd": [["p", 0, True]], "law": {"bdd": 0}}, "bdd[0][1]"),
    ({"bdd": [["p", False, -1]], "law": {"bdd": 0}}, "bdd[0][2]"),
    ({"bdd": [["p", 0.0, True]], "law": {"bdd": 0}}, "bdd[0][1]"),
    ({"bdd": [[1, False, True]], "law": {"bdd": 0}}, "bdd[0]"),
    ({"bdd": [["p", False, True]], "law": {"bdd": 3}}, "law"),
    ({"bdd": [["p", False, True]], "law": {"bdd": True}}, "law"),
    ({"bdd": [["p", False, True]], "law": {"bdd": 0, "x": 1}}, "law"),
    ({"law": {"bdd": 0}}, "law"),
    ({"bdd": [["p", False, False]], "law": {"bdd": 0}}, "law"),
])
def test_malformed_order_and_node_tables_name_the_place(change, place):
    with pytest.raises(ModelError, match=rf"^s\.json: {re.escape(place)}: "):
        structure_file_from_dict(BASE | change, source="s.json")


@pytest.mark.parametrize("key", ["law", "designated"])
def test_a_law_or_designated_row_over_a_primed_variable_is_refused(key):
    # A law or designated set is over the state's variables: a row naming p' makes a law
    # over the twin (count_states then fails with KeyError; del-check says "internal
    # error"), and a designated set over p' where neither p nor !p holds.
    change = {"bdd": [["p'", False, True]], key: {"bdd": 0}}
    with pytest.raises(ModelError, match=rf"^s\.json: {key}"):
        structure = structure_file_from_dict(BASE | change, source="s.json").structure
        structure.n_worlds  # noqa: B018  (what breaks when it is accepted)


def test_a_hidden_label_like_an_encoded_twin_is_not_read_as_the_twin():
    data = {"format": "belief-structure", "agents": ["a"], "vocabulary": ["p"],
            "hidden": ["p__primed"], "law": "true", "relations": {"a": "p__primed"},
            "designated": "p"}
    try:
        structure = structure_file_from_dict(data, source="s.json").structure
    except ModelError:
        return  # refusing the label is fine
    relation = structure.relations["a"]
    assert relation == manager().var(structure.hidden[0]), "read as the twin p'"
    assert relation != manager().var(primed("p"))


# -- malformed symbolic event-model files ------------------------------------------------------


TOLD = {"format": "knowledge-transformer", "agents": ["a", "b"], "event_vocabulary": ["x"],
        "law": "x <-> p", "observables": {"a": ["x"], "b": []}}
LIE = {"format": "belief-transformer", "agents": ["a", "b"], "event_vocabulary": ["x"],
       "law": "x <-> p", "relations": {"a": "x <-> x'", "b": "true"}}


@pytest.mark.parametrize(("data", "place"), [
    (TOLD | {"observables": ["x"]}, "observables"),
    (TOLD | {"observables": {"a": "x", "b": []}}, "observables.a"),
    (TOLD | {"observables": {"a": [1], "b": []}}, r"observables.a\[0\]"),
    (LIE | {"relations": {"a": 1, "b": "true"}}, "relations.a"),
])
def test_transformer_file_errors_name_the_source_once(data, place):
    with pytest.raises(ModelError, match=rf"^t\.json: {place}: "):
        symbolic_event_model_from_dict(data, source="t.json")


@pytest.mark.parametrize(("data", "place"), [
    (LIE | {"relations": {"a": "x' &", "b": "true"}}, "relations.a"),
    (LIE | {"beliefs": {"a": "(x'"}}, "beliefs.a"),
    (TOLD | {"event_vocabulary": ["x &"]}, r"event_vocabulary(\[0\])?"),
    (TOLD | {"actual": ["x &"]}, r"actual(\[0\])?"),
    (TOLD | {"observables": {"a": ["x &"], "b": []}}, r"observables.a(\[0\])?"),
    (TOLD | {"postconditions": {"p q": "x"}}, "postconditions"),
    (TOLD | {"beliefs": {"c": "x'"}}, "beliefs"),
])
def test_transformer_file_syntax_errors_name_the_place(data, place):
    with pytest.raises(ModelError, match=rf"^t\.json: {place}") as raised:
        symbolic_event_model_from_dict(data, source="t.json")
    assert "__primed" not in str(raised.value)


def test_only_plain_event_atoms_are_primed_in_relations():
    # a belief relation primes plain names only: e(1)' and B@A' are refused, clearly
    with pytest.raises(ModelError, match=r"^relations\.a: .* does not parse \(a primed copy x' "
                       r"follows a plain name\)"):
        BeliefTransformer(["a"], ["e(1)", "B@A"], "true", relations={"a": "e(1)' & B@A'"})
    lie = BeliefTransformer(["a"], ["e1", "x"], "true", relations={"a": "e1' & x'"})
    assert lie.to_event_model().knowledge["a"].edge_count() == 4
