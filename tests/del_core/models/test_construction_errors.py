"""Misused constructors raise del_core's own errors (``DelError`` subclasses, still
``ValueError``), naming the value: relations, the size budget and the search budget."""

from __future__ import annotations

import numpy as np
import pytest

from del_core import Budget, DelError, ModelError, PlanningError
from del_core.models.relations import Partition, SparseRelation
from del_core.planning.search import SearchBudget


@pytest.mark.parametrize(("build", "error", "message"), [
    (lambda: Partition(np.zeros((2, 2))), ModelError, "Partition: the labels must be one-"),
    (lambda: Partition.from_blocks([[0, 1], [1]], 2), ModelError, "world 1 stands in two"),
    (lambda: Partition.from_blocks([[0]], 2), ModelError, "world 1 stands in no block"),
    (lambda: SparseRelation(np.zeros((2, 3))), ModelError, "must be square, not 2 x 3"),
    (lambda: Budget(max_worlds=-1), ModelError, "Budget.max_worlds must be a positive"),
    (lambda: SearchBudget(max_nodes=0), PlanningError, "SearchBudget.max_nodes must be"),
    (lambda: SearchBudget(max_seconds=-1.0), PlanningError, "SearchBudget.max_seconds must"),
])
def test_a_misused_constructor_raises_a_del_error_naming_it(build, error, message):
    with pytest.raises(error, match=message) as caught:
        build()
    assert isinstance(caught.value, DelError) and isinstance(caught.value, ValueError)


@pytest.mark.parametrize(("valuation", "message"), [
    (np.zeros((2, 2)), r"valuation: 1 worlds x 1 atoms, not shape \(2, 2\)"),
    (np.zeros(5), r"valuation: 1 worlds x 1 atoms, not shape \(5,\)"),
    ("abc", r"valuation: truth values \(booleans or 0/1\), not <U3"),
])
def test_a_valuation_of_the_wrong_shape_or_kind_is_a_model_error(valuation, message):
    from del_core import KripkeModel

    with pytest.raises(ModelError, match=message):
        KripkeModel(("a",), ("w0",), ("p",), valuation, {"a": Partition.total(1)}, (0,))
