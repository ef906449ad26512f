"""Relations (partitions and sparse relations) and the basics of Kripke models."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import ModelError, UnknownAgentError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation, as_relation
from del_core.testing.models import partitions, sparse_relations


def pairs_of(relation) -> set[tuple[int, int]]:
    coo = relation.to_csr().tocoo()
    return set(zip(coo.row.tolist(), coo.col.tolist(), strict=True))


def naive_box(relation, extension) -> list[bool]:
    pairs = pairs_of(relation)
    return [all(extension[v] for x, v in pairs if x == w) for w in range(len(extension))]


def naive_diamond(relation, extension) -> list[bool]:
    pairs = pairs_of(relation)
    return [any(extension[v] for x, v in pairs if x == w) for w in range(len(extension))]


def with_extension(relations):
    """A relation over n worlds and a boolean extension over the same worlds."""
    return st.integers(1, 7).flatmap(lambda n: st.tuples(
        relations(n), st.lists(st.booleans(), min_size=n, max_size=n).map(np.array)))


# -- partitions ----------------------------------------------------------------------------------


def test_partition_labels_are_canonical():
    partition = Partition(np.array([7, 3, 7, 5]))
    assert partition.labels.tolist() == [0, 1, 0, 2]
    assert partition == Partition(np.array([0, 1, 0, 2]))
    assert hash(partition) == hash(Partition(np.array([1, 2, 1, 0])))
    assert partition.n_blocks == 3 and partition.n_worlds == 4
    assert [block.tolist() for block in partition.blocks()] == [[0, 2], [1], [3]]
    assert not partition.labels.flags.writeable


def test_partition_constructors():
    assert Partition.from_blocks([[2, 0], [1]], 3) == Partition(np.array([0, 1, 0]))
    assert Partition.identity(3).n_blocks == 3
    assert Partition.total(3).n_blocks == 1
    assert Partition.total(3).edge_count() == 9
    assert Partition.from_blocks([[0, 1], [2]], 3).edge_count() == 5
    with pytest.raises(ValueError, match="two blocks"):
        Partition.from_blocks([[0, 1], [1, 2]], 3)
    with pytest.raises(ValueError, match="no block"):
        Partition.from_blocks([[0, 1]], 3)
    with pytest.raises(ValueError, match="one-dimensional"):
        Partition(np.zeros((2, 2)))


def test_partition_successors_and_matrix():
    partition = Partition.from_blocks([[0, 2], [1]], 3)
    assert partition.successors(2).tolist() == [0, 2]
    assert pairs_of(partition) == {(0, 0), (0, 2), (2, 0), (2, 2), (1, 1)}


# -- sparse relations ------------------------------------------------------------------------------


def test_sparse_relation_basics():
    relation = SparseRelation.from_edges([(0, 1), (0, 1), (1, 2)], 3)
    assert relation.edge_count() == 2
    assert relation.edges().tolist() == [[0, 1], [1, 2]]
    assert relation.successors(0).tolist() == [1] and relation.successors(2).tolist() == []
    assert relation.box(np.array([False, False, False])).tolist() == [False, False, True]
    assert relation.diamond(np.array([True, True, True])).tolist() == [True, True, False]
    assert not relation.matrix.data.flags.writeable
    with pytest.raises(ValueError, match="square"):
        SparseRelation(sp.csr_matrix(np.ones((2, 3))))


def test_as_relation():
    dense = np.array([[True, False], [True, True]])
    relation = as_relation(dense)
    assert isinstance(relation, SparseRelation)
    assert relation.edges().tolist() == [[0, 0], [1, 0], [1, 1]]
    assert as_relation(relation) is relation
    assert as_relation(sp.csr_matrix(dense)) == relation


# -- both kinds agree ------------------------------------------------------------------------------


@given(with_extension(partitions))
def test_partition_and_its_sparse_form_agree(case):
    partition, extension = case
    sparse = SparseRelation(partition.to_csr())
    assert partition == sparse and sparse == partition
    assert partition.edge_count() == sparse.edge_count()
    assert partition.box(extension).tolist() == sparse.box(extension).tolist()
    assert partition.diamond(extension).tolist() == sparse.diamond(extension).tolist()
    assert partition.box(extension).tolist() == naive_box(partition, extension)
    for world in range(partition.n_worlds):
        assert partition.successors(world).tolist() == sparse.successors(world).tolist()


@given(with_extension(sparse_relations))
def test_sparse_box_and_diamond_are_the_definitions(case):
    relation, extension = case
    assert relation.box(extension).tolist() == naive_box(relation, extension)
    assert relation.diamond(extension).tolist() == naive_diamond(relation, extension)
    assert relation.diamond(extension).tolist() == (~relation.box(~extension)).tolist()


@given(st.integers(1, 7).flatmap(lambda n: st.tuples(
    partitions(n), st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))))
def test_restrict_agrees_between_kinds_and_with_the_definition(case):
    partition, keep = case
    sparse = SparseRelation(partition.to_csr())
    kept_partition, kept_sparse = partition.restrict(np.array(keep)), sparse.restrict(keep)
    assert isinstance(kept_partition, Partition)
    assert kept_partition == kept_sparse
    expected = {(i, j) for i, w in enumerate(keep) for j, v in enumerate(keep)
                if (w, v) in pairs_of(partition)}
    assert pairs_of(kept_sparse) == expected


def test_equality_across_kinds_and_sizes():
    assert Partition.total(2) == SparseRelation.from_edges([(0, 0), (0, 1), (1, 0), (1, 1)], 2)
    assert Partition.total(2) != SparseRelation.from_edges([(0, 0), (1, 1)], 2)
    assert Partition.total(2) != Partition.total(3)
    assert SparseRelation.from_edges([], 2) != SparseRelation.from_edges([], 3)
    assert Partition.total(2) != "not a relation"


# -- Kripke models ---------------------------------------------------------------------------------


def small_model(**changes) -> KripkeModel:
    fields = {
        "agents": ("a", "b"),
        "world_names": ("w0", "w1", "w2"),
        "atoms": ("p", "q"),
        "valuation": np.array([[True, False], [True, True], [False, False]]),
        "knowledge": {"a": Partition.from_blocks([[0, 1], [2]], 3),
                      "b": SparseRelation.from_edges([(0, 0), (0, 2), (1, 1), (2, 2)], 3)},
        "designated": (0,),
        "belief": {"a": SparseRelation.from_edges([(0, 1), (1, 1), (2, 2)], 3)},
    }
    fields.update(changes)
    return KripkeModel(**fields)


def test_model_lookups():
    model = small_model()
    assert model.n_worlds == 3
    assert model.world("w2") == 2
    assert model.atom_extension("q").tolist() == [False, True, False]
    assert model.atom_extension("never").tolist() == [False, False, False]
    assert model.true_atoms(1) == ("p", "q")
    assert model.belief_relation("a") is model.belief["a"]
    assert model.belief_relation("b") is model.knowledge["b"]
    assert model.designated_mask.tolist() == [True, False, False]
    assert not model.valuation.flags.writeable
    with pytest.raises(ModelError, match="unknown world 'w9'"):
        model.world("w9")
    with pytest.raises(UnknownAgentError, match="unknown agent 'z'"):
        model.knowledge_relation("z")
    with pytest.raises(TypeError):
        hash(model)


@pytest.mark.parametrize(("changes", "message"), [
    ({"agents": ("a", "a")}, "duplicate agent names"),
    ({"world_names": ("w0", "w0", "w2")}, "duplicate world names"),
    ({"atoms": ("p", "p")}, "duplicate atoms"),
    ({"knowledge": {"a": Partition.total(3)}}, r"missing for \['b'\]"),
    ({"belief": {"z": Partition.total(3)}}, r"unknown agents \['z'\]"),
    ({"designated": (3,)}, "designated world out of range"),
    ({"knowledge": {"a": Partition.total(2), "b": Partition.total(3)}}, "has 2 worlds"),
])
def test_model_validation(changes, message):
    with pytest.raises(ModelError, match=message):
        small_model(**changes)


def test_model_equality():
    model = small_model()
    assert model == small_model()
    reordered = small_model(atoms=("q", "p"), valuation=model.valuation[:, ::-1])
    assert reordered == model
    unused = small_model(atoms=("p", "q", "r"),
                         valuation=np.column_stack([model.valuation, np.zeros(3, bool)]))
    assert unused == model
    same_pairs = small_model(knowledge={"a": SparseRelation(model.knowledge["a"].to_csr()),
                                        "b": model.knowledge["b"]})
    assert same_pairs == model
    assert small_model(designated=(1,)) != model
    assert small_model(belief={}) != model
    assert small_model(world_names=("w0", "w1", "x")) != model
    assert small_model(valuation=np.zeros((3, 2), bool)) != model
    explicit = small_model(belief={"a": model.belief["a"], "b": model.knowledge["b"]})
    assert explicit == model  # an explicit belief equal to knowledge is the same model


def test_model_restrict_and_with_designated():
    model = small_model(designated=(0, 2))
    kept = model.restrict(np.array([True, True, False]))
    assert kept.world_names == ("w0", "w1") and kept.designated == (0,)
    assert kept.knowledge["a"] == Partition.total(2)
    assert kept.knowledge["b"].edges().tolist() == [[0, 0], [1, 1]]
    assert kept.belief["a"].edges().tolist() == [[0, 1], [1, 1]]
    reordered = model.restrict([2, 0])
    assert reordered.world_names == ("w2", "w0") and reordered.designated == (0, 1)
    assert reordered.knowledge["b"].edges().tolist() == [[0, 0], [1, 0], [1, 1]]
    empty_pointed = model.restrict([1])
    assert empty_pointed.designated == ()
    pointed = model.restrict([1, 2], designated=[1])
    assert pointed.designated == (0,)
    assert model.with_designated(["w1"]).designated == (1,)
    assert model.with_designated([2, "w0"]).designated == (0, 2)
