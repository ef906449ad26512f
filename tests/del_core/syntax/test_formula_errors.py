"""Formula constructors refuse bad fields with del_core's own errors (still ValueError and
TypeError, as before)."""

from __future__ import annotations

import pytest

from del_core.errors import DelError, FormulaError, FormulaTypeError
from del_core.syntax.formula import (
    And,
    Atom,
    CommonKnowledge,
    EventUpdate,
    Knows,
    Observes,
    Or,
    Predicate,
)
from del_core.syntax.parser import parse
from del_core.syntax.printer import to_text

p = Atom("p")


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Atom("K_a"), "invalid atom name 'K_a'"),
        (lambda: Atom("not"), "invalid atom name 'not'"),
        (lambda: Knows("a b", p), "invalid agent name 'a b'"),
        (lambda: Predicate("track", ()), "predicate 'track' needs at least one argument"),
        (lambda: Predicate("track", ("A 1",)), "invalid argument 'A 1' of predicate 'track'"),
        (lambda: Observes("A1", "2"), "invalid observer name '2'"),
        (lambda: And((p,)), "And needs at least two operands, got 1"),
        (lambda: CommonKnowledge((), p), "a group of agents must not be empty"),
        (lambda: EventUpdate("E", "not", p), "invalid event name 'not'"),
    ],
)
def test_bad_fields_raise_a_formula_error(build, message):
    with pytest.raises(FormulaError, match=message) as caught:
        build()
    assert isinstance(caught.value, DelError) and isinstance(caught.value, ValueError)


def test_what_is_not_a_formula_raises_a_formula_type_error():
    for build in (lambda: Or((p, "q")), lambda: parse(b"p"), lambda: to_text("p")):
        with pytest.raises(FormulaTypeError) as caught:
            build()
        assert isinstance(caught.value, DelError) and isinstance(caught.value, TypeError)


def test_one_atom_key_for_every_reader_of_atoms():
    from del_core.errors import FormulaSyntaxError, NotAnAtomError
    from del_core.syntax.parser import atom_key

    assert [atom_key(text) for text in ("p", "track(A1, p11_2)", "A2 @ A1", " q ")] == [
        "p", "track(A1,p11_2)", "A1@A2", "q"]
    with pytest.raises(NotAnAtomError, match="found the formula 'p & q'"):
        atom_key("p & q")
    with pytest.raises(FormulaSyntaxError) as caught:
        atom_key("p &")
    assert not isinstance(caught.value, NotAnAtomError)
    with pytest.raises(FormulaTypeError):
        atom_key(3)
