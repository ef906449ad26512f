"""The checker lends its memo to the product it builds for [E:e]: preconditions already
evaluated are not evaluated again, and what the product evaluated is there afterwards."""

from __future__ import annotations

import numpy as np
import pytest

from del_core.models.event_builders import announcement_event
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_with_origins
from del_core.syntax.parser import parse


def coin() -> KripkeModel:
    return KripkeModel(("a", "b"), ("h", "t"), ("p",), np.array([[True], [False]]),
                       {"a": Partition.identity(2), "b": Partition.total(2)}, (0,))


def test_preconditions_are_evaluated_in_the_callers_memo():
    events = {"E": announcement_event(parse("K_a p"), ("a", "b"))}
    checker = Checker(coin(), events)
    assert checker.check("[E:e] K_b p")
    before = checker.computed
    checker.extension("K_a p")  # the precondition: evaluated while building the product
    assert checker.computed == before


def test_a_checker_of_another_model_is_refused():
    model = coin()
    event_model = announcement_event(parse("p"), ("a", "b"))
    with pytest.raises(ValueError, match="checker must be one of this model"):
        product_with_origins(model, event_model, checker=Checker(coin()))
    product, world_of, _ = product_with_origins(model, event_model, checker=Checker(model))
    assert product.world_names == ("h.e",) and world_of.tolist() == [0]
