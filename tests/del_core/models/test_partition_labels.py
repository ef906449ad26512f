"""Partition labels are canonical (blocks numbered by first appearance) on every path."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from del_core.models.relations import Partition


def canonical_by_sorting(labels: np.ndarray) -> np.ndarray:
    _, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
    rank = np.empty(len(first), dtype=np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))
    return rank[inverse]


label_lists = st.lists(st.integers(-3, 40), min_size=1, max_size=40) | st.lists(
    st.integers(0, 10**9), min_size=1, max_size=10)


@given(label_lists)
def test_labels_match_the_sorting_definition(labels):
    array = np.array(labels, dtype=np.int64)
    assert Partition(array).labels.tolist() == canonical_by_sorting(array).tolist()


@given(label_lists)
def test_same_blocks_as_given(labels):
    array = np.array(labels, dtype=np.int64)
    result = Partition(array).labels
    assert np.array_equal(result[:, None] == result[None, :], array[:, None] == array[None, :])


def test_examples():
    assert Partition(np.array([3, 3, 1, 0])).labels.tolist() == [0, 0, 1, 2]
    assert Partition(np.array([0, 1, 0, 2])).labels.tolist() == [0, 1, 0, 2]
    assert Partition(np.array([1, 0])).labels.tolist() == [0, 1]
    assert Partition(np.array([], dtype=np.int64)).n_blocks == 0
