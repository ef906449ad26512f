"""The symbolic checker agrees with the explicit one on random models, formulas and event
models, through the translations both ways (SMCDEL's semanticEquivTest)."""

from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update
from del_core.symbolic.checker import SymbolicChecker
from del_core.symbolic.manager import manager
from del_core.symbolic.transformers import update
from del_core.symbolic.translation import to_explicit, translate
from del_core.testing.events import event_models
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")
static = formulas(agents=AGENTS, atoms=ATOMS, max_depth=3)
announcing = formulas(agents=AGENTS, atoms=ATOMS, max_depth=3, dynamic=True)
updating = formulas(agents=AGENTS, atoms=ATOMS, max_depth=3, dynamic=True,
                    event_models={"E": ("e0", "e1", "e2")})
small_events = event_models(agents=AGENTS, atoms=ATOMS, max_events=3,
                            formulas=formulas(agents=AGENTS, atoms=ATOMS, max_depth=1))


def symbolic_extension(model, formula, events=None) -> list[bool]:
    translation = translate(model)
    checker = SymbolicChecker(translation.structure, events)
    bdd = manager()
    holds = checker.extension(formula)
    return [bdd.let(state, holds) == bdd.true for state in translation.states]


def agree(model, formula, events=None) -> bool:
    explicit = Checker(model, events).extension(formula).tolist()
    return explicit == symbolic_extension(model, formula, events)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5"), announcing)
def test_s5_models(model, formula):
    assert agree(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="any"), announcing)
def test_arbitrary_frames(model, formula):
    assert agree(model, formula)


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                     belief_frames="mixed"), static)
def test_mixed_frames_with_beliefs(model, formula):
    assert agree(model, formula)


@settings(max_examples=60)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True),
       small_events, updating)
def test_event_models_in_formulas(model, event_model, formula):
    events = {"E": event_model}
    if not all(e in event_model.event_names for e in _events_named(formula)):
        return  # the formula names an event the drawn model lacks: an error either way
    assert agree(model, formula, events)


def _events_named(formula):
    from del_core.syntax.formula import EventUpdate, EventUpdateDual

    return {node.event for node in formula.walk()
            if isinstance(node, (EventUpdate, EventUpdateDual)) and node.event is not None}


@settings(max_examples=40)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5"),
       event_models(agents=AGENTS, atoms=ATOMS, max_events=3, frames="s5", with_beliefs=False,
                    formulas=formulas(agents=AGENTS, atoms=ATOMS, max_depth=1)),
       static)
def test_s5_updates_stay_knowledge_structures(model, event_model, formula):
    from del_core.errors import UpdateError
    from del_core.symbolic.structures import KnowledgeStructure

    try:
        explicit = product_update(model, event_model)
    except UpdateError:
        return
    symbolic = update(translate(model).structure, event_model)
    assert isinstance(symbolic, KnowledgeStructure)
    assert Checker(explicit).check(formula) == SymbolicChecker(symbolic).check(formula)
    assert symbolic.n_worlds == explicit.n_worlds


@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True),
       st.lists(static, min_size=1, max_size=3))
def test_round_trip_keeps_every_answer(model, several):
    translation = translate(model)
    back = to_explicit(translation.structure)
    names = [translation.structure.world_name(state) for state in translation.states]
    assert sorted(names) == sorted(back.world_names)
    assert sorted(back.world_names[w] for w in back.designated) == sorted(
        names[w] for w in model.designated)
    for formula in several:
        original = Checker(model).extension(formula)
        returned = Checker(back).extension(formula)
        position = {name: k for k, name in enumerate(back.world_names)}
        assert [bool(returned[position[name]]) for name in names] == original.tolist()


@settings(max_examples=80)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True),
       small_events, st.sampled_from([None, "e0"]), st.booleans(), static)
def test_every_formula_after_an_update(model, event_model, event, dual, formula):
    from del_core.syntax.formula import EventUpdate, EventUpdateDual

    node = (EventUpdateDual if dual else EventUpdate)("E", event, formula)
    assert agree(model, node, {"E": event_model})


@settings(max_examples=60)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5"),
       event_models(agents=AGENTS, atoms=ATOMS, max_events=3, frames="s5", with_beliefs=False,
                    formulas=formulas(agents=AGENTS, atoms=ATOMS, max_depth=1)),
       st.booleans(), static)
def test_every_formula_after_an_s5_update(model, event_model, dual, formula):
    from del_core.syntax.formula import EventUpdate, EventUpdateDual

    node = (EventUpdateDual if dual else EventUpdate)("E", None, formula)
    assert agree(model, node, {"E": event_model})
