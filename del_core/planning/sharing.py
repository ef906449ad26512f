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

from del_core.syntax.formula import Formula

__all__ = ["ValueNumbers", "shared"]


def _rebuilt(node: Formula, shared_of: dict[int, Formula]) -> Formula:
    """``node`` with each sub-formula field replaced by its shared object (``shared_of`` maps
    the id of every sub-formula met to it)."""
    changes = {}
    for name in node._field_names:
        value = getattr(node, name)
        if isinstance(value, Formula):
            replacement = shared_of[id(value)]
        elif isinstance(value, tuple) and value and isinstance(value[0], Formula):
            replacement = tuple(shared_of[id(item)] for item in value)
            if all(new is old for new, old in zip(replacement, value, strict=True)):
                continue
        else:
            continue
        if replacement is not value:
            changes[name] = replacement
    return dataclasses.replace(node, **changes) if changes else node


class ValueNumbers:
    """A number for each formula value met: equal formulas, whatever their objects, get the
    same number, found without comparing two trees node by node.

    Children come before their parents, so a node's value is new exactly when its type, its
    names and its children's numbers are. Every object met is kept, so ids stay valid."""

    def __init__(self) -> None:
        self._number_of: dict[int, int] = {}  # the id of each node met -> its value's number
        self._by_shape: dict[tuple, int] = {}
        self._met: list[Formula] = []

    def number(self, formula: Formula) -> int:
        """The number of ``formula``'s value."""
        number_of = self._number_of
        found = number_of.get(id(formula))
        if found is not None:
            return found
        self._met.append(formula)
        stack: list[tuple[Formula, bool]] = [(formula, False)]
        while stack:
            node, children_done = stack.pop()
            if id(node) in number_of:
                continue
            if not children_done:
                stack.append((node, True))
                stack.extend((child, False) for child in reversed(node.children())
                             if id(child) not in number_of)
                continue
            shape = (type(node), node._scalars(),
                     tuple([number_of[id(child)] for child in node.children()]))
            number_of[id(node)] = self._by_shape.setdefault(shape, len(self._by_shape))
        return number_of[id(formula)]


def shared(formulas: Iterable[Formula]) -> list[Formula]:
    """The formulas, equal sub-formulas (across all of them) made one object each.

    Children come before their parents, so a node is equal to one met before exactly when it
    has the same type and names and the same shared children: a look-up by those, never a
    comparison of two trees node by node."""
    shared_of: dict[int, Formula] = {}  # id of each node met (all kept alive by ``given``)
    by_shape: dict[tuple, Formula] = {}
    given, result = [], []
    for formula in formulas:
        given.append(formula)
        stack: list[tuple[Formula, bool]] = [(formula, False)]
        while stack:
            node, children_done = stack.pop()
            if id(node) in shared_of:
                continue
            if not children_done:
                stack.append((node, True))
                stack.extend((child, False) for child in reversed(node.children())
                             if id(child) not in shared_of)
                continue
            shape = (type(node), node._scalars(),
                     tuple(id(shared_of[id(child)]) for child in node.children()))
            if shape not in by_shape:
                by_shape[shape] = _rebuilt(node, shared_of)
            shared_of[id(node)] = by_shape[shape]
        result.append(shared_of[id(formula)])
    return result
