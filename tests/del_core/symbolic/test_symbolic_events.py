"""Symbolic event models (knowledge and belief transformers) against their explicit event
models: the product on a structure, without listing events, is the explicit product."""

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from del_core.errors import ModelError, UpdateError
from del_core.examples import muddy_children
from del_core.models.symbolic_events import BeliefTransformer, KnowledgeTransformer
from del_core.semantics.bisimilarity import bisimilar_models
from del_core.semantics.checker import Checker
from del_core.semantics.update import product_update
from del_core.symbolic.checker import SymbolicChecker
from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure
from del_core.symbolic.transformers import update
from del_core.symbolic.translation import to_explicit, to_symbolic
from del_core.testing.formulas import formulas
from del_core.testing.models import kripke_models
from del_core.testing.symbolic_events import symbolic_event_models

AGENTS = ("a", "b")
ATOMS = ("p", "q")
after_formulas = formulas(agents=AGENTS, atoms=ATOMS, max_depth=3)


def explicit_or_error(model, transformer):
    try:
        return product_update(model, transformer.to_event_model())
    except (UpdateError, ModelError) as error:
        return type(error)


def symbolic_or_error(structure, transformer):
    try:
        transformer.to_event_model()  # no event designated: the same error as explicitly
    except ModelError as error:
        return type(error)
    try:
        return update(structure, transformer)
    except UpdateError as error:
        return type(error)


@settings(max_examples=120)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="mixed", separate_beliefs=True,
                     belief_frames="mixed"),
       symbolic_event_models(agents=AGENTS, atoms=ATOMS), st.lists(after_formulas, max_size=3))
def test_product_equals_the_explicit_product(model, transformer, checked):
    explicit = explicit_or_error(model, transformer)
    symbolic = symbolic_or_error(to_symbolic(model), transformer)
    if isinstance(explicit, type):
        assert symbolic is explicit
        return
    assert not isinstance(symbolic, type)
    assert bisimilar_models(explicit, to_explicit(symbolic))
    for formula in checked:
        assert Checker(explicit).check(formula) == SymbolicChecker(symbolic).check(formula)


@settings(max_examples=60)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5"),
       symbolic_event_models(agents=AGENTS, atoms=ATOMS, kind="knowledge", with_beliefs=False))
def test_s5_with_a_knowledge_transformer_stays_a_knowledge_structure(model, transformer):
    after = symbolic_or_error(to_symbolic(model), transformer)
    assume(not isinstance(after, type))
    assert isinstance(after, KnowledgeStructure)
    assert bisimilar_models(product_update(model, transformer.to_event_model()),
                            to_explicit(after))


@settings(max_examples=60)
@given(kripke_models(agents=AGENTS, atoms=ATOMS, frames="s5"),
       symbolic_event_models(agents=AGENTS, atoms=ATOMS))
def test_symbolic_and_listed_events_give_the_same_structure(model, transformer):
    structure = to_symbolic(model)
    after = symbolic_or_error(structure, transformer)
    assume(not isinstance(after, type))
    listed = update(structure, transformer.to_event_model())
    assert bisimilar_models(to_explicit(listed), to_explicit(after))


def test_a_private_coin_toss_is_known_to_its_tosser_only():
    light = KnowledgeStructure(["on"], "true", {"a": ["on"], "b": ["on"]}, actual=[])
    toss = KnowledgeTransformer(["a", "b"], ["x"], "true", observables={"a": ["x"], "b": []},
                                postconditions={"on": "x"}, actual=["x"])
    after = update(light, toss)
    assert after.check("on & K_a on & !Kw_b on & K_b (Kw_a on)")
    assert after.n_worlds == 4 and len(after.hidden) == 2  # old value of on, and x


def test_a_belief_transformer_misleads():
    coin = KnowledgeStructure(["p"], "true", {"a": ["p"], "b": []}, actual=["p"])
    # b believes the event was the announcement of !p, whichever happened
    lie = BeliefTransformer(["a", "b"], ["x"], "x <-> !p",
                            relations={"a": "x <-> x'", "b": "x'"}, actual=[])
    after = update(coin, lie)
    assert isinstance(after, BeliefStructure)
    assert after.check("p & K_a p & K_b !p")


def test_twenty_event_bits_on_forty_children():
    children = muddy_children.knowledge_structure(40)
    bits = [f"b{i}" for i in range(20)]
    told = KnowledgeTransformer(
        children.agents, bits, " & ".join(f"(b{i} <-> m{i})" for i in range(20)),
        observables={f"c{i}": [f"b{i}"] if i < 20 else [] for i in range(40)})
    after = update(children, told)
    assert after.check(" & ".join(f"K_c{i} m{i}" for i in range(20)))
    assert after.check("!Kw_c20 m20")


def test_event_atoms_stay_outside_modalities_and_apart_from_the_structure():
    with pytest.raises(ModelError, match="event atom 'x' inside K_a x"):
        KnowledgeTransformer(["a"], ["x"], "K_a x", observables={"a": []})
    with pytest.raises(ModelError, match="'z' is not an event atom"):
        KnowledgeTransformer(["a"], ["x"], "true", observables={"a": ["z"]})
    clash = KnowledgeTransformer(["a"], ["p"], "true", observables={"a": []})
    with pytest.raises(ModelError, match="also an atom of the structure"):
        update(KnowledgeStructure(["p"], "true", {"a": []}), clash)
    with pytest.raises(UpdateError, match="agents"):
        update(KnowledgeStructure(["q"], "true", {"b": []}),
               KnowledgeTransformer(["a"], [], "true", observables={"a": []}))


def test_listing_refuses_too_many_event_atoms():
    wide = KnowledgeTransformer(["a"], [f"x{i}" for i in range(17)], "true",
                                observables={"a": []})
    with pytest.raises(ModelError, match="2\\^17 events"):
        wide.to_event_model()


def test_relations_over_listed_events_pair_each_event_with_each():
    from del_core.models.symbolic_events import MAX_LISTED_PAIRS, pairs_where
    from del_core.syntax.primed import parse_primed

    events = [{"x": False, "y": False}, {"x": True, "y": False}, {"x": True, "y": True}]
    relation = pairs_where(parse_primed("x -> y' | !x'"), events)
    assert relation.to_csr().toarray().tolist() == [[True, True, True], [True, False, True],
                                                    [True, False, True]]
    many = [{"x": bool(i % 2)} for i in range(int(MAX_LISTED_PAIRS ** 0.5) + 1)]
    with pytest.raises(ModelError, match="pairs, more than this lists"):
        pairs_where(parse_primed("x'"), many)
