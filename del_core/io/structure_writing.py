"""Structure files written (``docs/models.md``, "Knowledge structures"): any knowledge or belief
structure, updated ones included, as a file that reads back as the same structure
(:func:`~del_core.symbolic.comparison.same_structure`).

Hidden variables are written under labels (``h0``, ``h1``, ...; never an atom of the
vocabulary) and read back as fresh variables, placed in the variable order where ``order``
says; each function (law, designated states,
relations) is a formula when it is short and a row of the file's node table ``bdd`` otherwise,
so the file grows with the BDDs, not with the worlds.

>>> from del_core.symbolic.structures import KnowledgeStructure
>>> from del_core.symbolic.transformers import announce
>>> muddy = KnowledgeStructure(["m0", "m1"], "true", {"c0": ["m1"], "c1": ["m0"]},
...                            actual=["m0", "m1"])
>>> structure_to_dict(announce(muddy, "m0 | m1"))["law"]
'm0 | m1'
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from typing import IO, TYPE_CHECKING, Any

from del_core.models.events import EventModel

if TYPE_CHECKING:
    from dd.cudd import Function

    from del_core.symbolic.structures import Structure

__all__ = ["dumps_structure", "json_layout", "save_structure", "structure_to_dict"]

_SHORT = 60
"""The longest nested value (with its indent) written on one line."""


def _hidden_labels(structure: Structure) -> dict[str, str]:
    """Each hidden variable's label: ``h0``, ``h1``, ..., with a prefix no atom starts."""
    prefix = "h"
    while any(atom.startswith(prefix) for atom in structure.vocabulary):
        prefix += "_"
    return {name: f"{prefix}{index}" for index, name in enumerate(structure.hidden)}


def _level_order(structure: Structure) -> list[str]:
    """The structure's variables in the manager's order (where the file's reader places the
    hidden ones again: a law that pairs each event bit with an atom is linear in that order
    and exponential with the hidden variables last)."""
    from del_core.symbolic.manager import manager

    return sorted(structure.variables, key=manager().level_of_var)


def _single_state(structure: Structure, designated: Function) -> list[str] | None:
    """The atoms true in the one designated state, when there is exactly one and no hidden
    variable (what ``actual`` can say); else None."""
    from del_core.symbolic.counting import count_states

    if structure.hidden or count_states(designated, structure.variables) != 1:
        return None
    state = next(structure.states(designated))
    return [atom for atom in structure.vocabulary if state[atom]]


def structure_to_dict(structure: Structure, *,
                      event_models: Mapping[str, EventModel] | None = None) -> dict[str, Any]:
    """The structure (and the event models its formulas may name) as the dict of a structure
    file."""
    from del_core.symbolic.function_json import FunctionWriter
    from del_core.symbolic.manager import primed
    from del_core.symbolic.structures import KnowledgeStructure

    labels = _hidden_labels(structure)
    names = {atom: atom for atom in structure.vocabulary} | labels
    writer = FunctionWriter(names | {primed(v): primed(n) for v, n in names.items()})
    knowledge = isinstance(structure, KnowledgeStructure)
    data: dict[str, Any] = {
        "format": "knowledge-structure" if knowledge else "belief-structure",
        "agents": list(structure.agents),
        "vocabulary": list(structure.vocabulary),
    }
    if labels:
        data["hidden"] = list(labels.values())
        data["order"] = [names[variable] for variable in _level_order(structure)]
    data["law"] = writer.entry(structure.law)
    if knowledge:
        data["observables"] = {agent: [names[name] for name in structure.observables[agent]]
                               for agent in structure.agents}
    else:
        data["relations"] = {agent: writer.entry(structure.relations[agent])  # type: ignore[attr-defined]
                             for agent in structure.agents}
    if structure.belief:
        data["beliefs"] = {agent: writer.entry(structure.belief[agent])
                           for agent in structure.agents if agent in structure.belief}
    if structure.designated != structure.law:
        actual = _single_state(structure, structure.designated)
        if actual is not None:
            data["actual"] = actual
        else:
            data["designated"] = writer.entry(structure.designated)
    if event_models:
        from del_core.io.writing import event_model_to_dict

        data["event_models"] = {name: event_model_to_dict(model)
                                for name, model in event_models.items()}
    if writer.nodes:
        data["bdd"] = writer.nodes
    return data


def json_layout(value: object, depth: int) -> str:
    """JSON with one member of each object per line, and arrays on one line unless they hold
    arrays or objects (node table rows, event lists), then one item per line; a value nested
    in the file that fits in a short line stays on it."""
    pad = " " * (depth + 1)
    compact = json.dumps(value, ensure_ascii=False)
    if depth > 0 and len(compact) + depth <= _SHORT:
        return compact
    if isinstance(value, dict) and value:
        members = [f"{pad}{json.dumps(key)}: {json_layout(item, depth + 1)}"
                   for key, item in value.items()]
        return "{\n" + ",\n".join(members) + "\n" + " " * depth + "}"
    if isinstance(value, list) and any(isinstance(item, (list, dict)) for item in value):
        items = [pad + (json.dumps(item, ensure_ascii=False) if isinstance(item, list)
                        else json_layout(item, depth + 1)) for item in value]
        return "[\n" + ",\n".join(items) + "\n" + " " * depth + "]"
    return json.dumps(value, ensure_ascii=False)


def dumps_structure(structure: Structure, *,
                    event_models: Mapping[str, EventModel] | None = None) -> str:
    """The structure file's text: deterministic JSON, one member per line, one node table row
    per line."""
    return json_layout(structure_to_dict(structure, event_models=event_models), 0) + "\n"


def save_structure(structure: Structure, target: str | os.PathLike | IO[str], *,
                   event_models: Mapping[str, EventModel] | None = None) -> None:
    """Write the structure as a structure file; loading it gives the same structure.
    ``target`` is a path (written atomically), ``"-"`` (stdout) or a text stream."""
    from del_core.io.writing import _write_atomically

    _write_atomically(dumps_structure(structure, event_models=event_models), target)
