"""Renaming worlds: the same model with other world names.

Product update names the world (w, e) ``w.e``, so names grow by one event name per update; a
model updated sixty times carries names hundreds of characters long. ``rename_worlds`` gives
short names that depend only on the world order (``w0``, ``w1``, ...), or names of the caller's
choosing. Nothing else changes: relations, valuation and designated worlds are kept index by
index, so every formula has the same truth value at a world before and after.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> model = KripkeModel(("a",), ("w0.e.f", "w1.e.f"), ("p",), np.array([[True], [False]]),
...     {"a": Partition.total(2)}, (1,))
>>> rename_worlds(model).world_names
('w0', 'w1')
>>> renamed = rename_worlds(model, ["heads", "tails"])
>>> renamed.world_names[renamed.designated[0]]
'tails'
"""

from __future__ import annotations

from collections.abc import Iterable

from del_core.errors import ModelError
from del_core.models.kripke import KripkeModel

__all__ = ["rename_worlds"]


def _valid_name(name: object) -> bool:
    return isinstance(name, str) and bool(name) and not any(c.isspace() for c in name)


def rename_worlds(model: KripkeModel, names: Iterable[str] | None = None, *,
                  prefix: str = "w") -> KripkeModel:
    """The model with world k named ``names[k]``, or ``{prefix}{k}`` when no names are given.

    World names must be distinct non-empty strings without white space (as in model files);
    ``ModelError`` names the first that is not. A model whose names already are the requested
    ones comes back as is.
    """
    if names is None:
        if not _valid_name(prefix + "0"):
            raise ModelError(f"rename_worlds: prefix {prefix!r} would make names with white "
                             "space")
        wanted = tuple(f"{prefix}{k}" for k in range(model.n_worlds))
    else:
        wanted = tuple(names)
        if len(wanted) != model.n_worlds:
            raise ModelError(f"rename_worlds: {len(wanted)} names for {model.n_worlds} worlds")
        for position, name in enumerate(wanted):
            if not _valid_name(name):
                raise ModelError(f"rename_worlds: name {position} ({name!r}) is not a non-empty "
                                 "string without white space")
        if len(set(wanted)) != len(wanted):
            seen: set[str] = set()
            duplicate = next(n for n in wanted if n in seen or seen.add(n))
            raise ModelError(f"rename_worlds: the name {duplicate!r} is given twice")
    if wanted == model.world_names:
        return model
    return KripkeModel(model.agents, wanted, model.atoms, model.valuation, model.knowledge,
                       model.designated, model.belief)
