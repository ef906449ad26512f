"""Boolean formulas as BDDs: the connectives both the laws of structures and the symbolic
checker build on, and :func:`boolean_function` for the formulas without modalities that laws
and relations are written in.

>>> from del_core.syntax.parser import parse
>>> from del_core.symbolic.manager import declare, manager
>>> declare(["p", "q"])
>>> boolean_function(parse("p & !q"), frozenset({"p", "q"})) == manager().add_expr("p & ~q")
True
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING

from del_core.errors import ModelError
from del_core.symbolic.manager import manager
from del_core.syntax.formula import (
    And,
    AtomicFormula,
    Bottom,
    Formula,
    Iff,
    Implies,
    Not,
    Or,
    Top,
)

if TYPE_CHECKING:
    from dd.cudd import Function

__all__ = ["boolean_function", "connective", "fold"]


def fold(items: Iterable[Function], combine: Callable[[Function, Function], Function]
          ) -> Function:
    """Combine the items left to right with ``combine`` (on muddy children this beats a
    balanced tree: the running conjunction of "nobody knows" stays as small as the law, pairs
    of operands do not)."""
    iterator = iter(items)
    result = next(iterator)
    for item in iterator:
        result = combine(result, item)
    return result


def connective(node: Formula, memo: Mapping[Formula, Function]) -> Function | None:
    """The BDD of a Boolean connective or constant from its operands' BDDs (None otherwise)."""
    bdd = manager()
    match node:
        case Top():
            return bdd.true
        case Bottom():
            return bdd.false
        case Not(operand=operand):
            return ~memo[operand]
        case And(operands=operands):
            return fold([memo[o] for o in operands], lambda x, y: x & y)
        case Or(operands=operands):
            return fold([memo[o] for o in operands], lambda x, y: x | y)
        case Implies(left=left, right=right):
            return ~memo[left] | memo[right]
        case Iff(left=left, right=right):
            return memo[left].equiv(memo[right])
    return None


def boolean_function(formula: Formula, variables: frozenset[str],
                     renamed: Mapping[str, str] | None = None) -> Function:
    """The BDD of a formula without modalities over ``variables`` (atoms outside are false;
    ``renamed`` maps an atom key to the variable that stands for it). A modal or dynamic
    formula is a ``ModelError``: laws and relations are Boolean."""
    bdd = manager()
    memo: dict[Formula, Function] = {}
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if node in memo:
            continue
        if not expanded:
            stack.append((node, True))
            stack.extend((child, False) for child in node.children() if child not in memo)
            continue
        if isinstance(node, AtomicFormula):
            if node.key not in variables:
                memo[node] = bdd.false
            else:
                memo[node] = bdd.var(renamed.get(node.key, node.key) if renamed else node.key)
            continue
        value = connective(node, memo)
        if value is None:
            raise ModelError(f"{node} is not a Boolean formula (a law or relation may use "
                             "atoms and connectives only)")
        memo[node] = value
    return memo[formula]
