"""Print formulas as canonical ASCII with the fewest parentheses that parse back to them.

Binding, loosest first: ``<->``, ``->``, ``|``, ``&``, prefix operators (negation, modalities,
``[..]``, ``<..>``), atoms. An operand gets parentheses only when it binds more loosely than its
place requires: the left side of ``->`` (and of ``<->``) needs parentheses around a ``->`` (a
``<->``) because both are right-associative, and an ``&`` inside an ``&`` (an ``|`` inside an
``|``) keeps its parentheses because a chain without them is one n-ary node.

The layout (which pieces, which operands at which binding level) is shared by every notation:
``to_text`` spells it in ASCII, :func:`del_core.syntax.latex.to_latex` in LaTeX. The walk uses an
explicit stack, so formulas of any depth print.

>>> from del_core.syntax.parser import parse
>>> to_text(parse("(p & q) | r"))
'p & q | r'
>>> to_text(parse("(p -> q) -> r & (s & t)"))
'(p -> q) -> r & (s & t)'
>>> to_text(parse("K_a(p ∧ ¬q)"))
'K_a (p & !q)'
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum
from typing import NamedTuple

from del_core.errors import FormulaTypeError
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    Atom,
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
)

__all__ = [
    "AGENT_PREFIXES",
    "GROUP_PREFIXES",
    "Level",
    "Operand",
    "Symbol",
    "layout",
    "precedence",
    "render",
    "spell_ascii",
    "to_text",
]


class Level(IntEnum):
    """How tightly a construct binds: an operand needs parentheses below its place's level."""

    EQUIVALENCE = 1
    IMPLICATION = 2
    DISJUNCTION = 3
    CONJUNCTION = 4
    PREFIX = 5
    ATOMIC = 6


class Symbol(NamedTuple):
    """A piece of printed text other than a sub-formula: its ``kind`` and, for names and
    modal prefixes, a ``value`` (a name, or ``(prefix, agent)``, or ``(prefix, group)``)."""

    kind: str
    value: object = None


class Operand(NamedTuple):
    """A sub-formula in a layout, with the binding level its place requires."""

    formula: Formula
    level: Level


Piece = Symbol | Operand

#: Prefix of each agent modality and each group modality, as written.
AGENT_PREFIXES: dict[type, str] = {Knows: "K", Believes: "B", KnowsWhether: "Kw"}
GROUP_PREFIXES: dict[type, str] = {
    EverybodyKnows: "E",
    CommonKnowledge: "C",
    DistributedKnowledge: "D",
    CommonBelief: "CB",
}

_LEVELS: dict[type, Level] = {Iff: Level.EQUIVALENCE, Implies: Level.IMPLICATION,
                              Or: Level.DISJUNCTION, And: Level.CONJUNCTION}
_ATOMIC_TYPES = (Top, Bottom, Atom, Predicate, Observes)


def precedence(formula: Formula) -> Level:
    """The binding level of the formula's outermost construct.

    >>> from del_core.syntax.formula import Atom, Not
    >>> precedence(Not(Atom("p"))).name
    'PREFIX'
    """
    level = _LEVELS.get(type(formula))
    if level is not None:
        return level
    return Level.ATOMIC if isinstance(formula, _ATOMIC_TYPES) else Level.PREFIX


def _separated(operands: tuple[Formula, ...], kind: str, level: Level) -> list[Piece]:
    pieces: list[Piece] = []
    for index, operand in enumerate(operands):
        if index:
            pieces.append(Symbol(kind))
        pieces.append(Operand(operand, level))
    return pieces


def _event_pieces(node: EventUpdate | EventUpdateDual, open_kind: str, close_kind: str
                  ) -> list[Piece]:
    pieces: list[Piece] = [Symbol(open_kind), Symbol("name", node.model)]
    if node.event is not None:
        pieces += [Symbol("event_separator"), Symbol("name", node.event)]
    return [*pieces, Symbol(close_kind), Operand(node.operand, Level.PREFIX)]


