"""Formulas as disjunctions of conjunctions of *epistemic literals*, for the relaxed planning
graph (:mod:`del_core.planning.relaxation`).

A literal is a formula whose truth the graph tracks as a whole: an atom, a modal formula
(``B_a p``, ``K_a (p & q)``, ``C_{a,b} p``, ...), a negated atom or a negated modal formula,
or any other formula the boolean rewriting does not open (an announcement modality, ``D_G``).
:func:`disjunctive_form` pushes negations inward through the boolean connectives (``->`` and
``<->`` rewritten, ``K?_a φ`` read as ``K_a φ | K_a !φ``) and multiplies out: the formula is
equivalent to the disjunction, over the sets it returns, of the conjunction of each set's
literals. A product with more than :data:`MAX_DISJUNCTS` sets keeps the smallest ones (a
weaker formula, so only a coarser estimate, never a wrong plan).

>>> from del_core.syntax.parser import parse
>>> table = LiteralTable()
>>> form = disjunctive_form(parse("!(p & B_a q) | r"), table)
>>> sorted(sorted(str(table.formulas[k]) for k in part) for part in form)
[['!B_a q'], ['!p'], ['r']]
"""

from __future__ import annotations

from del_core.planning.sharing import ValueNumbers
from del_core.syntax.analysis import atom_keys
from del_core.syntax.formula import (
    And,
    Bottom,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
)

__all__ = ["MAX_DISJUNCTS", "DisjunctiveForm", "LiteralTable", "disjunctive_form"]

#: The most conjunctions a disjunctive form keeps.
MAX_DISJUNCTS = 16

DisjunctiveForm = frozenset[frozenset[int]]
"""A disjunction of conjunctions of literals (their numbers in a :class:`LiteralTable`):
the empty set of sets is false, a set holding the empty set is true."""

TRUE: DisjunctiveForm = frozenset({frozenset()})
FALSE: DisjunctiveForm = frozenset()


class LiteralTable:
    """The literals met so far, each numbered once: ``formulas[k]`` is literal k, and
    ``atoms[k]`` the keys of the atoms it mentions; and the forms of the formulas met."""

    def __init__(self) -> None:
        self.formulas: list[Formula] = []
        self.atoms: list[frozenset[str]] = []
        self.numbers: dict[Formula, int] = {}
        self.mentioning: dict[str, list[int]] = {}
        """The literals that mention each atom ("" for those that mention none)."""
        self.values = ValueNumbers()
        """A number per formula value: literals and forms are found by it, so an equal
        formula of another object (each frame of an action builds its own) finds them
        without a comparison of the two trees."""
        self._by_value: dict[int, int] = {}  # the literal of each value number
        self.forms: dict[tuple[int, bool], DisjunctiveForm] = {}
        """The forms found so far, by the formula's value number."""

    def number(self, literal: Formula) -> int:
        """The number of ``literal``, a new one the first time it is met (an object met
        before is found by identity, without comparing formulas)."""
        value = self.values.number(literal)
        found = self._by_value.get(value)
        if found is None:
            found = self._by_value[value] = self.numbers[literal] = len(self.formulas)
            self.formulas.append(literal)
            self.atoms.append(atom_keys(literal))
            for key in self.atoms[found] or ("",):
                self.mentioning.setdefault(key, []).append(found)
        return found


def conjoin(left: DisjunctiveForm, right: DisjunctiveForm) -> DisjunctiveForm:
    """The conjunction of two forms, multiplied out, at most :data:`MAX_DISJUNCTS` kept."""
    product = {a | b for a in left for b in right}
    if len(product) > MAX_DISJUNCTS:
        product = set(sorted(product, key=lambda part: (len(part), sorted(part)))
                      [:MAX_DISJUNCTS])
    return frozenset(product)


def _rewritten(formula: Formula) -> Formula:
    """``formula`` with its top connective expressed by ``&``, ``|`` and ``!``, when it is
    ``->``, ``<->`` or ``K?``."""
    if isinstance(formula, Implies):
        return Or((Not(formula.left), formula.right))
    if isinstance(formula, Iff):
        return Or((And((formula.left, formula.right)),
                   And((Not(formula.left), Not(formula.right)))))
    if isinstance(formula, KnowsWhether):
        return Or((Knows(formula.agent, formula.operand),
                   Knows(formula.agent, Not(formula.operand))))
    return formula


def disjunctive_form(formula: Formula, table: LiteralTable,
                     positive: bool = True) -> DisjunctiveForm:
    """``formula`` (its negation when not ``positive``) as a disjunction of conjunctions of
    literals numbered in ``table`` (each formula object's form computed once)."""
    key = (table.values.number(formula), positive)
    known = table.forms.get(key)
    if known is None:
        known = table.forms[key] = _form(formula, table, positive)
    return known


def _form(formula: Formula, table: LiteralTable, positive: bool) -> DisjunctiveForm:
    formula = _rewritten(formula)
    if isinstance(formula, Not):
        return disjunctive_form(formula.operand, table, not positive)
    if isinstance(formula, Top | Bottom):
        return TRUE if isinstance(formula, Top) == positive else FALSE
    if isinstance(formula, And | Or):
        parts = [disjunctive_form(part, table, positive) for part in formula.operands]
        if isinstance(formula, And) == positive:
            result = TRUE
            for part in parts:
                result = conjoin(result, part)
            return result
        return conjoin(frozenset().union(*parts), TRUE)
    return frozenset({frozenset({table.number(formula if positive else Not(formula))})})
