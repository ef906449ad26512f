"""The one error tree of del_core: every failure a user can cause is a ``DelError``."""

from __future__ import annotations

__all__ = [
    "DelError",
    "FormulaSyntaxError",
    "ModelError",
    "UnknownAgentError",
    "UpdateError",
]


class DelError(Exception):
    """Base of every error del_core raises on bad input."""


class FormulaSyntaxError(DelError, ValueError):
    """A formula's text does not parse.

    Carries the 1-based ``line`` and ``column`` of the offending character, the offending
    line of text with a caret under it (``context``) and a ``reason`` in words.
    """

    def __init__(self, reason: str, text: str, line: int, column: int) -> None:
        self.reason = reason
        self.text = text
        self.line = line
        self.column = column
        lines = text.splitlines() or [""]
        shown = lines[line - 1] if 0 < line <= len(lines) else ""
        self.context = f"{shown}\n{' ' * max(column - 1, 0)}^"
        super().__init__(f"line {line}, column {column}: {reason}\n{self.context}")


class ModelError(DelError, ValueError):
    """A Kripke or event model is malformed; the message names the file and the place in it."""


class UnknownAgentError(DelError, KeyError):
    """A formula names an agent the model does not have."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class UpdateError(DelError, ValueError):
    """A product update or announcement cannot be applied (no designated world survives, or the
    event model's agents differ from the model's)."""
