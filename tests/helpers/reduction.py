"""A second evaluation path for dynamic formulas: rewrite ``[!φ]ψ`` and ``[E:e]ψ`` away by the
reduction axioms, then evaluate the static formula that remains.

The axioms (announcements and event models, innermost operator first):

- ``[!φ]p ↔ (φ → p)``, ``[!φ]¬ψ ↔ (φ → ¬[!φ]ψ)``, ``[!φ](ψ ∧ χ) ↔ [!φ]ψ ∧ [!φ]χ``,
  ``[!φ]□_a ψ ↔ (φ → □_a (φ → [!φ]ψ))`` for □ in K, B, D_G;
- ``[E,e]p ↔ (pre(e) → post_e(p))``, ``[E,e]¬ψ ↔ (pre(e) → ¬[E,e]ψ)``, conjunctions distribute,
  ``[E,e]□_a ψ ↔ (pre(e) → ∧_{e R_a f} □_a [E,f]ψ)`` with R_a the event model's relation of the
  same kind as □ (belief for B), and ``[E]ψ ↔ ∧_{e designated} [E,e]ψ``.

Common knowledge and common belief have no reduction axiom in this language: formulas with them
under a dynamic operator are not rewritten (``reduce`` raises ``NotReducible``). Preconditions and
postconditions must themselves be static.
"""

from __future__ import annotations

from collections.abc import Mapping

from del_core.models.events import EventModel
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    AtomicFormula,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Top,
)

__all__ = ["NotReducible", "reduce"]


class NotReducible(Exception):
    """The formula has common knowledge or common belief under a dynamic operator."""


def _conjunction(parts: list[Formula]) -> Formula:
    if not parts:
        return Top()
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def _static(formula: Formula) -> Formula:
    """The formula with K_w, E_G, ->, <->, | written with ¬, ∧, K, B, D (same truth)."""
    match formula:
        case AtomicFormula() | Top() | Bottom():
            return formula
        case Not(operand):
            return Not(_static(operand))
        case And(operands):
            return And(tuple(_static(item) for item in operands))
        case Or(operands):
            return Not(And(tuple(Not(_static(item)) for item in operands)))
        case Implies(left, right):
            return Not(And((_static(left), Not(_static(right)))))
        case Iff(left, right):
            a, b = _static(left), _static(right)
            return And((Not(And((a, Not(b)))), Not(And((b, Not(a))))))
        case Knows(agent, operand):
            return Knows(agent, _static(operand))
        case Believes(agent, operand):
            return Believes(agent, _static(operand))
        case KnowsWhether(agent, operand):
            inner = _static(operand)
            return Not(And((Not(Knows(agent, inner)), Not(Knows(agent, Not(inner))))))
        case EverybodyKnows(group, operand):
            inner = _static(operand)
            return _conjunction([Knows(agent, inner) for agent in group])
        case DistributedKnowledge(group, operand):
            return DistributedKnowledge(group, _static(operand))
        case CommonKnowledge(group, operand):
            return CommonKnowledge(group, _static(operand))
        case CommonBelief(group, operand):
            return CommonBelief(group, _static(operand))
    raise TypeError(f"not a static formula: {formula!r}")


def _after_announcement(announced: Formula, formula: Formula) -> Formula:
    """[!announced]formula for a static, normalised ``formula`` (¬, ∧, K, B, D, atoms)."""
    def guard(inner: Formula) -> Formula:  # φ → inner
        return Not(And((announced, Not(inner))))

    match formula:
        case AtomicFormula() | Top() | Bottom():
            return guard(formula)
        case Not(operand):
            return guard(Not(_after_announcement(announced, operand)))
        case And(operands):
            return And(tuple(_after_announcement(announced, item) for item in operands))
        case Knows(agent, operand):
            return guard(Knows(agent, guard(_after_announcement(announced, operand))))
        case Believes(agent, operand):
            return guard(Believes(agent, guard(_after_announcement(announced, operand))))
        case DistributedKnowledge(group, operand):
            return guard(DistributedKnowledge(group, guard(_after_announcement(announced,
                                                                                 operand))))
    raise NotReducible(f"no reduction axiom for {type(formula).__name__} after an announcement")


