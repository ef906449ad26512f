"""Writing model files: deterministic, readable JSON (one world, one block or one edge per
line), checked to load back as an equal model, through a temporary file; and the general JSON
writer the command line prints its answers with."""

from __future__ import annotations

import json
import os
import re
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import IO, Any

import numpy as np

from del_core.errors import DelError, ModelError, OutputError
from del_core.files import write_atomically
from del_core.io.sources import _collection_paused
from del_core.io.validation import _ATOM_FORMS, _SURROGATE, _WORLD_NAME
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation
from del_core.syntax.formula import is_name
from del_core.syntax.parser import atom_key

__all__ = [
    "dumps_event_model",
    "dumps_model",
    "event_model_to_dict",
    "json_text",
    "model_to_dict",
    "save_event_model",
    "save_model",
]

# -- writing ---------------------------------------------------------------------------------------


def _check_names(agents: Sequence[str], names: Sequence[str], kind: str,
                 valid: Callable[[str], object]) -> None:
    for agent in agents:
        if not is_name(agent):
            raise ModelError(f"cannot save: invalid agent name {agent!r}")
    if not all(isinstance(name, str) and valid(name) for name in names):
        bad = next(name for name in names if not (isinstance(name, str) and valid(name)))
        raise ModelError(f"cannot save: invalid {kind} name {bad!r}")


def _check_atom_keys(keys: Iterable[str]) -> None:
    for key in keys:
        try:
            canonical = atom_key(key)
        except DelError:
            canonical = None
        if canonical != key:
            raise ModelError(f"cannot save: {key!r} is not the valuation key of an atom "
                             f"({_ATOM_FORMS})")


def _check_event_model(event_model: EventModel) -> None:
    _check_names(event_model.agents, event_model.event_names, "event", is_name)
    _check_atom_keys(event_model.changed_atoms())


def _check_model(model: KripkeModel, event_models: Mapping[str, EventModel] | None) -> None:
    """Raise ``ModelError`` unless the model file would load back as an equal model."""
    if not model.designated:
        raise ModelError("cannot save a model with no designated world (the file format needs "
                         "one or more)")
    _check_names(model.agents, model.world_names, "world",
                 lambda name: _WORLD_NAME.fullmatch(name) and not _SURROGATE.search(name))
    used = model.valuation.any(axis=0)
    _check_atom_keys(atom for atom, true in zip(model.atoms, used, strict=True) if true)
    for label, event_model in (event_models or {}).items():
        if not is_name(label):
            raise ModelError(f"cannot save: invalid event model name {label!r}")
        difference = event_model.agents_difference(model.agents)
        if difference:
            raise ModelError(f"cannot save: event model {label!r}: {difference}")
        _check_event_model(event_model)


def _true_atoms(model: KripkeModel, *, quoted: bool = False) -> tuple[list[str], list[int]]:
    """The atoms true in each world (as JSON literals when ``quoted``), flattened in world
    order, each world's sorted, and the offset of each world's run (n + 1 offsets)."""
    order = np.argsort(np.array(model.atoms, dtype=object), kind="stable")
    names = [model.atoms[k] for k in order]
    labels = _quoted(names) if quoted else np.array(names, dtype=object)
    rows, columns = np.nonzero(model.valuation[:, order])
    offsets = np.searchsorted(rows, np.arange(model.n_worlds + 1)).tolist()
    return labels[columns].tolist(), offsets


def _relation_to_dict(relation: Relation, names: np.ndarray) -> dict[str, list[Any]]:
    """A partition as ``{"partition": blocks}`` (blocks by smallest member), any other relation
    as ``{"edges": pairs}`` (sorted)."""
    if isinstance(relation, Partition):
        return {"partition": [names[block].tolist() for block in relation.blocks()]}
    return {"edges": names[relation.edges()].tolist()}


def _event_entries(event_model: EventModel) -> dict[str, dict[str, Any]]:
    """Each event's ``{"pre": ..., "post": {...}}`` (``post`` only when it changes facts)."""
    entries: dict[str, dict[str, Any]] = {}
    for name, pre, post in zip(event_model.event_names, event_model.preconditions,
                               event_model.postconditions, strict=True):
        entry: dict[str, Any] = {"pre": str(pre)}
        if post:
            entry["post"] = {atom: str(formula) for atom, formula in post.items()}
        entries[name] = entry
    return entries


