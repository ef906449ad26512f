"""The size budget of explicit models: how many worlds a model listed world by world may have
before building it is refused with a clear error instead of exhausting memory.

One mechanism for every place that would list worlds (model builders, translations of
structures to explicit models, the command line): each asks :func:`check_worlds` before it
allocates anything, and the error says that the symbolic backend represents such models.

>>> check_worlds(2 ** 20, "muddy children (n = 20)")
>>> check_worlds(2 ** 40, "muddy children (n = 40)")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
del_core.budget.ModelTooLargeError: muddy children (n = 40): 1,099,511,627,776 worlds, over ...
"""

from __future__ import annotations

from del_core.errors import ModelError

__all__ = ["MAX_WORLDS", "ModelTooLargeError", "check_worlds"]

MAX_WORLDS = 10_000_000
"""The default budget: the most worlds an explicit model may have."""


class ModelTooLargeError(ModelError):
    """An explicit model would have more worlds than the budget allows."""


def check_worlds(count: float, what: str, max_worlds: int | None = None) -> None:
    """Raise :class:`ModelTooLargeError` if ``what`` would have more than ``max_worlds``
    worlds (default :data:`MAX_WORLDS`), naming the size and the symbolic backend."""
    budget = MAX_WORLDS if max_worlds is None else max_worlds
    if count > budget:
        raise ModelTooLargeError(
            f"{what}: {int(count):,} worlds, over the budget of {budget:,} worlds for a model "
            "listed world by world; the symbolic backend (del_core.symbolic, del-check "
            "--backend symbolic, pip install 'epiplan[symbolic]') represents such models as "
            "knowledge structures")
