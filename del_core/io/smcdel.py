"""SMCDEL's input files (``.smcdel.txt``): a knowledge structure and queries, read into our
structures and formulas (the grammar is ``grammar/smcdel.lark``).

SMCDEL numbers its variables (``VARS 1,2,3``); variable n becomes the atom ``pn``. The law is
the ``LAW`` formula, each ``OBS`` line an agent and the variables it observes, and every state
of the law is designated (SMCDEL's structures have no actual state). Queries: ``TRUE? {1,3} φ``
(φ at the state where exactly p1 and p3 hold), ``VALID? φ`` (φ at every state) and
``WHERE? φ`` (the states where φ holds). Formulas translate as the table in ``docs/symbolic.md``
says; SMCDEL's group announcements and Boolean quantifiers have no counterpart in our language
and are refused with their place.

>>> text = '''VARS 1,2
... LAW Top
... OBS alice: 2
...     bob: 1
... VALID? alice knows whether 2 & ~ alice knows that 1
... TRUE? {1} [! 1 | 2] bob knows that 1'''
>>> read = smcdel_from_text(text)
>>> [(query.kind, str(query.formula)) for query in read.queries]
[('VALID?', 'Kw_alice p2 & !K_alice p1'), ('TRUE?', '[!p1 | p2]K_bob p1')]
>>> read.structure.observables["alice"], read.queries[1].state
(('p2',), ('p1',))
"""

from __future__ import annotations

import importlib.resources
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from del_core.errors import ModelError
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    Atom,
    Bottom,
    CommonKnowledge,
    DistributedKnowledge,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
    is_name,
)

if TYPE_CHECKING:
    from lark import Lark, Token

    from del_core.symbolic.structures import KnowledgeStructure

__all__ = ["Query", "SmcdelInput", "smcdel_from_text", "variable_atom"]

_GRAMMAR_FILE = "smcdel.lark"


def variable_atom(number: int | str) -> Atom:
    """The atom that stands for SMCDEL's variable ``number``: ``p{number}``."""
    return Atom(f"p{int(number)}")


@dataclass(frozen=True)
class Query:
    """One query of the file: ``kind`` is ``TRUE?``, ``VALID?`` or ``WHERE?``; ``state`` the
    atoms true at the state of a ``TRUE?`` query; ``line`` where it stands."""

    kind: str
    formula: Formula
    state: tuple[str, ...] | None
    line: int


@dataclass(frozen=True)
class SmcdelInput:
    """What an SMCDEL file holds: its knowledge structure and its queries, in order."""

    structure: KnowledgeStructure
    queries: tuple[Query, ...]


class _Unsupported(Exception):
    def __init__(self, reason: str, line: int, column: int) -> None:
        super().__init__(reason)
        self.reason, self.line, self.column = reason, line, column


def _grammar_text() -> str:
    try:
        return importlib.resources.files("del_core.grammar").joinpath(_GRAMMAR_FILE).read_text(
            encoding="utf-8")
    except (ModuleNotFoundError, FileNotFoundError):
        source = Path(__file__).resolve().parents[2] / "grammar" / _GRAMMAR_FILE
        return source.read_text(encoding="utf-8")


