"""The initial state of an mA* problem, built as deep builds it (``KripkeState::build_initial``
and ``InitialStateInformation`` in its repository): a finitary S5 model.

- An ``initially`` fluent formula (no modality) describes the actual world; the worlds are every
  valuation of the fluents that satisfies the fluent formulas of the ``initially C(G, ...)``
  statements: ``C(G, φ)`` and ``C(G, B(i, φ))`` make φ hold at every world;
- every agent considers every world possible, except that ``C(G, B(i, φ) | B(i, -φ))`` (i
  knows whether φ) separates, for agent i, the worlds where φ holds from those where it does
  not; ``C(G, -B(i, φ), -B(i, -φ))`` leaves the worlds as they are (deep reads neither kind's
  group G). Each agent's relation is thus a partition;
- the actual world, the one designated, is a world where the fluent formulas hold; where they
  leave fluents open it is the one deep points at, the last it generates: in the alphabetical
  order of the fluents, false at the first fluent where the candidates differ.

A statement of any other form is an error naming its line, as in deep.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import product

import numpy as np

from del_core.budget import Budget
from del_core.errors import ModelError
from del_core.mastar.domain import Declarations, check_formula
from del_core.mastar.parser import Statement
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.operators import boolean_connective
from del_core.syntax.formula import (
    And,
    Atom,
    Believes,
    Bottom,
    CommonKnowledge,
    Formula,
    Not,
    Or,
    Top,
)

__all__ = ["initial_model"]

_FORMS = ("a fluent formula (the actual world), or C([agents], ψ) with ψ a fluent formula, "
          "B(i, φ), B(i, φ) | B(i, -φ) or -B(i, φ), -B(i, -φ) for fluent formulas φ")


def _is_fluent_formula(formula: Formula) -> bool:
    if isinstance(formula, (Atom, Top, Bottom)):
        return True
    if isinstance(formula, Not):
        return _is_fluent_formula(formula.operand)
    return isinstance(formula, (And, Or)) and all(map(_is_fluent_formula, formula.operands))


def _believed(formula: Formula) -> tuple[str, Formula] | None:
    """(i, φ) when ``formula`` is B(i, φ) with φ a fluent formula."""
    if isinstance(formula, Believes) and _is_fluent_formula(formula.operand):
        return formula.agent, formula.operand
    return None


def _knows_whether(formula: Formula) -> tuple[str, Formula] | None:
    """(i, φ) when ``formula`` is B(i, φ) | B(i, -φ), in either order."""
    if not (isinstance(formula, Or) and len(formula.operands) == 2):
        return None
    first, second = map(_believed, formula.operands)
    if first is None or second is None or first[0] != second[0]:
        return None
    if second[1] == Not(first[1]):
        return first
    return second if first[1] == Not(second[1]) else None


def _common_part(part: Formula, everywhere: list[Formula],
                 whether: list[tuple[str, Formula]]) -> bool:
    """Record what one conjunct inside C(...) requires; False for a form deep refuses."""
    believed = _believed(part)
    if _is_fluent_formula(part) or believed is not None:
        everywhere.append(part if believed is None else believed[1])
        return True
    known = _knows_whether(part)
    if known is not None:
        whether.append(known)
        return True
    return isinstance(part, Not) and _believed(part.operand) is not None


def _conjuncts(formula: Formula) -> tuple[Formula, ...]:
    if isinstance(formula, And):
        return tuple(part for operand in formula.operands for part in _conjuncts(operand))
    return (formula,)


def _truth(formula: Formula, columns: dict[str, np.ndarray], count: int) -> np.ndarray:
    """Where a fluent formula holds, over ``count`` valuations given column by column (the
    checker's own connectives, before any model exists)."""
    if isinstance(formula, Atom):
        return columns[formula.name]
    memo = {part: _truth(part, columns, count) for part in formula.children()}
    extension = boolean_connective(formula, memo, count)
    assert extension is not None, formula  # fluent formulas only (checked by _classify)
    return extension


def _valuations(fluents: Sequence[str], everywhere: Sequence[Formula], budget: Budget
                ) -> np.ndarray:
    """Every valuation (a row per world) where the ``everywhere`` formulas hold; the fluents a
    conjunct fixes are not enumerated (as deep skips its initially known fluents)."""
    fixed: dict[str, bool] = {}
    for formula in everywhere:
        for part in _conjuncts(formula):
            inner = part.operand if isinstance(part, Not) else part
            if isinstance(inner, Atom):
                fixed.setdefault(inner.name, not isinstance(part, Not))
    free = [fluent for fluent in fluents if fluent not in fixed]
    budget.check("the initial state", worlds=2 ** len(free), atoms=len(fluents))
    rows = np.array(list(product((False, True), repeat=len(free))), dtype=bool).reshape(
        -1, len(free))
    count = rows.shape[0]
    columns = {fluent: np.full(count, value) for fluent, value in fixed.items()}
    columns |= {fluent: rows[:, k] for k, fluent in enumerate(free)}
    keep = np.logical_and.reduce([_truth(f, columns, count) for f in everywhere]) \
        if everywhere else np.ones(count, dtype=bool)
    return np.column_stack([columns[fluent][keep] for fluent in fluents])


def _partition(agent: str, whether: Sequence[tuple[str, Formula]],
               columns: dict[str, np.ndarray], count: int) -> Partition:
    known = [_truth(formula, columns, count) for who, formula in whether if who == agent]
    if not known:
        return Partition(np.zeros(count, dtype=int))
    labels = np.unique(np.column_stack(known), axis=0, return_inverse=True)[1]
    return Partition(labels.reshape(-1))


def _classify(statements: Sequence[Statement], known: Declarations, source: str
              ) -> tuple[list[Statement], list[Formula], list[tuple[str, Formula]]]:
    """The actual-world statements, the formulas true everywhere, the (agent, φ) pairs."""
    actual, everywhere, whether = [], [], []
    for statement in statements:
        where = f"{source}: line {statement.line}"
        check_formula(statement.formula, known, where)
        for part in _conjuncts(statement.formula):
            if _is_fluent_formula(part):
                actual.append(Statement("initially", statement.line, formula=part))
            elif not (isinstance(part, CommonKnowledge)
                      and all(_common_part(inner, everywhere, whether)
                              for inner in _conjuncts(part.operand))):
                raise ModelError(f"{where}: deep builds no initial state from {part}: an "
                                 f"initially statement is {_FORMS}")
    return actual, everywhere, whether


def initial_model(statements: Sequence[Statement], known: Declarations, source: str,
                  budget: Budget | None = None) -> KripkeModel:
    """The initial pointed model the ``initially`` statements describe (module docstring)."""
    statements = [statement for statement in statements if statement.kind == "initially"]
    actual, everywhere, whether = _classify(statements, known, source)
    budget = budget or Budget()
    valuation = _valuations(known.fluents, everywhere, budget)
    count = valuation.shape[0]
    columns = {fluent: valuation[:, k] for k, fluent in enumerate(known.fluents)}
    pointed = np.flatnonzero(np.logical_and.reduce(
        [_truth(statement.formula, columns, count) for statement in actual])) if actual else (
        np.arange(count))
    if len(pointed) == 0:
        lines = ", ".join(str(line) for line in dict.fromkeys(s.line for s in actual))
        raise ModelError(f"{source}: line {lines}: the actual world's fluents hold at none of "
                         f"the {count} initial worlds the C(...) statements allow")
    order = sorted(range(len(known.fluents)), key=lambda k: known.fluents[k])
    candidates = valuation[pointed][:, order]
    first = np.lexsort(candidates.T[::-1])[0]  # false before true, alphabetical fluents
    knowledge = {agent: _partition(agent, whether, columns, count) for agent in known.agents}
    names = tuple(f"w{k}" for k in range(count))
    return KripkeModel(known.agents, names, known.fluents, valuation, knowledge,
                       (int(pointed[first]),))
