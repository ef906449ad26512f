"""The planner's reduction of small states is the vectorised one: the contraction of the
generated submodel, world for world."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from del_core.models.kripke import KripkeModel
from del_core.models.submodels import generated_submodel
from del_core.planning.reduction import reduced
from del_core.semantics.bisimulation import contract
from del_core.testing.models import partitions, sparse_relations


@st.composite
def pointed_models(draw):
    """Models of 1 to 9 worlds, two agents with a partition or any relation each, and a
    separate belief relation for some, one to three designated worlds."""
    n = draw(st.integers(1, 9))
    relation = st.one_of(partitions(n), sparse_relations(n))
    knowledge = {agent: draw(relation) for agent in ("a", "b")}
    belief = {agent: draw(relation) for agent in draw(st.sets(st.sampled_from(("a", "b"))))}
    valuation = np.array(draw(st.lists(st.booleans(), min_size=2 * n, max_size=2 * n)))
    designated = draw(st.sets(st.integers(0, n - 1), min_size=1, max_size=3))
    names = tuple(draw(st.permutations([f"w{k}" for k in range(n)])))
    return KripkeModel(("a", "b"), names, ("p", "q"), valuation.reshape(n, 2), knowledge,
                       tuple(designated), belief)


@given(pointed_models())
def test_the_reduction_is_the_contraction_of_the_generated_submodel(model):
    expected = contract(generated_submodel(model))
    found = reduced(model)
    assert found == expected
    assert found.world_names == expected.world_names
    assert found.valuation.tolist() == expected.valuation.tolist()
    for agent in model.agents:
        assert type(found.knowledge[agent]) is type(expected.knowledge[agent])
        assert found.knowledge[agent] == expected.knowledge[agent]
    assert set(found.belief) == set(expected.belief)
    for agent in found.belief:
        assert type(found.belief[agent]) is type(expected.belief[agent])
        assert found.belief[agent] == expected.belief[agent]
