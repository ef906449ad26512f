"""Optional dependencies of epiplan, named by the extra that installs them.

The geometry layer needs only the base install (numpy, scipy, networkx); the simulated world,
the cvxpy model of the assignment problem and the planner need the ``planner`` extra. A module
or function that needs an optional library asks :func:`require` for it, and a missing library
becomes one :class:`~epiplan.errors.MissingExtraError` that says what to install.

>>> require("json", "planner", "this example").__name__
'json'
"""

from __future__ import annotations

import importlib
from types import ModuleType

from epiplan.errors import MissingExtraError

__all__ = ["EXTRA_OF", "require"]

EXTRA_OF = {
    "cvxpy": "planner",
    "ortools": "planner",
    "pettingzoo": "planner",
    "gymnasium": "planner",
    "shapely": "planner",
    "tqdm": "planner",
    "matplotlib": "render",
    "irsim": "irsim",
    "yaml": "irsim",
    "mcap": "record",
    "hypothesis": "testing",
    "dask": "cluster",
    "distributed": "cluster",
}
"""The extra that installs each optional library epiplan uses."""


def require(module: str, extra: str, needed_by: str) -> ModuleType:
    """Import ``module``, or raise :class:`MissingExtraError` naming ``extra`` if it is absent.

    Only the absence of ``module`` itself (or of its parent package) is translated; any other
    import failure inside it propagates unchanged.

    >>> require("no_such_library", "planner", "epiplan.sim")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    epiplan.errors.MissingExtraError: epiplan.sim needs ... pip install 'epiplan[planner]'
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as error:
        if error.name is None or not (module == error.name
                                       or module.startswith(error.name + ".")):
            raise
        missing = MissingExtraError(
            f"{needed_by} needs {module}, which the '{extra}' extra installs: "
            f"pip install 'epiplan[{extra}]'"
        )
        missing.name = module
        raise missing from None
