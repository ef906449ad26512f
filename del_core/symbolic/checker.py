"""The symbolic model checker: the extension of a formula on a structure, as a BDD over its
variables (SMCDEL's ``bddOf``).

``SymbolicChecker(structure).extension(φ)`` is the BDD of the states where φ holds; only its
values on the states of the law matter. Each distinct sub-formula is translated once (a memo
per checker), by an iterative post-order walk with an explicit stack, so formulas thousands of
levels deep are fine and a formula that repeats a sub-formula builds its BDD once:

- atoms are variables (false when the structure does not have them), connectives are BDD
  operations;
- ``K_a``, ``B_a``, ``D_G`` are the structure's boxes (quantification over the unobserved
  variables, or over primed twins through a relation), ``Kw_a φ`` is ``K_a φ | K_a !φ``
  (for an atom on a knowledge structure one quantification of the law), ``E_G`` a
  conjunction;
- ``C_G φ`` and ``CB_G φ`` are greatest fixed points: X = ∧_{a∈G} □_a(φ ∧ X), from X = ⊤;
- ``[!φ]ψ`` is φ → ψ evaluated on the structure with law θ ∧ φ, ``<!φ>ψ`` φ ∧ ψ there;
- ``[E:e]ψ`` evaluates ψ on the product with the event model E
  (:mod:`del_core.symbolic.product`) and maps its BDD back to the states before, event
  by event.

>>> from del_core.symbolic.structures import KnowledgeStructure
>>> coin = KnowledgeStructure(["p"], "true", {"a": [], "b": ["p"]}, actual=["p"])
>>> checker = SymbolicChecker(coin)
>>> checker.check("K_b p"), checker.check("K_a p"), checker.valid("C_{a,b} (K_b p | K_b !p)")
(True, False, True)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING

from del_core.errors import DelError, ModelError
from del_core.semantics.evaluation import evaluate
from del_core.symbolic.boolean import boolean_function, connective, fold
from del_core.symbolic.manager import manager
from del_core.symbolic.product import transform
from del_core.symbolic.structures import Structure
from del_core.syntax.formula import (
    Announcement,
    AnnouncementDual,
    AtomicFormula,
    Believes,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Knows,
    KnowsWhether,
    as_formula,
)

if TYPE_CHECKING:
    from dd.cudd import Function

    from del_core.models.events import EventModel
    from del_core.symbolic.product import Product
    from del_core.symbolic.structure_base import State

__all__ = ["SymbolicChecker", "boolean_function"]

class SymbolicChecker:
    """A structure and the memo of its sub-formulas' BDDs; structures derived by
    announcements and updates inside formulas get checkers of their own, built once.
    ``event_models`` names the event models that ``[E:e]ψ`` formulas refer to."""

    def __init__(self, structure: Structure,
                 event_models: Mapping[str, EventModel] | None = None) -> None:
        if not isinstance(structure, Structure):
            raise TypeError(f"expected a knowledge or belief structure, got "
                            f"{type(structure).__name__}")
        self._structure = structure
        self._event_models: Mapping[str, EventModel] = MappingProxyType(dict(event_models or {}))
        self._memo: dict[Formula, Function] = {}
        self._announced: dict[Formula, SymbolicChecker] = {}
        self._products: dict[str, tuple[Product, SymbolicChecker]] = {}

    @property
    def structure(self) -> Structure:
        """The structure this checker evaluates formulas on."""
        return self._structure

    @property
    def event_models(self) -> Mapping[str, EventModel]:
        """The event models ``[E:e]ψ`` can name, by name (read-only)."""
        return self._event_models

    # -- queries ----------------------------------------------------------------------------

    def extension(self, formula: Formula | str) -> Function:
        """The BDD of the states where the formula holds (meaningful on the law's states)."""
        return evaluate(self, as_formula(formula))

    def check(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every designated state (a ``ModelError`` if none)."""
        designated = self._structure.designated
        if designated == manager().false:
            raise ModelError("the structure has no designated state")
        return (designated & ~self.extension(formula)) == manager().false

    def valid(self, formula: Formula | str) -> bool:
        """Whether the formula holds at every state of the law."""
        return (self._structure.law & ~self.extension(formula)) == manager().false

    def holds_at(self, world: str | State | Iterable[str], formula: Formula | str) -> bool:
        """Whether the formula holds at one world: its name (``w110``), its state, or the
        atoms true there."""
        state = self._structure.state_of(world)
        return manager().let(state, self.extension(formula)) == manager().true

    def count(self, formula: Formula | str) -> int:
        """How many worlds satisfy the formula."""
        from del_core.symbolic.counting import count_states

        structure = self._structure
        return count_states(structure.law & self.extension(formula), structure.variables)

    def worlds_where(self, formula: Formula | str) -> tuple[str, ...]:
        """The names of the worlds where the formula holds, in binary order (for few)."""
        structure = self._structure
        return tuple(structure.world_name(state)
                     for state in structure.states(self.extension(formula)))

    # -- derived structures, each built once --------------------------------------------------

    def after_announcement(self, announced: Formula | str) -> SymbolicChecker:
        """The checker of the structure restricted by the announced formula (law θ ∧ φ)."""
        announced = as_formula(announced)
        if announced not in self._announced:
            holds = self.extension(announced)
            law = self._structure.law & holds
            inner = (self._structure.restricted(holds) if law != manager().false else None)
            self._announced[announced] = (SymbolicChecker(inner, self._event_models)
                                          if inner is not None else _EmptyChecker())
        return self._announced[announced]

    def event_model(self, name: str) -> EventModel:
        """The event model called ``name`` (a ``ModelError`` naming it if unknown)."""
        try:
            return self._event_models[name]
        except KeyError:
            known = ", ".join(sorted(self._event_models)) or "none given"
            raise ModelError(f"unknown event model {name!r} (known event models: {known})"
                             ) from None

    def after_update(self, name: str) -> tuple[Product, SymbolicChecker]:
        """The product with the event model called ``name`` and its checker (built once)."""
        if name not in self._products:
            event_model = self.event_model(name)
            from del_core.models.events import event_model_cycle

            cycle = event_model_cycle(name, self._event_models)
            if cycle is not None:
                raise ModelError(
                    f"event model {name!r} is defined in terms of itself "
                    f"({' -> '.join(cycle)}): the pre- and postconditions of an event model "
                    "cannot use [E:e] of that event model, directly or through others")
            product = transform(self._structure, event_model, self.extension)
            self._products[name] = (product, SymbolicChecker(product.structure,
                                                             self._event_models))
        return self._products[name]

    def _chosen_events(self, node: EventUpdate | EventUpdateDual, event_model: EventModel
                       ) -> tuple[int, ...]:
        if node.event is None:
            return event_model.designated
        return (event_model.event(node.event),)

    # -- one operator -----------------------------------------------------------------------

    def _store(self, node: Formula, inner: SymbolicChecker | None) -> None:
        """Compute the BDD of ``node`` and keep it in the memo."""
        self._memo[node] = self._compute(node, inner)

    def _compute(self, node: Formula, inner: SymbolicChecker | None) -> Function:
        memo = self._memo
        structure = self._structure
        bdd = manager()
        if isinstance(node, AtomicFormula):
            return bdd.var(node.key) if node.key in structure.variables else bdd.false
        value = connective(node, memo)
        if value is not None:
            return value
        match node:
            case Knows(agent=agent, operand=operand):
                return structure.knows(agent, memo[operand])
            case Believes(agent=agent, operand=operand):
                return structure.believes(agent, memo[operand])
            case KnowsWhether(agent=agent, operand=AtomicFormula() as atom) if (
                    atom.key in structure.variables):
                return structure.knows_whether_variable(agent, atom.key)
            case KnowsWhether(agent=agent, operand=operand):
                return structure.knows_whether(agent, memo[operand])
            case EverybodyKnows(group=group, operand=operand):
                return fold([structure.knows(agent, memo[operand]) for agent in group],
                                 lambda x, y: x & y)
            case DistributedKnowledge(group=group, operand=operand):
                return structure.distributed(group, memo[operand])
            case CommonKnowledge(group=group, operand=operand):
                return _greatest_fixed_point(structure.knows, group, memo[operand])
            case CommonBelief(group=group, operand=operand):
                return _greatest_fixed_point(structure.believes, group, memo[operand])
            case Announcement(announced=announced, operand=operand):
                assert inner is not None
                return ~memo[announced] | inner._memo[operand]
            case AnnouncementDual(announced=announced, operand=operand):
                assert inner is not None
                return memo[announced] & inner._memo[operand]
            case EventUpdate(operand=operand) | EventUpdateDual(operand=operand):
                assert inner is not None
                product, _ = self.after_update(node.model)
                chosen = self._chosen_events(node, product.event_model)
                after = inner._memo[operand]
                if isinstance(node, EventUpdate):
                    parts = [~product.precondition(e) | product.back(after, e) for e in chosen]
                    return fold(parts, lambda x, y: x & y)
                parts = [product.precondition(e) & product.back(after, e) for e in chosen]
                return fold(parts, lambda x, y: x | y)
        raise DelError(f"the symbolic checker cannot evaluate a {type(node).__name__} formula")

    def _inner(self, node: Formula) -> SymbolicChecker:
        if isinstance(node, (Announcement, AnnouncementDual)):
            return self.after_announcement(node.announced)
        assert isinstance(node, (EventUpdate, EventUpdateDual))
        return self.after_update(node.model)[1]


class _EmptyChecker(SymbolicChecker):
    """The checker after an announcement true nowhere: every formula holds vacuously there
    (its value never matters, as ``[!φ]ψ`` is true and ``<!φ>ψ`` false where φ fails)."""

    def __init__(self) -> None:  # no structure: nothing is ever asked of it
        self._memo = _AllTrue()


class _AllTrue(dict):
    """A memo that answers ⊤ for every formula."""

    def __contains__(self, key: object) -> bool:
        return True

    def __missing__(self, key: object) -> Function:
        return manager().true


def _greatest_fixed_point(box: Callable[[str, Function], Function], group: tuple[str, ...],
                          operand: Function) -> Function:
    """νX. ∧_{a∈G} □_a(φ ∧ X): φ along every path of one step or more."""
    current = manager().true
    while True:
        step = operand & current
        following = fold([box(agent, step) for agent in group], lambda x, y: x & y)
        if following == current:
            return current
        current = following
