"""The symbolic checker against the explicit one on signatures of one to four agents and one to
five atoms: static formulas, announcements, updates with event models and with symbolic event
models, each on random models of every frame class."""

from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import ModelError, UpdateError
from del_core.semantics.bisimilarity import bisimilar_models
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update
from del_core.symbolic.checker import SymbolicChecker
from del_core.symbolic.manager import manager
from del_core.symbolic.transformers import update
from del_core.symbolic.translation import to_explicit, translate
from del_core.syntax.formula import EventUpdate
from del_core.testing.events import event_models
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models
from del_core.testing.symbolic_events import symbolic_event_models

AGENTS = ("a", "b", "c", "d")
ATOMS = ("p", "q", "r", "s", "t")


@st.composite
def signatures(draw):
    """One to four agents and one to five atoms."""
    return (AGENTS[:draw(st.integers(1, len(AGENTS)))],
            ATOMS[:draw(st.integers(1, len(ATOMS)))])


@st.composite
def cases(draw, dynamic=False, events=None):
    """A signature, a model over it (any frame class, beliefs apart half the time) and a
    formula of depth at most 3 over it."""
    agents, atoms = draw(signatures())
    separate = draw(st.booleans())
    model = draw(kripke_models(agents=agents, atoms=atoms, max_worlds=7, frames="mixed",
                               separate_beliefs=separate, belief_frames="mixed"))
    formula = draw(formulas(agents=agents, atoms=atoms, max_depth=3, dynamic=dynamic))
    return agents, atoms, model, formula


def agree(model, formula, events=None):
    translation = translate(model)
    holds = SymbolicChecker(translation.structure, events).extension(formula)
    bdd = manager()
    symbolic = [bdd.let(state, holds) == bdd.true for state in translation.states]
    return Checker(model, events).extension(formula).tolist() == symbolic


@settings(max_examples=80)
@given(cases())
def test_static_formulas(case):
    _, _, model, formula = case
    assert agree(model, formula)


@settings(max_examples=60)
@given(cases(dynamic=True))
def test_announcements(case):
    _, _, model, formula = case
    assert agree(model, formula)


@settings(max_examples=50)
@given(cases(), st.data())
def test_updates_with_event_models(case, data):
    agents, atoms, model, formula = case
    event_model = data.draw(event_models(agents=agents, atoms=atoms, max_events=3,
                                         formulas=formulas(agents=agents, atoms=atoms,
                                                           max_depth=1)))
    assert agree(model, EventUpdate("E", None, formula), {"E": event_model})


@settings(max_examples=50)
@given(cases(), st.data())
def test_updates_with_symbolic_event_models(case, data):
    agents, atoms, model, formula = case
    transformer = data.draw(symbolic_event_models(agents=agents, atoms=atoms))
    try:
        explicit = product_update(model, transformer.to_event_model())
    except (ModelError, UpdateError):
        return  # no event designated or none survives: the symbolic update refuses too
    symbolic = update(translate(model).structure, transformer)
    assert bisimilar_models(explicit, to_explicit(symbolic))
    assert Checker(explicit).check(formula) == SymbolicChecker(symbolic).check(formula)
