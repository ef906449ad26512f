"""The product kernel below the checker and the update: the same product either way, and the
checks (agents, event models defined through themselves) made before it, in models."""

from __future__ import annotations

import numpy as np
import pytest

from del_core.errors import ModelError, UpdateError
from del_core.models.event_builders import (
    factual_change_event,
    private_announcement_event,
    semi_private_announcement_event,
)
from del_core.models.events import EventModel, event_model_cycle
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import Checker
from del_core.semantics.product import product_model, relation_product
from del_core.semantics.update import product_with_origins
from del_core.syntax.formula import Atom, EventUpdate, Top, as_formula

AGENTS = ("a", "b")


def coin(sparse: bool) -> KripkeModel:
    b = (SparseRelation.from_edges([(0, 0), (0, 1), (1, 0), (1, 1)], 2) if sparse
         else Partition.total(2))
    return KripkeModel(AGENTS, ("h", "t"), ("p",), np.array([[True], [False]]),
                       {"a": Partition.identity(2), "b": b}, designated=(0,))


EVENTS = [
    semi_private_announcement_event("p", "a", AGENTS),
    private_announcement_event("p", "a", AGENTS),
    factual_change_event({"q": "p", "p": False}, AGENTS),
]


@pytest.mark.parametrize("sparse", [False, True])
@pytest.mark.parametrize("event_model", EVENTS, ids=["semi-private", "private", "change"])
def test_kernel_update_and_checker_build_the_same_product(sparse, event_model):
    model = coin(sparse)
    checker = Checker(model, {"E": event_model})
    kernel, world_of, event_of = product_model(model, event_model,
                                               checker.preconditions(event_model),
                                               checker.extension)
    update, update_world_of, update_event_of = product_with_origins(model, event_model)
    inside = checker.after_update("E")
    assert kernel == update == inside.checker.model
    assert world_of.tolist() == update_world_of.tolist() == inside.world_of.tolist()
    assert event_of.tolist() == update_event_of.tolist() == inside.event_of.tolist()


def test_relation_product_of_partitions_is_a_partition():
    world_of, event_of = np.array([0, 0, 1]), np.array([0, 1, 1])
    product = relation_product(Partition.total(2), Partition.identity(2), world_of, event_of)
    assert product == Partition.from_blocks([[0], [1, 2]], 3)


def test_agents_are_checked_before_the_kernel():
    other = semi_private_announcement_event("p", "a", ("a", "c"))
    with pytest.raises(UpdateError, match=r"agents must be the model's \(a, b\): missing "
                       r"agents 'b'; agents not in the model 'c'"):
        product_with_origins(coin(False), other)
    with pytest.raises(UpdateError, match="missing agents 'b'"):
        Checker(coin(False), {"E": other}).after_update("E")
    EVENTS[0].check_agents(("b", "a"))  # the order does not matter


def _using(*names: str) -> EventModel:
    pre = Top()
    for name in names:
        pre = EventUpdate(name, "e", pre)
    return EventModel(AGENTS, ("e",), (pre,), ({},),
                      {agent: Partition.total(1) for agent in AGENTS}, (0,))


def test_event_models_defined_through_themselves_are_found_in_models():
    event_models = {"E": _using("F"), "F": _using("G"), "G": _using("E"), "H": _using()}
    assert _using("F", "G").event_models_used() == frozenset({"F", "G"})
    assert event_model_cycle("E", event_models) == ("E", "F", "G", "E")
    assert event_model_cycle("H", event_models) is None
    with pytest.raises(ModelError, match=r"'E' is defined in terms of itself \(E -> F -> G -> E\)"):
        Checker(coin(False), event_models).extension(EventUpdate("E", "e", Atom("p")))


def test_worlds_by_name_or_index_and_formulas_by_text_or_node():
    model = coin(False)
    assert model.world("t") == model.world(1) == 1
    with pytest.raises(ModelError, match="unknown world 'x'"):
        model.world("x")
    with pytest.raises(ModelError, match="world index 2 out of range: the model has 2 worlds"):
        model.world(2)
    with pytest.raises(TypeError):
        model.world(True)
    assert as_formula("p") == as_formula(Atom("p")) == Atom("p")
