"""The warnings of ``del-check``: atoms that occur nowhere in the model (usually typos), and
``--minimize`` with distributed knowledge."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from del_core.cli.arguments import PROGRAM, StepKind
from del_core.messages import quoted_list
from del_core.syntax.formula import Formula

if TYPE_CHECKING:
    from del_core.cli.loading import Plan

__all__ = ["mentions_distributed_knowledge", "unknown_atom_warnings"]


def unknown_atom_warnings(plan: Plan) -> list[str]:
    """One warning per formula (announced or checked) that names an atom neither the model nor
    any event model's postconditions mention: such an atom is false everywhere, and usually a
    typo (``a_0`` for ``a0``)."""
    from del_core.syntax.analysis import atom_keys

    known = set(plan.model.atoms)
    for event_model in plan.event_models.values():
        known |= event_model.changed_atoms()
    labelled: list[tuple[str, Formula]] = []
    for label, kind, payload in plan.steps:
        if kind is StepKind.UPDATE:
            known |= payload[0].changed_atoms()  # type: ignore[index]
        else:
            labelled.append((label, payload))  # type: ignore[arg-type]
    labelled += [(plan.formula_label(index), formula)
                 for index, formula in enumerate(plan.formulas)]
    warnings = []
    keys: dict[int, frozenset[str]] = {}  # by identity: a formula given again is parsed once
    for label, formula in labelled:
        if id(formula) not in keys:
            keys[id(formula)] = atom_keys(formula)
        unknown = sorted(keys[id(formula)] - known)
        if unknown:
            named = quoted_list(unknown)
            verb = "does" if len(unknown) == 1 else "do"
            warnings.append(f"{PROGRAM}: warning: {label}: {_plural('atom', unknown)} {named} "
                            f"{verb} not occur in the model, so "
                            f"{'it is' if len(unknown) == 1 else 'they are'} false everywhere")
    return warnings


def _plural(noun: str, items: Sequence[object]) -> str:
    return noun if len(items) == 1 else noun + "s"


def mentions_distributed_knowledge(formulas: Sequence[Formula]) -> bool:
    """Whether a formula has a ``D_`` operator, whose answers ``--minimize`` can change
    (distributed knowledge is not invariant under bisimulation)."""
    from del_core.syntax.formula import DistributedKnowledge

    return any(isinstance(node, DistributedKnowledge) for f in formulas for node in f.walk())
