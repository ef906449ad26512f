"""The announcements and updates of the command line, applied in order to a Kripke model
(product update) or to a knowledge structure (its symbolic transformers): one loop for both."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from del_core.cli.arguments import StepKind
from del_core.cli.errors import UsageError, described
from del_core.errors import DelError

if TYPE_CHECKING:
    from del_core.cli.loading import Plan
    from del_core.models.kripke import KripkeModel
    from del_core.symbolic.structures import Structure

__all__ = ["apply_steps"]

#: How many world names a message lists.
_NAMES_SHOWN = 3

_Step = Callable[[object, StepKind, object], object]


def _explicit_step(plan: Plan) -> _Step:
    """One step on a Kripke model: a public announcement or a product update."""
    from del_core.semantics.update import announce, product_update

    def step(model: object, kind: StepKind, payload: object) -> object:
        if kind is StepKind.ANNOUNCE:
            return announce(model, payload, event_models=plan.event_models,  # type: ignore[arg-type]
                            budget=plan.budget)
        event_model, event = payload  # type: ignore[misc]
        if hasattr(event_model, "to_event_model"):  # a symbolic event model: list its events
            event_model = event_model.to_event_model()
        return product_update(model, event_model, event=event,  # type: ignore[arg-type]
                              event_models=plan.event_models, budget=plan.budget)

    return step


def _symbolic_step(plan: Plan) -> _Step:
    """One step on a knowledge structure: its announcement or its update transformer."""
    from del_core.symbolic.transformers import announce, update

    def step(structure: object, kind: StepKind, payload: object) -> object:
        if kind is StepKind.ANNOUNCE:
            return announce(structure, payload,  # type: ignore[arg-type]
                            event_models=plan.event_models)
        event_model, event = payload  # type: ignore[misc]
        return update(structure, event_model, event=event,  # type: ignore[arg-type]
                      event_models=plan.event_models)

    return step


def apply_steps(plan: Plan, minimize: bool = False, world: str | None = None
                ) -> tuple[KripkeModel | Structure, str | None]:
    """The model (or structure) after every announcement and update, in order, contracted
    after each step when ``minimize``; and, when the world ``world`` is in the first model but
    not in the final one, what made it go (for the error message)."""
    model: object = plan.model
    if not plan.steps:
        return plan.model, None
    from del_core.cli.loading import is_structure

    step = _symbolic_step(plan) if is_structure(model) else _explicit_step(plan)
    if minimize:
        from del_core.semantics.bisimulation import contract
    gone: str | None = None
    for label, kind, payload in plan.steps:
        before = model
        try:
            model = step(model, kind, payload)
        except DelError as error:
            raise UsageError(f"{label}: {described(error)}") from None
        after_step = model
        if minimize:
            model = contract(model)  # type: ignore[arg-type]
        if gone is None and world is not None and world in before.world_names:  # type: ignore[attr-defined]
            gone = _how_world_went(world, label, kind, after_step, model)  # type: ignore[arg-type]
    return model, gone  # type: ignore[return-value]


def _how_world_went(world: str, label: str, kind: StepKind, after_step: KripkeModel,
                    model: KripkeModel) -> str | None:
    """Why ``world`` of the model before a step is not in ``model`` after it (None if it is):
    the step removed it, renamed it (a product update names its copies ``world.event``), or
    ``--minimize`` merged it with a bisimilar world."""
    if world in model.world_names:
        return None
    if world in after_step.world_names:
        return f"--minimize after {label} merged it with a bisimilar world"
    copies = [name for name in model.world_names if name.rpartition(".")[0] == world]
    if kind is StepKind.UPDATE and copies:
        shown = ", ".join(map(repr, copies[:_NAMES_SHOWN])) + (
            ", ..." if len(copies) > _NAMES_SHOWN else "")
        return f"{label} renamed it: its copies are {shown}"
    return f"{label} removed it"
