"""Modal axioms as properties: each formula is valid (true at every world) on its frames, and
the axioms that characterise a frame class fail somewhere outside it."""

from hypothesis import given
from hypothesis import strategies as st

from del_core.models.kripke import KripkeModel
from del_core.models.relations import SparseRelation
from del_core.semantics.checker import extension
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EverybodyKnows,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
)
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")
operands = formulas(agents=AGENTS, atoms=ATOMS, max_depth=2)
agents = st.sampled_from(AGENTS)
groups = st.lists(agents, min_size=1, max_size=2, unique=True).map(tuple)
any_frames = st.one_of(
    kripke_models(agents=AGENTS, atoms=ATOMS, frames="any", separate_beliefs=True,
                  belief_frames="any"),
    kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                  belief_frames="mixed"),
)
s5_models = kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5")
kd45_beliefs = kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5", separate_beliefs=True,
                             belief_frames="kd45")


def valid(model: KripkeModel, formula) -> bool:
    return bool(extension(model, formula).all())


def conjunction(items):
    items = tuple(items)
    return items[0] if len(items) == 1 else And(items)


# -- every frame ---------------------------------------------------------------------------------


@given(any_frames, agents, operands, operands)
def test_distribution_axiom_k_on_every_frame(model, agent, phi, psi):
    for modality in (Knows, Believes):
        axiom = Implies(modality(agent, Implies(phi, psi)),
                        Implies(modality(agent, phi), modality(agent, psi)))
        assert valid(model, axiom)


@given(any_frames, agents, operands, operands)
def test_box_distributes_over_conjunction(model, agent, phi, psi):
    assert valid(model, Iff(Knows(agent, And((phi, psi))),
                            And((Knows(agent, phi), Knows(agent, psi)))))


@given(any_frames, groups, operands)
def test_common_knowledge_is_the_fixed_point_of_everybody_knows(model, group, phi):
    assert valid(model, Iff(CommonKnowledge(group, phi),
                            EverybodyKnows(group, And((phi, CommonKnowledge(group, phi))))))


@given(any_frames, groups, operands)
def test_common_belief_is_the_fixed_point_of_everybody_believes(model, group, phi):
    everybody_believes = conjunction(Believes(agent, And((phi, CommonBelief(group, phi))))
                                     for agent in group)
    assert valid(model, Iff(CommonBelief(group, phi), everybody_believes))


@given(any_frames, groups, operands, operands)
def test_induction_for_common_knowledge(model, group, phi, psi):
    # The induction rule: if ψ -> E(ψ & φ) is valid in a model, so is ψ -> Cφ.
    premise = Implies(psi, EverybodyKnows(group, And((psi, phi))))
    if valid(model, premise):
        assert valid(model, Implies(psi, CommonKnowledge(group, phi)))


@given(any_frames, agents, operands)
def test_knowing_whether_is_symmetric_in_negation(model, agent, phi):
    assert valid(model, Iff(KnowsWhether(agent, phi), KnowsWhether(agent, Not(phi))))
    assert valid(model, Iff(KnowsWhether(agent, phi),
                            Or((Knows(agent, phi), Knows(agent, Not(phi))))))


@given(any_frames, agents, groups, operands)
def test_dualities_and_singleton_groups(model, agent, group, phi):
    assert valid(model, Iff(EverybodyKnows((agent,), phi), Knows(agent, phi)))
    assert valid(model, Iff(DistributedKnowledge((agent,), phi), Knows(agent, phi)))
    assert valid(model, Iff(EverybodyKnows(group, phi),
                            conjunction(Knows(member, phi) for member in group)))
    # Knowing is monotone in the group for D, and C implies E.
    assert valid(model, Implies(Knows(group[0], phi), DistributedKnowledge(group, phi)))
    assert valid(model, Implies(CommonKnowledge(group, phi), EverybodyKnows(group, phi)))
    assert valid(model, Iff(Not(Knows(agent, Not(phi))),
                            Not(Knows(agent, Implies(phi, And((phi, Not(phi))))))))


# -- S5: partitions ------------------------------------------------------------------------------


@given(s5_models, agents, operands)
def test_truth_axiom_t_on_partitions(model, agent, phi):
    assert valid(model, Implies(Knows(agent, phi), phi))


@given(s5_models, agents, operands)
def test_positive_introspection_4_on_partitions(model, agent, phi):
    assert valid(model, Implies(Knows(agent, phi), Knows(agent, Knows(agent, phi))))


@given(s5_models, agents, operands)
def test_negative_introspection_5_on_partitions(model, agent, phi):
    assert valid(model, Implies(Not(Knows(agent, phi)), Knows(agent, Not(Knows(agent, phi)))))


@given(s5_models, groups, operands)
def test_common_knowledge_on_partitions_is_factive_and_introspective(model, group, phi):
    common = CommonKnowledge(group, phi)
    assert valid(model, Implies(common, phi))
    assert valid(model, Implies(common, CommonKnowledge(group, common)))
    assert valid(model, Implies(DistributedKnowledge(group, phi), phi))


# -- KD45: beliefs -------------------------------------------------------------------------------


@given(kd45_beliefs, agents, operands)
def test_consistency_axiom_d_for_kd45_beliefs(model, agent, phi):
    assert valid(model, Implies(Believes(agent, phi), Not(Believes(agent, Not(phi)))))


@given(kd45_beliefs, agents, operands)
def test_positive_introspection_4_for_kd45_beliefs(model, agent, phi):
    assert valid(model, Implies(Believes(agent, phi), Believes(agent, Believes(agent, phi))))


@given(kd45_beliefs, agents, operands)
def test_negative_introspection_5_for_kd45_beliefs(model, agent, phi):
    assert valid(model, Implies(Not(Believes(agent, phi)),
                                Believes(agent, Not(Believes(agent, phi)))))


# -- the axioms are not vacuous: they fail outside their frame class -----------------------------


def one_agent_model(edges, n, truth) -> KripkeModel:
    return KripkeModel(("a",), tuple(f"w{i}" for i in range(n)), ("p",),
                       [[value] for value in truth],
                       {"a": SparseRelation.from_edges(edges, n)}, designated=(0,))


def test_t_fails_on_a_non_reflexive_frame():
    model = one_agent_model([(0, 1)], 2, [False, True])
    assert not valid(model, Implies(Knows("a", Atom("p")), Atom("p")))


def test_4_fails_on_a_non_transitive_frame():
    model = one_agent_model([(0, 1), (1, 2)], 3, [True, True, False])
    assert not valid(model, Implies(Knows("a", Atom("p")), Knows("a", Knows("a", Atom("p")))))


def test_5_fails_on_a_non_euclidean_frame():
    model = one_agent_model([(0, 0), (0, 1), (1, 1)], 2, [False, True])
    p = Atom("p")
    assert not valid(model, Implies(Not(Knows("a", p)), Knows("a", Not(Knows("a", p)))))


def test_d_fails_on_a_non_serial_frame():
    model = one_agent_model([], 1, [True])
    p = Atom("p")
    assert not valid(model, Implies(Knows("a", p), Not(Knows("a", Not(p)))))
