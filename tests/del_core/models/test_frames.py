"""Frame checks: hand cases, agreement with the set-based definitions, models and reports."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp
from hypothesis import given
from hypothesis import strategies as st

from del_core.io import load_model
from del_core.models.frames import (
    equivalence_partition,
    frame_name,
    frame_report,
    is_equivalence,
    is_euclidean,
    is_kd45,
    is_reflexive,
    is_s5,
    is_serial,
    is_symmetric,
    is_transitive,
)
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.testing.models import kd45_relations, partitions, sparse_relations

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def pairs_of(relation: SparseRelation) -> set[tuple[int, int]]:
    return {(int(w), int(v)) for w, v in relation.edges()}


def naive_properties(relation: SparseRelation) -> dict[str, bool]:
    """The textbook definitions, by loops over pairs."""
    worlds = range(relation.n_worlds)
    pairs = pairs_of(relation)
    return {
        "reflexive": all((w, w) in pairs for w in worlds),
        "symmetric": all((v, w) in pairs for w, v in pairs),
        "transitive": all((w, u) in pairs for w, v in pairs for x, u in pairs if x == v),
        "euclidean": all((v, u) in pairs for w, v in pairs for x, u in pairs if x == w),
        "serial": all(any(x == w for x, _ in pairs) for w in worlds),
    }


def fast_properties(relation: object) -> dict[str, bool]:
    return {
        "reflexive": is_reflexive(relation),
        "symmetric": is_symmetric(relation),
        "transitive": is_transitive(relation),
        "euclidean": is_euclidean(relation),
        "serial": is_serial(relation),
    }


def edges(pairs: list[tuple[int, int]], n: int) -> SparseRelation:
    return SparseRelation.from_edges(pairs, n)


# -- hand cases -----------------------------------------------------------------------------------


def test_each_property_on_small_relations():
    chain = edges([(0, 1), (1, 2)], 3)
    assert fast_properties(chain) == {"reflexive": False, "symmetric": False,
                                      "transitive": False, "euclidean": False,
                                      "serial": False}
    closed = edges([(0, 1), (1, 2), (0, 2), (2, 2)], 3)
    assert is_transitive(closed) and is_serial(closed) and not is_euclidean(closed)
    believes_one = edges([(0, 1), (1, 1), (2, 1)], 3)
    assert is_serial(believes_one) and is_transitive(believes_one)
    assert is_euclidean(believes_one) and not is_reflexive(believes_one)
    loops = edges([(0, 0), (1, 1)], 2)
    assert is_equivalence(loops)
    swap = edges([(0, 1), (1, 0)], 2)
    assert is_symmetric(swap) and not is_transitive(swap) and is_serial(swap)
    empty = edges([], 2)
    assert is_symmetric(empty) and is_transitive(empty) and is_euclidean(empty)
    assert not is_serial(empty) and not is_reflexive(empty)


def test_partitions_have_every_property():
    for partition in (Partition.total(4), Partition.identity(3),
                      Partition.from_blocks([[0, 2], [1]], 3)):
        assert all(fast_properties(partition).values())
        assert is_s5(partition) and is_kd45(partition)
        assert frame_name(partition) == "S5"


def test_frame_names():
    assert frame_name(edges([(0, 0), (1, 1), (0, 1), (1, 0)], 2)) == "S5"
    assert frame_name(edges([(0, 1), (1, 1)], 2)) == "KD45"
    assert frame_name(edges([(0, 0), (1, 1), (0, 1)], 2)) == "S4"
    assert frame_name(edges([(0, 1), (1, 1)], 3)) == "K45"
    assert frame_name(edges([(0, 1), (1, 2), (0, 2), (2, 2)], 3)) == "KD4"
    assert frame_name(edges([(0, 1)], 2)) == "K4"  # not euclidean: 0R1 needs 1R1
    assert frame_name(edges([(0, 1), (1, 2), (0, 2)], 3)) == "K4"
    assert frame_name(edges([(0, 0), (1, 1), (0, 1), (1, 2), (2, 2)], 3)) == "T"
    assert frame_name(edges([(0, 1), (1, 0), (0, 0)], 2)) == "KD"
    assert frame_name(edges([(0, 1), (1, 2)], 3)) == "K"


def test_matrices_are_accepted():
    dense = np.array([[True, True], [False, True]])
    assert is_reflexive(dense) and is_transitive(dense) and not is_symmetric(dense)
    assert frame_name(sp.csr_matrix(dense)) == "S4"


# -- agreement with the definitions ----------------------------------------------------------------


@given(st.integers(1, 6).flatmap(sparse_relations))
def test_sparse_checks_agree_with_the_definitions(relation):
    assert fast_properties(relation) == naive_properties(relation)


@given(st.integers(1, 6).flatmap(kd45_relations))
def test_kd45_relations_are_kd45(relation):
    assert is_kd45(relation)


@given(st.integers(1, 7).flatmap(partitions))
def test_equivalence_partition_recovers_the_blocks(partition):
    as_edges = SparseRelation(partition.to_csr())
    assert is_equivalence(as_edges)
    recovered = equivalence_partition(as_edges)
    assert isinstance(recovered, Partition)
    assert np.array_equal(recovered.labels, partition.labels)
    assert equivalence_partition(partition) is partition


@given(st.integers(1, 6).flatmap(sparse_relations))
def test_equivalence_partition_is_none_exactly_for_non_equivalences(relation):
    result = equivalence_partition(relation)
    assert (result is None) == (not is_equivalence(relation))
    if result is not None:
        assert result == relation


# -- models ---------------------------------------------------------------------------------------


def belief_model() -> KripkeModel:
    return KripkeModel(
        agents=("a", "b"),
        world_names=("w0", "w1", "w2"),
        atoms=("p",),
        valuation=np.array([[True], [False], [False]]),
        knowledge={"a": Partition.total(3), "b": edges([(0, 0), (1, 1), (2, 2), (0, 1)], 3)},
        designated=(0,),
        belief={"a": edges([(0, 1), (1, 1), (2, 1)], 3)},
    )


def test_models():
    muddy = load_model(EXAMPLES / "muddy3.json")
    assert is_s5(muddy) and is_kd45(muddy)
    model = belief_model()
    assert not is_s5(model)  # b's knowledge is S4 only
    assert not is_kd45(model)  # b believes by its knowledge relation, not euclidean
    robots = load_model(EXAMPLES / "two_robots.json")
    assert is_s5(robots) and is_kd45(robots)


def test_frame_report():
    report = frame_report(belief_model())
    assert set(report) == {"a", "b"}
    assert report["a"]["knowledge"] == {
        "representation": "partition", "reflexive": True, "symmetric": True,
        "transitive": True, "euclidean": True, "serial": True, "frame": "S5"}
    assert report["a"]["belief"] == {
        "representation": "edges", "reflexive": False, "symmetric": False,
        "transitive": True, "euclidean": True, "serial": True, "frame": "KD45",
        "explicit": True}
    assert report["b"]["knowledge"]["frame"] == "S4"
    assert report["b"]["belief"] == {**report["b"]["knowledge"], "explicit": False}
