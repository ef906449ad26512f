"""Product update, announcements: worked cases, world names, relation kinds, errors."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from del_core.errors import ModelError, UpdateError
from del_core.models.event_builders import announcement_event, semi_private_announcement_event
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.semantics.checker import extension
from del_core.semantics.update import announce, product_update, product_with_origins
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    Bottom,
    EventUpdateDual,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
)

p, q = Atom("p"), Atom("q")


def muddy_children(n: int, actual: str) -> KripkeModel:
    """Muddy children: world ``w`` + bits (bit i: child i muddy), child i sees all but itself."""
    bits = np.array(list(itertools.product([False, True], repeat=n)), dtype=bool)
    names = tuple("w" + "".join("1" if b else "0" for b in row) for row in bits)
    index = np.arange(2**n)
    knowledge = {f"c{i}": Partition(index & ~(1 << (n - 1 - i))) for i in range(n)}
    return KripkeModel(agents=tuple(knowledge), world_names=names,
                       atoms=tuple(f"m{i}" for i in range(n)), valuation=bits,
                       knowledge=knowledge, designated=(names.index(actual),))


def nobody_knows(n: int) -> And:
    return And(tuple(Not(KnowsWhether(f"c{i}", Atom(f"m{i}"))) for i in range(n)))


def coin(agents: tuple[str, ...] = ("a", "b")) -> KripkeModel:
    """Two worlds, h (p) and t (not p), nobody can tell them apart, h actual."""
    return KripkeModel(agents=agents, world_names=("h", "t"), atoms=("p",),
                       valuation=np.array([[True], [False]]),
                       knowledge={a: Partition.total(2) for a in agents}, designated=(0,))


def one_event(pre=None, post=None, agents=("a", "b"), relation=None, belief=None):
    return EventModel(agents=agents, event_names=("e",), preconditions=(pre or Top(),),
                      postconditions=(post or {},),
                      knowledge={a: relation or Partition.total(1) for a in agents},
                      designated=(0,), belief=belief or {})


# -- worked cases ---------------------------------------------------------------------------


def test_muddy_children_by_product_update_names_worlds_w_dot_e():
    model = muddy_children(3, "w110")
    father = product_update(model, announcement_event(Or((Atom("m0"), Atom("m1"), Atom("m2"))),
                                                      model.agents))
    assert father.n_worlds == 7
    assert father.world_names[father.designated[0]] == "w110.e"
    assert "w000.e" not in father.world_names
    round_one = product_update(father, announcement_event(nobody_knows(3), model.agents))
    assert sorted(round_one.world_names) == ["w011.e.e", "w101.e.e", "w110.e.e", "w111.e.e"]
    muddy_know = extension(round_one, And((Knows("c0", Atom("m0")), Knows("c1", Atom("m1")))))
    assert [round_one.world_names[w] for w in np.flatnonzero(muddy_know)] == ["w110.e.e"]
    assert isinstance(round_one.knowledge["c0"], Partition)


def test_worlds_are_ordered_by_world_then_event_and_origins_match():
    model = coin()
    peek = semi_private_announcement_event(p, ("a",), model.agents)
    both = EventModel(agents=model.agents, event_names=("x", "y"), preconditions=(Top(), Top()),
                      postconditions=({}, {}),
                      knowledge={a: Partition.total(2) for a in model.agents}, designated=(1,))
    product, world_of, event_of = product_with_origins(model, both)
    assert product.world_names == ("h.x", "h.y", "t.x", "t.y")
    assert world_of.tolist() == [0, 0, 1, 1] and event_of.tolist() == [0, 1, 0, 1]
    assert product.designated == (1,)
    product, world_of, event_of = product_with_origins(model, peek)
    assert product.world_names == ("h.yes", "t.no")
    assert product.designated == (0,)


def test_semi_private_announcement_relations():
    model = coin()
    after = product_update(model, semi_private_announcement_event(p, ("a",), model.agents))
    assert after.knowledge["a"] == Partition.identity(2)
    assert after.knowledge["b"] == Partition.total(2)
    assert after.check(Knows("a", p))
    assert after.check(Knows("b", KnowsWhether("a", p)))
    assert not after.check(KnowsWhether("b", p))


def test_partition_times_partition_is_the_partition_of_block_pairs():
    model = muddy_children(2, "w11")
    event_model = EventModel(
        agents=model.agents, event_names=("x", "y", "z"), preconditions=(Top(), Top(), Top()),
        postconditions=({}, {}, {}),
        knowledge={"c0": Partition(np.array([0, 0, 1])), "c1": Partition.identity(3)},
        designated=(0,))
    product, world_of, event_of = product_with_origins(model, event_model)
    for agent in model.agents:
        relation = product.knowledge[agent]
        assert isinstance(relation, Partition)
        world_labels = model.knowledge[agent].labels
        event_labels = event_model.knowledge[agent].labels
        same_world_block = world_labels[world_of][:, None] == world_labels[world_of][None, :]
        same_event_block = event_labels[event_of][:, None] == event_labels[event_of][None, :]
        assert np.array_equal(relation.to_csr().toarray(), same_world_block & same_event_block)


def test_partition_times_sparse_is_sparse_with_the_restricted_kronecker_edges():
    model = coin()
    skip_relation = SparseRelation.from_edges([(0, 1), (1, 1)], 2)
    event_model = EventModel(agents=model.agents, event_names=("e", "skip"),
                             preconditions=(p, Top()), postconditions=({}, {}),
                             knowledge={"a": Partition.identity(2), "b": skip_relation},
                             designated=(0,))
    product, _, _ = product_with_origins(model, event_model)
    assert product.world_names == ("h.e", "h.skip", "t.skip")
    assert isinstance(product.knowledge["a"], Partition)
    assert isinstance(product.knowledge["b"], SparseRelation)
    assert product.knowledge["b"].edges().tolist() == [[0, 1], [0, 2], [1, 1], [1, 2], [2, 1],
                                                       [2, 2]]
    assert product.holds_at("h.e", Knows("a", p))
    assert product.holds_at("h.e", Not(Knows("b", p)))


def test_sparse_times_sparse_keeps_dead_ends():
    model = KripkeModel(agents=("a",), world_names=("u", "v"), atoms=("p",),
                        valuation=np.array([[True], [False]]),
                        knowledge={"a": SparseRelation.from_edges([(0, 1)], 2)}, designated=(0,))
    event_model = one_event(relation=SparseRelation.from_edges([(0, 0)], 1), agents=("a",))
    product = product_update(model, event_model)
    assert product.knowledge["a"].edges().tolist() == [[0, 1]]
    dead_end = one_event(relation=SparseRelation.from_edges([], 1), agents=("a",))
    product = product_update(model, dead_end)
    assert product.knowledge["a"].edge_count() == 0
    assert product.check(Knows("a", Bottom()))


def test_beliefs_in_either_model_give_a_product_belief_relation():
    model = KripkeModel(agents=("a", "b", "c"), world_names=("h", "t"), atoms=("p",),
                        valuation=np.array([[True], [False]]),
                        knowledge={x: Partition.total(2) for x in "abc"},
                        belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)},
                        designated=(0,))
    event_model = one_event(agents=("a", "b", "c"),
                            belief={"b": SparseRelation.from_edges([(0, 0)], 1)})
    product = product_update(model, event_model)
    assert set(product.belief) == {"a", "b"}
    assert product.belief["a"].edges().tolist() == [[0, 1], [1, 1]]
    # b believes by its knowledge relation in the model, by its belief relation over events.
    assert product.belief["b"] == Partition.total(2)
    assert product.check(Believes("a", Not(p)))


def test_belief_product_uses_each_side_separately_from_knowledge():
    model = coin(("a",))
    event_model = EventModel(agents=("a",), event_names=("e", "skip"),
                             preconditions=(p, Top()), postconditions=({}, {}),
                             knowledge={"a": Partition.total(2)},
                             belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)},
                             designated=(0,))
    product = product_update(model, event_model)
    assert product.world_names == ("h.e", "h.skip", "t.skip")
    assert product.knowledge["a"] == Partition.total(3)
    assert product.belief["a"].edges().tolist() == [[0, 1], [0, 2], [1, 1], [1, 2], [2, 1],
                                                    [2, 2]]
    assert product.check(Not(Believes("a", p)) & Not(Knows("a", p)))


# -- postconditions -------------------------------------------------------------------------


def test_postconditions_are_evaluated_before_the_update():
    model = KripkeModel(agents=("a",), world_names=("w0", "w1"), atoms=("p", "q"),
                        valuation=np.array([[True, False], [False, False]]),
                        knowledge={"a": Partition.identity(2)}, designated=(0,))
    swap = one_event(post={"p": q, "q": p}, agents=("a",))
    product = product_update(model, swap)
    assert product.true_atoms(0) == ("q",)
    assert product.true_atoms(1) == ()


def test_a_new_atom_becomes_a_new_column_and_untouched_atoms_keep_their_value():
    model = coin(("a",))
    event_model = EventModel(agents=("a",), event_names=("set", "keep"),
                             preconditions=(Top(), Top()),
                             postconditions=({"r": Not(p), "p": Top()}, {}),
                             knowledge={"a": Partition.identity(2)}, designated=(0, 1))
    product = product_update(model, event_model)
    assert product.atoms == ("p", "r")
    truth = {product.world_names[w]: product.true_atoms(w) for w in range(product.n_worlds)}
    assert truth == {"h.set": ("p",), "h.keep": ("p",), "t.set": ("p", "r"), "t.keep": ()}


def test_postconditions_may_be_modal():
    model = coin()
    event_model = one_event(post={"q": Knows("a", p)})
    assert not product_update(model, event_model).check(q)
    learned = product_update(model, semi_private_announcement_event(p, "a", model.agents))
    assert product_update(learned, event_model).check(q)


# -- designation and errors -----------------------------------------------------------------


def test_event_names_the_actual_event():
    model = coin()
    both = EventModel(agents=model.agents, event_names=("x", "y"), preconditions=(Top(), p),
                      postconditions=({}, {}),
                      knowledge={a: Partition.total(2) for a in model.agents}, designated=(0,))
    chosen = product_update(model, both, event="y")
    assert [chosen.world_names[w] for w in chosen.designated] == ["h.y"]
    with pytest.raises(ModelError, match="unknown event 'z'"):
        product_update(model, both, event="z")


def test_no_surviving_designated_world_is_an_update_error():
    model = coin()
    with pytest.raises(UpdateError, match=r"no designated world survives: the precondition of "
                                          r"'e' \(.*\) is false at every designated world \(h\)"):
        product_update(model, announcement_event(Not(p), model.agents))
    two = EventModel(agents=model.agents, event_names=("x", "y"),
                     preconditions=(Not(p), Bottom()), postconditions=({}, {}),
                     knowledge={a: Partition.total(2) for a in model.agents}, designated=(0, 1))
    with pytest.raises(UpdateError, match=r"each of 'x' .*, 'y' "):
        product_update(model, two)


def test_full_product_may_have_no_designated_world():
    model = coin()
    product, world_of, event_of = product_with_origins(model, announcement_event(Not(p),
                                                                                 model.agents))
    assert product.world_names == ("t.e",) and product.designated == ()
    assert world_of.tolist() == [1] and event_of.tolist() == [0]
    product, world_of, _ = product_with_origins(model, announcement_event(Bottom(), model.agents))
    assert product.n_worlds == 0 and world_of.shape == (0,)


def test_agents_must_be_the_models():
    model = coin(("a", "b"))
    with pytest.raises(UpdateError, match=r"missing agents 'b'; agents not in the model 'c'"):
        product_update(model, one_event(agents=("a", "c")))
    with pytest.raises(UpdateError, match=r"agents not in the model 'c'"):
        product_update(model, one_event(agents=("a", "b", "c")))
    reordered = product_update(model, one_event(agents=("b", "a")))
    assert reordered.agents == ("a", "b")


def test_colliding_product_names_are_an_update_error():
    model = KripkeModel(agents=("a",), world_names=("x.y", "x"), atoms=(),
                        valuation=np.zeros((2, 0)), knowledge={"a": Partition.total(2)},
                        designated=(0,))
    event_model = EventModel(agents=("a",), event_names=("z", "y.z"),
                             preconditions=(Top(), Top()), postconditions=({}, {}),
                             knowledge={"a": Partition.total(2)}, designated=(0,))
    with pytest.raises(UpdateError, match=r"'x\.y\.z'"):
        product_update(model, event_model)


# -- announcements --------------------------------------------------------------------------


def test_announce_restricts_and_keeps_names():
    model = muddy_children(3, "w110")
    father = announce(model, Or((Atom("m0"), Atom("m1"), Atom("m2"))))
    assert father.world_names == tuple(name for name in model.world_names if name != "w000")
    assert father.world_names[father.designated[0]] == "w110"
    after = announce(father, nobody_knows(3))
    assert after.world_names == ("w011", "w101", "w110", "w111")
    assert after.check(Knows("c0", Atom("m0")) & Knows("c1", Atom("m1")))
    assert not after.check(KnowsWhether("c2", Atom("m2")))


def test_announce_accepts_text():
    assert announce(coin(), "p").world_names == ("h",)


def test_announcing_a_formula_false_at_every_designated_world_is_an_update_error():
    with pytest.raises(UpdateError, match=r"false at every designated world \(h\)"):
        announce(coin(), Not(p))


def test_announce_keeps_the_designated_worlds_where_the_formula_holds():
    model = coin().with_designated([0, 1])
    after = announce(model, p)
    assert after.world_names == ("h",) and after.designated == (0,)


def test_dynamic_preconditions_use_the_named_event_models():
    model = coin()
    learn = semi_private_announcement_event(p, "a", model.agents)
    # Executable where a would come to know p by the peek: at h only.
    event_model = announcement_event(EventUpdateDual("peek", None, Knows("a", p)), model.agents)
    with pytest.raises(ModelError, match="unknown event model 'peek'"):
        product_update(model, event_model)
    after = product_update(model, event_model, event_models={"peek": learn})
    assert after.world_names == ("h.e",)
    announced = announce(model, EventUpdateDual("peek", None, Knows("a", p)),
                         event_models={"peek": learn})
    assert announced.world_names == ("h",)
