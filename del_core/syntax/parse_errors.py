"""What a formula that does not parse gets wrong, in words: the reason and the offset a
:class:`~del_core.errors.FormulaSyntaxError` shows, worked out from Lark's error, the parser's
expected terminals and the tokens before the failure (no Lark message reaches the user).
"""

from __future__ import annotations

import functools

from lark import Lark, Token
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.lexer import BasicLexer, LexerThread

from del_core.syntax.names import AGENT_PREFIXES, MODAL_PREFIX

__all__ = ["explain"]

_NEGATIONS = frozenset({"!", "~", "¬", "not"})
_BINARY_OPERATORS = frozenset(
    {"<->", "↔", "<=>", "⇔", "->", "→", "=>", "⇒", "|", "∨", "||", "or", "&", "∧", "&&", "and"}
)
_OPENERS = {"(": ")", "[": "]", "<": ">", "{": "}"}
_CLOSERS = {closer: opener for opener, closer in _OPENERS.items()}
_END = "$END"
_ANNOUNCEMENT_SHAPES = {"[": "[!φ]ψ", "<": "<!φ>ψ"}
_MODAL_TERMINALS = frozenset({"AGENT_MODALITY", "GROUP_MODALITY", "GROUP_MODALITY_OPEN"})


@functools.cache
def _terminal_names(parser: Lark) -> frozenset[str]:
    return frozenset(terminal.name for terminal in parser.terminals)


def _literal(parser: Lark, terminal: str) -> str:
    """The text a terminal stands for: its string, or its name for a pattern terminal."""
    if terminal == _END:
        return _END
    definition = parser.get_terminal(terminal)
    return definition.pattern.value if definition.pattern.type == "str" else terminal


def _token_text(token: Token) -> str:
    """How a token is quoted in a message: its text in quotes, or the end of the formula."""
    return "the end of the formula" if token.type == _END else f"'{token}'"


@functools.cache
def _relexer(parser: Lark) -> BasicLexer:
    """A lexer of every terminal at once, to re-read a text that failed to parse."""
    return BasicLexer(parser.lexer_conf)


def _tokens_before(parser: Lark, text: str, offset: int) -> list[Token]:
    """The tokens of ``text`` that end at or before ``offset`` (as far as the text lexes)."""
    tokens: list[Token] = []
    try:
        for token in LexerThread.from_text(_relexer(parser), text).lex(None):
            if token.end_pos > offset:
                break
            tokens.append(token)
    except LarkError:
        pass
    return tokens


def _unclosed_opener(tokens: list[Token]) -> Token | None:
    """The innermost bracket token among ``tokens`` that is still open at their end."""
    stack: list[Token] = []
    for token in tokens:
        value = str(token)
        if value in _OPENERS or value.endswith("{"):
            stack.append(token)
        elif value in _CLOSERS and stack:
            stack.pop()
    return stack[-1] if stack else None


def _opener_of(token: Token) -> str:
    return "{" if str(token).endswith("{") else str(token)


def explain(parser: Lark, error: LarkError, text: str) -> tuple[str, int]:
    """A reason in words and the offset it points at, for an error of ``parser`` on ``text``:
    what a :class:`~del_core.errors.FormulaSyntaxError` says instead of Lark's message."""
    if isinstance(error, UnexpectedCharacters):
        return _explain_character(text, error.pos_in_stream)
    if isinstance(error, UnexpectedToken):
        return _explain_token(parser, text, error)
    if isinstance(error, UnexpectedInput):
        return "the formula ends too early", len(text.rstrip())
    return f"the formula cannot be read ({type(error).__name__})", 0


def _explain_character(text: str, offset: int) -> tuple[str, int]:
    prefix = MODAL_PREFIX.match(text, offset)
    if prefix:
        written = prefix.group()
        after = prefix.end()
        agent_modality = written[:-1] in AGENT_PREFIXES
        if agent_modality and text[after : after + 1] == "{":
            return f"'{written}' takes one agent, not a group: write {written}a", after
        if agent_modality:
            return f"agent name missing after '{written}'", after
        return (
            f"agent or group missing after '{written}': write {written}a or {written}{{a,b}}",
            after,
        )
    character = text[offset]
    hints = {
        "-": " (implication is written '->')",
        "=": " (equivalence is written '<->', implication '->')",
        "_": " (names begin with a letter)",
        "{": " (a group follows its modality: E_{a,b})",
    }
    shown = character if character.isprintable() else repr(character)[1:-1]
    return f"unexpected character '{shown}'{hints.get(character, '')}", offset


_PUNCTUATION_ORDER = (",", ":", ")", "]", ">", "}")


