"""The one BDD manager of the process and the names of its variables.

Every structure shares one CUDD manager (``dd.cudd``), so equal functions are equal nodes across
structures, announcements and updates, and CUDD's caches serve them all. Each variable is
declared together with its primed twin, right below it (``p``, ``p'``): the relations of belief
structures pair each variable with its twin, and a relation over interleaved copies stays small.
Dynamic reordering is off: the order of declaration is the order of the vocabulary, which keeps
related atoms together, and reordering costs more than it saves on the structures built here.

Variables that are not atoms of the language (an update's event bits, the old value of an atom
that an update changes) have names beginning with ``#``, which no atom key can.

>>> bdd = manager()
>>> declare(["p", "q"])
>>> primed("p"), bdd.level_of_var("p") + 1 == bdd.level_of_var("p'")
("p'", True)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from itertools import count
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from dd.cudd import BDD, Function

__all__ = ["declare", "fresh_names", "fresh_names_near", "manager", "primed", "state_cube"]

_MANAGER: list[Any] = []
_FRESH = count()

#: CUDD's memory and cache sizes: generous, so the computed table keeps what repeated
#: quantifications reuse (the defaults thrash on laws of a few thousand nodes).
_MEMORY = 1 << 30
_CACHE = 1 << 18


def manager() -> BDD:
    """The process's BDD manager, made on first use (reordering off)."""
    if not _MANAGER:
        from del_core.extras import require

        cudd = require("dd.cudd", "symbolic", "del_core.symbolic")
        bdd = cudd.BDD(memory_estimate=_MEMORY, initial_cache_size=_CACHE)
        bdd.configure(reordering=False)
        _MANAGER.append(bdd)
    return _MANAGER[0]


def primed(name: str) -> str:
    """The name of a variable's primed twin (the successor state's copy in a relation)."""
    return name + "'"


def declare(names: Iterable[str]) -> None:
    """Declare each variable not yet known, in the order given, each followed by its twin."""
    bdd = manager()
    known = bdd.vars
    for name in names:
        if name not in known:
            bdd.declare(name, primed(name))


def fresh_names(role: str, size: int) -> tuple[str, ...]:
    """``size`` new variable names for an update's bits (``#3.e0``, ``#3.e1``), declared."""
    stamp = next(_FRESH)
    names = tuple(f"#{stamp}.{role}{index}" for index in range(size))
    declare(names)
    return names


def fresh_names_near(role: str, anchors: Sequence[str | None]) -> tuple[str, ...]:
    """As :func:`fresh_names`, one name per anchor, each placed in the variable order right
    below its anchor variable (after the twin, and after the names placed there before it),
    or last where the anchor is None: an update's variables go where its law ties them to
    the structure's, which keeps the law's BDD small (b_i <-> m_i for 20 pairs: linear
    interleaved, 2^20 nodes with the new variables last)."""
    stamp = next(_FRESH)
    names = tuple(f"#{stamp}.{role}{index}" for index in range(len(anchors)))
    bdd = manager()
    below: dict[str, str] = {}
    for name, anchor in zip(names, anchors, strict=True):
        if anchor is None or anchor not in bdd.vars:
            declare([name])
            continue
        level = bdd.level_of_var(below.get(anchor, primed(anchor))) + 1
        bdd.insert_var(name, level)
        bdd.insert_var(primed(name), level + 1)
        below[anchor] = primed(name)
    return names


def state_cube(values: Mapping[str, bool]) -> Function:
    """The conjunction of the literals that fix each named variable to its value (CUDD builds
    it bottom up, in time linear in the variables: a conjunction taken top down is
    quadratic, 5 s for 5,000 atoms)."""
    if not values:
        return manager().true
    return manager().cube(dict(values))
