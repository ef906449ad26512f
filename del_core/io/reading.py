"""Reading Kripke models and event models from decoded JSON, validating everything before a
model is built (``docs/models.md``)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from del_core.budget import Budget
from del_core.errors import DelError
from del_core.io.flat import _check_strings, _first_repeat, _Flat, _flatten, _indices
from del_core.io.sources import (
    MAX_INPUT_SIZE,
    Source,
    _collection_paused,
    _decode,
    _read_json,
    _read_text,
    _source_name,
)
from del_core.io.validation import (
    _EVENT_KEYS,
    _EVENT_MODEL_KEYS,
    _EVENT_MODEL_REQUIRED,
    _MODEL_KEYS,
    _MODEL_REQUIRED,
    _RELATION_KINDS,
    _SURROGATE,
    _WORLD_NAME,
    _child,
    _item,
    _read_agents,
    _Reader,
)
from del_core.messages import quoted
from del_core.models.events import EventModel, agents_difference
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import Formula, Top, is_name
from del_core.syntax.parser import atom_key

__all__ = [
    "ModelFile",
    "event_model_from_dict",
    "load_event_model",
    "load_model",
    "load_model_file",
    "model_file_from_dict",
    "model_from_dict",
]

# -- the result of loading a model file -----------------------------------------------------------


@dataclass(frozen=True)
class ModelFile:
    """What a model file holds: the Kripke model and the event models of its optional
    ``event_models`` entry (name -> event model, in file order; formulas say ``[NAME:e]φ``)."""

    model: KripkeModel
    event_models: Mapping[str, EventModel] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "event_models", MappingProxyType(dict(self.event_models)))


# -- the parts of a file --------------------------------------------------------------------------


def _read_worlds(reader: _Reader, value: object, path: str, budget: Budget
                 ) -> tuple[tuple[str, ...], tuple[str, ...], np.ndarray]:
    """World names, atom keys (sorted) and the valuation matrix, once the budget allows it."""
    worlds = reader.object(value, path, "an object (world name -> atoms true there)")
    if not worlds:
        raise reader.error(path, "empty; a model needs at least one world")
    names = tuple(worlds)
    _check_budget(reader, budget, path, worlds=len(names))
    if not all(map(_WORLD_NAME.fullmatch, names)):
        bad = next(name for name in names if not _WORLD_NAME.fullmatch(name))
        reason = "is empty" if not bad else "contains white space"
        raise reader.error(path, f"world name {quoted(bad)} {reason} (a world name is any "
                           "non-empty string without white space)")
    if _SURROGATE.search("".join(names)):
        bad = next(name for name in names if _SURROGATE.search(name))
        raise reader.error(path, f"world name {quoted(bad)} is not valid Unicode text (it holds "
                           "a lone surrogate, which has no UTF-8 encoding)")
    flat = _flatten(reader, list(worlds.values()), lambda world: _child(path, names[world]),
                    "an array (the atoms true there)")
    _check_strings(reader, flat, "a string (an atom)")
    key_of = _atom_keys(reader, flat)
    atoms = tuple(sorted(set(key_of.values())))
    _check_budget(reader, budget, path, worlds=len(names), atoms=len(atoms))
    column_of_key = {key: column for column, key in enumerate(atoms)}
    column_of = {text: column_of_key[key] for text, key in key_of.items()}
    columns = np.fromiter(map(column_of.__getitem__, flat.items), dtype=np.int64,
                          count=len(flat.items))
    rows = np.repeat(np.arange(len(names), dtype=np.int64), flat.lengths)
    repeat = _first_repeat(rows * max(len(atoms), 1) + columns)
    if repeat is not None:
        later, earlier = repeat
        raise reader.error(flat.path(later), f"atom {quoted(atoms[columns[later]])} listed twice "
                           f"(also at {flat.path(earlier)})")
    valuation = np.zeros((len(names), len(atoms)), dtype=bool)
    valuation[rows, columns] = True
    return names, atoms, valuation


def _atom_keys(reader: _Reader, flat: _Flat) -> dict[str, str]:
    """The valuation key of each distinct atom text, in one pass (the place of a text in the
    file is looked up only when it does not parse)."""
    key_of: dict[str, str] = {}
    for text in dict.fromkeys(flat.items):
        try:
            key_of[text] = atom_key(text)
        except DelError:
            reader.atom_key(text, flat.path(flat.items.index(text)))  # raises, with its place
            raise
    return key_of


def _check_budget(reader: _Reader, budget: Budget, path: str, *, worlds: int, atoms: int = 0,
                  relation_entries: int = 0) -> None:
    """Refuse, before building it, a model the budget does not allow."""
    budget.check(f"{reader.source}: {path}: the model", worlds=worlds, atoms=atoms,
                 relation_entries=relation_entries)


def _relation_entries(value: object) -> int:
    """How many entries the relation given by a decoded ``{"partition": ...}`` or
    ``{"edges": ...}`` will store: its edges, or one per world for a partition (0 for what is
    not a relation: validating it names the problem)."""
    if isinstance(value, Mapping) and isinstance(value.get("edges"), list):
        return len(value["edges"])
    if isinstance(value, Mapping) and isinstance(value.get("partition"), list):
        return sum(len(block) for block in value["partition"] if isinstance(block, list))
    return 0


def _read_partition(reader: _Reader, value: object, path: str, index: Mapping[str, int],
                    kind: str) -> Partition:
    blocks = reader.array(value, path, f"an array of blocks (arrays of {kind} names)")
    flat = _flatten(reader, blocks, lambda block: _item(path, block),
                    f"an array (a block of {kind} names)")
    empty = np.flatnonzero(flat.lengths == 0)
    if empty.size:
        raise reader.error(_item(path, int(empty[0])), "empty block")
    members = _indices(reader, flat, index, kind)
    repeat = _first_repeat(members)
    if repeat is not None:
        later, earlier = repeat
        name = flat.items[later]
        if flat.owner(later) == flat.owner(earlier):
            reason = f"{kind} {quoted(name)} listed twice in one block"
        else:
            reason = f"{kind} {quoted(name)} is in two blocks"
        raise reader.error(flat.path(later), f"{reason} (also at {flat.path(earlier)})")
    if members.size < len(index):
        covered = np.zeros(len(index), dtype=bool)
        covered[members] = True
        missing = list(index)[int(np.flatnonzero(~covered)[0])]
        raise reader.error(path, f"{kind} {quoted(missing)} is in no block (the blocks must cover "
                           f"every {kind} exactly once)")
    labels = np.empty(len(index), dtype=np.int64)
    labels[members] = np.repeat(np.arange(len(blocks), dtype=np.int64), flat.lengths)
    return Partition(labels)


def _read_edges(reader: _Reader, value: object, path: str, index: Mapping[str, int],
                kind: str) -> SparseRelation:
    edges = reader.array(value, path, f"an array of edges (pairs of {kind} names)")
    pair = f"a pair [from, to] of {kind} names"
    flat = _flatten(reader, edges, lambda edge: _item(path, edge), pair)
    wrong = np.flatnonzero(flat.lengths != 2)
    if wrong.size:
        position = int(wrong[0])
        count = int(flat.lengths[position])
        raise reader.error(_item(path, position), f"expected {pair}, got an array of {count} "
                           f"item{'' if count == 1 else 's'}")
    ends = _indices(reader, flat, index, kind).reshape(-1, 2)
    n = len(index)
    repeat = _first_repeat(ends[:, 0] * n + ends[:, 1])
    if repeat is not None:
        later, earlier = repeat
        raise reader.error(_item(path, later), f"edge {json.dumps(list(edges[later]))} listed "
                           f"twice (also at {_item(path, earlier)})")
    return SparseRelation.from_pairs(ends[:, 0], ends[:, 1], n)


def _read_relation(reader: _Reader, value: object, path: str, index: Mapping[str, int],
                   kind: str) -> Relation:
    relation = reader.object(value, path, 'an object ({"partition": ...} or {"edges": ...})')
    for key in relation:
        if key not in _RELATION_KINDS:
            raise reader.error(_child(path, key), "unknown key (a relation is given by "
                               "'partition' or 'edges')")
    if len(relation) != 1:
        reason = "both given" if relation else "missing"
        raise reader.error(path, f"'partition' or 'edges': {reason}; give exactly one")
    if "partition" in relation:
        return _read_partition(reader, relation["partition"], _child(path, "partition"), index,
                               kind)
    return _read_edges(reader, relation["edges"], _child(path, "edges"), index, kind)


def _read_relations(reader: _Reader, value: object, path: str, agents: Sequence[str],
                    index: Mapping[str, int], kind: str, required: bool
                    ) -> dict[str, Relation]:
    relations = reader.object(value, path, "an object (agent -> relation)")
    for agent in relations:
        if agent not in agents:
            raise reader.error(_child(path, agent), f"unknown agent {quoted(agent)}")
    if required:
        for agent in agents:
            if agent not in relations:
                raise reader.error(path, f"agent {quoted(agent)} has no relation")
    return {agent: _read_relation(reader, relations[agent], _child(path, agent), index, kind)
            for agent in agents if agent in relations}


def _read_designated(reader: _Reader, value: object, path: str, index: Mapping[str, int],
                     kind: str) -> tuple[int, ...]:
    designated = reader.array(value, path, f"an array of {kind} names")
    if not designated:
        raise reader.error(path, f"empty; a model needs one or more designated {kind}s")
    chosen: dict[int, int] = {}
    for position, name in enumerate(designated):
        place = _item(path, position)
        reader.string(name, place, f"a string (a {kind} name)")
        if name not in index:
            raise reader.error(place, f"unknown {kind} {quoted(name)}")
        if index[name] in chosen:
            raise reader.error(place, f"{kind} {quoted(name)} listed twice (also at "
                               f"{_item(path, chosen[index[name]])})")
        chosen[index[name]] = position
    return tuple(chosen)


def _read_event(reader: _Reader, value: object, path: str
                ) -> tuple[Formula, dict[str, Formula]]:
    event = reader.object(value, path, 'an object ({"pre": ..., "post": {...}})')
    reader.keys(event, path, _EVENT_KEYS, ())
    precondition = reader.formula(event["pre"], _child(path, "pre")) if "pre" in event else Top()
    postcondition: dict[str, Formula] = {}
    if "post" in event:
        post_path = _child(path, "post")
        post = reader.object(event["post"], post_path, "an object (atom -> formula)")
        written: dict[str, str] = {}
        for text, formula in post.items():
            key = reader.atom_key(text, _child(post_path, text), "postcondition atom")
            if key in written:
                raise reader.error(post_path, f"atom {quoted(key)} assigned twice (as "
                                   f"{quoted(written[key])} and {quoted(text)})")
            written[key] = text
            postcondition[key] = reader.formula(formula, _child(post_path, text))
    return precondition, postcondition


def _read_event_model(reader: _Reader, value: object, path: str,
                      model_agents: Sequence[str] | None = None) -> EventModel:
    data = reader.object(value, path, "an object (an event model)")
    if not path and "worlds" in data and "events" not in data:
        raise reader.error("", "this is a Kripke model, not an event model (it has 'worlds' "
                           "and no 'events'): give it to del-check as MODEL, or read it with "
                           "load_model")
    reader.keys(data, path, _EVENT_MODEL_KEYS, _EVENT_MODEL_REQUIRED)
    agents_path = _child(path, "agents")
    agents = _read_agents(reader, data["agents"], agents_path)
    difference = "" if model_agents is None else agents_difference(agents, model_agents)
    if difference:
        raise reader.error(agents_path, difference)
    events_path = _child(path, "events")
    events = reader.object(data["events"], events_path, "an object (event name -> event)")
    if not events:
        raise reader.error(events_path, "empty; an event model needs at least one event")
    for name in events:
        if not is_name(name):
            raise reader.error(events_path, f"invalid event name {quoted(name)} (event names are "
                               "[A-Za-z][A-Za-z0-9_]*, as in formulas [E:e])")
    read = [_read_event(reader, events[name], _child(events_path, name)) for name in events]
    index = {name: position for position, name in enumerate(events)}
    knowledge = _read_relations(reader, data["relations"], _child(path, "relations"), agents,
                                index, "event", required=True)
    belief = {}
    if "beliefs" in data:
        belief = _read_relations(reader, data["beliefs"], _child(path, "beliefs"), agents,
                                 index, "event", required=False)
    designated = _read_designated(reader, data["designated"], _child(path, "designated"),
                                  index, "event")
    return EventModel(
        agents=agents,
        event_names=tuple(events),
        preconditions=tuple(pre for pre, _ in read),
        postconditions=tuple(post for _, post in read),
        knowledge=knowledge,
        designated=designated,
        belief=belief,
    )


def _read_event_models(reader: _Reader, data: Mapping[str, Any], agents: tuple[str, ...]
                       ) -> dict[str, EventModel]:
    """A file's ``event_models`` (name -> event model), each over ``agents``; none without."""
    event_models: dict[str, EventModel] = {}
    if "event_models" in data:
        entries = reader.object(data["event_models"], "event_models",
                                "an object (name -> event model)")
        for name, entry in entries.items():
            if not is_name(name):
                raise reader.error("event_models", f"invalid event model name {quoted(name)} "
                                   "(names are [A-Za-z][A-Za-z0-9_]*, as in formulas [E:e])")
            event_models[name] = _read_event_model(reader, entry, _child("event_models", name),
                                                   agents)
    return event_models


