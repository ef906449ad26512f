"""Parse formula text into formula nodes (the grammar is ``grammar/del.lark``).

One LALR parser with the contextual lexer is made per process, on first use, from the tables
prebuilt from the grammar (:mod:`del_core.syntax.tables`; from the grammar itself when they do
not fit the installed Lark), and builds the
nodes while it parses (an inline transformer): no parse tree is kept and nothing recurses, so
formulas nested thousands of levels deep and 100 kB chains parse as easily as short ones.
Every failure is a :class:`~del_core.errors.FormulaSyntaxError` with a line, a column, a caret
and what was expected, in words; no Lark exception leaves this module.

>>> parse("K_a p & q")
And((Knows('a', Atom('p')), Atom('q')))
>>> parse("p ∧ ¬q") == parse("p and not q") == parse("p & !q")
True
>>> parse("C_{b,a,a} p") == parse("C_{a,b} p")
True
"""

from __future__ import annotations

import functools
import importlib.resources
import re
from pathlib import Path

from lark import Lark, Token, Transformer
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.lexer import BasicLexer, LexerThread

from del_core.errors import FormulaSyntaxError, FormulaTypeError, NotAnAtomError
from del_core.syntax.formula import (
    KEYWORDS,
    And,
    Announcement,
    AnnouncementDual,
    Atom,
    AtomicFormula,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
    is_name,
)

__all__ = ["atom_key", "build_parser", "grammar_text", "parse", "parse_atom"]

_GRAMMAR_FILE = "del.lark"

PARSER_OPTIONS = {"parser": "lalr", "lexer": "contextual", "maybe_placeholders": False}
"""How the grammar is turned into a parser, for :func:`build_parser` and the prebuilt tables."""

_AGENT_MODALITIES = {"K": Knows, "B": Believes, "Kw": KnowsWhether}
_GROUP_MODALITIES = {
    "E": EverybodyKnows,
    "C": CommonKnowledge,
    "D": DistributedKnowledge,
    "CB": CommonBelief,
}
_MODAL_PREFIX = re.compile(r"(?:Kw|CB|K|B|E|C|D)_")


def grammar_text() -> str:
    """The text of the grammar file ``del.lark``.

    It ships in the wheel as package data ``del_core.grammar``; in a source checkout it is read
    from the top-level ``grammar/`` folder.
    """
    try:
        return importlib.resources.files("del_core.grammar").joinpath(_GRAMMAR_FILE).read_text(
            encoding="utf-8"
        )
    except (ModuleNotFoundError, FileNotFoundError):
        source = Path(__file__).resolve().parents[2] / "grammar" / _GRAMMAR_FILE
        return source.read_text(encoding="utf-8")


class _InvalidName(Exception):
    """Raised while building nodes: a name at ``offset`` is a keyword or has a modal prefix."""

    def __init__(self, reason: str, offset: int) -> None:
        super().__init__(reason)
        self.reason = reason
        self.offset = offset


def _checked_name(text: str, offset: int, kind: str) -> str:
    """``text`` as a name of the given kind, or :class:`_InvalidName` saying why it is not one."""
    if text in KEYWORDS:
        raise _InvalidName(f"'{text}' is a keyword and cannot be {kind}", offset)
    prefix = _MODAL_PREFIX.match(text)
    if prefix:
        raise _InvalidName(
            f"'{text}' cannot be {kind}: names may not begin with the modal prefix "
            f"'{prefix.group()}'",
            offset,
        )
    return text


def _name(token: Token, kind: str) -> str:
    return _checked_name(str(token), token.start_pos, kind)


def _modal_agent(token: Token) -> tuple[str, str]:
    """Split a modal token such as ``Kw_robot_2`` into its prefix and its checked agent."""
    prefix, agent = str(token).split("_", 1)
    return prefix, _checked_name(agent, token.start_pos + len(prefix) + 1, "an agent name")


