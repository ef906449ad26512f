"""Packages whose public names load on first use (PEP 562): reading a model file does not load
the writers, checking a structure does not load the translations to Kripke models.

>>> import types
>>> package = types.ModuleType("demo")
>>> getter, lister = lazy_attributes("json", {"JSONEncoder": "encoder"}, vars(package))
>>> getter("JSONEncoder").__name__, "JSONEncoder" in vars(package)
('JSONEncoder', True)
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_attributes"]


def lazy_attributes(package: str, exports: Mapping[str, str], namespace: dict[str, Any]
                    ) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package``: each name of ``exports`` (name ->
    submodule) imported from its submodule on first use and kept in ``namespace``."""

    def __getattr__(name: str) -> object:
        """Import a public name from its module on first use (PEP 562)."""
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(namespace.get("__all__", ())))

    return __getattr__, __dir__
