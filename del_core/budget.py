"""The size budget: how large a model del_core will load or build before it refuses, so that
a model that would exhaust memory (a chain of updates whose relations explode, a file whose
valuation would need gigabytes) fails at once, with a message naming the step and the size it
would have reached, instead of after minutes of swapping.

Sizes are counted before anything is built: worlds, relation entries (the pairs of every
sparse relation, one entry per world for a partition, whose blocks are stored as labels) and
valuation entries (worlds x atoms, one byte each in the valuation matrix). One ``Budget`` is
given to whatever loads or updates models (``load_model_file``, ``product_update``,
``Checker``) and to any other backend that needs the same kind of limit.

>>> budget = Budget(max_worlds=1000)
>>> budget
Budget(max_worlds=1000, max_relation_entries=20000, max_valuation_entries=100000)
>>> budget.check("the product update", worlds=800, relation_entries=640_000)
Traceback (most recent call last):
    ...
del_core.errors.BudgetError: the product update would have 800 worlds and 640,000 relation ...
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import ClassVar

from del_core.errors import BudgetError, ModelError

__all__ = ["MAX_INPUT_SIZE", "MAX_VOCABULARY", "MAX_WORLDS", "Budget", "ModelTooLargeError",
           "check_worlds"]

#: The default limit on the size of one input (a model file, an event model, standard input):
#: 256 MiB of JSON, eight times the largest model files the benchmarks write, and already a few
#: gigabytes once decoded. Inputs are read no further than their limit.
MAX_INPUT_SIZE = 256 * 2**20

MAX_VOCABULARY = 20_000
"""The most atoms a structure file or SMCDEL input may declare (``del-check --max-vocabulary``
raises it): each atom is two BDD variables; 20,000 atoms take about 2 s to set up and 100,000
about 30 s and 2 GB, so a larger vocabulary is refused before CUDD is asked for anything."""


@dataclass(frozen=True)
class Budget:
    """At most ``max_worlds`` worlds, ``max_relation_entries`` relation entries (knowledge and
    belief relations together) and ``max_valuation_entries`` valuation entries in any one model.

    The two entry limits default to 20 and 100 per world of ``max_worlds``, so one number
    scales the whole budget; the defaults (10 million worlds, 200 million relation entries,
    a billion valuation entries) keep a model within a few gigabytes.
    """

    max_worlds: int = 10_000_000
    max_relation_entries: int | None = None
    max_valuation_entries: int | None = None

    RELATION_ENTRIES_PER_WORLD: ClassVar[int] = 20
    VALUATION_ENTRIES_PER_WORLD: ClassVar[int] = 100

    def __post_init__(self) -> None:
        defaults = {"max_relation_entries": self.RELATION_ENTRIES_PER_WORLD,
                    "max_valuation_entries": self.VALUATION_ENTRIES_PER_WORLD}
        for name in ("max_worlds", *defaults):
            value = getattr(self, name)
            if value is None and name in defaults:
                object.__setattr__(self, name, defaults[name] * self.max_worlds)
            elif (not isinstance(value, numbers.Integral) or isinstance(value, bool)
                  or value < 1):
                raise ModelError(f"Budget.{name} must be a positive integer, not {value!r}")

    def check(self, step: str, *, worlds: int, atoms: int = 0, relation_entries: int = 0
              ) -> None:
        """Raise ``BudgetError`` when a model of ``worlds`` worlds, ``atoms`` atoms and
        ``relation_entries`` relation entries, which ``step`` would build, is over budget."""
        if worlds > self.max_worlds:
            raise BudgetError(step, "worlds", worlds, self.max_worlds)
        valuation = worlds * atoms
        if valuation > self.max_valuation_entries:  # type: ignore[operator]  # set by then
            raise BudgetError(step, "valuation entries", valuation, self.max_valuation_entries,
                              f"{worlds:,} worlds x {atoms:,} atoms = {valuation:,} valuation "
                              f"entries ({_gigabytes(valuation)} as a dense matrix)")
        if relation_entries > self.max_relation_entries:  # type: ignore[operator]
            raise BudgetError(step, "relation entries", relation_entries,
                              self.max_relation_entries,
                              f"{worlds:,} worlds and {relation_entries:,} relation entries")


def _gigabytes(size: int) -> str:
    return f"{size / 1e9:.1f} GB"


MAX_WORLDS = Budget().max_worlds
"""The default budget's worlds: the most an explicit model may have (10 million)."""


class ModelTooLargeError(BudgetError, ModelError):
    """An explicit model would have more worlds than the budget allows: the budget's error,
    pointing to the symbolic backend, which represents such models.

    >>> check_worlds(2 ** 20, "muddy children (n = 20)")
    >>> check_worlds(2 ** 40, "muddy children (n = 40)")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    del_core.budget.ModelTooLargeError: muddy children (n = 40) would have 1,099,511,627,776 ...
    """

    def __init__(self, step: str, size: int, limit: int) -> None:
        super().__init__(step, "worlds", size, limit)
        self.args = (f"{self.args[0]} for a model listed world by world; the symbolic backend "
                     "(del_core.symbolic, del-check --backend symbolic, pip install "
                     "'epiplan[symbolic]') represents such models as knowledge structures",)


def check_worlds(count: float, what: str, max_worlds: int | None = None) -> None:
    """Raise :class:`ModelTooLargeError` if ``what`` would have more than ``max_worlds``
    worlds (default :data:`MAX_WORLDS`), before anything is allocated."""
    limit = MAX_WORLDS if max_worlds is None else max_worlds
    if count > limit:
        raise ModelTooLargeError(what, int(count), limit)
