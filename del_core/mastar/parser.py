"""The statements of an mA* problem file (the input of the planners deep and EFP), each with
its line, and its belief formulas as del_core formulas.

The language, as deep's scanner and grammar read it (``src/parse/lcp.lex`` and
``src/parse/lcp.y`` in its repository): statements end with ``;``, ``%`` starts a comment,
names are ``[A-Za-z][A-Za-z_0-9]*``. In formulas ``,`` is conjunction and binds tighter than
``|``; ``-`` negates; ``B(i, φ)`` is i's belief, ``E([i, j], φ)`` and ``C([i, j], φ)`` what the
group believes, and believes commonly. Statements may come in any order here.

>>> statements = parse_statements("fluent p; agent a;\\ngoal B(a, p), (-q | p);", "t.txt")
>>> [(s.kind, s.line, s.names) for s in statements]
[('fluent', 1, ('p',)), ('agent', 1, ('a',)), ('goal', 2, ())]
>>> str(statements[2].formula)
'B_a p & (!q | p)'
>>> parse_statements("fluent p\\nagent a;", "t.txt")
Traceback (most recent call last):
    ...
del_core.errors.ModelError: t.txt: line 2: expected ',' or ';' after 'p', found 'agent'
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from del_core.errors import ModelError
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    CommonKnowledge,
    EverybodyKnows,
    Formula,
    Not,
    Or,
    Top,
)
from del_core.syntax.names import is_name

__all__ = ["DECLARATIONS", "Statement", "parse_statements"]

DECLARATIONS = ("fluent", "action", "agent")
"""The statements that declare names."""

_ACTION_LAWS = ("causes", "determines", "announces")
_OBSERVATIONS = ("observes", "aware_of")
_GROUP_MODALITIES = {"C": CommonKnowledge, "E": EverybodyKnows}
_TOKEN = re.compile(r"(?P<space>[ \t\r]+)|(?P<newline>\n)|(?P<comment>%[^\n]*)"
                    r"|(?P<name>[A-Za-z][A-Za-z_0-9]*)|(?P<number>[0-9]+)"
                    r"|(?P<symbol>[;,|()\[\]-])")


@dataclass(frozen=True)
class Statement:
    """One statement: its ``kind`` (a declaration, ``executable``, an action law, an
    observation, ``initially`` or ``goal``), its ``line``, the ``names`` it declares or speaks
    of (the action; for an observation, the agent then the action), the ``literals`` of an
    action law and its ``formula`` (the ``if`` part, the initial condition or the goal)."""

    kind: str
    line: int
    names: tuple[str, ...] = ()
    literals: tuple[tuple[str, bool], ...] = ()
    formula: Formula = field(default_factory=Top)


@dataclass(frozen=True)
class _Token:
    text: str
    line: int


def _tokens(text: str, source: str) -> list[_Token]:
    tokens, line, offset = [], 1, 0
    while offset < len(text):
        match = _TOKEN.match(text, offset)
        if match is None:
            raise ModelError(f"{source}: line {line}: unexpected character "
                             f"{text[offset]!r}")
        kind = match.lastgroup
        if kind == "newline":
            line += 1
        elif kind in ("name", "number", "symbol"):
            tokens.append(_Token(match.group(), line))
        offset = match.end()
    return tokens


class _Reader:
    """Recursive descent over the tokens, one statement at a time."""

    def __init__(self, tokens: list[_Token], source: str) -> None:
        self.tokens = tokens
        self.source = source
        self.index = 0

    def peek(self, ahead: int = 0) -> str | None:
        place = self.index + ahead
        return self.tokens[place].text if place < len(self.tokens) else None

    def line(self) -> int:
        if self.index < len(self.tokens):
            return self.tokens[self.index].line
        return self.tokens[-1].line if self.tokens else 1

    def fail(self, expected: str) -> ModelError:
        found = self.peek()
        after = f" after {self.tokens[self.index - 1].text!r}" if self.index else ""
        shown = f"found {found!r}" if found is not None else "found the end of the file"
        return ModelError(f"{self.source}: line {self.line()}: expected {expected}{after}, "
                          f"{shown}")

    def take(self, text: str) -> None:
        if self.peek() != text:
            raise self.fail(repr(text))
        self.index += 1

    def accept(self, text: str) -> bool:
        if self.peek() == text:
            self.index += 1
            return True
        return False

    def name(self, kind: str) -> str:
        token = self.peek()
        if token is None or not token[0].isalpha():
            raise self.fail(f"a name of {kind}")
        if not is_name(token):
            raise ModelError(f"{self.source}: line {self.line()}: {token!r} cannot be a name "
                             "here (it reads as a modality or a keyword of del_core's "
                             "formulas)")
        self.index += 1
        return token

    def names(self, kind: str) -> tuple[str, ...]:
        found = [self.name(kind)]
        while self.accept(","):
            found.append(self.name(kind))
        return tuple(found)

    def literal(self) -> tuple[str, bool]:
        negated = self.accept("-")
        return self.name("fluent"), not negated

    def literals(self) -> tuple[tuple[str, bool], ...]:
        found = [self.literal()]
        while self.accept(","):
            found.append(self.literal())
        return tuple(found)

    # -- belief formulas: '|' over ',' over the unary forms ---------------------------------

    def formula(self) -> Formula:
        parts = [self.conjunction()]
        while self.accept("|"):
            parts.append(self.conjunction())
        return parts[0] if len(parts) == 1 else Or(tuple(parts))

    def conjunction(self) -> Formula:
        parts = [self.unary()]
        while self.accept(","):
            parts.append(self.unary())
        return parts[0] if len(parts) == 1 else And(tuple(parts))

    def unary(self) -> Formula:
        if self.accept("-"):
            return Not(self.unary())
        if self.accept("("):
            inner = self.formula()
            self.take(")")
            return inner
        token = self.peek()
        if token in ("B", *_GROUP_MODALITIES) and self.peek(1) == "(":
            self.index += 2
            if token == "B":
                agent = self.name("agent")
                self.take(",")
                formula: Formula = Believes(agent, self.formula())
            else:
                self.take("[")
                group = self.names("agent")
                self.take("]")
                self.take(",")
                formula = _GROUP_MODALITIES[token](group, self.formula())
            self.take(")")
            return formula
        return Atom(self.name("fluent"))

    # -- statements -------------------------------------------------------------------------

    def condition(self) -> Formula:
        return self.formula() if self.accept("if") else Top()

    def statement(self) -> Statement:
        line, first = self.line(), self.peek()
        if first in DECLARATIONS:
            self.index += 1
            found = Statement(first, line, self.names(first))
        elif first == "executable":
            self.index += 1
            found = Statement(first, line, (self.name("action"),), formula=self.condition())
        elif first in ("initially", "goal"):
            self.index += 1
            found = Statement(first, line, formula=self.formula())
        elif self.peek(1) in _ACTION_LAWS:
            law = self.peek(1)
            action = self.name("action")
            self.index += 1
            found = Statement(law, line, (action,), self.literals(), self.condition())
        elif self.peek(1) in _OBSERVATIONS:
            kind = self.peek(1)
            agent = self.name("agent")
            self.index += 1
            found = Statement(kind, line, (agent, self.name("action")),
                              formula=self.condition())
        else:
            raise self.fail("a statement (fluent, action, agent, executable, initially, goal, "
                            "or an action's causes, determines or announces, or an agent's "
                            "observes or aware_of)")
        if self.peek() != ";":
            raise self.fail("',' or ';'" if found.kind in DECLARATIONS else "';'")
        self.index += 1
        return found


def parse_statements(text: str, source: str) -> tuple[Statement, ...]:
    """The statements of an mA* file's ``text``; ``source`` names it in errors
    (``ModelError``: ``source: line N: ...``)."""
    reader = _Reader(_tokens(text, source), source)
    statements = []
    while reader.peek() is not None:
        statements.append(reader.statement())
    return tuple(statements)
