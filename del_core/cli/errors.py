"""The command lines' failures: one message on standard error and exit status 2, never a
traceback, with the option that lifts a limit named when a limit was hit."""

from __future__ import annotations

import sys
from collections.abc import Callable

from del_core.budget import Budget
from del_core.errors import BudgetError, DelError, InputTooLargeError

__all__ = ["UsageError", "described", "guarded"]


class UsageError(DelError):
    """A command-line argument is wrong (unknown world, malformed option value, ...)."""


def described(error: DelError) -> str:
    """The error's message, with the option that lifts the limit when it is one."""
    if isinstance(error, InputTooLargeError):
        return f"{error} (--max-input-size raises the limit)"
    if isinstance(error, BudgetError):
        per_world = {"relation entries": Budget.RELATION_ENTRIES_PER_WORLD,
                     "valuation entries": Budget.VALUATION_ENTRIES_PER_WORLD}.get(error.measure)
        scale = f": N worlds allow {per_world} N {error.measure}" if per_world else ""
        return f"{error} (--max-worlds N raises the budget{scale})"
    return str(error)


def guarded(run: Callable[[], int], program: str) -> int:
    """Run ``run`` and turn every failure into a one-line message from ``program`` and exit
    status 2 (never a traceback), so a command line always ends with a status."""
    try:
        return run()
    except (DelError, OSError) as error:
        message = described(error) if isinstance(error, DelError) else str(error)
        if isinstance(error, OSError) and error.filename is not None:
            message = f"{error.filename}: {error.strerror or error}"
        print(f"{program}: {message}", file=sys.stderr)
        return 2
    except RecursionError:
        print(f"{program}: the input is nested too deeply to process", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"{program}: out of memory", file=sys.stderr)
        return 2
    except Exception as error:  # a bug: still a message, never a traceback
        print(f"{program}: internal error ({type(error).__name__}: {error}); please report it "
              "with the command that caused it", file=sys.stderr)
        return 2
