"""How messages show what a user wrote (del_core.messages): bounded, around the error, with
control characters escaped; and the caret line of a formula's syntax error built from them."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import FormulaSyntaxError
from del_core.messages import escaped, quoted, quoted_list, shortened
from del_core.syntax.parser import parse


@given(st.text(), st.integers(min_value=10, max_value=100), st.none() | st.integers(0, 500))
def test_shortened_is_bounded_and_keeps_short_texts(text, width, at):
    shown = shortened(text, width, at)
    assert len(shown) <= width + 6
    if len(text) <= width:
        assert shown == text


@given(st.text(min_size=200), st.data())
def test_the_window_holds_the_place_of_the_error(text, data):
    at = data.draw(st.integers(0, len(text) - 1))
    shown = shortened(text, 60, at)
    start = max(0, min(at - 30, len(text) - 60))
    assert text[start:start + 60] in shown and start <= at < start + 60


@given(st.text())
def test_escaped_text_prints_and_printable_text_is_kept(text):
    shown = escaped(text)
    assert all(character == "\t" or character.isprintable() for character in shown)
    if text.replace("\t", " ").isprintable():
        assert shown == text


def test_quoting_escapes_and_shortens():
    assert quoted("a\x1b[2Jb") == "'a\\x1b[2Jb'"
    assert quoted("q" * 1000).startswith("'qqq") and len(quoted("q" * 1000)) < 70
    assert quoted_list(["a", "b"]) == "'a', 'b'"
    assert quoted_list([str(i) for i in range(9)], 2) == "'0', '1', ... (9 in all)"


@pytest.mark.parametrize(("text", "line", "wrong", "shown_as"), [
    ("p & \x1b & q", "p & \\x1b & q", "\x1b", "\\x1b"),
    ("p &\r q )", "p &\\r q )", ")", ")"),
    ("q & \u202ep", "q & \\u202ep", "\u202e", "\\u202e"),
    ("p\t& )", "p\t& )", ")", ")"),
])
def test_the_caret_points_at_the_error_in_the_escaped_line(text, line, wrong, shown_as):
    with pytest.raises(FormulaSyntaxError) as caught:
        parse(text)
    shown, caret = caught.value.context.split("\n")
    assert shown == line and text[caught.value.offset] == wrong
    assert caret.expandtabs(8).index("^") == shown.expandtabs(8).index(shown_as)


def test_the_offset_of_an_error_on_a_later_line():
    with pytest.raises(FormulaSyntaxError) as caught:
        parse("p &\nq &\n)")
    error = caught.value
    assert (error.line, error.column, error.offset) == (3, 1, 8)
