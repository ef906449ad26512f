"""Sally-Anne: the event models equal the spec's files, and the false belief comes out."""

from __future__ import annotations

from pathlib import Path

import pytest
from reference_semantics import evaluate

from del_core.examples import sally_anne as sa
from del_core.io import load_event_model, load_model
from del_core.semantics.checker import check
from del_core.syntax.parser import parse

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_start_model_equals_the_spec_file() -> None:
    assert sa.initial_model() == load_model(EXAMPLES / "sally_start.json")


@pytest.mark.parametrize(
    ("build", "file"),
    [
        (sa.sally_puts_marble, "sally_put.json"),
        (sa.sally_leaves, "sally_leaves.json"),
        (sa.anne_moves_marble, "anne_moves.json"),
        (sa.sally_returns, "sally_returns.json"),
    ],
)
def test_event_models_equal_the_spec_files(build, file: str) -> None:
    assert build() == load_event_model(EXAMPLES / file)


def test_the_spec_checks() -> None:
    final = sa.final_model()
    assert final.n_worlds == 2
    formulas = ["!t", "B_S t", "B_A !t", "B_A B_S t", "B_S !t"]
    assert [final.check(f) for f in formulas] == [True, True, True, True, False]
    assert final.check(sa.false_belief())
    assert final.check("p & K_A p")


def test_the_story_step_by_step() -> None:
    start, put, left, moved, back = sa.models()
    assert start.check("p & !t")
    assert put.check("t & C_{A,S} t")
    assert left.check("!p & t & B_S t")
    # Anne moved the marble: she knows it, and knows that Sally did not see it.
    assert moved.check("!t & B_A !t & B_S t & B_A B_S t")
    assert not moved.check("B_S !t")
    assert back.check("p") and back.check(sa.false_belief())


def test_a_watching_sally_has_no_false_belief() -> None:
    final = sa.final_model(sally_watches=True)
    assert final.check("!t & B_S !t & B_A B_S !t")
    assert not final.check(sa.false_belief())


def test_the_whole_story_as_one_dynamic_formula_agrees_with_the_reference() -> None:
    events = {"put": sa.sally_puts_marble(), "leave": sa.sally_leaves(),
              "move": sa.anne_moves_marble(), "back": sa.sally_returns()}
    start = sa.initial_model()
    for text, expected in [
        ("[put][leave][move:move][back](!t & B_S t)", True),
        ("[put][leave][move:move][back]B_S !t", False),
        ("<put><leave><move:skip><back>(t & B_S t)", True),
        ("[put][leave][move](B_A !t | B_A t)", True),
    ]:
        formula = parse(text)
        assert check(start, formula, events) is expected, text
        assert evaluate(start, 0, formula, events) is expected, text