def model_to_dict(model: KripkeModel, *,
                  event_models: Mapping[str, EventModel] | None = None) -> dict[str, Any]:
    """The model (and optional event models) as the dict of a model file.

    Partitions are written as ``partition``, sparse relations as ``edges``; ``beliefs`` only for
    agents with an explicit belief relation; each world lists its true atoms sorted (atoms
    false everywhere are not written), so equal models give equal files. Raises
    ``ModelError`` when the model has no designated world or a name the format cannot hold.
    """
    _check_model(model, event_models)
    names = np.array(model.world_names, dtype=object)
    atoms, offsets = _true_atoms(model)
    result: dict[str, Any] = {
        "agents": list(model.agents),
        "worlds": {name: atoms[offsets[w]:offsets[w + 1]]
                   for w, name in enumerate(model.world_names)},
        "relations": {a: _relation_to_dict(model.knowledge[a], names) for a in model.agents},
    }
    if model.belief:
        result["beliefs"] = {a: _relation_to_dict(model.belief[a], names)
                             for a in model.agents if a in model.belief}
    result["designated"] = names[list(model.designated)].tolist()
    if event_models:
        result["event_models"] = {label: _event_model_dict(event_model)
                                  for label, event_model in event_models.items()}
    return result


def _event_model_dict(event_model: EventModel) -> dict[str, Any]:
    names = np.array(event_model.event_names, dtype=object)
    result: dict[str, Any] = {
        "agents": list(event_model.agents),
        "events": _event_entries(event_model),
        "relations": {a: _relation_to_dict(event_model.knowledge[a], names)
                      for a in event_model.agents},
    }
    if event_model.belief:
        result["beliefs"] = {a: _relation_to_dict(event_model.belief[a], names)
                             for a in event_model.agents if a in event_model.belief}
    result["designated"] = names[list(event_model.designated)].tolist()
    return result


def event_model_to_dict(event_model: EventModel) -> dict[str, Any]:
    """The event model as the dict of an event-model file (``pre`` always written, ``post``
    only when the event changes facts)."""
    _check_event_model(event_model)
    return _event_model_dict(event_model)


# The text is laid out with one space of indent per level, as in the specification's examples,
# but with one world, one block, one edge or one event per line. Worlds and relations are
# written by joining pre-quoted names (one join per relation, no Python work per block), which
# keeps saving a 2^16-world model well under a second.

_PLAIN_STRING = re.compile(r'[^"\\\x00-\x1f]*')


def _quote(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)


def _quoted(names: Sequence[str]) -> np.ndarray:
    """Each name as a JSON string literal, in an object array (for fancy indexing)."""
    if all(map(_PLAIN_STRING.fullmatch, names)):
        literals = [f'"{name}"' for name in names]
    else:
        literals = [_quote(name) for name in names]
    array = np.empty(len(literals), dtype=object)
    array[:] = literals
    return array


def _object_text(members: Iterable[tuple[str, str]], depth: int) -> str:
    """An object, one member (a quoted key and its text) per line."""
    indent = " " * (depth + 1)
    lines = [f"{indent}{key}: {value}" for key, value in members]
    if not lines:
        return "{}"
    return "{\n" + ",\n".join(lines) + "\n" + " " * depth + "}"


def _rows_text(items: np.ndarray, lengths: np.ndarray, depth: int) -> str:
    """An array of non-empty arrays of quoted strings, one inner array per line: the items in
    order, ``lengths`` of them per inner array."""
    if lengths.size == 0:
        return "[]"
    indent = " " * (depth + 1)
    separators = np.full(items.size, ", ", dtype=object)
    separators[np.cumsum(lengths) - 1] = f"],\n{indent}["
    separators[-1] = "]"
    tokens = np.empty(2 * items.size, dtype=object)
    tokens[0::2] = items
    tokens[1::2] = separators
    return f"[\n{indent}[" + "".join(tokens.tolist()) + "\n" + " " * depth + "]"


def _relation_text(relation: Relation, quoted: np.ndarray, depth: int) -> str:
    if isinstance(relation, Partition):
        order = np.argsort(relation.labels, kind="stable")
        rows = _rows_text(quoted[order], np.bincount(relation.labels), depth + 1)
        return _object_text([('"partition"', rows)], depth)
    edges = relation.edges()
    rows = _rows_text(quoted[edges.reshape(-1)], np.full(len(edges), 2), depth + 1)
    return _object_text([('"edges"', rows)], depth)


def _relations_members(agents: Sequence[str], knowledge: Mapping[str, Relation],
                       belief: Mapping[str, Relation], quoted: np.ndarray, depth: int
                       ) -> list[tuple[str, str]]:
    """The ``relations`` member and, when some agent has one, the ``beliefs`` member."""
    members = [('"relations"', _object_text(
        [(_quote(a), _relation_text(knowledge[a], quoted, depth + 2)) for a in agents],
        depth + 1))]
    if belief:
        members.append(('"beliefs"', _object_text(
            [(_quote(a), _relation_text(belief[a], quoted, depth + 2))
             for a in agents if a in belief], depth + 1)))
    return members


def _event_model_members(event_model: EventModel, depth: int) -> list[tuple[str, str]]:
    """The members of an event model's object at ``depth``: agents, events, relations,
    beliefs (if any) and designated events."""
    quoted = _quoted(event_model.event_names)
    events = _object_text([(_quote(name), json.dumps(entry, ensure_ascii=False))
                           for name, entry in _event_entries(event_model).items()], depth + 1)
    return [
        ('"agents"', json.dumps(list(event_model.agents), ensure_ascii=False)),
        ('"events"', events),
        *_relations_members(event_model.agents, event_model.knowledge, event_model.belief,
                            quoted, depth),
        ('"designated"', "[" + ", ".join(quoted[list(event_model.designated)]) + "]"),
    ]