def _conjunction(parts: list[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def _disjunction(parts: list[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else Or(tuple(parts))


def _xor(left: Formula, right: Formula) -> Formula:
    return Not(Iff(left, right))


class _FormulaRules:
    """Tree nodes to formulas, applied while parsing (no second pass): the methods of the
    Lark transformer :func:`_make_transformer` builds (Lark is imported only then)."""

    def int_list(self, items: list[Token]) -> list[Token]:
        return list(items)

    def names(self, items: list[Token]) -> tuple[str, ...]:
        for item in items:
            if not is_name(str(item)):
                raise _Unsupported(f"agent name {str(item)!r} is not a name of our "
                                   "language (it is a keyword or has a modal prefix)",
                                   item.line, item.column)
        return tuple(str(item) for item in items)

    def group(self, items: list[tuple[str, ...]]) -> tuple[str, ...]:
        return items[0]

    def form_list(self, items: list[Formula]) -> list[Formula]:
        return list(items)

    def top(self, _: list[Any]) -> Formula:
        return Top()

    def bot(self, _: list[Any]) -> Formula:
        return Bottom()

    def variable(self, items: list[Token]) -> Formula:
        return variable_atom(items[0])

    def parenthesised(self, items: list[list[Formula]]) -> Formula | list[Formula]:
        formulas = items[0]
        return formulas[0] if len(formulas) == 1 else formulas

    def all_of(self, items: list[list[Formula]]) -> Formula:
        return _conjunction(items[0])

    def any_of(self, items: list[list[Formula]]) -> Formula:
        return _disjunction(items[0])

    def parity(self, items: list[list[Formula]]) -> Formula:
        result = items[0][0]
        for formula in items[0][1:]:
            result = _xor(result, formula)
        return result

    def one_of(self, items: list[list[Formula]]) -> Formula:
        formulas = items[0]
        return _disjunction([
            _conjunction([f if i == j else Not(f) for j, f in enumerate(formulas)])
            for i in range(len(formulas))])

    def implies(self, items: list[Formula]) -> Formula:
        return Implies(items[0], items[1])

    def iff(self, items: list[Formula]) -> Formula:
        return Iff(items[0], items[1])

    def conj(self, items: list[Formula]) -> Formula:
        left = items[0].operands if isinstance(items[0], And) else (items[0],)
        return And((*left, items[1]))

    def disj(self, items: list[Formula]) -> Formula:
        left = items[0].operands if isinstance(items[0], Or) else (items[0],)
        return Or((*left, items[1]))

    def neg(self, items: list[Any]) -> Formula:
        return Not(items[1])

    def _agent(self, token: Token) -> str:
        if not is_name(str(token)):
            raise _Unsupported(f"agent name {str(token)!r} is not a name of our language",
                               token.line, token.column)
        return str(token)

    def knows(self, items: list[Any]) -> Formula:
        return Knows(self._agent(items[0]), items[-1])

    def knows_whether(self, items: list[Any]) -> Formula:
        agent, operand = self._agent(items[0]), items[-1]
        if isinstance(operand, list):  # "a knows whether (f, g)": each of them
            return _conjunction([KnowsWhether(agent, f) for f in operand])
        return KnowsWhether(agent, operand)

    def common(self, items: list[Any]) -> Formula:
        return CommonKnowledge(items[0], items[-1])

    def common_whether(self, items: list[Any]) -> Formula:
        return Or((CommonKnowledge(items[0], items[-1]),
                   CommonKnowledge(items[0], Not(items[-1]))))

    def distributed(self, items: list[Any]) -> Formula:
        return DistributedKnowledge(items[0], items[-1])

    def distributed_whether(self, items: list[Any]) -> Formula:
        return Or((DistributedKnowledge(items[0], items[-1]),
                   DistributedKnowledge(items[0], Not(items[-1]))))

    def announce(self, items: list[Formula]) -> Formula:
        return Announcement(items[0], items[1])

    def announce_dual(self, items: list[Formula]) -> Formula:
        return AnnouncementDual(items[0], items[1])

    def announce_whether(self, items: list[Formula]) -> Formula:
        return And((Announcement(items[0], items[1]),
                    Announcement(Not(items[0]), items[1])))

    def announce_whether_dual(self, items: list[Formula]) -> Formula:
        return Or((AnnouncementDual(items[0], items[1]),
                   AnnouncementDual(Not(items[0]), items[1])))

    def __default__(self, data: Any, children: list[Any], meta: Any) -> Any:
        if str(data) in ("group_announcement", "quantifier"):
            what = ("announcements to a group ([alice ! f])" if data == "group_announcement"
                    else "Boolean quantifiers (ForAll, Exists)")
            token = next(c for c in _tokens(children))
            raise _Unsupported(f"SMCDEL's {what} have no counterpart in del_core's "
                               "language", token.line, token.column)
        return super().__default__(data, children, meta)


def _make_transformer() -> Any:
    from lark import Transformer

    class ToFormulas(_FormulaRules, Transformer):
        """The rules as a Lark transformer."""

    return ToFormulas()


def _tokens(items: list[Any]) -> Any:
    from lark import Token

    for item in items:
        if isinstance(item, Token):
            yield item
        elif isinstance(item, list):
            yield from _tokens(item)


@cache
def _parser() -> Lark:
    from lark import Lark

    return Lark(_grammar_text(), parser="lalr", lexer="contextual",
                transformer=_make_transformer(), maybe_placeholders=True, propagate_positions=False)


def _state(numbers: list[Any] | None) -> tuple[str, ...]:
    return tuple(variable_atom(n).name for n in (numbers or []))


def _vocabulary(numbers: Any, source: str, max_vocabulary: int | None) -> tuple[str, ...]:
    """The atoms of VARS: each once, and no more than the vocabulary limit."""
    from del_core.budget import MAX_VOCABULARY
    from del_core.io.structures import vocabulary_limit
    from del_core.io.validation import _Reader

    vocabulary = _state(numbers)
    vocabulary_limit(_Reader(source), len(vocabulary),
                     MAX_VOCABULARY if max_vocabulary is None else max_vocabulary, "VARS")
    if len(set(vocabulary)) != len(vocabulary):
        repeated = next(v for v in vocabulary if vocabulary.count(v) > 1)
        raise ModelError(f"{source}: VARS: variable {repeated[1:]} listed twice")
    return vocabulary


def smcdel_from_text(text: str, *, source: str = "<text>", max_vocabulary: int | None = None
                     ) -> SmcdelInput:
    """Read SMCDEL input: its structure and queries. Errors are ``ModelError``s naming
    ``source``, the line and the column; more than ``max_vocabulary`` variables (default
    ``del_core.budget.MAX_VOCABULARY``) are refused before any BDD is built."""
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput

    from del_core.symbolic.structures import KnowledgeStructure

    try:
        tree = _parser().parse(text)
    except _Unsupported as error:
        raise ModelError(f"{source}: line {error.line}, column {error.column}: {error.reason}"
                         ) from None
    except UnexpectedInput as error:
        if isinstance(error, UnexpectedEOF):
            where = "at the end of the input"
        else:
            where = f"line {error.line}, column {error.column}"
        if isinstance(error, UnexpectedCharacters):
            reason = f"unexpected character {text[error.pos_in_stream]!r}"
        else:
            token = getattr(error, "token", None)
            reason = (f"unexpected {str(token)!r}" if token and str(token)
                      else "unexpected end of input")
        context = error.get_context(text).rstrip("\n") if not isinstance(error, UnexpectedEOF) \
            else ""
        shown = ("\n" + "\n".join("  " + row for row in context.split("\n"))) if context else ""
        raise ModelError(f"{source}: {where}: SMCDEL input does not parse: {reason}{shown}"
                         ) from None
    numbers, law, *rest = tree.children
    observations = [item for item in rest if getattr(item, "data", None) == "obs_line"]
    jobs = [item for item in rest if getattr(item, "data", None) != "obs_line"]
    vocabulary = _vocabulary(numbers, source, max_vocabulary)
    observables: dict[str, tuple[str, ...]] = {}
    for line in observations:
        agent, observed = line.children
        name = str(agent)
        if not is_name(name):
            raise ModelError(f"{source}: line {agent.line}: agent name {name!r} is not a name "
                             "of our language")
        if name in observables:
            raise ModelError(f"{source}: line {agent.line}: agent {name!r} has two OBS lines")
        observables[name] = _state(observed)
        for atom in observables[name]:
            if atom not in vocabulary:
                raise ModelError(f"{source}: line {agent.line}: {name} observes variable "
                                 f"{atom[1:]}, which is not in VARS")
    from del_core.syntax.analysis import atom_keys

    for formula, where in [(law, "LAW")]:
        unknown = sorted(atom_keys(formula) - set(vocabulary))
        if unknown:
            raise ModelError(f"{source}: {where}: variable {unknown[0][1:]} is not in VARS")
    try:
        structure = KnowledgeStructure(vocabulary, law, observables)
    except ModelError as error:
        raise ModelError(f"{source}: {error}") from None
    queries = []
    for job in jobs:
        keyword = job.children[0]
        state = _state(job.children[1].children[0]) if job.data == "true_query" else None
        formula = job.children[-1]
        if isinstance(formula, list):
            raise ModelError(f"{source}: line {keyword.line}: a query is one formula, not a "
                             "list")
        if state is not None:
            try:
                structure.state_of(state)
            except ModelError as error:
                raise ModelError(f"{source}: line {keyword.line}: TRUE? {error}") from None
        queries.append(Query(str(keyword), formula, state, keyword.line))
    return SmcdelInput(structure, tuple(queries))
