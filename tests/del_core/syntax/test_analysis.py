"""Analysis helpers: atoms, agents, event models, sub-formulas, size and depths."""

from hypothesis import given

from del_core.syntax.analysis import (
    agents,
    atom_keys,
    atoms,
    depth,
    event_model_names,
    modal_depth,
    size,
    subformulas,
)
from del_core.syntax.formula import Atom, Observes, Predicate
from del_core.syntax.parser import parse
from del_core.testing.formulas import formulas


def test_atoms_and_their_keys():
    formula = parse("p & track(A1, p11_2) -> !(A2 @ A1) | p | true")
    assert atoms(formula) == {Atom("p"), Predicate("track", ("A1", "p11_2")),
                              Observes("A1", "A2")}
    assert atom_keys(formula) == {"p", "track(A1,p11_2)", "A1@A2"}
    assert atoms(parse("true -> false")) == frozenset()


def test_agents_come_from_modalities_not_from_observability_atoms():
    formula = parse("K_a A1 @ A2 & B_b p | Kw_c q -> E_{d,e} C_f D_{g} CB_{h} p")
    assert agents(formula) == set("abcdefgh")
    assert agents(parse("A1 @ A2 & track(A1, p)")) == frozenset()


def test_event_model_names():
    formula = parse("[E:e]p & <F>q & [!p]q & [E]r")
    assert event_model_names(formula) == {"E", "F"}


def test_subformulas_are_distinct_and_children_come_first():
    formula = parse("K_a (p & q) | !(p & q) | p")
    items = subformulas(formula)
    assert [str(item) for item in items] == [
        "p", "q", "p & q", "K_a (p & q)", "!(p & q)", "K_a (p & q) | !(p & q) | p",
    ]


@given(formulas(agents=("a", "b"), atoms=("p", "q"), dynamic=True, event_models={"E": ("e",)}))
def test_subformulas_are_post_order(formula):
    items = subformulas(formula)
    assert items[-1] == formula
    assert len(set(items)) == len(items)
    position = {item: index for index, item in enumerate(items)}
    for item in items:
        assert all(position[child] < position[item] for child in item.children())
    assert set(items) == set(formula.walk())


def test_size_counts_nodes_with_repeats():
    assert size(parse("p")) == 1
    assert size(parse("p & p")) == 3
    assert size(parse("K_a (p -> [!q]r)")) == 6


def test_depth_and_modal_depth():
    assert depth(parse("p")) == 0
    assert depth(parse("!p")) == 1
    assert depth(parse("K_a (p & q)")) == 2
    assert modal_depth(parse("p & !q")) == 0
    assert modal_depth(parse("K_a (p & B_b q)")) == 2
    assert modal_depth(parse("C_{a,b} K_a p | E_a q")) == 2
    assert modal_depth(parse("[!K_a p]q")) == 1
    assert modal_depth(parse("[!p]K_a K_b q")) == 2
    assert modal_depth(parse("<E:e>Kw_a p")) == 1


def test_helpers_handle_deep_formulas():
    formula = parse("K_a " * 10_000 + "p")
    assert depth(formula) == modal_depth(formula) == 10_000
    assert size(formula) == 10_001
    assert len(subformulas(formula)) == 10_001
    assert agents(formula) == {"a"} and atom_keys(formula) == {"p"}
