"""A chain of nested updates refused before its first product when the events with
precondition ``true`` alone grow it past the budget (``del_core.semantics.forced_growth``):
refused at the same depth as building would refuse it, without building, and never a chain
that building would accept (the forced size is a lower bound)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.budget import Budget
from del_core.errors import BudgetError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics import model_checker
from del_core.semantics.checker import Checker
from del_core.semantics.forced_growth import forced_sizes
from del_core.semantics.product import product_model
from del_core.syntax.formula import Atom, Top
from del_core.syntax.parser import parse
from del_core.testing.events import event_models
from del_core.testing.models import kripke_models


def doubling() -> tuple[KripkeModel, EventModel]:
    model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
                        {"a": Partition.total(2)}, (0,))
    split = EventModel(("a",), ("e0", "e1"), (Top(), Top()), ({}, {}),
                       {"a": Partition.total(2)}, (0, 1))
    return model, split


def test_a_doubling_chain_is_refused_before_any_product_is_built(monkeypatch):
    model, split = doubling()
    built = []
    original = model_checker.product_model

    def counting(*args, **kwargs):
        built.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(model_checker, "product_model", counting)
    checker = Checker(model, {"E": split}, budget=Budget(max_worlds=1000))
    try:
        checker.check(parse("[E]" * 12 + "p"))
        raise AssertionError("not refused")
    except BudgetError as error:
        assert str(error) == ("[E] at nesting depth 7 (the product with event model 'E') would "
                              "have 256 worlds and 65,536 relation entries: over the size "
                              "budget of 20,000 relation entries")
    assert built == []


def test_a_chain_whose_preconditions_prune_is_not_refused():
    """One event keeps every world, the other only p-worlds and makes p false: the forced part
    grows by one world a step, the real product stays small; the chain is checked."""
    model, _ = doubling()
    pruning = EventModel(("a",), ("keep", "only_p"), (Top(), Atom("p")),
                         ({}, {"p": parse("false")}), {"a": Partition.identity(2)}, (0,))
    checker = Checker(model, {"E": pruning}, budget=Budget(max_worlds=100))
    assert checker.check(parse("[E]" * 10 + "true"))


@settings(max_examples=40, deadline=None)
@given(kripke_models(max_worlds=4), st.data())
def test_the_forced_size_never_exceeds_the_product(model, data):
    events = data.draw(event_models(agents=model.agents, atoms=model.atoms, max_events=3))
    node = parse("[E]true")
    sizes = forced_sizes(model, node, {"E": events}.get)
    if not sizes:
        return
    checker = Checker(model, {"E": events})
    product, _, _ = product_model(model, events, checker.preconditions(events),
                                  checker.extension)
    entries = max(product.knowledge_relation(a).to_csr().nnz for a in model.agents)
    _, _, worlds, relation_entries = sizes[0]
    assert worlds <= product.n_worlds and relation_entries <= entries
