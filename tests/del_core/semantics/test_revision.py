"""Belief revision: contradicted agents come to believe the most plausible worlds they know."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given
from hypothesis import strategies as st

from del_core import (
    KripkeModel,
    ModelError,
    Partition,
    SparseRelation,
    UnknownAgentError,
    contradicted_agents,
    is_kd45,
    revise_beliefs,
)
from del_core.testing import kripke_models


def _empty_belief_model() -> KripkeModel:
    return KripkeModel(("a", "b"), ("w0", "w1", "w2"), ("p",),
                       np.array([[True], [False], [False]]),
                       {"a": Partition.total(3), "b": Partition.identity(3)}, (0,),
                       belief={"a": SparseRelation(sp.csr_matrix((3, 3), dtype=bool))})


def test_a_contradicted_agent_falls_back_on_knowledge_by_default():
    model = _empty_belief_model()
    assert model.check("B_a false")
    assert contradicted_agents(model) == ("a",)
    revised = revise_beliefs(model)
    assert contradicted_agents(revised) == ()
    assert revised.belief["a"] == Partition.total(3)
    assert revised.check("!B_a p & !B_a !p")


def test_ranks_pick_the_most_plausible_known_worlds():
    revised = revise_beliefs(_empty_belief_model(), ranks=[0, 1, 1])
    assert revised.check("B_a p")
    revised = revise_beliefs(_empty_belief_model(), ranks=np.array([5.0, 1.5, 1.5]))
    assert revised.check("B_a !p") and revised.belief["a"].edges().tolist() == [
        [0, 1], [0, 2], [1, 1], [1, 2], [2, 1], [2, 2]]


def test_uncontradicted_beliefs_are_kept_and_the_model_returned_as_is():
    model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
                        {"a": Partition.total(2)}, (0,),
                        belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)})
    assert revise_beliefs(model, ranks=[0, 9]) is model


def test_only_the_agents_asked_for_are_revised():
    model = _empty_belief_model()
    assert revise_beliefs(model, agents=["b"]) is model
    assert contradicted_agents(revise_beliefs(model, agents=["a"])) == ()


def test_bad_ranks_and_agents_are_refused_with_their_reason():
    model = _empty_belief_model()
    with pytest.raises(ModelError, match=r"one number per world \(3\)"):
        revise_beliefs(model, ranks=[0, 1])
    with pytest.raises(ModelError, match="finite numbers"):
        revise_beliefs(model, ranks=[0, np.nan, 1])
    with pytest.raises(UnknownAgentError, match="unknown agent 'c'"):
        revise_beliefs(model, agents=["c"])


@st.composite
def cell_constant_beliefs(draw: st.DrawFn) -> KripkeModel:
    """Models whose belief is, in each knowledge cell, one subset of the cell (maybe empty):
    what product updates of such models with such event models give."""
    model = draw(kripke_models(agents=("a", "b"), atoms=("p", "q"), max_worlds=7))
    belief = {}
    for agent in model.agents:
        edges = []
        for block in model.knowledge[agent].blocks():
            chosen = draw(st.sets(st.sampled_from(block.tolist()), max_size=len(block)))
            edges += [(w, v) for w in block.tolist() for v in sorted(chosen)]
        belief[agent] = SparseRelation.from_edges(edges, model.n_worlds)
    ranks = draw(st.lists(st.integers(0, 3), min_size=model.n_worlds,
                          max_size=model.n_worlds))
    return KripkeModel(model.agents, model.world_names, model.atoms, model.valuation,
                       model.knowledge, model.designated, belief), ranks


@given(cell_constant_beliefs())
def test_revision_restores_kd45_inside_knowledge_and_keeps_consistent_rows(case):
    model, ranks = case
    revised = revise_beliefs(model, ranks)
    assert is_kd45(revised)
    ranks = np.array(ranks)
    for agent in model.agents:
        before = model.belief_relation(agent).to_csr().toarray()
        after = revised.belief_relation(agent).to_csr().toarray()
        known = model.knowledge[agent].to_csr().toarray()
        assert not (after & ~known).any()
        for w in range(model.n_worlds):
            if before[w].any():
                assert (after[w] == before[w]).all()
            else:
                lowest = ranks[known[w]].min()
                assert (after[w] == (known[w] & (ranks == lowest))).all()
