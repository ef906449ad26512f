"""Parse formula text into formula nodes (the grammar is ``grammar/del.lark``).

One LALR parser with the contextual lexer is made per process, on first use (Lark itself loads
then, not when this module is imported), from the tables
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
from pathlib import Path
from typing import TYPE_CHECKING

from del_core.errors import FormulaSyntaxError, FormulaTypeError, NotAnAtomError
from del_core.syntax.formula import AtomicFormula, Formula, is_name

if TYPE_CHECKING:
    from lark import Lark

__all__ = ["atom_key", "build_parser", "grammar_text", "parse", "parse_atom"]

_GRAMMAR_FILE = "del.lark"

PARSER_OPTIONS = {"parser": "lalr", "lexer": "contextual", "maybe_placeholders": False}
"""How the grammar is turned into a parser, for :func:`build_parser` and the prebuilt tables."""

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


def build_parser(*, strict: bool = False) -> Lark:
    """A new LALR parser of the grammar that builds formula nodes as it parses.

    ``strict=True`` makes Lark reject any shift/reduce conflict or terminal collision (it needs
    the optional ``interegular`` package); :func:`parse` uses a cached non-strict build.
    """
    from lark import Lark

    from del_core.syntax.builder import FormulaBuilder

    return Lark(grammar_text(), transformer=FormulaBuilder(), strict=strict, **PARSER_OPTIONS)


@functools.cache
def _parser() -> Lark:
    return _prebuilt_parser() or build_parser()


def _prebuilt_parser() -> Lark | None:
    """The parser loaded from the prebuilt tables (``del_core.syntax.tables``), or None when
    they come from another Lark version or do not load (then the grammar is analysed anew)."""
    import lark

    from del_core.syntax import _parser_tables as tables
    from del_core.syntax.builder import FormulaBuilder

    if lark.__version__ != tables.LARK_VERSION:
        return None
    try:
        data, memo = _decode_tables(tables.TABLES)
        return lark.Lark._load_from_dict(data, memo, transformer=FormulaBuilder())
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
    parser = _parser()  # (Lark and the builder load with the first formula)
    from lark.exceptions import LarkError

    from del_core.syntax.builder import InvalidName

    try:
        return parser.parse(text)
    except InvalidName as error:
        raise FormulaSyntaxError.at_offset(error.reason, text, error.offset) from None
    except LarkError as error:
        original = getattr(error, "orig_exc", None)  # a VisitError wraps the builder's error
        if isinstance(original, InvalidName):
            raise FormulaSyntaxError.at_offset(original.reason, text, original.offset) from None
        from del_core.syntax.parse_errors import explain

        reason, offset = explain(parser, error, text)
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
