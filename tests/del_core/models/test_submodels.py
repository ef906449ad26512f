"""Generated submodels: the worlds the designated ones reach satisfy what the whole model does."""

from __future__ import annotations

import numpy as np
from hypothesis import given

from del_core import (
    KripkeModel,
    Partition,
    SparseRelation,
    check,
    generated_submodel,
    reachable_worlds,
    without_false_atoms,
)
from del_core.testing import formulas, kripke_models


@given(kripke_models(frames="mixed", separate_beliefs=True, belief_frames="any", max_worlds=6),
       formulas(dynamic=True))
def test_a_generated_submodel_satisfies_the_same_formulas(model, formula):
    small = generated_submodel(model)
    assert check(small, formula) == check(model, formula)
    narrow = without_false_atoms(model)
    assert check(narrow, formula) == check(model, formula)
    assert narrow.valuation.any(axis=0).all()
    assert set(small.world_names) == {model.world_names[w]
                                      for w in np.flatnonzero(reachable_worlds(model))}


def test_reachability_follows_belief_and_several_steps():
    model = KripkeModel(("a", "b"), ("w0", "w1", "w2", "w3"), ("p",),
                        np.zeros((4, 1), dtype=bool),
                        {"a": Partition.from_blocks([[0], [1, 2], [3]], 4),
                         "b": Partition.identity(4)}, (0,),
                        belief={"b": SparseRelation.from_edges([(0, 1), (2, 2), (3, 3)], 4)})
    assert reachable_worlds(model).tolist() == [True, True, True, False]
    assert generated_submodel(model).world_names == ("w0", "w1", "w2")
    whole = model.with_designated([0, 3])
    assert generated_submodel(whole) is whole