def _after_event(model: EventModel, event: int, formula: Formula) -> Formula:
    """[E,event]formula for a static, normalised ``formula``."""
    pre = _static(model.preconditions[event])

    def guard(inner: Formula) -> Formula:
        return Not(And((pre, Not(inner))))

    match formula:
        case AtomicFormula():
            assigned = model.postconditions[event].get(formula.key)
            return guard(formula if assigned is None else _static(assigned))
        case Top() | Bottom():
            return guard(formula)
        case Not(operand):
            return guard(Not(_after_event(model, event, operand)))
        case And(operands):
            return And(tuple(_after_event(model, event, item) for item in operands))
        case Knows(agent, operand) | Believes(agent, operand):
            relation = (model.knowledge_relation(agent) if isinstance(formula, Knows)
                        else model.belief_relation(agent))
            box = type(formula)
            return guard(_conjunction([box(agent, _after_event(model, int(f), operand))
                                       for f in relation.successors(event)]))
        case DistributedKnowledge(group, operand):
            successors = set(range(model.n_events))
            for agent in group:
                successors &= set(model.knowledge_relation(agent).successors(event).tolist())
            return guard(_conjunction([DistributedKnowledge(group,
                                                            _after_event(model, f, operand))
                                       for f in sorted(successors)]))
    raise NotReducible(f"no reduction axiom for {type(formula).__name__} after an event")


def reduce(formula: Formula, event_models: Mapping[str, EventModel] | None = None) -> Formula:
    """An equivalent formula without announcements and event-model operators."""
    event_models = event_models or {}
    match formula:
        case Announcement(announced, operand):
            return _after_announcement(reduce(announced, event_models),
                                       _static(reduce(operand, event_models)))
        case AnnouncementDual(announced, operand):
            inner = _after_announcement(reduce(announced, event_models),
                                        Not(_static(reduce(operand, event_models))))
            return Not(inner)
        case EventUpdate(name, event, operand) | EventUpdateDual(name, event, operand):
            model = event_models[name]
            events = list(model.designated) if event is None else [model.event(event)]
            body = _static(reduce(operand, event_models))
            if isinstance(formula, EventUpdateDual):
                body = Not(body)
            boxed = _conjunction([_after_event(model, e, body) for e in events])
            return Not(boxed) if isinstance(formula, EventUpdateDual) else boxed
        case AtomicFormula() | Top() | Bottom():
            return formula
        case Not(operand):
            return Not(reduce(operand, event_models))
        case And(operands):
            return And(tuple(reduce(item, event_models) for item in operands))
        case Or(operands):
            return Or(tuple(reduce(item, event_models) for item in operands))
        case Implies(left, right):
            return Implies(reduce(left, event_models), reduce(right, event_models))
        case Iff(left, right):
            return Iff(reduce(left, event_models), reduce(right, event_models))
        case Knows(agent, operand):
            return Knows(agent, reduce(operand, event_models))
        case Believes(agent, operand):
            return Believes(agent, reduce(operand, event_models))
        case KnowsWhether(agent, operand):
            return KnowsWhether(agent, reduce(operand, event_models))
        case EverybodyKnows(group, operand):
            return EverybodyKnows(group, reduce(operand, event_models))
        case DistributedKnowledge(group, operand):
            return DistributedKnowledge(group, reduce(operand, event_models))
        case CommonKnowledge(group, operand):
            return CommonKnowledge(group, reduce(operand, event_models))
        case CommonBelief(group, operand):
            return CommonBelief(group, reduce(operand, event_models))
    raise TypeError(f"not a formula: {formula!r}")
