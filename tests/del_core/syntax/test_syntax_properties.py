"""Properties of the language over generated formulas and texts (Hypothesis)."""

import contextlib

import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

from del_core.errors import FormulaSyntaxError
from del_core.syntax.analysis import agents, atom_keys, depth, event_model_names
from del_core.syntax.parser import parse
from del_core.syntax.printer import render, spell_ascii, to_text
from del_core.testing.formulas import formula_texts, formulas, spellings

ATOMS = ("p", "q", "track(A1,p11_2)", "A1@A2")
EVENT_MODELS = {"E": ("e", "f"), "F": ()}
EVERYTHING = formulas(
    agents=("a", "b", "robot_2"), atoms=ATOMS, dynamic=True, event_models=EVENT_MODELS
)
ALPHABET = "pqaK_BwECDk{},()[]<>!~¬&|-=:@∢∧∨→↔⊤⊥ \n\t01" + "notandrufls"


@given(EVERYTHING)
def test_printing_round_trips(formula):
    text = to_text(formula)
    assert parse(text) == formula
    assert to_text(parse(text)) == text


@given(st.data())
def test_every_spelling_parses_to_the_formula_and_prints_identically(data):
    formula = data.draw(EVERYTHING)
    text = data.draw(spellings(formula))
    parsed = parse(text)
    assert parsed == formula
    assert hash(parsed) == hash(formula)
    assert to_text(parsed) == to_text(formula)


def _without_one_pair_of_parentheses(formula):
    """Every printing of ``formula`` with one pair of grouping parentheses left out."""
    marked = render(
        formula,
        lambda symbol: {"open_parenthesis": "\x01", "close_parenthesis": "\x02"}.get(
            symbol.kind, spell_ascii(symbol)
        ),
    )
    pairs, stack = [], []
    for index, character in enumerate(marked):
        if character == "\x01":
            stack.append(index)
        elif character == "\x02":
            pairs.append((stack.pop(), index))
    for opening, closing in pairs:
        text = marked[:opening] + marked[opening + 1 : closing] + marked[closing + 1 :]
        yield text.replace("\x01", "(").replace("\x02", ")")


@given(EVERYTHING)
def test_printing_uses_the_fewest_parentheses(formula):
    for text in _without_one_pair_of_parentheses(formula):
        with contextlib.suppress(FormulaSyntaxError):
            assert parse(text) != formula, text


def _check_error(text):
    try:
        parse(text)
    except FormulaSyntaxError as error:
        lines = text.split("\n")
        assert 1 <= error.line <= len(lines)
        assert 1 <= error.column <= len(lines[error.line - 1]) + 1
        assert error.reason and "^" in error.context


@given(st.text(alphabet=ALPHABET, max_size=40))
def test_random_text_raises_only_syntax_errors(text):
    _check_error(text)


@given(st.text(max_size=30))
def test_arbitrary_unicode_raises_only_syntax_errors(text):
    _check_error(text)


@given(formula_texts(dynamic=True, event_models=EVENT_MODELS), st.data())
def test_damaged_formulas_raise_only_syntax_errors(text, data):
    position = data.draw(st.integers(min_value=0, max_value=len(text)))
    damage = data.draw(st.sampled_from(["delete", "insert", "swap"]))
    if damage == "delete":
        text = text[:position] + text[position + 1 :]
    elif damage == "insert":
        text = text[:position] + data.draw(st.sampled_from(ALPHABET)) + text[position:]
    else:
        text = text[position:] + text[:position]
    _check_error(text)


@given(st.integers(min_value=0, max_value=3), st.data())
def test_strategy_respects_its_bounds(max_depth, data):
    formula = data.draw(formulas(agents=("a",), atoms=("p", "A1@A2"), max_depth=max_depth))
    assert depth(formula) <= max_depth
    assert agents(formula) <= {"a"}
    assert atom_keys(formula) <= {"p", "A1@A2"}
    assert not event_model_names(formula)


@given(formulas(agents=(), atoms=(), max_depth=2))
def test_strategy_without_agents_or_atoms_uses_connectives_and_constants(formula):
    assert not agents(formula) and not atom_keys(formula)


@pytest.mark.parametrize(
    "options",
    [
        {"agents": ("K_a",)},
        {"agents": "ab"},
        {"atoms": ("p & q",)},
        {"atoms": "p"},
        {"atoms": (3,)},
        {"max_depth": -1},
        {"event_models": {"E": ("not",)}},
    ],
)
def test_strategy_rejects_bad_arguments(options):
    with pytest.raises((InvalidArgument, FormulaSyntaxError)):
        formulas(**options)
