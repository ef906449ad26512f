"""Equal sub-formulas made one object, so that a checker's memo finds them by identity.

A search checks the same preconditions on every state it expands, and the action files (or
builders) make each precondition its own objects: ``at_b_1`` in a hundred actions is a hundred
equal atoms. A memo lookup of an equal but distinct key compares the two formulas node by
node; after :func:`shared`, equal sub-formulas are one object and the lookup stops at the
identity test.

>>> from del_core.syntax.parser import parse
>>> first, second = shared([parse("p & K_a q"), parse("K_a q | r")])
>>> first.operands[1] is second.operands[0]
True
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable

from del_core.syntax.analysis import subformulas
from del_core.syntax.formula import Formula

__all__ = ["shared"]


def _rebuilt(node: Formula, table: dict[Formula, Formula]) -> Formula:
    """``node`` with each sub-formula field replaced by its shared object."""
    changes = {}
    for name in node._field_names:
        value = getattr(node, name)
        if isinstance(value, Formula):
            replacement = table[value]
        elif isinstance(value, tuple) and value and isinstance(value[0], Formula):
            replacement = tuple(table[item] for item in value)
            if all(new is old for new, old in zip(replacement, value, strict=True)):
                continue
        else:
            continue
        if replacement is not value:
            changes[name] = replacement
    return dataclasses.replace(node, **changes) if changes else node


def shared(formulas: Iterable[Formula]) -> list[Formula]:
    """The formulas, equal sub-formulas (across all of them) made one object each."""
    table: dict[Formula, Formula] = {}
    result = []
    for formula in formulas:
        for node in subformulas(formula):  # children before their parents
            if node not in table:
                table[node] = _rebuilt(node, table)
        result.append(table[formula])
    return result
