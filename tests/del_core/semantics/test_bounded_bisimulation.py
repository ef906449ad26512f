"""k-bisimilarity, the contraction to a depth and the bounded contraction: hand cases, the
classes against a naive k-step refinement over pairs of worlds, and the laws that make them
exact for what they keep (formulas of modal depth at most k keep their truth values, and so
after updates by propositional event models and after belief revision by valuation ranks)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core import (
    And,
    Atom,
    Believes,
    Bottom,
    DelError,
    EverybodyKnows,
    Knows,
    KnowsWhether,
    KripkeModel,
    ModelError,
    Not,
    Or,
    Partition,
    SparseRelation,
    bisimilar,
    bisimilar_models,
    bisimulation_classes,
    bisimulation_depth,
    bounded_contraction,
    contract,
    parse,
    product_update,
    revise_beliefs,
)
from del_core.semantics.checker import extension
from del_core.syntax.formula import Top
from del_core.testing.events import event_models
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")


def reference_depth_classes(model: KripkeModel, depth: int) -> list[int]:
    """k-bisimilarity by its definition: worlds are 0-bisimilar when they agree on every atom,
    (j+1)-bisimilar when j-bisimilar and every successor of one (by every relation) has a
    j-bisimilar successor of the other. Classes numbered by smallest world."""
    n = model.n_worlds
    atoms = [frozenset(model.true_atoms(w)) for w in range(n)]
    relations = [relation for agent in model.agents
                 for relation in (model.knowledge_relation(agent), model.belief_relation(agent))]
    successors = [[set(r.successors(w).tolist()) for w in range(n)] for r in relations]
    same = {(x, y) for x in range(n) for y in range(n) if atoms[x] == atoms[y]}
    for _ in range(depth):
        same = {(x, y) for x, y in same
                if all(all(any((u, v) in same for v in s[y]) for u in s[x])
                       and all(any((u, v) in same for u in s[x]) for v in s[y])
                       for s in successors)}
    labels: list[int] = []
    firsts: list[int] = []
    for w in range(n):
        for label, first in enumerate(firsts):
            if (w, first) in same:
                labels.append(label)
                break
        else:
            labels.append(len(firsts))
            firsts.append(w)
    return labels


models = kripke_models(agents=AGENTS, atoms=ATOMS, max_worlds=7, frames="mixed",
                       separate_beliefs=True)
s5_models = kripke_models(agents=AGENTS, atoms=ATOMS, max_worlds=7, frames="s5",
                          separate_beliefs=True)
@st.composite
def bounded_formulas(draw: st.DrawFn, max_depth: int = 4):
    """Formulas of atoms, connectives, K, B, Kw and E only (those a finite depth of
    bisimilarity settles), at most ``max_depth`` deep."""
    if max_depth == 0 or draw(st.integers(0, 3)) == 0:
        return draw(st.sampled_from([Atom(a) for a in ATOMS] + [Top(), Bottom()]))
    inner = bounded_formulas(max_depth - 1)
    kind = draw(st.sampled_from(["not", "and", "or", "K", "B", "Kw", "E"]))
    if kind == "not":
        return Not(draw(inner))
    if kind in ("and", "or"):
        parts = tuple(draw(st.lists(inner, min_size=2, max_size=3)))
        return And(parts) if kind == "and" else Or(parts)
    if kind == "E":
        return EverybodyKnows(AGENTS, draw(inner))
    modality = {"K": Knows, "B": Believes, "Kw": KnowsWhether}[kind]
    return modality(draw(st.sampled_from(AGENTS)), draw(inner))


propositional = formulas(agents=(), atoms=ATOMS, max_depth=2)


@given(model=models, depth=st.integers(0, 3))
def test_classes_are_k_bisimilarity(model: KripkeModel, depth: int) -> None:
    assert bisimulation_classes(model, depth).tolist() == reference_depth_classes(model, depth)


@given(model=st.one_of(models, s5_models), formula=bounded_formulas(), depth=st.integers(0, 3))
def test_formulas_within_the_depth_keep_their_truth(model: KripkeModel, formula,
                                                    depth: int) -> None:
    if bisimulation_depth(formula) > depth:
        depth = bisimulation_depth(formula)
    small = contract(model, depth=depth)
    classes = bisimulation_classes(model, depth)
    assert extension(small, formula)[classes].tolist() == extension(model, formula).tolist()


@given(model=st.one_of(models, s5_models), depth=st.integers(0, 3))
def test_the_contraction_is_k_bisimilar_minimal_and_idempotent(model: KripkeModel,
                                                               depth: int) -> None:
    small = contract(model, depth=depth)
    assert bisimilar_models(model, small, depth=depth)
    assert len(set(bisimulation_classes(small, depth).tolist())) == small.n_worlds
    assert contract(small, depth=depth).n_worlds == small.n_worlds
    assert small.n_worlds <= contract(model).n_worlds


@given(model=st.one_of(models, s5_models), depth=st.integers(0, 3), data=st.data())
def test_propositional_updates_keep_k_bisimilarity(model: KripkeModel, depth: int,
                                                   data: st.DataObject) -> None:
    event = data.draw(event_models(agents=AGENTS, atoms=ATOMS, formulas=propositional))
    small = contract(model, depth=depth)
    try:
        updated = product_update(model, event)
    except DelError:  # no designated world survives: then none survives in the quotient either
        with pytest.raises(DelError):
            product_update(small, event)
        return
    assert bisimilar_models(updated, product_update(small, event), depth=depth)


@given(model=st.one_of(models, s5_models), depth=st.integers(1, 3))
def test_revision_by_valuation_ranks_keeps_k_bisimilarity(model: KripkeModel,
                                                          depth: int) -> None:
    small = contract(model, depth=depth)
    assert bisimilar_models(revise_beliefs(model, _ranks(model)),
                            revise_beliefs(small, _ranks(small)), depth=depth)


def _chain() -> KripkeModel:
    """w0 -> w1 -> w2 -> w3, p only at w3: worlds differ only at increasing depth."""
    return KripkeModel(("a",), ("w0", "w1", "w2", "w3"), ("p",),
                       np.array([[False], [False], [False], [True]]),
                       {"a": SparseRelation.from_edges([(0, 1), (1, 2), (2, 3)], 4)}, (0,))


def test_each_depth_tells_apart_one_more_world_of_a_chain() -> None:
    chain = _chain()
    assert [contract(chain, depth=k).n_worlds for k in range(5)] == [2, 3, 4, 4, 4]
    assert contract(chain, depth=3).n_worlds == contract(chain).n_worlds
    assert bisimilar(chain, "w0", chain, "w1", depth=1)
    assert not bisimilar(chain, "w0", chain, "w1", depth=2)
    # K_a K_a !p (depth 2) holds at w0 and not at w1: kept at depth 2, lost at depth 1.
    formula = parse("K_a K_a !p")
    assert chain.holds_at("w0", formula) and not chain.holds_at("w1", formula)
    assert contract(chain, depth=2).holds_at("w0", formula)
    assert not contract(chain, depth=1).holds_at("w0", formula)


def test_a_partition_stays_a_partition_where_the_classes_allow() -> None:
    model = KripkeModel(("a", "b"), ("w0", "w1", "w2"), ("p",),
                        np.array([[True], [True], [False]]),
                        {"a": Partition.total(3), "b": Partition.identity(3)}, (0,))
    small = contract(model, depth=1)
    assert isinstance(small.knowledge["a"], Partition)
    assert small.n_worlds == 2


def test_a_partition_whose_blocks_meet_different_classes_becomes_a_relation() -> None:
    # a: {w0, w1} {w2, w3}; w1 and w2 agree on every atom, so at depth 0 they share a class
    # that meets both of a's blocks, each with a different partner (w0 with p, w3 with q).
    model = KripkeModel(("a", "b"), ("w0", "w1", "w2", "w3"), ("p", "q"),
                        np.array([[True, False], [False, False], [False, False],
                                  [False, True]]),
                        {"a": Partition(np.array([0, 0, 1, 1])),
                         "b": Partition.identity(4)}, (1,))
    small = contract(model, depth=0)
    assert small.n_worlds == 3
    assert not isinstance(small.knowledge["a"], Partition)
    assert small.knowledge["a"].successors(1).tolist() == [0, 1, 2]
    # depth 1 tells w1 (K_a !q) from w2 (K_a !p) and keeps a's partition.
    kept = contract(model, depth=1)
    assert kept.n_worlds == 4 and isinstance(kept.knowledge["a"], Partition)
    assert kept.holds_at("w1", "K_a !q") and not kept.holds_at("w2", "K_a !q")


@pytest.mark.parametrize("depth", [-1, 1.5, True, "2"])
def test_a_depth_is_a_whole_number(depth) -> None:
    with pytest.raises(ModelError, match="depth"):
        contract(_chain(), depth=depth)
    with pytest.raises(ModelError, match="depth"):
        bisimilar(_chain(), 0, _chain(), 0, depth=depth)


def test_the_depth_of_a_formula_for_bisimilarity() -> None:
    assert bisimulation_depth(parse("p & !q")) == 0
    assert bisimulation_depth(parse("K_a (p | B_b q)")) == 2
    assert bisimulation_depth(parse("E_{a,b} Kw_a p")) == 2
    for unbounded in ("C_{a,b} p", "CB_{a,b} p", "D_{a,b} p", "[!p] K_a q", "<!p> q"):
        assert bisimulation_depth(parse(unbounded)) is None


# -- the bounded contraction ------------------------------------------------------------------


def _ranks(model: KripkeModel) -> np.ndarray:
    return model.atom_extension("p").astype(int) + 2 * model.atom_extension("q").astype(int)


@given(model=st.one_of(models, s5_models), formula=bounded_formulas(), depth=st.integers(0, 3))
def test_the_bounded_contraction_answers_formulas_within_its_depth(model: KripkeModel, formula,
                                                                   depth: int) -> None:
    depth = max(depth, bisimulation_depth(formula))
    small = bounded_contraction(model, depth)
    assert small.check(formula) == model.check(formula)
    assert bisimilar_models(model, small, depth=depth)
    assert small.n_worlds <= model.n_worlds


@given(model=st.one_of(models, s5_models), depth=st.integers(0, 3), data=st.data())
def test_the_bounded_contraction_stays_exact_through_updates_and_revision(
        model: KripkeModel, depth: int, data: st.DataObject) -> None:
    exact, small = model, bounded_contraction(model, depth)
    for _ in range(data.draw(st.integers(1, 3), label="updates")):
        event = data.draw(event_models(agents=AGENTS, atoms=ATOMS, formulas=propositional))
        try:
            updated_exact = product_update(exact, event)
            exact = revise_beliefs(updated_exact, _ranks(updated_exact))
        except DelError:
            with pytest.raises(DelError):
                product_update(small, event)
            return
        updated = product_update(small, event)
        small = bounded_contraction(revise_beliefs(updated, _ranks(updated)), depth)
        assert bisimilar_models(exact, small, depth=depth)


def test_the_bounded_contraction_drops_what_lies_beyond_its_depth() -> None:
    chain = _chain()
    # Up to depth 2 nothing sees p: one world reaching itself answers every such formula.
    assert [bounded_contraction(chain, k).n_worlds for k in range(5)] == [1, 1, 1, 4, 4]
    assert bounded_contraction(chain, 2).check("K_a K_a !p")
    assert not bounded_contraction(chain, 3).check("K_a K_a K_a !p")
    with pytest.raises(ModelError, match="depth"):
        bounded_contraction(chain, -1)
    with pytest.raises(ModelError, match="2 levels of agents for depth 1"):
        bounded_contraction(chain, 1, [("a",), ("a",)])
    with pytest.raises(ModelError, match="unknown agent 'z'"):
        bounded_contraction(chain, 1, [("z",)])


@st.composite
def levelled(draw: st.DrawFn):
    """A depth, agents per level, and a formula whose modalities at level d are of those."""
    depth = draw(st.integers(1, 3))
    levels = [tuple(sorted(draw(st.sets(st.sampled_from(AGENTS), min_size=1))))
              for _ in range(depth)]

    def formula(level: int):
        if level == depth or draw(st.integers(0, 3)) == 0:
            return draw(st.sampled_from([Atom(a) for a in ATOMS] + [Top(), Bottom()]))
        kind = draw(st.sampled_from(["not", "and", "K", "B"]))
        if kind == "not":
            return Not(formula(level))
        if kind == "and":
            return And((formula(level), formula(level)))
        modality = Knows if kind == "K" else Believes
        return modality(draw(st.sampled_from(levels[level])), formula(level + 1))

    return depth, levels, formula(0)


@given(model=st.one_of(models, s5_models), case=levelled(), data=st.data())
def test_the_bounded_contraction_along_agents_answers_their_formulas(
        model: KripkeModel, case, data: st.DataObject) -> None:
    depth, levels, formula = case
    small = bounded_contraction(model, depth, levels)
    assert small.check(formula) == model.check(formula)
    assert bisimilar_models(model, small, depth=depth, agents=levels)
    event = data.draw(event_models(agents=AGENTS, atoms=ATOMS, formulas=propositional))
    try:
        exact = product_update(model, event)
    except DelError:
        return
    exact = revise_beliefs(exact, _ranks(exact))
    updated = product_update(small, event)
    again = bounded_contraction(revise_beliefs(updated, _ranks(updated)), depth, levels)
    assert again.check(formula) == exact.check(formula)
    assert bisimilar_models(exact, again, depth=depth, agents=levels)