def layout(formula: Formula) -> list[Piece]:
    """The pieces of the formula's outermost construct, left to right (no parentheses of its
    own: the caller adds them when the formula binds more loosely than its place requires)."""
    node = formula
    if isinstance(node, Top):
        return [Symbol("top")]
    if isinstance(node, Bottom):
        return [Symbol("bottom")]
    if isinstance(node, Atom):
        return [Symbol("name", node.name)]
    if isinstance(node, Predicate):
        pieces: list[Piece] = [Symbol("name", node.name), Symbol("open_arguments")]
        for index, argument in enumerate(node.args):
            if index:
                pieces.append(Symbol("argument_separator"))
            pieces.append(Symbol("name", argument))
        return [*pieces, Symbol("close_arguments")]
    if isinstance(node, Observes):
        return [Symbol("name", node.left), Symbol("observes"), Symbol("name", node.right)]
    if isinstance(node, Not):
        return [Symbol("not"), Operand(node.operand, Level.PREFIX)]
    if isinstance(node, And):
        return _separated(node.operands, "and", Level.PREFIX)
    if isinstance(node, Or):
        return _separated(node.operands, "or", Level.CONJUNCTION)
    if isinstance(node, Implies):
        return [Operand(node.left, Level.DISJUNCTION), Symbol("implies"),
                Operand(node.right, Level.IMPLICATION)]
    if isinstance(node, Iff):
        return [Operand(node.left, Level.IMPLICATION), Symbol("iff"),
                Operand(node.right, Level.EQUIVALENCE)]
    prefix = AGENT_PREFIXES.get(type(node))
    if prefix is not None:
        return [Symbol("agent_modality", (prefix, node.agent)), Operand(node.operand, Level.PREFIX)]
    prefix = GROUP_PREFIXES.get(type(node))
    if prefix is not None:
        return [Symbol("group_modality", (prefix, node.group)), Operand(node.operand, Level.PREFIX)]
    if isinstance(node, Announcement):
        return [Symbol("announcement_open"), Operand(node.announced, Level.EQUIVALENCE),
                Symbol("announcement_close"), Operand(node.operand, Level.PREFIX)]
    if isinstance(node, AnnouncementDual):
        return [Symbol("announcement_dual_open"), Operand(node.announced, Level.EQUIVALENCE),
                Symbol("announcement_dual_close"), Operand(node.operand, Level.PREFIX)]
    if isinstance(node, EventUpdate):
        return _event_pieces(node, "event_open", "event_close")
    if isinstance(node, EventUpdateDual):
        return _event_pieces(node, "event_dual_open", "event_dual_close")
    raise FormulaTypeError(f"not a formula node: {formula!r}")


def render(
    formula: Formula,
    spell: Callable[[Symbol], str],
    extra_parentheses: Callable[[Formula], bool] | None = None,
) -> str:
    """Lay ``formula`` out with the fewest parentheses and spell every symbol with ``spell``.

    ``extra_parentheses(node)`` may ask for parentheses the layout does not need (used to test
    that redundant ones parse away). Parentheses are spelled as the symbols
    ``open_parenthesis`` and ``close_parenthesis``. Iterative: any depth prints.
    """
    if not isinstance(formula, Formula):
        raise FormulaTypeError(f"expected a formula, not {type(formula).__name__}")
    opening, closing = Symbol("open_parenthesis"), Symbol("close_parenthesis")
    pieces: list[str] = []
    stack: list[Piece] = [Operand(formula, Level.EQUIVALENCE)]
    while stack:
        item = stack.pop()
        if isinstance(item, Symbol):
            pieces.append(spell(item))
            continue
        node, level = item
        parts = layout(node)
        if precedence(node) < level or (extra_parentheses is not None
                                        and extra_parentheses(node)):
            stack.append(closing)
            stack.extend(reversed(parts))
            stack.append(opening)
        else:
            stack.extend(reversed(parts))
    return "".join(pieces)


_ASCII = {
    "top": "true",
    "bottom": "false",
    "open_arguments": "(",
    "argument_separator": ", ",
    "close_arguments": ")",
    "observes": " @ ",
    "not": "!",
    "and": " & ",
    "or": " | ",
    "implies": " -> ",
    "iff": " <-> ",
    "announcement_open": "[!",
    "announcement_close": "]",
    "announcement_dual_open": "<!",
    "announcement_dual_close": ">",
    "event_open": "[",
    "event_close": "]",
    "event_dual_open": "<",
    "event_dual_close": ">",
    "event_separator": ":",
    "open_parenthesis": "(",
    "close_parenthesis": ")",
}


def spell_ascii(symbol: Symbol) -> str:
    """The canonical ASCII of one symbol (``K_a ``, ``E_{a,b} ``, `` & ``, ...)."""
    kind, value = symbol
    if kind == "name":
        return str(value)
    if kind == "agent_modality":
        prefix, agent = value
        return f"{prefix}_{agent} "
    if kind == "group_modality":
        prefix, group = value
        return f"{prefix}_{{{','.join(group)}}} "
    return _ASCII[kind]


def to_text(formula: Formula) -> str:
    """Canonical ASCII: ``parse(to_text(f)) == f``, with the fewest parentheses.

    >>> from del_core.syntax.formula import Atom, CommonKnowledge, Knows, Not
    >>> to_text(CommonKnowledge(("b", "a"), Not(Knows("a", Atom("p")))))
    'C_{a,b} !K_a p'
    """
    return render(formula, spell_ascii)
