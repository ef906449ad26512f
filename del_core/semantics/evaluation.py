"""The evaluation order both model checkers share: an iterative post-order walk over the
distinct sub-formulas of a formula, in which a dynamic modality moves its operand to the
checker of the announced or updated model.

A backend supplies the operations (:class:`Evaluation`): its memo of values by sub-formula, the
checker a dynamic modality evaluates its operand in, and the computation of one node from its
operands' values. The explicit checker (:mod:`del_core.semantics.checker`, boolean arrays over
worlds) and the symbolic one (:mod:`del_core.symbolic.checker`, BDDs) differ only there.

The walk keeps an explicit stack of (checker, formula, expanded) items, so formulas thousands of
levels deep need no recursion, and each distinct sub-formula is computed once per checker.
(:func:`del_core.syntax.analysis.subformulas` gives the same order for one model; here an
operand of ``[!φ]ψ`` or ``[E:e]ψ`` belongs to another checker's memo, hence a walk of its own.)
"""

from __future__ import annotations

from collections.abc import MutableMapping
from typing import Any, Protocol, TypeVar

from del_core.syntax.formula import (
    Announcement,
    AnnouncementDual,
    EventUpdate,
    EventUpdateDual,
    Formula,
)

__all__ = ["DYNAMIC", "Evaluation", "evaluate", "prerequisites"]

DYNAMIC = (Announcement, AnnouncementDual, EventUpdate, EventUpdateDual)
"""The modalities whose operand is evaluated on another model."""

Value = TypeVar("Value")


class Evaluation(Protocol[Value]):
    """What a checker gives the walk: its memo, the checker of a dynamic modality's model, and
    the storing of one node's value computed from its operands' (already in the memos)."""

    _memo: MutableMapping[Formula, Value]

    def _inner(self, node: Formula) -> Any:
        """The checker (an ``Evaluation`` too) that a dynamic modality's operand is evaluated
        by."""

    def _store(self, node: Formula, inner: Any) -> None:
        """Compute ``node``'s value (``inner`` is the checker of a dynamic modality, else None)
        and put it in the memo."""


def prerequisites(node: Formula) -> tuple[Formula, ...]:
    """The sub-formulas evaluated on the same model before ``node``: its children, except that
    a dynamic modality's operand belongs to the announced or updated model."""
    if isinstance(node, (Announcement, AnnouncementDual)):
        return (node.announced,)
    if isinstance(node, (EventUpdate, EventUpdateDual)):
        return ()
    return node.children()


def evaluate(checker: Evaluation[Value], formula: Formula) -> Value:
    """The value of ``formula`` in ``checker``: post-order over the distinct sub-formulas not
    yet in the memos, so each is computed once per checker."""
    memo = checker._memo
    known = memo.get(formula)
    if known is not None:
        return known
    if not isinstance(formula, DYNAMIC) and all(child in memo for child in formula.children()):
        checker._store(formula, None)  # the common case: one node over evaluated operands
        return memo[formula]
    stack: list[tuple[Evaluation[Value], Formula, bool]] = [(checker, formula, False)]
    while stack:
        context, node, expanded = stack.pop()
        memo = context._memo
        if node in memo:
            continue
        if not expanded:
            stack.append((context, node, True))
            stack.extend((context, child, False)
                         for child in reversed(prerequisites(node)) if child not in memo)
            continue
        inner = context._inner(node) if isinstance(node, DYNAMIC) else None
        if inner is not None and node.operand not in inner._memo:  # type: ignore[attr-defined]
            stack.append((context, node, True))
            stack.append((inner, node.operand, False))  # type: ignore[attr-defined]
            continue
        context._store(node, inner)
    return checker._memo[formula]
