"""Optional dependencies, named by the extra that installs them.

The base install (lark, numpy, scipy, networkx) is all that formulas, models, updates and
``del-check`` need. A module or function that needs more asks :func:`require` for it, and a
missing library becomes one :class:`MissingExtraError` that says what to install.

>>> require("json", "render", "this example").__name__
'json'
>>> require("no_such_library", "render", "picture")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
del_core.extras.MissingExtraError: picture needs no_such_library, ... pip install 'epiplan[render]'
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType

from del_core.errors import DelError

__all__ = ["EXTRA_OF", "MissingExtraError", "require"]

EXTRA_OF = {
    "matplotlib": "render",
    "hypothesis": "testing",
    "dd": "symbolic",
}
"""The extra that installs each optional library del_core uses."""

_LEFT_OUT = {"dd": "networkx"}
"""Libraries an optional one imports for features del_core never calls, kept out while it is
imported: dd imports networkx only to export BDDs as graphs, and importing networkx is 0.13 s
of the 0.4 s a ``del-check`` on a structure file spends starting up."""


class MissingExtraError(DelError, ModuleNotFoundError):
    """An optional library is not installed; the message names the extra that installs it."""


def require(module: str, extra: str, needed_by: str) -> ModuleType:
    """Import ``module``, or raise :class:`MissingExtraError` naming ``extra`` if it is absent.

    Only the absence of ``module`` itself (or of its parent package) is translated; any other
    import failure inside it propagates unchanged.
    """
    try:
        return _imported(module)
    except ModuleNotFoundError as error:
        if error.name is None or not (module == error.name
                                       or module.startswith(error.name + ".")):
            raise
        raise MissingExtraError(
            f"{needed_by} needs {module}, which the '{extra}' extra installs: "
            f"pip install 'epiplan[{extra}]'",
            name=module,
        ) from None


def _imported(module: str) -> ModuleType:
    """``module``, imported with the library :data:`_LEFT_OUT` names for it hidden (unless
    something imported either already)."""
    top = module.partition(".")[0]
    hidden = _LEFT_OUT.get(top)
    if hidden is None or hidden in sys.modules or top in sys.modules:
        return importlib.import_module(module)
    sys.modules[hidden] = None  # type: ignore[assignment]  # import fails: the library skips it
    try:
        return importlib.import_module(module)
    finally:
        del sys.modules[hidden]
