"""How many states satisfy a BDD, exactly, whatever the number of variables.

CUDD counts minterms in floating point: exact only below 2^53, and an overflow past 2^1023
(a structure of more than about a thousand variables, whose law allows most states) ends in
"overflow of integer type double" or "CUDD out of memory". :func:`count_states` counts with
Python integers instead, by one pass over the BDD's nodes (complemented edges included).

>>> from del_core.symbolic.manager import declare, manager
>>> declare(["p", "q", "r"])
>>> count_states(manager().add_expr("p | q"), ["p", "q", "r"])
6
>>> count_states(manager().true, [f"v{i}" for i in range(3000)]) == 2 ** 3000
True
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from del_core.symbolic.manager import manager

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["count_states"]


def count_states(function: Function, variables: Sequence[str]) -> int:
    """The number of assignments to ``variables`` that satisfy ``function``, whose support must
    lie among them (names not declared yet count as free variables)."""
    bdd = manager()
    known = bdd.vars
    declared = [name for name in variables if name in known]
    levels = sorted(bdd.level_of_var(name) for name in declared)
    free = len(variables) - len(declared)
    rank = {level: k for k, level in enumerate(levels)}
    depth = len(levels)

    def rank_of(node: Function) -> int:
        return depth if node.var is None else rank[node.level]

    counts: dict[Function, int] = {}

    def counted(node: Function) -> int | None:
        """The count below ``node`` over the ranks from its own down, if known."""
        if node.var is None:
            return 0 if node.negated else 1
        if node in counts:
            return counts[node]
        return None

    stack = [function]
    while stack:
        node = stack[-1]
        if counted(node) is not None:
            stack.pop()
            continue
        regular = ~node if node.negated else node
        low, high = regular.low, regular.high
        waiting = [child for child in (low, high) if counted(child) is None]
        if waiting:
            stack.extend(waiting)
            continue
        stack.pop()
        here = rank_of(regular)
        total = sum(counted(child) << (rank_of(child) - here - 1)  # type: ignore[operator]
                    for child in (low, high))
        counts[regular] = total
        if node.negated:
            counts[node] = (1 << (depth - here)) - total
    top = counted(function)
    assert top is not None
    return top << (rank_of(function) + free)