def _event_model_text(event_model: EventModel, depth: int) -> str:
    return _object_text(_event_model_members(event_model, depth), depth)


def _model_text(model: KripkeModel, event_models: Mapping[str, EventModel] | None) -> str:
    quoted = _quoted(model.world_names)
    atoms, offsets = _true_atoms(model, quoted=True)
    worlds = _object_text(
        ((name, "[" + ", ".join(atoms[start:stop]) + "]")
         for name, start, stop in zip(quoted.tolist(), offsets[:-1], offsets[1:], strict=True)),
        1)
    members = [
        ('"agents"', json.dumps(list(model.agents), ensure_ascii=False)),
        ('"worlds"', worlds),
        *_relations_members(model.agents, model.knowledge, model.belief, quoted, 0),
        ('"designated"', "[" + ", ".join(quoted[list(model.designated)]) + "]"),
    ]
    if event_models:
        members.append(('"event_models"', _object_text(
            [(_quote(label), _event_model_text(event_model, 2))
             for label, event_model in event_models.items()], 1)))
    return _object_text(members, 0) + "\n"


def dumps_model(model: KripkeModel, *,
                event_models: Mapping[str, EventModel] | None = None) -> str:
    """The model file's text: deterministic JSON, one world, block or edge per line (equal
    models give equal text; ``json.loads`` of it equals ``model_to_dict``).

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
    ...                     {"a": Partition.total(2)}, (0,))
    >>> print(dumps_model(model), end="")
    {
     "agents": ["a"],
     "worlds": {
      "w0": ["p"],
      "w1": []
     },
     "relations": {
      "a": {
       "partition": [
        ["w0", "w1"]
       ]
      }
     },
     "designated": ["w0"]
    }
    """
    _check_model(model, event_models)
    with _collection_paused():
        return _model_text(model, event_models)


def dumps_event_model(event_model: EventModel) -> str:
    """The event-model file's text: deterministic JSON, one event, block or edge per line."""
    _check_event_model(event_model)
    return _event_model_text(event_model, 0) + "\n"


def _write_atomically(text: str, target: str | os.PathLike | IO[str]) -> None:
    """Write ``text`` to a stream, or to a file through a temporary file in the same folder
    that replaces it only when complete (an error never leaves a half-written file; a link is
    followed to the file it names; a device or a folder is refused)."""
    if not isinstance(target, (str, os.PathLike)):
        target.write(text)
        return
    if isinstance(target, str) and target == "-":
        sys.stdout.write(text)
        return
    try:
        write_atomically(target, text.encode("utf-8"))
    except OutputError as error:
        raise ModelError(str(error)) from None


def save_model(model: KripkeModel, target: str | os.PathLike | IO[str], *,
               event_models: Mapping[str, EventModel] | None = None) -> None:
    """Write the model (and optional event models) as a model file; loading it gives an equal
    model. ``target`` is a path (written atomically), ``"-"`` (stdout) or a text stream."""
    _write_atomically(dumps_model(model, event_models=event_models), target)


def save_event_model(event_model: EventModel, target: str | os.PathLike | IO[str]) -> None:
    """Write the event model as an event-model file (atomically, as ``save_model``)."""
    _write_atomically(dumps_event_model(event_model), target)


# -- any JSON value, as the command line prints it ---------------------------------------------


class _Encoded(str):
    """JSON text already encoded (a piece of punctuation or a key), as opposed to a value."""


def json_text(value: object) -> str:
    """``json.dumps(value, indent=1, ensure_ascii=False)``, without recursion: the explanation
    of a formula nested thousands of levels deep nests twice as deep in JSON.

    >>> print(json_text({"holds": False, "worlds": ["w0"], "path": []}))
    {
     "holds": false,
     "worlds": [
      "w0"
     ],
     "path": []
    }
    """
    pieces: list[str] = []
    stack: list[tuple[object, int]] = [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, _Encoded):
            pieces.append(item)
            continue
        if isinstance(item, (dict, list)) and item:
            opening, closing = ("{", "}") if isinstance(item, dict) else ("[", "]")
            indent = "\n" + " " * (depth + 1)
            members = item.items() if isinstance(item, dict) else ((None, v) for v in item)
            parts: list[tuple[object, int]] = []
            for index, (key, member) in enumerate(members):
                prefix = ("," if index else "") + indent
                if key is not None:
                    prefix += json.dumps(key, ensure_ascii=False) + ": "
                parts += [(_Encoded(prefix), depth), (member, depth + 1)]
            parts.append((_Encoded("\n" + " " * depth + closing), depth))
            pieces.append(opening)
            stack.extend(reversed(parts))
            continue
        pieces.append(json.dumps(item, ensure_ascii=False))
    return "".join(pieces)
