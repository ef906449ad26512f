"""Canonical states: bisimilar pointed models get one key, others different keys."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.models.renaming import rename_worlds
from del_core.planning import canonical_state
from del_core.semantics.bisimilarity import bisimilar_models
from del_core.testing import kripke_models

MODELS = kripke_models(agents=("a", "b"), atoms=("p", "q"), max_worlds=5,
                       frames="mixed")


def _shuffled(model, seed):
    """The same model with its worlds in another order and renamed."""
    order = np.random.default_rng(seed).permutation(model.n_worlds)
    moved = model.restrict(order)
    return rename_worlds(moved, [f"x{k}" for k in range(model.n_worlds)])


@settings(max_examples=60)
@given(MODELS, st.integers(0, 1000))
def test_a_reordered_copy_has_the_same_key(model, seed):
    assert canonical_state(_shuffled(model, seed)).key == canonical_state(model).key


@settings(max_examples=60)
@given(MODELS, MODELS)
def test_equal_keys_exactly_for_bisimilar_models(first, second):
    same = canonical_state(first).key == canonical_state(second).key
    if same:
        assert bisimilar_models(first, second)
    if bisimilar_models(first, second) and all(
            type(first.knowledge[a]) is type(second.knowledge[a]) for a in first.agents):
        assert same


@settings(max_examples=40)
@given(MODELS)
def test_the_state_satisfies_what_the_model_does(model):
    state = canonical_state(model)
    assert bisimilar_models(state.model, model)
    assert sorted(state.model.world_names) == [f"s{k}" for k in range(state.model.n_worlds)]
