"""The one error tree of epiplan: every failure a caller can cause is an ``EpiplanError``."""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["AssignmentError", "EpiplanError", "MissingExtraError", "counted", "shortened",
           "shown", "unknown_key"]


class EpiplanError(ValueError):
    """Base of every error epiplan raises on bad input (settings, arrays, scenarios)."""


class MissingExtraError(EpiplanError, ModuleNotFoundError):
    """An optional library is not installed; the message names the extra that installs it
    (``pip install 'epiplan[planner]'``)."""


class AssignmentError(EpiplanError):
    """Bad input to the frontier assignment: shapes, bounds, costs, or a solver failure
    (``epiplan.geometry.assignment`` and ``epiplan.geometry.costs``)."""


def shortened(text: str, limit: int = 120) -> str:
    """``text`` cut to ``limit`` characters, for a one-line message about user input."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def shown(value: object, limit: int = 40) -> str:
    """``repr(value)`` shortened (:func:`shortened`)."""
    return shortened(repr(value), limit)


def unknown_key(key: object, known: Iterable[str]) -> str:
    """The message for a key that is none of ``known``: the key shortened, and the nearest
    known keys (a typo), or how many there are."""
    import difflib

    names = sorted(known)
    near = difflib.get_close_matches(str(key)[:100], names, n=3) if isinstance(key, str) else []
    hint = ("did you mean " + " or ".join(repr(n) for n in near) + "?") if near else (
        f"{len(names)} keys are known: {', '.join(names[:6])}{', ...' if len(names) > 6 else ''}")
    return f"unknown key {shown(key)} ({hint})"


def counted(count: int, noun: str) -> str:
    """``count`` and ``noun``, plural unless the count is one.

    >>> counted(1, "failure"), counted(0, "failure"), counted(2, "robot")
    ('1 failure', '0 failures', '2 robots')
    """
    return f"{count} {noun}" + ("" if count == 1 else "s")
