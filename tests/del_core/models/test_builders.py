"""Model builders: interpreted-systems observation models and hand-made models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import ModelError
from del_core.io import load_model
from del_core.models.builders import (
    MAX_OBSERVATION_ATOMS,
    from_indistinguishability,
    from_observations,
)
from del_core.models.relations import Partition, SparseRelation

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def muddy_observations(n: int) -> tuple[dict[str, list[str]], list[str]]:
    atoms = [f"m{i}" for i in range(n)]
    return {f"c{i}": [m for j, m in enumerate(atoms) if j != i] for i in range(n)}, atoms


# -- from_observations ---------------------------------------------------------------------------


def test_muddy_children_equals_the_example_file():
    sees, atoms = muddy_observations(3)
    model = from_observations(sees, atoms, actual="w110")
    assert model == load_model(EXAMPLES / "muddy3.json")
    assert model.world_names == ("w000", "w001", "w010", "w011", "w100", "w101", "w110", "w111")
    assert model.worlds_where("m0") == ("w100", "w101", "w110", "w111")


def test_muddy_children_statically():
    sees, atoms = muddy_observations(4)
    model = from_observations(sees, atoms, actual={"m0", "m2"})
    assert model.world_names[model.designated[0]] == "w1010"
    nobody_knows = " & ".join(f"!Kw_c{i} m{i}" for i in range(4))
    assert model.check(nobody_knows)
    assert model.check("K_c0 m2 & K_c1 (m0 & m2) & !K_c0 m0")


@given(st.integers(1, 5).flatmap(lambda n: st.tuples(
    st.just(n), st.lists(st.sets(st.integers(0, n - 1)), min_size=1, max_size=3))))
def test_agents_confuse_exactly_the_worlds_that_agree_on_what_they_observe(case):
    n, observed = case
    atoms = [f"p{k}" for k in range(n)]
    sees = {f"a{i}": [atoms[k] for k in sorted(seen)] for i, seen in enumerate(observed)}
    model = from_observations(sees, atoms)
    assert model.designated == tuple(range(2 ** n))
    for agent, seen in sees.items():
        relation = model.knowledge[agent]
        assert isinstance(relation, Partition)
        columns = [atoms.index(atom) for atom in seen]
        for w in range(model.n_worlds):
            same = [v for v in range(model.n_worlds)
                    if (model.valuation[w, columns] == model.valuation[v, columns]).all()]
            assert relation.successors(w).tolist() == same


def test_observing_nothing_or_everything():
    model = from_observations({"blind": [], "seer": ["p", "q"]}, ["p", "q"])
    assert model.knowledge["blind"] == Partition.total(4)
    assert model.knowledge["seer"] == Partition.identity(4)


def test_given_worlds_as_matrix_or_as_atom_sets():
    rows = np.array([[True, False], [False, True], [True, True]])
    by_matrix = from_observations({"a": ["p"]}, ["p", "q"], worlds=rows, actual="w11")
    by_sets = from_observations({"a": ["p"]}, ["p", "q"], worlds=[{"p"}, ["q"], ("p", "q")],
                                actual={"q", "p"})
    assert by_matrix == by_sets
    assert by_sets.world_names == ("w10", "w01", "w11")
    assert by_sets.designated == (2,)
    assert by_sets.knowledge["a"] == Partition.from_blocks([[0, 2], [1]], 3)


def test_names_can_be_given():
    model = from_observations({"a": []}, ["p"], names=["dry", "wet"], actual="wet")
    assert model.world_names == ("dry", "wet") and model.designated == (1,)


def test_atom_forms_are_normalised():
    model = from_observations({"A1": ["A2 @ A1"]}, ["A1@A2", "track(A1, p11_1)"])
    assert model.atoms == ("A1@A2", "track(A1,p11_1)")
    assert model.knowledge["A1"] == Partition(np.array([0, 0, 1, 1]))


def test_many_observed_atoms_use_the_general_path():
    n = 70
    atoms = [f"p{k}" for k in range(n)]
    rng = np.random.default_rng(3)
    rows = rng.random((6, n)) < 0.5
    rows[3] = rows[1]
    rows[3, 0] = not rows[1, 0]  # differs from row 1 only in p0, which b does not see
    model = from_observations({"a": atoms, "b": atoms[1:]}, atoms, worlds=rows,
                              names=[f"v{k}" for k in range(6)])
    assert model.knowledge["a"] == Partition.identity(6)
    assert model.knowledge["b"].successors(1).tolist() == [1, 3]


def test_sixteen_children():
    sees, atoms = muddy_observations(16)
    model = from_observations(sees, atoms, actual="w" + "1" * 16)
    assert model.n_worlds == 2 ** 16
    assert model.world_names[-1] == "w" + "1" * 16 and model.designated == (2 ** 16 - 1,)
    assert all(model.knowledge[agent].n_blocks == 2 ** 15 for agent in model.agents)
    assert model.knowledge["c15"].successors(0).tolist() == [0, 1]
    assert model.knowledge["c0"].successors(0).tolist() == [0, 2 ** 15]


@pytest.mark.parametrize(("call", "message"), [
    (lambda: from_observations({"a": ["r"]}, ["p"]), "agent 'a' observes 'r', which is not"),
    (lambda: from_observations({"a": []}, ["p", "p"]), "duplicate atoms"),
    (lambda: from_observations({"a": []}, ["p q"]), r"atoms\[0\]: 'p q' is not an atom"),
    (lambda: from_observations({"K_a": []}, ["p"]), "invalid agent name 'K_a'"),
    (lambda: from_observations({"a": []}, ["p"], actual="w7"), "actual: unknown world 'w7'"),
    (lambda: from_observations({"a": []}, ["p"], worlds=[["p"]], actual=[]),
     "no world has exactly the atoms"),
    (lambda: from_observations({"a": []}, ["p"], worlds=[["p"], ["p"]]),
     "two worlds have the same valuation"),
    (lambda: from_observations({"a": []}, ["p"], worlds=["p"]), "got the string 'p'"),
    (lambda: from_observations({"a": []}, ["p"], worlds=[["q"]]), "'q' is not one of"),
    (lambda: from_observations({"a": []}, ["p"], worlds=np.ones((2, 2))), "1 columns"),
    (lambda: from_observations({"a": []}, ["p"], names=["x"]), "1 names for 2 worlds"),
    (lambda: from_observations({}, [f"p{k}" for k in range(MAX_OBSERVATION_ATOMS + 1)]),
     "pass worlds= explicitly"),
])
def test_observation_errors(call, message):
    with pytest.raises(ModelError, match=message):
        call()


# -- from_indistinguishability -------------------------------------------------------------------


def test_hand_made_model_with_beliefs():
    calls = []

    def same(agent, w, v):
        calls.append((agent, w, v))
        return agent == "b" or w == v

    model = from_indistinguishability(
        ["sun", "rain", "snow"], {"sun": ["dry", "warm"], "snow": ["cold"]}, ["a", "b"], same,
        believes=lambda agent, w, v: v == "sun", designated=["rain"])
    assert len(calls) == 2 * 3 * 3
    assert model.atoms == ("cold", "dry", "warm")
    assert model.worlds_where("dry") == ("sun",)
    assert model.knowledge["a"] == Partition.identity(3)
    assert model.knowledge["b"] == Partition.total(3)
    assert isinstance(model.belief["a"], SparseRelation)
    assert model.belief["a"].edges().tolist() == [[0, 0], [1, 0], [2, 0]]
    assert model.designated == (1,)
    assert model.check("K_a !dry & B_a dry & B_b dry & !K_b dry")


def test_non_equivalences_stay_sparse_and_everything_is_designated_by_default():
    model = from_indistinguishability(["w0", "w1"], {}, ["a"],
                                      lambda agent, w, v: v == "w1")
    assert isinstance(model.knowledge["a"], SparseRelation)
    assert model.knowledge["a"].edges().tolist() == [[0, 1], [1, 1]]
    assert model.designated == (0, 1)
    assert model.belief == {}


@pytest.mark.parametrize(("arguments", "message"), [
    ((["w 0"], {}, ["a"]), "invalid world name 'w 0'"),
    ((["", "w"], {}, ["a"]), "invalid world name ''"),
    ((["w", "w"], {}, ["a"]), "duplicate world names"),
    ((["w"], {"v": ["p"]}, ["a"]), r"valuation: unknown worlds \['v'\]"),
    ((["w"], {"w": ["p q"]}, ["a"]), "'p q' is not an atom"),
    ((["w"], {}, ["a", "a"]), "duplicate agents"),
])
def test_indistinguishability_errors(arguments, message):
    with pytest.raises(ModelError, match=message):
        from_indistinguishability(*arguments, lambda agent, w, v: True)


def test_unknown_designated_world():
    with pytest.raises(ModelError, match=r"designated: unknown worlds \['x'\]"):
        from_indistinguishability(["w"], {}, ["a"], lambda agent, w, v: True, designated="x")
