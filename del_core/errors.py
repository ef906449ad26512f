"""The one error tree of del_core: every failure a user can cause is a ``DelError``."""

from __future__ import annotations

__all__ = [
    "BudgetError",
    "DelError",
    "FormulaError",
    "FormulaSyntaxError",
    "FormulaTypeError",
    "InputTooLargeError",
    "ModelError",
    "NotAnAtomError",
    "OutputError",
    "PlanningError",
    "SearchBudgetError",
    "UnknownAgentError",
    "UpdateError",
]

from del_core.messages import escaped


class DelError(Exception):
    """Base of every error del_core raises on bad input."""


class FormulaError(DelError, ValueError):
    """A formula node cannot be built: an invalid agent, atom or event model name, a predicate
    without arguments, a connective with too few operands, an empty group.

    >>> from del_core.syntax.formula import Knows, Atom
    >>> Knows("K_a", Atom("p"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    del_core.errors.FormulaError: invalid agent name 'K_a': names are [A-Za-z][A-Za-z0-9_]*, ...
    """


class FormulaTypeError(FormulaError, TypeError):
    """A value that is not a formula (or, for the parser, not text) stands where one is needed."""


class FormulaSyntaxError(DelError, ValueError):
    """A formula's text does not parse.

    Carries the 1-based ``line`` and ``column`` of the offending character, the offending
    line of text with a caret under it (``context``) and a ``reason`` in words. Lines are
    separated by ``\\n`` only; a line longer than 80 characters is shown as a window around
    the column, with ``...`` where it is cut, and characters that do not print (an escape
    sequence, a carriage return) as their escapes, the caret still under the character.

    >>> error = FormulaSyntaxError("expected a formula after '&'", "p &", 1, 4)
    >>> print(error)
    line 1, column 4: expected a formula after '&'
      p &
         ^
    """

    def __init__(self, reason: str, text: str, line: int, column: int) -> None:
        self.reason = reason
        self.text = text
        self.line = line
        self.column = column
        self.context = _caret_context(text, line, column)
        indented = "\n".join("  " + row for row in self.context.split("\n"))
        super().__init__(f"line {line}, column {column}: {reason}\n{indented}")

    @classmethod
    def at_offset(cls, reason: str, text: str, offset: int) -> FormulaSyntaxError:
        """The error for the character at 0-based ``offset`` of ``text`` (or just past its end)."""
        offset = max(0, min(offset, len(text)))
        line = text.count("\n", 0, offset) + 1
        column = offset - (text.rfind("\n", 0, offset) + 1) + 1
        return cls(reason, text, line, column)

    @property
    def offset(self) -> int:
        """The 0-based index in ``text`` of the offending character."""
        lines = self.text.split("\n")
        return sum(len(row) + 1 for row in lines[:self.line - 1]) + self.column - 1


_CONTEXT_WIDTH = 80


def _caret_context(text: str, line: int, column: int) -> str:
    """The line ``line`` of ``text`` and, below it, a caret under ``column`` (tabs kept)."""
    lines = text.split("\n")
    shown = lines[line - 1].rstrip("\r") if 0 < line <= len(lines) else ""
    index = max(column - 1, 0)
    if len(shown) > _CONTEXT_WIDTH:
        start = max(0, min(index - _CONTEXT_WIDTH // 2, len(shown) - _CONTEXT_WIDTH))
        end = start + _CONTEXT_WIDTH
        head = "..." if start > 0 else ""
        tail = "..." if end < len(shown) else ""
        shown = head + shown[start:end] + tail
        index = index - start + len(head)
    padding = "".join("\t" if character == "\t" else " " * len(escaped(character))
                      for character in shown[:index])
    return f"{escaped(shown)}\n{padding}{' ' * (index - len(shown[:index]))}^"


class NotAnAtomError(FormulaSyntaxError):
    """Text that parses, but to a formula that is not one atom, where an atom is needed (a
    valuation key, a postcondition's atom)."""


class ModelError(DelError, ValueError):
    """A Kripke or event model is malformed; the message names the file and the place in it."""


class UnknownAgentError(DelError, KeyError):
    """A formula names an agent the model does not have."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class UpdateError(DelError, ValueError):
    """A product update or announcement cannot be applied (no designated world survives, or the
    event model's agents differ from the model's)."""


class InputTooLargeError(ModelError):
    """An input (a model file, standard input) is larger than the limit it is read with;
    ``limit`` is that limit in bytes."""

    def __init__(self, message: str, limit: int) -> None:
        super().__init__(message)
        self.limit = limit


class BudgetError(DelError, ValueError):
    """A model would outgrow the size budget (:class:`del_core.budget.Budget`): ``step`` is
    what would build it, ``measure`` what is counted (``worlds``, ``relation entries``, ...),
    ``size`` how many there would be and ``limit`` how many the budget allows. Raised before
    anything that large is built, so it costs no memory.

    >>> print(BudgetError("the product update", "worlds", 40_000_000, 10_000_000))
    the product update would have 40,000,000 worlds: over the size budget of 10,000,000 worlds
    """

    def __init__(self, step: str, measure: str, size: int, limit: int, detail: str = "") -> None:
        self.step = step
        self.measure = measure
        self.size = size
        self.limit = limit
        super().__init__(f"{step} would have {detail or f'{size:,} {measure}'}: over the size "
                         f"budget of {limit:,} {measure}")


class OutputError(DelError):
    """A file cannot be written (nothing was written or changed); ``filename`` is the path the
    caller gave, never a temporary file, and the message starts with it."""

    def __init__(self, filename: str, reason: str) -> None:
        self.filename = filename
        self.reason = reason
        super().__init__(f"{filename}: cannot write the file: {reason}")


class PlanningError(DelError, ValueError):
    """A planning problem cannot be searched: an action without a name or with an agent the
    event model lacks, two actions of one name, an action without an executing agent where the
    plan must be implicitly coordinated, an unknown search or heuristic."""


class SearchBudgetError(BudgetError):
    """A plan search used up its node or time budget before it found a plan or showed that
    none exists (``measure`` is ``nodes`` or ``seconds``); nothing is known about the plans
    beyond the states it expanded.

    >>> print(SearchBudgetError("nodes", 1000, 1000))
    the search expanded 1,000 nodes without finding a plan: its budget of 1,000 nodes is used up
    """

    def __init__(self, measure: str, size: float, limit: float) -> None:
        super().__init__("the search", measure, int(size), int(limit))
        done = (f"expanded {size:,} nodes" if measure == "nodes"
                else f"ran for {size:,.1f} seconds")
        shown = f"{limit:,} nodes" if measure == "nodes" else f"{limit:,g} seconds"
        self.args = (f"the search {done} without finding a plan: its budget of {shown} is "
                     "used up",)
