"""Syntax errors: the reason in words, the line, the column and the caret."""

import pytest
from lark.exceptions import LarkError

from del_core.errors import DelError, FormulaSyntaxError
from del_core.syntax.parser import parse


def error_of(text: str) -> FormulaSyntaxError:
    with pytest.raises(FormulaSyntaxError) as caught:
        parse(text)
    assert not isinstance(caught.value, LarkError)
    assert caught.value.__cause__ is None and caught.value.__suppress_context__
    return caught.value


@pytest.mark.parametrize(
    ("text", "reason", "column"),
    [
        ("", "empty formula: expected a formula", 1),
        ("   ", "empty formula: expected a formula", 1),
        ("p &", "expected a formula after '&'", 4),
        ("p and", "expected a formula after 'and'", 6),
        ("p |", "expected a formula after '|'", 4),
        ("p ->", "expected a formula after '->'", 5),
        ("p <->", "expected a formula after '<->'", 6),
        ("!", "expected a formula after '!'", 2),
        ("not", "expected a formula after 'not'", 4),
        ("K_a", "expected a formula after 'K_a'", 4),
        ("[!p]", "expected a formula after ']'", 5),
        ("p & & q", "expected a formula after '&', found '&'", 5),
        ("p & )", "expected a formula after '&', found ')'", 5),
        ("p & 12", "expected a formula after '&', found '12' (names begin with a letter)", 5),
        ("(p & q", "unclosed '('", 1),
        ("((p)", "unclosed '('", 1),
        ("p & (q | (r)", "unclosed '('", 5),
        ("track(A1", "unclosed '('", 6),
        ("[!p", "unclosed '['", 1),
        ("[E:e", "unclosed '['", 1),
        ("<!p", "unclosed '<'", 1),
        ("E_{a,b", "unclosed '{'", 1),
        ("p)", "unmatched ')'", 2),
        ("(p))", "unmatched ')'", 4),
        ("(p]", "unmatched ']'", 3),
        ("p > q", "unmatched '>' (implication is written '->')", 3),
        ("K_ p", "agent name missing after 'K_'", 3),
        ("K_", "agent name missing after 'K_'", 3),
        ("Kw_ p", "agent name missing after 'Kw_'", 4),
        ("B_", "agent name missing after 'B_'", 3),
        ("C_ p", "agent or group missing after 'C_': write C_a or C_{a,b}", 3),
        ("CB_", "agent or group missing after 'CB_': write CB_a or CB_{a,b}", 4),
        ("K_{a} p", "'K_' takes one agent, not a group: write K_a", 3),
        ("E_{} p", "empty group: a group needs at least one agent", 4),
        ("E_{a b} p", "expected ',' or '}' after 'a', found 'b'", 6),
        ("E_{a,} p", "expected an agent name after ',', found '}'", 6),
        ("[~p]q", "an announcement is written [!φ]ψ: use '!' after '['", 2),
        ("[¬p]q", "an announcement is written [!φ]ψ: use '!' after '['", 2),
        ("[not p]q", "an announcement is written [!φ]ψ: use '!' after '['", 2),
        ("<~p>q", "an announcement is written <!φ>ψ: use '!' after '<'", 2),
        ("<not p>q", "an announcement is written <!φ>ψ: use '!' after '<'", 2),
        ("[(p)]q", "expected '!' (an announcement [!φ]ψ) or an event model name after '[', "
                   "found '('", 2),
        ("[p & q]r", "expected ':' or ']' after the event model name 'p', found '&' "
                     "(an announcement is written [!φ]ψ)", 4),
        ("[E:]p", "expected an event name after ':', found ']'", 4),
        ("[E:e p", "expected ']' after 'e', found 'p'", 6),
        ("p q", "expected an operator or the end of the formula, found 'q'", 3),
        ("K_a p K_b q", "expected an operator or the end of the formula, found 'K_b'", 7),
        ("(p q)", "expected an operator or ')', found 'q'", 4),
        ("[!p q]r", "expected an operator or ']', found 'q'", 5),
        ("<!p q>r", "expected an operator or '>', found 'q'", 5),
        ("p <- q", "expected an operator or the end of the formula, found '<'", 3),
        ("track()", "expected an argument (a name or an integer) after '(', found ')'", 7),
        ("track(A1 A2)", "expected ',' or ')' after 'A1', found 'A2'", 10),
        ("A1 @", "expected a name after '@'", 5),
        ("A1 @ K_a", "expected a name after '@', found 'K_a': names may not begin with the "
                     "modal prefix 'K_'", 6),
        ("track(C_x)", "expected an argument (a name or an integer) after '(', found 'C_x': "
                       "names may not begin with the modal prefix 'C_'", 7),
        ("K_K_a p", "'K_a' cannot be an agent name: names may not begin with the modal "
                    "prefix 'K_'", 3),
        ("C_{a, K_b} p", "expected an agent name after ',', found 'K_b': names may not begin "
                         "with the modal prefix 'K_'", 7),
        ("K_true p", "'true' is a keyword and cannot be an agent name", 3),
        ("[true]p", "'true' is a keyword and cannot be an event model name", 2),
        ("[E:or]p", "'or' is a keyword and cannot be an event name", 4),
        ("A1 @ not", "'not' is a keyword and cannot be a name", 6),
        ("track(and)", "'and' is a keyword and cannot be an argument", 7),
        ("E_{false} p", "'false' is a keyword and cannot be an agent name", 4),
        ("p - q", "unexpected character '-' (implication is written '->')", 3),
        ("p = q", "unexpected character '=' (equivalence is written '<->', implication '->')", 3),
        ("_p", "unexpected character '_' (names begin with a letter)", 1),
        ("p $ q", "unexpected character '$'", 3),
        ("p & é", "unexpected character 'é'", 5),
        ("p\x00", "unexpected character '\\x00'", 2),
        ("K_a {p}", "unexpected character '{' (a group follows its modality: E_{a,b})", 5),
    ],
)
def test_error_messages(text, reason, column):
    error = error_of(text)
    assert error.reason == reason
    assert (error.line, error.column) == (1, column)


