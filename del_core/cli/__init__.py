"""``del-check``: check formulas on a model file, after announcements and updates.

Everything is loaded, parsed, validated and evaluated before anything is printed, so an error
never leaves partial results: the output is all the answers or one message on standard error
(exit status 2). Exit status 0 means every formula holds, 1 that at least one does not.

The command line's parts, one module each: :mod:`~del_core.cli.arguments` (the parser),
:mod:`~del_core.cli.loading` (files and formulas read into a plan), :mod:`~del_core.cli.steps`
(the announcements and updates, on either backend), :mod:`~del_core.cli.explicit` and
:mod:`~del_core.cli.symbolic` (the two checkers' answers), :mod:`~del_core.cli.output`
(printing and writing), :mod:`~del_core.cli.diagnostics` (warnings), :mod:`~del_core.cli.errors`
(one message, never a traceback) and :mod:`~del_core.cli.check` (``main``).
"""

from del_core.cli.arguments import build_parser
from del_core.cli.check import main

__all__ = ["build_parser", "main"]
