"""Bisimulation classes, contraction and bisimilarity: hand cases, and properties checked against
a naive greatest-fixpoint bisimulation computed over pairs of worlds."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import del_core.semantics.refinement as refinement_module
from del_core.errors import DelError, ModelError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.bisimilarity import bisimilar
from del_core.semantics.bisimulation import bisimulation_classes, contract
from del_core.semantics.checker import extension
from del_core.syntax.analysis import subformulas
from del_core.syntax.formula import DistributedKnowledge
from del_core.testing.formulas import formulas
from del_core.testing.models import FRAMES, kripke_models

# -- a naive reference ------------------------------------------------------------------------


def _relations(model: KripkeModel) -> list:
    return [relation for agent in model.agents
            for relation in (model.knowledge_relation(agent), model.belief_relation(agent))]


def _frame(model: KripkeModel) -> tuple[list[frozenset[str]], list[list[set[int]]]]:
    """True atoms per world and, per relation, the successor sets (for the reference)."""
    atoms = [frozenset(model.true_atoms(w)) for w in range(model.n_worlds)]
    successors = [[set(relation.successors(w).tolist()) for w in range(model.n_worlds)]
                  for relation in _relations(model)]
    return atoms, successors


def reference_bisimulation(model1: KripkeModel, model2: KripkeModel) -> set[tuple[int, int]]:
    """The largest bisimulation between two models with the same agents (in the same order), as
    pairs (world of model1, world of model2): the greatest fixpoint of the zig and zag
    conditions, by deleting failing pairs until none fails."""
    atoms1, successors1 = _frame(model1)
    atoms2, successors2 = _frame(model2)
    pairs = {(x, y) for x in range(model1.n_worlds) for y in range(model2.n_worlds)
             if atoms1[x] == atoms2[y]}
    changed = True
    while changed:
        changed = False
        for x, y in sorted(pairs):
            for first, second in zip(successors1, successors2, strict=True):
                zig = all(any((u, v) in pairs for v in second[y]) for u in first[x])
                zag = all(any((u, v) in pairs for u in first[x]) for v in second[y])
                if not (zig and zag):
                    pairs.discard((x, y))
                    changed = True
                    break
    return pairs


def reference_class_count(model: KripkeModel) -> int:
    pairs = reference_bisimulation(model, model)
    return len({frozenset(y for y in range(model.n_worlds) if (x, y) in pairs)
                for x in range(model.n_worlds)})


# -- models: the library's strategy, with worlds renamed in a random order ------------------


def renamed(model: KripkeModel, names: list[str]) -> KripkeModel:
    return KripkeModel(model.agents, tuple(names), model.atoms, model.valuation, model.knowledge,
                       model.designated, model.belief)


@st.composite
def models(draw, max_worlds: int = 7, pointed: bool = True):
    """Models of every frame class (partitions, sparse, KD45, mixed), with or without separate
    beliefs, their worlds named in a random order so that string order and index order differ."""
    model = draw(kripke_models(
        agents=("a", "b"), atoms=draw(st.sampled_from([(), ("p",), ("q", "p")])),
        max_worlds=max_worlds, frames=draw(st.sampled_from(FRAMES)),
        separate_beliefs=draw(st.booleans()), belief_frames=draw(st.sampled_from(FRAMES)),
        pointed=pointed))
    names = [f"w{k}" for k in range(0, 3 * model.n_worlds, 3)]
    return renamed(model, draw(st.permutations(names)))


def _model(valuation, knowledge, belief=None, names=None, designated=(0,), atoms=("p",)):
    valuation = np.array(valuation, dtype=bool).reshape(-1, len(atoms))
    n_worlds = valuation.shape[0]
    names = names or tuple(f"w{k}" for k in range(n_worlds))
    return KripkeModel(tuple(knowledge), tuple(names), atoms, valuation, knowledge,
                       designated, belief or {})


def _chain(n_worlds: int, cycle: bool = False) -> SparseRelation:
    edges = [(k, k + 1) for k in range(n_worlds - 1)]
    if cycle:
        edges.append((n_worlds - 1, 0))
    return SparseRelation.from_edges(edges, n_worlds)


# -- hand cases -------------------------------------------------------------------------------


def test_two_indistinguishable_p_worlds_collapse():
    model = _model([[True], [True], [False]], {"a": Partition.from_blocks([[0, 1], [2]], 3)})
    assert bisimulation_classes(model).tolist() == [0, 0, 1]
    small = contract(model)
    assert small.world_names == ("w0", "w2")
    assert small.valuation.tolist() == [[True], [False]]
    assert small.knowledge["a"] == Partition.identity(2)
    assert small.designated == (0,)


def test_a_minimal_model_stays_as_it_is():
    model = _model([[True], [False]], {"a": Partition.total(2), "b": Partition.identity(2)})
    assert bisimulation_classes(model).tolist() == [0, 1]
    assert contract(model) == model


def test_worlds_agreeing_on_atoms_are_told_apart_by_what_an_agent_considers():
    # w0 and w1 both satisfy p, but only w1's block holds a ¬p world.
    model = _model([[True], [True], [False]], {"a": Partition.from_blocks([[0], [1, 2]], 3)})
    assert bisimulation_classes(model).tolist() == [0, 1, 2]


def test_a_chain_of_sparse_edges_is_told_apart_by_its_distance_to_the_dead_end():
    model = _model([[False]] * 6, {"a": _chain(6)})
    assert bisimulation_classes(model).tolist() == [0, 1, 2, 3, 4, 5]
    assert contract(model) == model


def test_a_cycle_of_sparse_edges_collapses_to_one_reflexive_world():
    model = _model([[False]] * 5, {"a": _chain(5, cycle=True)}, designated=(3,))
    small = contract(model)
    assert small.world_names == ("w0",)
    assert small.knowledge["a"] == SparseRelation.from_edges([(0, 0)], 1)
    assert small.designated == (0,)


def test_a_chain_splits_only_where_the_valuation_reaches():
    # w0 -> w1 -> w3 (p), w2 -> w3: w1 and w2 both see p next, w0 sees it two steps ahead.
    model = _model([[False], [False], [False], [True]],
                   {"a": SparseRelation.from_edges([(0, 1), (1, 3), (2, 3)], 4)})
    assert bisimulation_classes(model).tolist() == [0, 1, 1, 2]
    small = contract(model)
    assert small.world_names == ("w0", "w1", "w3")
    assert small.knowledge["a"] == SparseRelation.from_edges([(0, 1), (1, 2)], 3)


def test_belief_relations_are_taken_into_account():
    knowledge = {"a": Partition.total(3)}
    same = _model([[True], [True], [False]], knowledge)
    assert bisimulation_classes(same).tolist() == [0, 0, 1]
    # a believes ¬p at w1 only: w0 and w1 no longer match.
    belief = {"a": SparseRelation.from_edges([(0, 0), (1, 2), (2, 2)], 3)}
    told_apart = _model([[True], [True], [False]], knowledge, belief)
    assert bisimulation_classes(told_apart).tolist() == [0, 1, 2]
    # The belief relation alone can split worlds the knowledge relation cannot.
    blind = _model([[False]] * 3, knowledge,
                   {"a": SparseRelation.from_edges([(0, 1), (1, 2)], 3)})
    assert bisimulation_classes(blind).tolist() == [0, 1, 2]


def test_a_belief_relation_is_quotiented_beside_the_knowledge_relation():
    knowledge = {"a": Partition.total(4), "b": Partition.identity(4)}
    belief = {"a": SparseRelation.from_edges([(0, 2), (1, 3), (2, 2), (3, 3)], 4)}
    model = _model([[True], [True], [False], [False]], knowledge, belief, designated=(1,))
    small = contract(model)
    assert small.world_names == ("w0", "w2")
    assert small.belief["a"] == SparseRelation.from_edges([(0, 1), (1, 1)], 2)
    assert "b" not in small.belief
    assert small.knowledge["a"] == Partition.total(2)
    assert small.knowledge["b"] == Partition.identity(2)
    assert small.designated == (0,)


def test_classes_are_named_after_their_smallest_member_in_string_order():
    names = ("w2", "w10", "w3", "b", "a0")
    model = _model([[True], [True], [False], [False], [True]], {"a": Partition.total(5)},
                   names=names, designated=(2,))
    small = contract(model)
    # Classes in order of their smallest member's index, each named after min() of its names.
    assert small.world_names == ("a0", "b")
    assert [small.world_names[w] for w in small.designated] == ["b"]
    assert min(["w2", "w10"]) == "w10"
    two = _model([[True], [True]], {"a": Partition.total(2)}, names=("w2", "w10"))
    assert contract(two).world_names == ("w10",)


def test_the_partition_quotient_joins_classes_whose_members_share_blocks():
    # Classes {0, 1} (p) and {2, 3} (¬p); a's blocks {0, 3} and {1, 2} cross them, so the first
    # members 0 and 2 are not in one block although the classes are a-related.
    model = _model([[True], [True], [False], [False]],
                   {"a": Partition.from_blocks([[0, 3], [1, 2]], 4)})
    small = contract(model)
    assert small.world_names == ("w0", "w2")
    assert small.knowledge["a"] == Partition.total(2)


def test_a_model_without_designated_worlds_contracts():
    model = _model([[True], [True]], {"a": Partition.total(2)}, designated=())
    assert contract(model).designated == ()


def test_bisimilar_takes_worlds_by_index_or_name():
    one = _model([[True], [False]], {"a": Partition.total(2)}, names=("u", "v"))
    two = _model([[False], [True], [True]], {"a": Partition.total(3)}, names=("x", "y", "z"))
    assert bisimilar(one, "u", two, "y")
    assert bisimilar(one, 0, two, 2)
    assert bisimilar(one, "v", two, 0)
    assert not bisimilar(one, "u", two, "x")


def test_bisimilar_matches_atoms_by_key_whatever_their_order():
    one = _model([[True, False], [False, True]], {"a": Partition.identity(2)}, atoms=("p", "q"))
    two = _model([[True, False], [False, True]], {"a": Partition.identity(2)}, atoms=("q", "p"))
    assert bisimilar(one, 0, two, 1)
    assert not bisimilar(one, 0, two, 0)
    # An atom one model does not mention is false there.
    three = _model([[True], [False]], {"a": Partition.identity(2)}, atoms=("q",))
    assert bisimilar(one, 1, three, 0)
    assert bisimilar(one, 0, three, 1) is False


def test_bisimilar_uses_the_belief_relations():
    knowledge = {"a": Partition.total(2)}
    plain = _model([[True], [False]], knowledge)
    believing = _model([[True], [False]], knowledge,
                       {"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)})
    assert bisimilar(plain, 1, plain, 1)
    assert not bisimilar(plain, 0, believing, 0)
    assert not bisimilar(plain, 1, believing, 1)


def test_models_with_different_agents_are_an_error_naming_the_difference():
    one = _model([[True]], {"a": Partition.total(1), "b": Partition.total(1)})
    two = _model([[True]], {"a": Partition.total(1), "c": Partition.total(1)})
    with pytest.raises(DelError, match=r"only in the first: \['b'\].*second: \['c'\]"):
        bisimilar(one, 0, two, 0)


def test_agents_in_another_order_are_the_same_agents():
    one = _model([[True]], {"a": Partition.total(1), "b": Partition.total(1)})
    two = _model([[True]], {"b": Partition.total(1), "a": Partition.total(1)})
    assert bisimilar(one, 0, two, 0)


def test_unknown_worlds_are_an_error():
    model = _model([[True]], {"a": Partition.total(1)})
    with pytest.raises(ModelError, match="unknown world 'nowhere'"):
        bisimilar(model, "nowhere", model, 0)
    with pytest.raises(ModelError, match="the second model: world index 3 out of range"):
        bisimilar(model, 0, model, 3)


def test_hash_collisions_never_merge_worlds(monkeypatch):
    # With every weight zero every signature collides; the exact comparison must still decide.
    model = _model([[False]] * 7, {"a": _chain(7), "b": Partition.from_blocks(
        [[0, 6], [1, 2], [3], [4, 5]], 7)}, belief={"a": _chain(7, cycle=True)})
    expected = bisimulation_classes(model).tolist()
    monkeypatch.setattr(refinement_module, "pseudo_random_weights",
                        lambda count: np.zeros(count, dtype=np.uint64))
    assert bisimulation_classes(model).tolist() == expected == list(range(7))
    cycle = _model([[False]] * 4, {"a": _chain(4, cycle=True)})
    assert bisimulation_classes(cycle).tolist() == [0, 0, 0, 0]


# -- properties -------------------------------------------------------------------------------


@given(models())
def test_classes_are_the_reference_bisimulation(model):
    classes = bisimulation_classes(model)
    pairs = reference_bisimulation(model, model)
    for x, y in itertools.product(range(model.n_worlds), repeat=2):
        assert (classes[x] == classes[y]) == ((x, y) in pairs)
    assert classes.max() + 1 == reference_class_count(model)
    # Classes are numbered in order of their smallest world.
    _, first = np.unique(classes, return_index=True)
    assert np.all(np.diff(first) > 0)


@given(models())
def test_every_world_is_bisimilar_to_its_class_in_the_contraction(model):
    small = contract(model)
    classes = bisimulation_classes(model)
    pairs = reference_bisimulation(model, small)
    for world in range(model.n_worlds):
        assert bisimilar(model, world, small, int(classes[world]))
        assert (world, int(classes[world])) in pairs
    assert small.n_worlds == reference_class_count(model)
    # Each class is named after its smallest member, and the designated worlds' classes are
    # the designated worlds.
    for label, name in enumerate(small.world_names):
        assert name == min(model.world_names[w] for w in range(model.n_worlds)
                           if classes[w] == label)
    assert {small.world_names[w] for w in small.designated} == {
        min(model.world_names[v] for v in range(model.n_worlds) if classes[v] == classes[w])
        for w in model.designated}


@given(models())
def test_contraction_is_idempotent_and_minimal(model):
    small = contract(model)
    assert contract(small) == small
    assert bisimulation_classes(small).tolist() == list(range(small.n_worlds))
    for agent, relation in model.knowledge.items():
        assert isinstance(small.knowledge[agent], type(relation))


@given(models(max_worlds=5), st.randoms(use_true_random=False))
def test_renaming_worlds_and_reordering_atoms_keeps_bisimilarity(model, random):
    order = list(range(model.n_worlds))
    random.shuffle(order)
    atom_order = list(range(len(model.atoms)))
    random.shuffle(atom_order)
    shuffled = KripkeModel(
        agents=model.agents,
        world_names=tuple(f"v{k}" for k in range(model.n_worlds)),
        atoms=tuple(model.atoms[k] for k in atom_order),
        valuation=model.valuation[order][:, atom_order],
        knowledge={a: r.restrict(np.array(order)) for a, r in model.knowledge.items()},
        belief={a: r.restrict(np.array(order)) for a, r in model.belief.items()},
        designated=(0,),
    )
    pairs = reference_bisimulation(model, model)
    for new, old in enumerate(order):
        assert bisimilar(shuffled, new, model, old)
        for other in range(model.n_worlds):
            assert bisimilar(model, other, shuffled, new) == ((other, old) in pairs)


@given(models(max_worlds=5), models(max_worlds=5, pointed=False))
def test_bisimilar_agrees_with_the_reference_across_two_models(model1, model2):
    pairs = reference_bisimulation(model1, model2)
    for x, y in itertools.product(range(model1.n_worlds), range(model2.n_worlds)):
        assert bisimilar(model1, x, model2, y) == ((x, y) in pairs)


def _without_distributed_knowledge(formula) -> bool:
    return not any(isinstance(part, DistributedKnowledge) for part in subformulas(formula))


modal_formulas = formulas(agents=("a", "b"), atoms=("p", "q"), max_depth=4, dynamic=True)


@given(models(), modal_formulas)
def test_formulas_keep_their_truth_value_at_a_worlds_class(model, formula):
    assume(_without_distributed_knowledge(formula))
    classes = bisimulation_classes(model)
    before = extension(model, formula)
    after = extension(contract(model), formula)
    assert before.tolist() == after[classes].tolist()


@given(models(max_worlds=5), models(max_worlds=5), modal_formulas)
def test_bisimilar_worlds_satisfy_the_same_formulas(model1, model2, formula):
    assume(_without_distributed_knowledge(formula))
    first, second = extension(model1, formula), extension(model2, formula)
    for x, y in itertools.product(range(model1.n_worlds), range(model2.n_worlds)):
        if bisimilar(model1, x, model2, y):
            assert first[x] == second[y]


def test_distributed_knowledge_is_not_invariant_under_contraction():
    # a and b each see one of two bisimilar p-worlds; together they see none, until the two are
    # merged into one world both see.
    model = _model([[False], [True], [True]],
                   {"a": SparseRelation.from_edges([(0, 1)], 3),
                    "b": SparseRelation.from_edges([(0, 2)], 3)})
    small = contract(model)
    assert small.n_worlds == 2
    assert extension(model, "D_{a,b} false").tolist()[0]
    assert not extension(small, "D_{a,b} false").tolist()[0]


def _twisted_cover_relation(relation, twist: np.ndarray, position: np.ndarray):
    """A relation on two copies of the worlds, each edge w -> v lifted to (w, i) -> (v, i ^ t)
    with its own twist bit t (for a partition: one bit per world, which keeps it a partition).
    ``position[w, i]`` is the index of (w, i) in the cover."""
    n_worlds = relation.n_worlds
    if isinstance(relation, Partition):
        labels = np.empty(2 * n_worlds, dtype=np.int64)
        for sheet in (0, 1):
            labels[position[:, sheet]] = 2 * relation.labels + (sheet ^ twist[:n_worlds])
        return Partition(labels)
    edges = relation.edges()
    bits = twist[:len(edges)]
    lifted = [(position[w, sheet], position[v, sheet ^ bit])
              for (w, v), bit in zip(edges.tolist(), bits.tolist(), strict=True)
              for sheet in (0, 1)]
    return SparseRelation.from_edges(lifted, 2 * n_worlds)


@given(models(max_worlds=6), st.randoms(use_true_random=False))
def test_a_twisted_double_cover_contracts_like_the_model_it_covers(model, random):
    # Both copies of a world are bisimilar to it (projection is a bounded morphism), but the
    # copies are shuffled and their blocks and edges cross between the sheets, so the members
    # of one class need not share a block with the members of the next.
    n_worlds = model.n_worlds
    order = list(range(2 * n_worlds))
    random.shuffle(order)
    position = np.array(order).reshape(n_worlds, 2)
    def twist():
        return np.array([random.randint(0, 1) for _ in range(n_worlds * n_worlds)])
    covering = {kind: {agent: _twisted_cover_relation(relation, twist(), position)
                       for agent, relation in relations.items()}
                for kind, relations in (("knowledge", model.knowledge), ("belief", model.belief))}
    valuation = np.empty((2 * n_worlds, len(model.atoms)), dtype=bool)
    valuation[position.reshape(-1)] = np.repeat(model.valuation, 2, axis=0)
    cover = KripkeModel(model.agents, tuple(f"c{k}" for k in range(2 * n_worlds)), model.atoms,
                        valuation, covering["knowledge"], (), covering["belief"])
    small = contract(cover)
    assert small.n_worlds == contract(model).n_worlds
    classes = bisimulation_classes(cover)
    pairs = reference_bisimulation(small, model)
    for world, sheet in itertools.product(range(n_worlds), (0, 1)):
        assert bisimilar(cover, int(position[world, sheet]), model, world)
        assert (int(classes[position[world, sheet]]), world) in pairs


# -- larger models against a plain signature refinement ---------------------------------------


def signature_refinement(model: KripkeModel) -> list[int]:
    """Class ids by the textbook refinement with Python sets: split by (class, frozenset of
    successor classes per relation) until the number of classes stays put."""
    successors = _frame(model)[1]
    ids: dict = {}
    classes = [ids.setdefault(tuple(row), len(ids)) for row in model.valuation.tolist()]
    while True:
        ids = {}
        refined = [ids.setdefault((classes[w], *(frozenset(classes[v] for v in relation[w])
                                                  for relation in successors)), len(ids))
                   for w in range(model.n_worlds)]
        if len(ids) == len(set(classes)):
            return classes
        classes = refined


def _same_partition(labels: np.ndarray, other: list[int]) -> bool:
    pairs = set(zip(labels.tolist(), other, strict=True))
    return len(pairs) == len(set(other)) == len(set(labels.tolist()))


def _muddy_like(n_children: int) -> KripkeModel:
    worlds = np.arange(2 ** n_children)
    knowledge = {f"c{i}": Partition(worlds & ~(1 << i)) for i in range(n_children)}
    return KripkeModel(tuple(knowledge), tuple(f"w{w}" for w in worlds), ("nobody", "odd"),
                       np.column_stack([worlds == 0, worlds % 3 == 1]), knowledge, (0,))


def _blown_up(n_base: int, copies: int, seed: int) -> KripkeModel:
    rng = np.random.default_rng(seed)
    n_worlds = n_base * copies
    origin = rng.permutation(n_worlds) % n_base
    copy_of = np.argsort(origin, kind="stable").reshape(n_base, copies)
    relations = {}
    for agent in ("a", "b"):
        base_edges = rng.integers(0, n_base, (2 * n_base, 2))
        edges = [(int(w), int(copy_of[target, rng.integers(copies)]))
                 for w in range(n_worlds) for source, target in base_edges.tolist()
                 if source == origin[w]]
        relations[agent] = SparseRelation.from_edges(edges, n_worlds)
    valuation = (rng.random((n_base, 1)) < 0.3)[origin]
    return KripkeModel(("a", "b"), tuple(f"w{k}" for k in range(n_worlds)), ("p",), valuation,
                       {"a": relations["a"], "b": Partition(origin % 5)}, (0,),
                       {"b": relations["b"]})


@pytest.mark.parametrize("model", [
    _muddy_like(7),
    _blown_up(40, 6, seed=1),
    _blown_up(60, 3, seed=2),
    _model([[k == 0] for k in range(80)], {"a": _chain(80, cycle=True)}),
], ids=["muddy-like", "blown-up-6", "blown-up-3", "long-cycle"])
def test_larger_models_agree_with_a_plain_signature_refinement(model):
    classes = bisimulation_classes(model)
    assert _same_partition(classes, signature_refinement(model))
    small = contract(model)
    assert small.n_worlds == classes.max() + 1
    assert contract(small) == small


@given(kripke_models(separate_beliefs=True, max_worlds=5), st.data())
def test_bisimilar_models_is_matching_designated_worlds_both_ways(model, data):
    from del_core import bisimilar_models

    other = model.with_designated(data.draw(st.sets(st.integers(0, model.n_worlds - 1),
                                                    min_size=1)))
    assert bisimilar_models(model, contract(model))

    def matched(first, second):
        return all(any(bisimilar(first, w, second, v) for v in second.designated)
                   for w in first.designated)

    assert bisimilar_models(model, other) == (matched(model, other) and matched(other, model))
