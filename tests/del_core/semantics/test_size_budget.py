"""The size budget in the product: the worlds, valuation entries and relation entries of
M ⊗ E are counted exactly before anything is built (so the budget is neither lax nor strict),
a product over budget is refused without being built, and the checker names the modality and
its nesting depth."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.budget import Budget
from del_core.errors import BudgetError
from del_core.models.event_builders import announcement_event
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics import product as kernel
from del_core.semantics.checker import Checker
from del_core.semantics.update import announce, product_update, product_with_origins
from del_core.syntax.formula import Top
from del_core.testing.events import event_models
from del_core.testing.models import kripke_models, partitions, sparse_relations

AGENTS = ("a", "b")
ATOMS = ("p", "q")


def stored_entries(model: KripkeModel) -> int:
    """What the model's relations store: one label per world for a partition, the pairs of a
    sparse relation, each distinct relation object once."""
    relations = {id(r): r for r in (*model.knowledge.values(), *model.belief.values())}
    return sum(r.n_worlds if isinstance(r, Partition) else r.edge_count()
               for r in relations.values())


def products():
    models = st.one_of(*[kripke_models(AGENTS, ATOMS, max_worlds=5, frames=frames,
                                       separate_beliefs=separate)
                         for frames in ("s5", "mixed") for separate in (False, True)])
    return st.tuples(models, event_models(AGENTS, ATOMS, max_events=3))


@given(products())
def test_the_budget_counts_the_product_exactly(case):
    model, event_model = case
    product, _, _ = product_with_origins(model, event_model)
    worlds, entries = product.n_worlds, stored_entries(product)
    atoms = len(product.atoms)
    exact = Budget(max_worlds=max(worlds, 1), max_relation_entries=max(entries, 1),
                   max_valuation_entries=max(worlds * atoms, 1))
    assert product_with_origins(model, event_model, budget=exact)[0] == product
    if entries > 1:
        with pytest.raises(BudgetError, match="relation entries") as caught:
            product_with_origins(model, event_model, budget=Budget(
                max_worlds=max(worlds, 1), max_relation_entries=entries - 1))
        assert caught.value.size == entries


def test_a_product_over_budget_is_never_built(monkeypatch):
    def no_building(self):
        raise AssertionError("the product was built")

    monkeypatch.setattr(kernel._RelationProduct, "build", no_building)
    model = KripkeModel(AGENTS, ("w0", "w1"), ("p",), np.array([[True], [False]]),
                        {"a": Partition.total(2), "b": SparseRelation.from_edges(
                            [(0, 0), (0, 1), (1, 0), (1, 1)], 2)}, designated=(0,))
    with pytest.raises(BudgetError) as caught:
        product_update(model, announcement_event("true", AGENTS),
                       budget=Budget(max_worlds=2, max_relation_entries=5))
    assert str(caught.value) == ("the product update would have 2 worlds and 6 relation "
                                 "entries: over the size budget of 5 relation entries")


def test_entries_of_a_partition_times_a_sparse_relation_without_listing_the_blocks():
    # A single block of a million worlds would be 10^12 pairs as a matrix; counting needs none.
    n = 1_000_000
    world_of, event_of = np.arange(n), np.zeros(n, dtype=np.int64)
    product = kernel._RelationProduct(Partition.total(n), SparseRelation.from_edges([], 1),
                                      world_of, event_of)
    assert product.entries == 0
    loop = kernel._RelationProduct(Partition.total(n), SparseRelation.from_edges([(0, 0)], 1),
                                   world_of, event_of)
    assert loop.entries == n * n


def doubling() -> tuple[KripkeModel, EventModel]:
    """Each update with E doubles the worlds and multiplies the relation entries by four."""
    edges = [(i, j) for block in ((0, 1), (2, 3)) for i in block for j in block]
    model = KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
                        np.array([[True], [False], [True], [False]]),
                        {"a": SparseRelation.from_edges(edges, 4)}, designated=(0,))
    event_model = EventModel(agents=("a",), event_names=("e0", "e1"),
                             preconditions=(Top(), Top()), postconditions=({}, {}),
                             knowledge={"a": Partition.total(2)}, designated=(0, 1))
    return model, event_model


def test_the_checker_names_the_nested_update_over_budget():
    model, event_model = doubling()
    checker = Checker(model, {"E": event_model}, budget=Budget(max_worlds=1000))
    assert checker.budget.max_relation_entries == 20_000
    with pytest.raises(BudgetError) as caught:
        checker.check("[E][E][E][E][E][E][E][E]p")
    assert str(caught.value) == ("[E] at nesting depth 6 (the product with event model 'E') "
                                 "would have 256 worlds and 32,768 relation entries: over the "
                                 "size budget of 20,000 relation entries")
    assert Checker(model, {"E": event_model}, budget=Budget(max_worlds=1000)).check(
        "[E][E][E][E][E]!K_a p")


def test_announcements_inside_formulas_keep_the_budget():
    model, event_model = doubling()
    small = Budget(max_worlds=10)
    with pytest.raises(BudgetError, match=r"\[E\] at nesting depth 4 .* 16 worlds"):
        Checker(model, {"E": event_model}, budget=small).check("[!p][E][E][E]p")
    with pytest.raises(BudgetError, match=r"\[E\] at nesting depth 2"):
        announce(model, "[E][E]p", event_models={"E": event_model}, budget=small)


def test_budget_values():
    assert Budget() == Budget(10_000_000, 200_000_000, 1_000_000_000)
    assert Budget(5, max_relation_entries=7).max_valuation_entries == 500
    for wrong in (0, -1, 2.5, True, None):
        with pytest.raises(ValueError, match="must be a positive integer"):
            Budget(max_worlds=wrong)
    with pytest.raises(ValueError, match="max_relation_entries must be a positive integer"):
        Budget(max_relation_entries=0)


def _relations(size: int):
    return st.one_of(partitions(size), sparse_relations(size))


@st.composite
def relation_products(draw):
    """A world relation, an event relation and the surviving pairs (ordered by world)."""
    n_worlds, n_events = draw(st.integers(1, 7)), draw(st.integers(1, 4))
    surviving = draw(st.lists(st.booleans(), min_size=n_worlds * n_events,
                              max_size=n_worlds * n_events))
    world_of, event_of = np.nonzero(np.array(surviving).reshape(n_worlds, n_events))
    return draw(_relations(n_worlds)), draw(_relations(n_events)), world_of, event_of


@pytest.mark.parametrize("chunk", [1, 3, 2**21])
@given(case=relation_products())
def test_the_kernel_is_the_definition_in_chunks_of_any_size(chunk, case):
    world_relation, event_relation, world_of, event_of = case
    pairs = range(len(world_of))
    worlds, events = world_relation.to_csr().toarray(), event_relation.to_csr().toarray()
    expected = {(k, j) for k in pairs for j in pairs
                if worlds[world_of[k], world_of[j]] and events[event_of[k], event_of[j]]}
    with pytest.MonkeyPatch.context() as patch:  # tiny chunks: every batch and chunk path
        patch.setattr(kernel, "_CHUNK", chunk)
        counted = kernel._RelationProduct(world_relation, event_relation, world_of, event_of)
        product = counted.build()
    assert {tuple(edge) for edge in np.argwhere(product.to_csr().toarray()).tolist()} == expected
    both_partitions = isinstance(product, Partition)
    assert counted.entries == (len(world_of) if both_partitions else len(expected))