def _describe_expected(literals: set[str], previous: str | None, opener: Token | None) -> str:
    """The expected continuation, in words, for the literal texts the parser would accept.

    LALR merges states, so the closers it would accept are narrowed to the one that closes the
    innermost open bracket (or the end of the formula when none is open).
    """
    if literals & _BINARY_OPERATORS:
        if opener is None:
            ending = " or the end of the formula" if _END in literals else ""
        else:
            closer = _OPENERS[_opener_of(opener)]
            ending = f" or '{closer}'" if closer in literals else ""
        return "an operator" + ending
    if literals == {"NAME", "INTEGER"}:
        return "an argument (a name or an integer)"
    if literals == {"NAME"}:
        if previous == ":":
            return "an event name"
        if previous in {"@", "∢"}:
            return "a name"
        return "an agent name"
    named = [literal for literal in _PUNCTUATION_ORDER if literal in literals]
    return " or ".join(f"'{literal}'" for literal in named) or "something else"


def _formula_expected(tokens: list[Token], token: Token, after: str) -> str:
    """The reason when a formula was expected at ``token`` (``tokens`` come before it)."""
    at_end = token.type == _END
    previous = str(tokens[-1]) if tokens else None
    found = _token_text(token)
    value = str(token)
    if previous is None and at_end:
        return "empty formula: expected a formula"
    name_hint = ""
    if tokens and tokens[-1].type in ("AGENT_MODALITY", "GROUP_MODALITY") and (
            (at_end and len(tokens) > 1) or value in _BINARY_OPERATORS
            or value in _CLOSERS):
        # Followed by an operator, a closer or (after other text) the end, as an atom would
        # be, a modal token is likely a would-be name; alone, it is missing its formula.
        prefix = MODAL_PREFIX.match(previous or "")
        written = prefix.group() if prefix else ""
        name_hint = (f" (or, if '{previous}' is meant as a name: names may not begin with "
                     f"the modal prefix '{written}')")
    if at_end:
        return f"expected a formula{after}{name_hint}"
    hint = " (names begin with a letter)" if token.type == "INTEGER" else name_hint
    return f"expected a formula{after}, found {found}{hint}"


def _explain_token(parser: Lark, text: str, error: UnexpectedToken) -> tuple[str, int]:
    token = error.token
    at_end = token.type == _END
    offset = len(text.rstrip()) if at_end else token.start_pos
    state = error.state
    if state is not None:  # the parser's own view includes '$END', the lexer's does not
        actions = state.parse_conf.parse_table.states[state.position]
        expected = {name for name in actions if name == _END or name in _terminal_names(parser)}
    else:
        expected = set(error.expected)
    literals = {_literal(parser, terminal) for terminal in expected}
    tokens = _tokens_before(parser, text, offset)
    previous = str(tokens[-1]) if tokens else None
    after = f" after '{previous}'" if previous is not None else ""
    found = _token_text(token)
    value = str(token)

    opener = _unclosed_opener(tokens)

    if "~" in literals:  # a formula is expected here
        return _formula_expected(tokens, token, after), offset
    if previous in {"[", "<"} and "!" in literals:  # the opening of a dynamic modality
        shape = _ANNOUNCEMENT_SHAPES[previous]
        if value in _NEGATIONS:
            return f"an announcement is written {shape}: use '!' after '{previous}'", offset
        return (
            f"expected '!' (an announcement {shape}) or an event model name after "
            f"'{previous}', found {found}",
            offset,
        )
    if len(tokens) >= 2 and str(tokens[-2]) in _ANNOUNCEMENT_SHAPES and tokens[-1].type == "NOT":
        shape = _ANNOUNCEMENT_SHAPES[str(tokens[-2])]
        return (
            f"an announcement is written {shape}: use '!' after '{tokens[-2]}'",
            tokens[-1].start_pos,
        )
    if at_end and opener is not None and _OPENERS[_opener_of(opener)] in literals:
        return f"unclosed '{_opener_of(opener)}'", opener.start_pos
    if (
        value in _CLOSERS
        and value not in literals
        and (opener is None or _opener_of(opener) != _CLOSERS[value])
    ):
        hint = " (implication is written '->')" if value == ">" else ""
        return f"unmatched '{value}'{hint}", offset
    if value == "}" and previous is not None and previous.endswith("{"):
        return "empty group: a group needs at least one agent", offset
    description = _describe_expected(literals, previous, opener)
    if token.type in _MODAL_TERMINALS and "NAME" in literals:
        prefix = MODAL_PREFIX.match(value)
        written = prefix.group() if prefix else value
        return (
            f"expected {description}{after}, found '{value}': names may not begin with the "
            f"modal prefix '{written}'",
            offset,
        )
    hint = ""
    if literals & _BINARY_OPERATORS:
        after = ""
    elif (
        len(tokens) >= 2
        and str(tokens[-2]) in _ANNOUNCEMENT_SHAPES
        and tokens[-1].type == "NAME"
        and ":" in literals
    ):
        after = f" after the event model name '{previous}'"
        hint = f" (an announcement is written {_ANNOUNCEMENT_SHAPES[str(tokens[-2])]})"
    if at_end:
        return f"expected {description}{after}{hint}", offset
    return f"expected {description}{after}, found {found}{hint}", offset