def _read_model_file(reader: _Reader, value: object, budget: Budget) -> ModelFile:
    data = reader.object(value, "", "a JSON object (a Kripke model)")
    if "events" in data and "worlds" not in data:
        raise reader.error("", "this is an event model, not a Kripke model (it has 'events' "
                           "and no 'worlds'): give it to del-check with --update, or read it "
                           "with load_event_model")
    reader.keys(data, "", _MODEL_KEYS, _MODEL_REQUIRED)
    agents = _read_agents(reader, data["agents"], "agents")
    names, atoms, valuation = _read_worlds(reader, data["worlds"], "worlds", budget)
    given = [relation for key in ("relations", "beliefs") if isinstance(data.get(key), Mapping)
             for relation in data[key].values()]
    _check_budget(reader, budget, "relations", worlds=len(names), atoms=len(atoms),
                  relation_entries=sum(map(_relation_entries, given)))
    index = {name: position for position, name in enumerate(names)}
    knowledge = _read_relations(reader, data["relations"], "relations", agents, index, "world",
                                required=True)
    belief = {}
    if "beliefs" in data:
        belief = _read_relations(reader, data["beliefs"], "beliefs", agents, index, "world",
                                 required=False)
    designated = _read_designated(reader, data["designated"], "designated", index, "world")
    event_models = _read_event_models(reader, data, agents)
    model = KripkeModel(agents=agents, world_names=names, atoms=atoms, valuation=valuation,
                        knowledge=knowledge, designated=designated, belief=belief)
    return ModelFile(model, event_models)


