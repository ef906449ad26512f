"""The fast checker agrees with the reference evaluator on random models and formulas."""

from hypothesis import given
from hypothesis import strategies as st
from reference_semantics import evaluate
from reference_semantics import extension as reference_extension

from del_core.semantics.checker import Checker, extension
from del_core.syntax.formula import (
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EverybodyKnows,
)
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models, pointed_models

AGENTS = ("a", "b", "c")
ATOMS = ("p", "q")
static_formulas = formulas(agents=AGENTS, atoms=ATOMS, max_depth=3)


def agree(model, formula) -> bool:
    return extension(model, formula).tolist() == reference_extension(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5"), static_formulas)
def test_agrees_on_s5_models(model, formula):
    assert agree(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="any"), static_formulas)
def test_agrees_on_arbitrary_frames(model, formula):
    assert agree(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="kd45", separate_beliefs=True),
       static_formulas)
def test_agrees_on_kd45_frames_with_beliefs(model, formula):
    assert agree(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                     belief_frames="mixed"), static_formulas)
def test_agrees_on_mixed_frames(model, formula):
    assert agree(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5", separate_beliefs=True,
                     max_worlds=12, min_worlds=7), formulas(agents=AGENTS, atoms=ATOMS,
                                                            max_depth=2))
def test_agrees_on_larger_models(model, formula):
    assert agree(model, formula)


@given(pointed_models(agents=AGENTS, atoms=ATOMS, frames="mixed"),
       st.lists(static_formulas, min_size=2, max_size=5))
def test_one_memo_for_many_formulas_agrees_with_fresh_checks(pointed, several):
    model, world = pointed
    shared = Checker(model)
    for formula in several:
        assert shared.holds_at(world, formula) == evaluate(model, world, formula)
        assert shared.extension(formula).tolist() == extension(model, formula).tolist()


GROUP_MODALITIES = (EverybodyKnows, DistributedKnowledge, CommonKnowledge, CommonBelief)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                     belief_frames="mixed", max_worlds=8),
       st.sampled_from(GROUP_MODALITIES),
       st.lists(st.sampled_from(AGENTS), min_size=1, max_size=3, unique=True),
       formulas(agents=AGENTS, atoms=ATOMS, max_depth=2))
def test_group_modalities_agree_on_mixed_groups(model, modality, group, operand):
    assert agree(model, modality(tuple(group), operand))
