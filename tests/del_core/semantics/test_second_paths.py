"""Two ways to one answer (the idea of SMCDEL's semanticEquivTest):

- dynamic formulas evaluated by the checker, and the same formulas rewritten by the reduction
  axioms into static ones (tests/helpers/reduction.py) and evaluated without any update;
- one model written with partitions and with sparse relations: the checker, the product update
  and the bisimulation contraction give the same answers for both.
"""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from reduction import NotReducible, reduce

from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.bisimilarity import bisimilar
from del_core.semantics.bisimulation import contract
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_with_origins
from del_core.syntax.formula import (
    Announcement,
    AnnouncementDual,
    Atom,
    EventUpdate,
    EventUpdateDual,
    Knows,
    Not,
)
from del_core.testing.events import event_models
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")


@given(st.data(), kripke_models(AGENTS, ATOMS, max_worlds=5, frames="mixed",
                                separate_beliefs=True),
       event_models(AGENTS, ATOMS, max_events=3))
def test_the_reduction_axioms_give_the_checker_s_answers(data, model, event_model):
    named = {"E": event_model}
    parts = formulas(AGENTS, ATOMS, max_depth=2, dynamic=True,
                     event_models={"E": event_model.event_names})
    event = st.sampled_from((None, *event_model.event_names))
    # A dynamic operator at the root, so that every example exercises an axiom.
    formula = data.draw(st.one_of(
        st.builds(Announcement, parts, parts),
        st.builds(AnnouncementDual, parts, parts),
        st.builds(EventUpdate, st.just("E"), event, parts),
        st.builds(EventUpdateDual, st.just("E"), event, parts),
    ))
    try:
        static = reduce(formula, named)
    except NotReducible:
        assume(False)
    checker = Checker(model, named)
    static_checker = Checker(model)
    assert checker.extension(formula).tolist() == static_checker.extension(static).tolist()
    # Every atom after every event, and knowledge of it: the axioms' base cases, each time.
    for name in (None, *event_model.event_names):
        for atom in ATOMS:
            for after in (EventUpdate("E", name, Atom(atom)),
                          EventUpdate("E", name, Knows("a", Atom(atom)))):
                assert (checker.extension(after).tolist()
                        == static_checker.extension(reduce(after, named)).tolist()), after


def test_the_reduction_of_a_known_case():
    p, q = Atom("p"), Atom("q")
    # [!p] K_a p is valid; [!q] K_a p is K_a (q -> p) where q holds.
    model = KripkeModel(AGENTS, ("w0", "w1", "w2"), ATOMS,
                        np.array([[True, True], [False, True], [True, False]]),
                        {"a": Partition.total(3), "b": Partition.identity(3)}, (0,))
    checker = Checker(model)
    for formula in (Announcement(p, Knows("a", p)), Announcement(q, Knows("a", p)),
                    Not(Announcement(Not(q), Knows("b", q)))):
        assert (checker.extension(formula).tolist()
                == checker.extension(reduce(formula)).tolist())


def _as_sparse(relation):
    return SparseRelation(relation.to_csr()) if isinstance(relation, Partition) else relation


def _sparse_twin(model):
    if isinstance(model, EventModel):
        return EventModel(model.agents, model.event_names, model.preconditions,
                          model.postconditions,
                          {a: _as_sparse(r) for a, r in model.knowledge.items()},
                          model.designated, {a: _as_sparse(r) for a, r in model.belief.items()})
    return KripkeModel(model.agents, model.world_names, model.atoms, model.valuation,
                       {a: _as_sparse(r) for a, r in model.knowledge.items()}, model.designated,
                       belief={a: _as_sparse(r) for a, r in model.belief.items()})


@given(st.data(), kripke_models(AGENTS, ATOMS, max_worlds=6, frames="s5",
                                separate_beliefs=True, belief_frames="s5"),
       event_models(AGENTS, ATOMS, max_events=3, frames="s5", belief_frames="s5"))
def test_partitions_and_sparse_relations_give_the_same_answers(data, model, event_model):
    twin, twin_events = _sparse_twin(model), _sparse_twin(event_model)
    assert any(isinstance(r, SparseRelation) for r in twin.knowledge.values())
    formula = data.draw(formulas(AGENTS, ATOMS, max_depth=3, dynamic=True,
                                 event_models={"E": event_model.event_names}))
    answers = Checker(model, {"E": event_model}).extension(formula)
    twin_answers = Checker(twin, {"E": twin_events}).extension(formula)
    assert answers.tolist() == twin_answers.tolist()
    product, world_of, event_of = product_with_origins(model, event_model)
    twin_product, twin_world_of, twin_event_of = product_with_origins(twin, twin_events)
    assert product == twin_product
    assert (world_of.tolist(), event_of.tolist()) == (twin_world_of.tolist(),
                                                     twin_event_of.tolist())
    smaller, twin_smaller = contract(model), contract(twin)
    assert smaller.n_worlds == twin_smaller.n_worlds
    assert all(bisimilar(model, w, twin, w) for w in range(model.n_worlds))
    assert all(bisimilar(smaller, w, twin_smaller, w) for w in range(smaller.n_worlds))
    # And the reduction path agrees on the twin too.
    try:
        static = reduce(formula, {"E": twin_events})
    except NotReducible:
        return
    assert Checker(twin).extension(static).tolist() == twin_answers.tolist()


def test_event_updates_reduce_over_designated_events():
    p = Atom("p")
    flip = EventModel(AGENTS, ("e", "f"), (p, Not(p)), ({"p": Not(p)}, {}),
                      {"a": Partition.total(2), "b": Partition.identity(2)}, (0, 1))
    model = KripkeModel(AGENTS, ("w0", "w1"), ("p",), np.array([[True], [False]]),
                        {"a": Partition.total(2), "b": Partition.total(2)}, (0,))
    for formula in (EventUpdate("F", None, Knows("b", Not(p))),
                    EventUpdate("F", "e", Knows("a", p)), EventUpdate("F", "f", p)):
        assert (Checker(model, {"F": flip}).extension(formula).tolist()
                == Checker(model).extension(reduce(formula, {"F": flip})).tolist())