def load_model_file(source: Source, *, name: str | None = None,
                    max_input_size: int = MAX_INPUT_SIZE, budget: Budget | None = None
                    ) -> ModelFile:
    """Read a model file: its Kripke model and the event models of its ``event_models`` entry.

    ``source`` is a path, an open file or ``"-"`` (standard input); ``name`` is how errors
    name the file (default: the path as given, ``<stdin>`` for ``"-"``). Raises ``ModelError``
    naming the file, the place inside it and what is wrong: an ``InputTooLargeError`` for an
    input of more than ``max_input_size`` bytes, which is read no further. A model larger than
    ``budget`` (default: ``Budget()``) is a ``BudgetError``, raised before it is built.
    """
    display = _source_name(source, name)
    text = _read_text(source, display, max_input_size)
    with _collection_paused():
        data = _decode(text, display)
        loaded = _read_model_file(_Reader(display), data, budget or Budget())
        del data  # freed by reference counting, before the collector would walk it
    return loaded


def load_model(source: Source, *, name: str | None = None,
               max_input_size: int = MAX_INPUT_SIZE, budget: Budget | None = None
               ) -> KripkeModel:
    """Read the Kripke model of a model file (its event models are validated, then dropped);
    the arguments as for ``load_model_file``."""
    return load_model_file(source, name=name, max_input_size=max_input_size,
                           budget=budget).model


def load_event_model(source: Source, *, name: str | None = None,
                     max_input_size: int = MAX_INPUT_SIZE) -> EventModel:
    """Read an event-model file (``docs/models.md``, "Event model"); errors and the size limit
    as for models."""
    display, data = _read_json(source, name, max_input_size)
    return _read_event_model(_Reader(display), data, "")


def model_file_from_dict(data: Mapping[str, Any], *, source: str = "<dict>",
                         budget: Budget | None = None) -> ModelFile:
    """Validate a decoded model file (a dict as ``json.load`` gives) and build its models;
    errors name ``source`` as the file; ``budget`` as for ``load_model_file``."""
    with _collection_paused():
        return _read_model_file(_Reader(source), data, budget or Budget())


def model_from_dict(data: Mapping[str, Any], *, source: str = "<dict>",
                    budget: Budget | None = None) -> KripkeModel:
    """The Kripke model of a decoded model file (see ``model_file_from_dict``)."""
    return model_file_from_dict(data, source=source, budget=budget).model


def event_model_from_dict(data: Mapping[str, Any], *, source: str = "<dict>") -> EventModel:
    """Validate a decoded event-model file and build the event model."""
    return _read_event_model(_Reader(source), data, "")
