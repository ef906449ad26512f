"""Properties of the product update on random models and random event models: it agrees with the
naive reference update, the trivial event model changes nothing, an announcement is the update
with the one-event model, updates respect bisimulation, and public announcement logic's
reduction axioms hold."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from reference_semantics import evaluate, kripke_model, plain_model, reference_product_update

from del_core.errors import UpdateError
from del_core.models.event_builders import announcement_event
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.bisimilarity import bisimilar
from del_core.semantics.bisimulation import bisimulation_classes, contract
from del_core.semantics.checker import extension
from del_core.semantics.update import announce, product_update, product_with_origins
from del_core.syntax.formula import Announcement, Top
from del_core.testing.events import event_models
from del_core.testing.formulas import formulas as library_formulas
from del_core.testing.models import kripke_models as library_kripke_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")


def kripke_models(max_worlds: int = 5) -> st.SearchStrategy[KripkeModel]:
    """Models of every frame class, with and without separate (KD45) beliefs."""
    return st.one_of(*[
        library_kripke_models(AGENTS, ATOMS, max_worlds=max_worlds, frames=frames,
                              separate_beliefs=separate)
        for frames in ("s5", "mixed") for separate in (False, True)
    ])


formulas = library_formulas(AGENTS, ATOMS, max_depth=3)


def renamed(model: KripkeModel, suffix: str) -> KripkeModel:
    return KripkeModel(model.agents, tuple(name + suffix for name in model.world_names),
                       model.atoms, model.valuation, model.knowledge, model.designated,
                       model.belief)


# -- the vectorised product is the definition ---------------------------------------------------


@given(kripke_models(), event_models(AGENTS, ("p", "q", "r")))
def test_product_agrees_with_the_reference_update(model, event_model):
    product, world_of, event_of = product_with_origins(model, event_model)
    assert plain_model(product) == reference_product_update(plain_model(model), event_model)
    assert list(product.world_names) == [
        f"{model.world_names[w]}.{event_model.event_names[e]}"
        for w, e in zip(world_of.tolist(), event_of.tolist(), strict=True)]


@given(kripke_models(max_worlds=4),
       st.lists(event_models(AGENTS, ATOMS, max_events=2), min_size=2, max_size=3))
def test_sequences_of_updates_agree_with_the_reference(model, sequence):
    plain = plain_model(model)
    for event_model in sequence:
        model, _, _ = product_with_origins(model, event_model)
        plain = reference_product_update(plain, event_model)
        assert plain_model(model) == plain


@given(kripke_models(), event_models(AGENTS, ATOMS), formulas)
def test_formulas_after_an_update_agree_with_the_reference(model, event_model, formula):
    product, _, _ = product_with_origins(model, event_model)
    reference = kripke_model(reference_product_update(plain_model(model), event_model))
    assert reference.world_names == product.world_names
    fast = extension(product, formula)
    assert fast.tolist() == [evaluate(reference, w, formula) for w in range(reference.n_worlds)]




@given(kripke_models(), event_models(AGENTS, ATOMS))
def test_product_update_raises_exactly_when_no_designated_pair_survives(model, event_model):
    product, _, _ = product_with_origins(model, event_model)
    if product.designated:
        assert product_update(model, event_model) == product
    else:
        with pytest.raises(UpdateError, match="no designated world survives"):
            product_update(model, event_model)


# -- laws -----------------------------------------------------------------------------------------


@st.composite
def trivial_event_models(draw) -> EventModel:
    """One event, pre true, no change, reflexive for everyone (as a partition or an edge)."""
    kinds = st.sampled_from([Partition.total(1), SparseRelation.from_edges([(0, 0)], 1)])
    believers = draw(st.lists(st.sampled_from(AGENTS), unique=True))
    return EventModel(agents=AGENTS, event_names=("e",), preconditions=(Top(),),
                      postconditions=({},), knowledge={a: draw(kinds) for a in AGENTS},
                      belief={a: draw(kinds) for a in believers}, designated=(0,))


@given(kripke_models(), trivial_event_models())
def test_the_trivial_event_model_changes_nothing_but_names(model, event_model):
    product = product_update(model, event_model)
    assert product == renamed(model, ".e")
    for w in range(model.n_worlds):
        assert bisimilar(model, w, product, w)


@given(kripke_models(), formulas)
def test_announcement_is_the_update_with_the_one_event_model(model, formula):
    try:
        announced = announce(model, formula)
    except UpdateError:
        with pytest.raises(UpdateError):
            product_update(model, announcement_event(formula, AGENTS))
        return
    updated = product_update(model, announcement_event(formula, AGENTS))
    assert updated == renamed(announced, ".e")
    for w in announced.designated:
        assert bisimilar(announced, w, updated, w)


@given(kripke_models(), event_models(AGENTS, ATOMS))
def test_product_update_respects_bisimulation(model, event_model):
    contracted = contract(model)
    classes = bisimulation_classes(model)
    product, world_of, event_of = product_with_origins(model, event_model)
    quotient, quotient_world_of, quotient_event_of = product_with_origins(contracted,
                                                                          event_model)
    position = {(int(w), int(e)): k for k, (w, e) in
                enumerate(zip(quotient_world_of, quotient_event_of, strict=True))}
    for k, (w, e) in enumerate(zip(world_of.tolist(), event_of.tolist(), strict=True)):
        twin = position[(int(classes[w]), e)]
        assert bisimilar(product, k, quotient, twin)


@given(kripke_models(), formulas, formulas)
def test_announce_agrees_with_the_checker_on_announcement_formulas(model, announced, formula):
    holds = extension(model, announced)
    assume(holds.any())
    after = model.with_designated(np.flatnonzero(holds))
    mapped = np.ones(model.n_worlds, dtype=bool)
    mapped[holds] = extension(announce(after, announced), formula)
    assert extension(model, Announcement(announced, formula)).tolist() == mapped.tolist()