class _FormulaBuilder(Transformer):
    """Builds formula nodes during the LALR parse (one method per named grammar alternative)."""

    def equivalence(self, children: list[Formula]) -> Formula:
        return Iff(children[0], children[1])

    def implication(self, children: list[Formula]) -> Formula:
        return Implies(children[0], children[1])

    def disjunction(self, children: list[Formula]) -> Formula:
        return Or(tuple(children))

    def conjunction(self, children: list[Formula]) -> Formula:
        return And(tuple(children))

    def negation(self, children: list[Formula]) -> Formula:
        return Not(children[0])

    def agent_modality(self, children: list) -> Formula:
        token, operand = children
        prefix, agent = _modal_agent(token)
        return _AGENT_MODALITIES[prefix](agent, operand)

    def group_modality(self, children: list) -> Formula:
        token, *members, operand = children
        if members:
            prefix = str(token)[:-2]
            group = tuple(_name(member, "an agent name") for member in members)
        else:
            prefix, agent = _modal_agent(token)
            group = (agent,)
        return _GROUP_MODALITIES[prefix](group, operand)

    def announcement(self, children: list[Formula]) -> Formula:
        return Announcement(children[0], children[1])

    def announcement_dual(self, children: list[Formula]) -> Formula:
        return AnnouncementDual(children[0], children[1])

    def event_update(self, children: list) -> Formula:
        return EventUpdate(*_event_fields(children))

    def event_update_dual(self, children: list) -> Formula:
        return EventUpdateDual(*_event_fields(children))

    def top(self, children: list) -> Formula:
        return Top()

    def bottom(self, children: list) -> Formula:
        return Bottom()

    def atom(self, children: list[Token]) -> Formula:
        return Atom(_name(children[0], "an atom name"))

    def predicate(self, children: list[Token]) -> Formula:
        name, *arguments = children
        return Predicate(
            _name(name, "a predicate name"),
            tuple(
                str(argument) if argument.type == "INTEGER" else _name(argument, "an argument")
                for argument in arguments
            ),
        )

    def observes(self, children: list[Token]) -> Formula:
        return Observes(_name(children[0], "a name"), _name(children[1], "a name"))


def _event_fields(children: list) -> tuple[str, str | None, Formula]:
    *names, operand = children
    model = _name(names[0], "an event model name")
    event = _name(names[1], "an event name") if len(names) == 2 else None
    return model, event, operand


def build_parser(*, strict: bool = False) -> Lark:
    """A new LALR parser of the grammar that builds formula nodes as it parses.

    ``strict=True`` makes Lark reject any shift/reduce conflict or terminal collision (it needs
    the optional ``interegular`` package); :func:`parse` uses a cached non-strict build.
    """
    return Lark(grammar_text(), transformer=_FormulaBuilder(), strict=strict, **PARSER_OPTIONS)


@functools.cache
def _parser() -> Lark:
    return _prebuilt_parser() or build_parser()


def _prebuilt_parser() -> Lark | None:
    """The parser loaded from the prebuilt tables (``del_core.syntax.tables``), or None when
    they come from another Lark version or do not load (then the grammar is analysed anew)."""
    import lark

    from del_core.syntax import _parser_tables as tables

    if lark.__version__ != tables.LARK_VERSION:
        return None
    try:
        data, memo = _decode_tables(tables.TABLES)
        return Lark._load_from_dict(data, memo, transformer=_FormulaBuilder())
    except Exception:  # a format this Lark does not read: the grammar gives the same parser
        return None


def _decode_tables(text: str) -> tuple[dict, dict]:
    """``del_core.syntax.tables.decode``, without importing that module (it imports this one)."""
    import json

    def integer_keys(pairs: list[tuple[str, object]]) -> dict[object, object]:
        return {int(key) if key.isdigit() else key: value for key, value in pairs}

    tables = json.loads(text, object_pairs_hook=integer_keys)
    return tables["data"], tables["memo"]


def parse(text: str) -> Formula:
    """The formula written in ``text`` (canonical ASCII, Unicode or word aliases; see docs).

    Raises :class:`~del_core.errors.FormulaSyntaxError` with the line, the column, a caret and
    what was expected when ``text`` is not a formula.

    >>> parse("!K_a p -> q | r")
    Implies(Not(Knows('a', Atom('p'))), Or((Atom('q'), Atom('r'))))
    >>> parse("p &")
    Traceback (most recent call last):
    ...
    del_core.errors.FormulaSyntaxError: line 1, column 4: expected a formula after '&'
      p &
         ^
    """
    if not isinstance(text, str):
        raise FormulaTypeError(f"parse() takes formula text (str), not {type(text).__name__}")
    return _parse_text(text)


@functools.lru_cache(maxsize=256)
def _parse_text(text: str) -> Formula:
    """:func:`parse`, remembering the most recent texts: formulas are immutable values, and a
    command line that announces one text a hundred times parses it once."""
    try:
        return _parser().parse(text)
    except _InvalidName as error:
        raise FormulaSyntaxError.at_offset(error.reason, text, error.offset) from None
    except LarkError as error:
        original = getattr(error, "orig_exc", None)  # a VisitError wraps the builder's error
        if isinstance(original, _InvalidName):
            raise FormulaSyntaxError.at_offset(original.reason, text, original.offset) from None
        reason, offset = _explain(error, text)
    raise FormulaSyntaxError.at_offset(reason, text, offset) from None


