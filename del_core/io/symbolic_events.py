"""Symbolic event-model files (``docs/models.md``, "Symbolic event models"): knowledge and
belief transformers read, validated and written.

A file whose ``format`` is ``knowledge-transformer`` holds the agents, the event vocabulary,
the event law, optional postconditions, each agent's observed event atoms and an optional
designated formula (or ``actual``: the event atoms true in the one designated event);
``belief-transformer`` holds, instead of observables, each agent's relation as a formula over
event atoms and their primed copies ``x'``. Either may add ``beliefs``. Reading needs no BDD
library: the formulas are kept as formulas until an update.

>>> told = {"format": "knowledge-transformer", "agents": ["a", "b"],
...         "event_vocabulary": ["x"], "law": "x <-> p", "observables": {"a": ["x"], "b": []}}
>>> symbolic_event_model_from_dict(told).to_event_model().event_names
('x0', 'x1')
>>> symbolic_event_model_from_dict(told | {"observables": {"a": ["y"], "b": []}}, source="t.json")
Traceback (most recent call last):
    ...
del_core.errors.ModelError: t.json: observables.a: 'y' is not an event atom
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import IO, Any

from del_core.errors import DelError
from del_core.io.sources import MAX_INPUT_SIZE, Source
from del_core.io.validation import _child, _read_agents, _Reader
from del_core.models.symbolic_events import (
    BeliefTransformer,
    KnowledgeTransformer,
    SymbolicEventModel,
)

__all__ = ["TRANSFORMER_FORMATS", "dumps_symbolic_event_model", "load_symbolic_event_model",
           "save_symbolic_event_model", "symbolic_event_model_from_dict",
           "symbolic_event_model_to_dict"]

TRANSFORMER_FORMATS = ("knowledge-transformer", "belief-transformer")
"""The values of ``format`` that mark a symbolic event-model file."""

_COMMON = ("format", "agents", "event_vocabulary", "law", "postconditions", "beliefs",
           "designated", "actual")
_PER_AGENT = {"knowledge-transformer": "observables", "belief-transformer": "relations"}


def _strings(reader: _Reader, value: object, path: str) -> list[str]:
    """An array of atoms, each checked to be one (its place named otherwise)."""
    items = reader.array(value, path, "an array of atoms")
    atoms = []
    for index, item in enumerate(items):
        place = f"{path}[{index}]"
        atoms.append(reader.atom_key(reader.string(item, place, "a string (an atom)"), place))
    return atoms


def _formulas(reader: _Reader, value: object, path: str, what: str) -> dict[str, str]:
    entries = reader.object(value, path, f"an object ({what} -> formula)")
    return {key: reader.string(text, _child(path, key), "a string (a formula)")
            for key, text in entries.items()}


def _relations(reader: _Reader, value: object, path: str, agents: tuple[str, ...]
               ) -> dict[str, str]:
    """Agent -> relation text, every agent known and every text a formula once ``x'`` is
    read as ``x__primed`` (the place and the text as written named otherwise)."""
    from del_core.syntax.primed import parse_primed

    texts = _formulas(reader, value, path, "agent")
    for agent, text in texts.items():
        if agent not in agents:
            raise reader.error(_child(path, agent), f"unknown agent {agent!r}")
        try:
            parse_primed(text)
        except DelError as error:
            raise reader.syntax_error(_child(path, agent), "relation", text, error) from None
    return texts


def _read(reader: _Reader, data: Mapping[str, Any]) -> SymbolicEventModel:
    kind = data["format"]
    per_agent = _PER_AGENT[kind]
    reader.keys(data, "", (*_COMMON, per_agent),
                ("format", "agents", "event_vocabulary", "law", per_agent))
    agents = _read_agents(reader, data["agents"], "agents")
    events = _strings(reader, data["event_vocabulary"], "event_vocabulary")
    law = reader.formula(data["law"], "law")
    post = {reader.atom_key(key, _child("postconditions", key)): reader.formula(
        text, _child("postconditions", key)) for key, text in _formulas(
        reader, data.get("postconditions", {}), "postconditions", "atom").items()}
    designated = reader.formula(data["designated"], "designated") if "designated" in data \
        else None
    actual = _strings(reader, data["actual"], "actual") if "actual" in data else None
    belief = _relations(reader, data.get("beliefs", {}), "beliefs", agents)
    if kind == "knowledge-transformer":
        entries = reader.object(data[per_agent], per_agent, "an object (agent -> atoms)")
        observables = {agent: _strings(reader, names, _child(per_agent, agent))
                       for agent, names in entries.items()}
    else:
        relations = _relations(reader, data[per_agent], per_agent, agents)
    try:  # what is left to check is the transformer's own: its messages begin with the place
        if kind == "knowledge-transformer":
            return KnowledgeTransformer(agents, events, law, observables=observables,
                                        postconditions=post, designated=designated,
                                        actual=actual, belief=belief)
        return BeliefTransformer(agents, events, law, relations=relations, postconditions=post,
                                 designated=designated, actual=actual, belief=belief)
    except DelError as error:
        place, separator, reason = str(error).partition(": ")
        raise (reader.error(place, reason) if separator else reader.error("", str(error))
               ) from None


def symbolic_event_model_from_dict(data: Mapping[str, Any], *, source: str = "<dict>"
                                   ) -> SymbolicEventModel:
    """Validate a decoded symbolic event-model file and build the transformer; a
    ``ModelError`` names ``source`` and the place."""
    reader = _Reader(source)
    reader.object(data, "", "a JSON object (a symbolic event model)")
    if data.get("format") not in TRANSFORMER_FORMATS:
        raise reader.error("format", f"expected one of "
                           f"{', '.join(map(repr, TRANSFORMER_FORMATS))}, got "
                           f"{data.get('format')!r}")
    return _read(reader, data)


def load_symbolic_event_model(source: Source, *, name: str | None = None,
                              max_input_size: int = MAX_INPUT_SIZE) -> SymbolicEventModel:
    """Read a symbolic event-model file (a path, an open file or ``-``)."""
    from del_core.io.sources import _read_json

    display, data = _read_json(source, name, max_input_size)
    return symbolic_event_model_from_dict(data, source=display)


def symbolic_event_model_to_dict(model: SymbolicEventModel) -> dict[str, Any]:
    """The transformer as the dict of its file (reading it gives an equal transformer)."""
    def relation(formula: object) -> str:
        return str(formula).replace("__primed", "'")

    knowledge = isinstance(model, KnowledgeTransformer)
    data: dict[str, Any] = {
        "format": "knowledge-transformer" if knowledge else "belief-transformer",
        "agents": list(model.agents),
        "event_vocabulary": list(model.event_vocabulary),
        "law": str(model.law),
    }
    if model.postconditions:
        data["postconditions"] = {atom: str(f) for atom, f in model.postconditions.items()}
    if isinstance(model, KnowledgeTransformer):
        data["observables"] = {agent: list(model.observables[agent]) for agent in model.agents}
    else:
        assert isinstance(model, BeliefTransformer)
        data["relations"] = {agent: relation(model.relations[agent]) for agent in model.agents}
    if model.belief:
        data["beliefs"] = {agent: relation(f) for agent, f in model.belief.items()}
    data["designated"] = str(model.designated)
    return data


def dumps_symbolic_event_model(model: SymbolicEventModel) -> str:
    """The file's text: deterministic JSON, one member per line."""
    from del_core.io.structure_writing import json_layout

    return json_layout(symbolic_event_model_to_dict(model), 0) + "\n"


def save_symbolic_event_model(model: SymbolicEventModel,
                              target: str | os.PathLike | IO[str]) -> None:
    """Write the transformer's file (atomically, as ``save_model``)."""
    from del_core.io.writing import _write_atomically

    _write_atomically(dumps_symbolic_event_model(model), target)