def test_the_error_is_a_value_error_under_the_package_error():
    error = error_of("p &")
    assert isinstance(error, ValueError)
    assert isinstance(error, DelError)


def test_message_has_line_column_reason_and_caret():
    error = error_of("K_a p &")
    assert error.context == "K_a p &\n       ^"
    assert str(error) == (
        "line 1, column 8: expected a formula after '&'\n  K_a p &\n         ^"
    )


def test_multi_line_text_points_at_the_right_line():
    error = error_of("p &\n  q &\n  & r")
    assert (error.line, error.column) == (3, 3)
    assert error.context == "  & r\n  ^"
    assert error.reason == "expected a formula after '&', found '&'"


def test_unclosed_parenthesis_on_an_earlier_line():
    error = error_of("K_a (p &\nq")
    assert (error.line, error.column) == (1, 5)
    assert error.reason == "unclosed '('"


def test_caret_keeps_tabs():
    error = error_of("\tp\t q")
    assert error.context == "\tp\t q\n\t \t ^"


def test_long_lines_are_shown_as_a_window():
    text = " & ".join(["p"] * 1000) + " & "
    error = error_of(text)
    shown, caret = error.context.split("\n")
    assert shown.startswith("...") and len(shown) <= 90
    assert caret.index("^") == len(shown.rstrip())
    assert error.column == len(text.rstrip()) + 1


def test_no_lark_exception_escapes_on_odd_input():
    for text in ["\x00", "p\x00", "(((", ")))", "]]]", ">>>", "<<<", "[[[", "{", "}", "p,q",
                 "p:q", "K_a{", "E_{", "E_{a", "E_{a,", "<E:", "[!]p", "<!>p", "@", "p @",
                 "track(", "track(A1,", "p\r\n&"]:
        error_of(text)


def test_deep_unclosed_input_gives_a_clear_error():
    error = error_of("K_a (" * 10_000 + "p")
    assert error.reason == "unclosed '('"
    assert error.column == len("K_a (" * 10_000)
