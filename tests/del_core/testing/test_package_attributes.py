"""del_core.testing as docs/formulas.md writes it: ``formulas(...)`` is a strategy, and
``del_core.testing.formulas.spellings(f)`` draws texts of one formula."""

from __future__ import annotations

from hypothesis import given, settings

import del_core.testing
from del_core.syntax.parser import parse
from del_core.testing import formula_texts, formulas, spellings
from del_core.testing import formulas as formulas_module_attribute

FORMULA = parse("C_{a,b} (p -> K_a q)")


def test_the_documented_spelling_of_spellings_works():
    assert del_core.testing.formulas.spellings is spellings
    assert del_core.testing.formulas.formula_texts is formula_texts
    assert formulas_module_attribute is formulas


@settings(max_examples=25)
@given(del_core.testing.formulas.spellings(FORMULA))
def test_spellings_parse_back_to_the_formula(text):
    assert parse(text) == FORMULA


@settings(max_examples=25)
@given(del_core.testing.formulas(agents=("a", "b"), atoms=("p", "q")))
def test_formulas_is_still_the_strategy(formula):
    assert parse(str(formula)) == formula
