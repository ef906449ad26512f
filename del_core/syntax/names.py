"""The names of the language: agents, atoms, predicate arguments, events and event models, and
the words that are never names."""

from __future__ import annotations

import re

from del_core.errors import FormulaError

__all__ = ["AGENT_PREFIXES", "KEYWORDS", "MODAL_PREFIX", "NAME_PATTERN", "check_name", "is_name"]

#: Names of agents, atoms, predicate arguments, events and event models.
NAME_PATTERN = r"(?!(?:K|B|Kw|E|C|D|CB)_)[A-Za-z][A-Za-z0-9_]*"
_NAME = re.compile(NAME_PATTERN)
#: The modal prefixes of one agent (``K_a``, ``B_a``, ``Kw_a``).
AGENT_PREFIXES = ("K", "B", "Kw")
#: A modal prefix at the start of a text: no name begins with one.
MODAL_PREFIX = re.compile(r"(?:Kw|CB|K|B|E|C|D)_")
#: Words that are operators or constants, never names.
KEYWORDS = frozenset({"true", "false", "not", "and", "or"})


def is_name(text: str) -> bool:
    """Whether ``text`` is a valid name: ``[A-Za-z][A-Za-z0-9_]*``, no keyword, no modal prefix.

    >>> is_name("robot_2"), is_name("K_a"), is_name("not"), is_name("Kw")
    (True, False, False, True)
    """
    return bool(_NAME.fullmatch(text)) and text not in KEYWORDS


def check_name(kind: str, text: object) -> None:
    """A ``FormulaError`` naming the ``kind`` of name unless ``text`` is a valid name, so that
    every node checks its names in one way."""
    if not isinstance(text, str) or not is_name(text):
        raise FormulaError(f"invalid {kind} name {text!r}: names are [A-Za-z][A-Za-z0-9_]*, "
                         "not a keyword and not beginning with a modal prefix (K_, B_, ...)")
