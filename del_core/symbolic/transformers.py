"""Updates of structures (SMCDEL's knowledge and belief transformers): the public update
F ⊗ E with an event model, and the public announcement, each checking first that a designated
state survives. The product itself is :mod:`del_core.symbolic.product`.

:meth:`~del_core.symbolic.product.Product.back` maps the BDD of a formula after the update
to the states before it, for one event: ``[E:e]ψ`` is pre(e) → back(ψ, e).

>>> from del_core.models.event_builders import factual_change_event
>>> from del_core.syntax.formula import Atom, Not
>>> from del_core.symbolic.structures import KnowledgeStructure
>>> light = KnowledgeStructure(["on"], "true", {"a": ["on"]}, actual=[])
>>> flip = factual_change_event({"on": Not(Atom("on"))}, ("a",))
>>> after = update(light, flip)
>>> after.check("on & K_a on"), len(after.hidden), after.n_worlds
(True, 1, 2)

A symbolic event model is applied without listing its events: here a coin is tossed (event
atom ``x``), the new value of ``on`` is the coin's, and only ``a`` sees the coin.

>>> from del_core.models.symbolic_events import KnowledgeTransformer
>>> toss = KnowledgeTransformer(["a"], ["x"], "true", observables={"a": ["x"]},
...                             postconditions={"on": "x"})
>>> update(light, toss).check("Kw_a on"), update(light, toss).n_worlds
(True, 4)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from del_core.errors import UpdateError
from del_core.models.symbolic_events import SymbolicEventModel
from del_core.symbolic.checker import SymbolicChecker
from del_core.symbolic.manager import manager
from del_core.symbolic.product import Product, transform
from del_core.symbolic.structures import Structure
from del_core.syntax.formula import Formula, as_formula

if TYPE_CHECKING:
    from del_core.models.events import EventModel

__all__ = ["Product", "announce", "transform", "update"]


def update(structure: Structure, event_model: EventModel | SymbolicEventModel, *,
           event: str | None = None,
           event_models: Mapping[str, EventModel] | None = None) -> Structure:
    """The update F ⊗ E with every designated event of E, or the one named ``event``; E is an
    event model or a symbolic one (a knowledge or belief transformer, applied without listing
    its events).

    Raises ``UpdateError`` when no designated state survives or when the agents differ."""
    if isinstance(event_model, SymbolicEventModel):
        if event is not None:
            raise UpdateError(f"a symbolic event model's events have no names ({event!r}): "
                              "its designated formula chooses them")
        from del_core.symbolic.transformer_product import transform_symbolic

        checker = SymbolicChecker(structure, event_models)
        after = transform_symbolic(structure, event_model, checker.extension)
        if after.designated == manager().false:
            raise UpdateError("no designated world survives: the event law holds for no "
                              "designated event at any designated world")
        return after
    if event is not None:
        event_model = event_model.with_designated([event])
    checker = SymbolicChecker(structure, event_models)
    product = transform(structure, event_model, checker.extension)
    if product.structure.designated == manager().false:
        events = ", ".join(f"{event_model.event_names[e]!r} ({event_model.preconditions[e]})"
                           for e in event_model.designated)
        which = events if len(event_model.designated) == 1 else f"each of {events}"
        raise UpdateError(f"no designated world survives: the precondition of {which} is false "
                          "at every designated world")
    return product.structure


def announce(structure: Structure, formula: Formula | str, *,
             event_models: Mapping[str, EventModel] | None = None) -> Structure:
    """The public announcement of φ: the law becomes θ ∧ φ, the designated states those where
    φ holds. Raises ``UpdateError`` when φ is false at every designated state.

    >>> from del_core.symbolic.structures import KnowledgeStructure
    >>> coin = KnowledgeStructure(["p"], "true", {"a": []}, actual=["p"])
    >>> announce(coin, "p").check("K_a p")
    True
    """
    announced = as_formula(formula)
    holds = SymbolicChecker(structure, event_models).extension(announced)
    if (structure.designated & holds) == manager().false:
        raise UpdateError(f"cannot announce {announced}: it is false at every designated world")
    return structure.restricted(holds)
