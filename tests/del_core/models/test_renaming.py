"""Renaming worlds keeps everything but the names."""

from __future__ import annotations

import pytest
from hypothesis import given

from del_core import ModelError, bisimilar_models, rename_worlds
from del_core.testing import kripke_models


@given(kripke_models(separate_beliefs=True))
def test_renaming_changes_names_only(model):
    renamed = rename_worlds(model)
    assert renamed.world_names == tuple(f"w{k}" for k in range(model.n_worlds))
    assert renamed.designated == model.designated
    assert (renamed.valuation == model.valuation).all()
    assert all(renamed.knowledge[a] == model.knowledge[a] for a in model.agents)
    assert all(renamed.belief_relation(a) == model.belief_relation(a) for a in model.agents)
    assert bisimilar_models(renamed, model)


@given(kripke_models())
def test_a_prefix_and_explicit_names(model):
    assert rename_worlds(model, prefix="s").world_names[0] == "s0"
    names = [f"world-{k}" for k in range(model.n_worlds)]
    assert rename_worlds(model, names).world_names == tuple(names)


@pytest.mark.parametrize(("names", "message"), [
    (["a"], "1 names for 2 worlds"),
    (["a", "a"], "the name 'a' is given twice"),
    (["a", "b c"], r"name 1 \('b c'\) is not a non-empty string without white space"),
    (["", "b"], "name 0"),
])
def test_bad_names_are_refused(names, message):
    import numpy as np

    from del_core import KripkeModel, Partition

    model = KripkeModel(("a",), ("u", "v"), ("p",), np.array([[True], [False]]),
                        {"a": Partition.total(2)}, (0,))
    with pytest.raises(ModelError, match=message):
        rename_worlds(model, names)
    assert rename_worlds(model, ["u", "v"]) is model
    with pytest.raises(ModelError, match="prefix"):
        rename_worlds(model, prefix="a b")
