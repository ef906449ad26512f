"""How error messages show what a user wrote: long texts shortened to a window (around the
place of the error when there is one) and control characters escaped, so that a message stays
one readable line whatever the input (a 100,000-character formula, an escape sequence).

>>> quoted("p & q")
"'p & q'"
>>> quoted("p & " * 30 + "q", width=20)
"'p & p & p ... p & p & q'"
>>> shortened("abcdefghijklmnopqrstuvwxyz", width=10, at=13)
'...ijklmnopqr...'
>>> quoted_list(["a", "b", "c", "d", "e", "f", "g"])
"'a', 'b', 'c', 'd', 'e', ... (7 in all)"
>>> listed([f"c{i}" for i in range(12)])
'c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, ... (12 in all)'
>>> escaped("p \\x1b[31m\\tq")
'p \\\\x1b[31m\\tq'
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = ["QUOTED_WIDTH", "agents_difference", "escaped", "listed", "quoted", "quoted_list",
           "shortened", "size_text"]

#: How many characters of a user's text a message quotes.
QUOTED_WIDTH = 60
#: How many items of a list a message quotes.
LISTED = 5

_CUT = "..."


def shortened(text: str, width: int = QUOTED_WIDTH, at: int | None = None) -> str:
    """``text`` when it has at most ``width`` characters; otherwise ``width`` of them, with
    ``...`` where it is cut: a window around index ``at`` when given, else its beginning and
    its end (where a formula's shape shows)."""
    if len(text) <= width:
        return text
    if at is None:
        head = (width + 1) // 2
        return f"{text[:head].rstrip()} {_CUT} {text[len(text) - (width - head):].lstrip()}"
    start = max(0, min(at - width // 2, len(text) - width))
    end = start + width
    return (_CUT if start else "") + text[start:end] + (_CUT if end < len(text) else "")


def quoted(text: str, width: int = QUOTED_WIDTH, at: int | None = None) -> str:
    """``text`` shortened (as :func:`shortened`) in quotes, every character that does not print
    written as its escape (``'\\x1b'``), as Python's ``repr`` writes it."""
    return repr(shortened(text, width, at))


def quoted_list(texts: Sequence[str], count: int = LISTED) -> str:
    """The first ``count`` texts, each quoted, separated by commas, and how many there are in
    all when that is more."""
    return _list([quoted(text) for text in texts[:count]], len(texts))


def listed(names: Sequence[str], count: int = 2 * LISTED) -> str:
    """As :func:`quoted_list`, for names shown without quotes (agents, events)."""
    return _list([escaped(shortened(name)) for name in names[:count]], len(names))


def _list(shown: list[str], total: int) -> str:
    return ", ".join(shown) + (f", ... ({total} in all)" if total > len(shown) else "")


def size_text(size: int) -> str:
    """A byte count as people read it: ``256 MiB``, ``1.5 GiB``, ``800 bytes``.

    >>> size_text(256 * 2**20), size_text(3 * 2**29), size_text(800)
    ('256 MiB', '1.5 GiB', '800 bytes')
    """
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if size >= scale:
            return f"{size / scale:.4g} {unit}"
    return f"{size} bytes"


def escaped(text: str) -> str:
    """``text`` with each character that does not print (controls, line separators, bidi
    overrides) written as its escape, tabs kept: safe to echo to a terminal."""
    if text.isprintable():
        return text
    return "".join(character if character == "\t" or character.isprintable()
                   else repr(character)[1:-1] for character in text)


def agents_difference(event_agents: Iterable[str], model_agents: Iterable[str]) -> str:
    """How an event model's agents differ from a model's, in words: the one message every check
    of the agents gives (updates, ``[E:e]``, model files, ``--events``), "" when they agree.

    >>> difference = agents_difference(("a", "c"), ("a", "b"))
    >>> difference.startswith("the event model's agents must be the model's (a, b): ")
    True
    >>> difference.split(": ", 1)[1]
    "missing agents 'b'; agents not in the model 'c'"
    >>> agents_difference(("b", "a"), ("a", "b"))
    ''
    """
    theirs, wanted = tuple(event_agents), tuple(model_agents)
    if set(wanted) == set(theirs):
        return ""
    missing = [agent for agent in wanted if agent not in theirs]
    unknown = [agent for agent in theirs if agent not in wanted]
    details = []
    if missing:
        details.append(f"missing agents {', '.join(map(repr, missing))}")
    if unknown:
        details.append(f"agents not in the model {', '.join(map(repr, unknown))}")
    return (f"the event model's agents must be the model's ({', '.join(wanted)}): "
            f"{'; '.join(details)}")
