"""Relations between states, written as formulas over atoms and their primed copies: ``x'`` is
the copy of a plain name x in the state considered possible, read as the atom ``x__primed``
(the language has no primes). A syntax error is reported on the text as written.

>>> parse_primed("p <-> p'")
Iff(Atom('p'), Atom('p__primed'))
>>> parse_primed("p' &")
Traceback (most recent call last):
    ...
del_core.errors.FormulaSyntaxError: line 1, column 5: expected a formula after '&'
  p' &
      ^
"""

from __future__ import annotations

from del_core.errors import FormulaSyntaxError
from del_core.syntax.formula import Formula

__all__ = ["PRIMED_SUFFIX", "parse_primed"]

PRIMED_SUFFIX = "__primed"
"""How an atom's primed copy ``x'`` is spelled as an atom: ``x__primed``."""


def parse_primed(text: str) -> Formula:
    """The formula of a relation's text, ``x'`` read as ``x__primed``; a
    ``FormulaSyntaxError`` names the line and column of the text as written."""
    from del_core.syntax.parser import parse

    try:
        return parse(text.replace("'", PRIMED_SUFFIX))
    except FormulaSyntaxError as error:
        rows = text.split("\n")
        row = rows[error.line - 1] if 0 < error.line <= len(rows) else ""
        written, column = 0, len(row) + 1
        for index, character in enumerate(row):
            written += len(PRIMED_SUFFIX) if character == "'" else 1
            if written >= error.column:
                column = index + 1
                break
        raise FormulaSyntaxError(error.reason, text, error.line, column) from None