def parse_atom(text: str) -> AtomicFormula:
    """The atom written in ``text``: a proposition, a predicate atom or an observability atom.

    Valuation keys parse back to their atoms, so this also reads model files' atom keys.

    >>> parse_atom("track(A1,p11_2)").key
    'track(A1,p11_2)'
    >>> parse_atom("A2 @ A1")
    Observes('A1', 'A2')
    """
    formula = parse(text)
    if not isinstance(formula, AtomicFormula):
        raise NotAnAtomError.at_offset(
            f"expected an atom (p, track(A1, p11_2) or A1 @ A2), found the formula '{formula}'",
            text,
            len(text) - len(text.lstrip()),
        )
    return formula


def atom_key(text: str) -> str:
    """The valuation key of the atom written in ``text``: the one way del_core turns an atom's
    text into the key of its valuation column.

    A plain name is its own key (without parsing); ``"track(A1, p11_2)"`` is
    ``track(A1,p11_2)`` and ``"A2 @ A1"`` is ``A1@A2``. Raises ``FormulaTypeError`` for what is not
    text, ``FormulaSyntaxError`` for text that does not parse and its subclass
    ``NotAnAtomError`` for a formula that is not one atom.

    >>> atom_key("p"), atom_key("track(A1, p11_2)"), atom_key("A2 @ A1")
    ('p', 'track(A1,p11_2)', 'A1@A2')
    """
    if not isinstance(text, str):
        raise FormulaTypeError(f"an atom is written as text, not {type(text).__name__} {text!r}")
    if is_name(text):
        return text
    return parse_atom(text).key


# -- explaining what went wrong ------------------------------------------------------------------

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
def _terminal_names() -> frozenset[str]:
    return frozenset(terminal.name for terminal in _parser().terminals)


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
def _relexer() -> BasicLexer:
    """A lexer of every terminal at once, to re-read a text that failed to parse."""
    return BasicLexer(_parser().lexer_conf)


def _tokens_before(text: str, offset: int) -> list[Token]:
    """The tokens of ``text`` that end at or before ``offset`` (as far as the text lexes)."""
    tokens: list[Token] = []
    try:
        for token in LexerThread.from_text(_relexer(), text).lex(None):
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


def _explain(error: LarkError, text: str) -> tuple[str, int]:
    """A reason in words and the offset it points at, for a Lark error on ``text``."""
    parser = _parser()
    if isinstance(error, UnexpectedCharacters):
        return _explain_character(text, error.pos_in_stream)
    if isinstance(error, UnexpectedToken):
        return _explain_token(parser, text, error)
    if isinstance(error, UnexpectedInput):
        return "the formula ends too early", len(text.rstrip())
    return f"the formula cannot be read ({type(error).__name__})", 0


def _explain_character(text: str, offset: int) -> tuple[str, int]:
    prefix = _MODAL_PREFIX.match(text, offset)
    if prefix:
        written = prefix.group()
        after = prefix.end()
        agent_modality = written[:-1] in _AGENT_MODALITIES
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


def _explain_token(parser: Lark, text: str, error: UnexpectedToken) -> tuple[str, int]:
    token = error.token
    at_end = token.type == _END
    offset = len(text.rstrip()) if at_end else token.start_pos
    state = error.state
    if state is not None:  # the parser's own view includes '$END', the lexer's does not
        actions = state.parse_conf.parse_table.states[state.position]
        expected = {name for name in actions if name == _END or name in _terminal_names()}
    else:
        expected = set(error.expected)
    literals = {_literal(parser, terminal) for terminal in expected}
    tokens = _tokens_before(text, offset)
    previous = str(tokens[-1]) if tokens else None
    after = f" after '{previous}'" if previous is not None else ""
    found = _token_text(token)
    value = str(token)

    opener = _unclosed_opener(tokens)

    if "~" in literals:  # a formula is expected here
        if previous is None and at_end:
            return "empty formula: expected a formula", offset
        name_hint = ""
        if tokens and tokens[-1].type in ("AGENT_MODALITY", "GROUP_MODALITY") and (
                (at_end and len(tokens) > 1) or value in _BINARY_OPERATORS
                or value in _CLOSERS):
            # Followed by an operator, a closer or (after other text) the end, as an atom would
            # be, a modal token is likely a would-be name; alone, it is missing its formula.
            prefix = _MODAL_PREFIX.match(previous or "")
            written = prefix.group() if prefix else ""
            name_hint = (f" (or, if '{previous}' is meant as a name: names may not begin with "
                         f"the modal prefix '{written}')")
        if at_end:
            return f"expected a formula{after}{name_hint}", offset
        hint = " (names begin with a letter)" if token.type == "INTEGER" else name_hint
        return f"expected a formula{after}, found {found}{hint}", offset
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
        prefix = _MODAL_PREFIX.match(value)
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
