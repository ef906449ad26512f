"""JSON files of Kripke models and event models (``docs/models.md``): load, validate, save.

Loading validates everything before a model is built, and every problem is a ``ModelError``
whose message names the file (``<stdin>`` for ``-``), the place inside it and what is wrong::

    muddy.json: relations.bob: unknown agent 'bob'
    muddy.json: relations.a.partition[1][0]: world 'w3' is in two blocks (also at ...)
    muddy.json: line 3, column 7: malformed JSON: Expecting ',' delimiter

Loading is vectorised where the files are large: the valuation and the relations are built by
dictionary lookups and numpy, never by Python work per world beyond one lookup, so a file of
2^16 worlds with 16 partitions (30 MB) loads in under a second. Saving writes deterministic,
readable JSON (one world, one block or one edge per line) through a temporary file in the target
folder that replaces the target only once it is complete. Nothing is ever evaluated or
unpickled: atoms and formulas go through the formula parser.

>>> text = '''{"agents": ["a"], "worlds": {"w0": ["p"], "w1": []},
...            "relations": {"a": {"partition": [["w0", "w1"]]}}, "designated": ["w0"]}'''
>>> model = model_from_dict(json.loads(text))
>>> model.world_names, model.atoms, model.knowledge["a"]
(('w0', 'w1'), ('p',), Partition(blocks=[[0, 1]]))
>>> model_from_dict(json.loads(text) | {"designated": ["w7"]}, source="demo.json")
Traceback (most recent call last):
    ...
del_core.errors.ModelError: demo.json: designated[0]: unknown world 'w7'
"""

from __future__ import annotations

import gc
import json
import os
import re
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from itertools import chain
from pathlib import Path
from types import MappingProxyType
from typing import IO, Any

import numpy as np

from del_core.errors import DelError, ModelError, NotAnAtomError
from del_core.files import write_atomically
from del_core.models.events import EventModel, agents_difference
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation, SparseRelation
from del_core.syntax.formula import Formula, Top, is_name
from del_core.syntax.parser import atom_key, parse

__all__ = [
    "ModelFile",
    "Source",
    "load_model_file",
    "load_model",
    "load_event_model",
    "model_file_from_dict",
    "model_from_dict",
    "event_model_from_dict",
    "model_to_dict",
    "event_model_to_dict",
    "dumps_model",
    "dumps_event_model",
    "save_model",
    "save_event_model",
]

#: Where a model is read from: a path, an open file (text or binary), or ``"-"`` for stdin.
Source = str | os.PathLike | IO[str] | IO[bytes]

_MODEL_KEYS = ("agents", "worlds", "relations", "beliefs", "designated", "event_models")
_MODEL_REQUIRED = ("agents", "worlds", "relations", "designated")
_EVENT_MODEL_KEYS = ("agents", "events", "relations", "beliefs", "designated")
_EVENT_MODEL_REQUIRED = ("agents", "events", "relations", "designated")
_EVENT_KEYS = ("pre", "post")
_RELATION_KINDS = ("partition", "edges")
_WORLD_NAME = re.compile(r"\S+")
#: A lone surrogate: a JSON escape such as "\udcff" decodes to one, but it is no Unicode
#: character and has no UTF-8 encoding, so a name holding one could never be written back.
_SURROGATE = re.compile(r"[\ud800-\udfff]")
_PLAIN_KEY = re.compile(r"[A-Za-z0-9_]+")
_SHOWN_TEXT = 60
_ATOM_FORMS = "an atom is a name p, a predicate track(A1,p11_2) or an observation A1@A2"


# -- the result of loading a model file -----------------------------------------------------------


@dataclass(frozen=True)
class ModelFile:
    """What a model file holds: the Kripke model and the event models of its optional
    ``event_models`` entry (name -> event model, in file order; formulas say ``[NAME:e]φ``)."""

    model: KripkeModel
    event_models: Mapping[str, EventModel] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "event_models", MappingProxyType(dict(self.event_models)))


# -- places inside a file and errors naming them ---------------------------------------------------


def _child(path: str, key: str) -> str:
    """The path of ``key`` inside the object at ``path``: ``relations.a``, ``post["A1@A2"]``."""
    if _PLAIN_KEY.fullmatch(key):
        return f"{path}.{key}" if path else key
    return f"{path}[{json.dumps(key, ensure_ascii=False)}]"


def _item(path: str, index: int) -> str:
    return f"{path}[{index}]"


def _json_type(value: object) -> str:
    """The JSON name of a decoded value's type, with its article."""
    if isinstance(value, Mapping):
        return "an object"
    if isinstance(value, (list, tuple)):
        return "an array"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if value is None:
        return "null"
    return f"a Python {type(value).__name__}"


class _DuplicateKeyObject(dict):
    """A decoded JSON object that repeated a key; the error is raised where it is visited, so
    that it can name its place in the file."""

    duplicate_key: str


def _object_from_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """``object_pairs_hook`` of the decoder: a dict, marked when a key is repeated."""
    result = dict(pairs)
    if len(result) == len(pairs):
        return result
    seen: set[str] = set()
    for key, _ in pairs:
        if key in seen:
            break
        seen.add(key)
    marked = _DuplicateKeyObject(result)
    marked.duplicate_key = key
    return marked


@dataclass(frozen=True)
class _Reader:
    """Validation helpers bound to the name of the file being read."""

    source: str

    def error(self, path: str, reason: str) -> ModelError:
        return ModelError(f"{self.source}: {path}: {reason}" if path else
                          f"{self.source}: {reason}")

    def object(self, value: object, path: str, what: str = "an object") -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.error(path, f"expected {what}, got {_json_type(value)}")
        if isinstance(value, _DuplicateKeyObject):
            raise self.error(path, f"duplicate key {value.duplicate_key!r}")
        for key in value:
            if not isinstance(key, str):
                raise self.error(path, f"key {key!r} is not a string")
        return value

    def array(self, value: object, path: str, what: str = "an array") -> Sequence[Any]:
        if not isinstance(value, (list, tuple)):
            raise self.error(path, f"expected {what}, got {_json_type(value)}")
        return value

    def string(self, value: object, path: str, what: str = "a string") -> str:
        if not isinstance(value, str):
            raise self.error(path, f"expected {what}, got {_json_type(value)}")
        return value

    def keys(self, data: Mapping[str, Any], path: str, allowed: Sequence[str],
             required: Sequence[str]) -> None:
        for key in data:
            if key not in allowed:
                raise self.error(_child(path, key),
                                 f"unknown key (expected one of: {', '.join(allowed)})")
        for key in required:
            if key not in data:
                raise self.error(path, f"missing key {key!r}")

    def syntax_error(self, path: str, what: str, text: str, error: Exception) -> ModelError:
        """A formula or atom that does not parse, with the parser's line, column and caret."""
        shown = text if len(text) <= _SHOWN_TEXT else text[:_SHOWN_TEXT - 3] + "..."
        return self.error(path, f"{what} {shown!r} does not parse: {error}")

    def atom_key(self, text: str, path: str, what: str = "atom") -> str:
        """The valuation key of an atom's text (``A2 @ A1`` -> ``A1@A2``)."""
        try:
            return atom_key(text)
        except NotAnAtomError:
            raise self.error(path, f"{text!r} is not an atom ({_ATOM_FORMS})") from None
        except DelError as error:
            raise self.syntax_error(path, what, text, error) from None

    def formula(self, value: object, path: str) -> Formula:
        text = self.string(value, path, "a string (a formula)")
        try:
            return parse(text)
        except (DelError, ValueError) as error:
            raise self.syntax_error(path, "formula", text, error) from None


# -- flattened arrays of arrays -------------------------------------------------------------------


@dataclass(frozen=True)
class _Flat:
    """A list of lists flattened: ``items`` in file order, the offset of each list, and
    ``place(i)``, the path of list i (computed only when an error needs it)."""

    items: list[Any]
    offsets: np.ndarray
    place: Callable[[int], str]

    @property
    def lengths(self) -> np.ndarray:
        return np.diff(self.offsets)

    def owner(self, position: int) -> int:
        """The index of the list holding flat item ``position``."""
        return int(np.searchsorted(self.offsets, position, side="right")) - 1

    def path(self, position: int) -> str:
        """The path of flat item ``position``: ``worlds.w0[2]``."""
        owner = self.owner(position)
        return _item(self.place(owner), position - int(self.offsets[owner]))


def _flatten(reader: _Reader, lists: Sequence[Any], place: Callable[[int], str],
             what: str) -> _Flat:
    """Check every entry is an array and flatten them (C-speed checks; a loop only on error)."""
    if not set(map(type, lists)) <= {list, tuple}:
        for position, value in enumerate(lists):
            reader.array(value, place(position), what)
    lengths = np.fromiter(map(len, lists), dtype=np.int64, count=len(lists))
    offsets = np.zeros(len(lists) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    return _Flat(list(chain.from_iterable(lists)), offsets, place)


def _check_strings(reader: _Reader, flat: _Flat, what: str) -> None:
    if set(map(type, flat.items)) <= {str}:
        return
    for position, value in enumerate(flat.items):
        reader.string(value, flat.path(position), what)


def _first_repeat(codes: np.ndarray) -> tuple[int, int] | None:
    """The first position (in order) whose code occurred before, and that earlier position."""
    if codes.size < 2:
        return None
    order = np.argsort(codes, kind="stable")
    ordered = codes[order]
    repeats = np.flatnonzero(ordered[1:] == ordered[:-1]) + 1
    if repeats.size == 0:
        return None
    later = int(order[repeats].min())
    earlier = int(np.flatnonzero(codes == codes[later])[0])
    return later, earlier


def _indices(reader: _Reader, flat: _Flat, index: Mapping[str, int], kind: str) -> np.ndarray:
    """Map the flat names to indices (one dictionary lookup each); the first item that is not
    a string or not a known name is an error at its place."""
    try:
        return np.fromiter(map(index.__getitem__, flat.items), dtype=np.int64,
                           count=len(flat.items))
    except (KeyError, TypeError):
        for position, name in enumerate(flat.items):
            reader.string(name, flat.path(position), f"a string (a {kind} name)")
            if name not in index:
                raise reader.error(flat.path(position), f"unknown {kind} {name!r}") from None
        raise


# -- the parts of a file --------------------------------------------------------------------------


def _read_agents(reader: _Reader, value: object, path: str) -> tuple[str, ...]:
    agents = reader.array(value, path)
    seen: dict[str, int] = {}
    for position, agent in enumerate(agents):
        place = _item(path, position)
        reader.string(agent, place, "a string (an agent name)")
        if not is_name(agent):
            raise reader.error(place, f"invalid agent name {agent!r} (names are "
                               "[A-Za-z][A-Za-z0-9_]*, not a keyword, not beginning with K_, "
                               "B_, Kw_, E_, C_, D_ or CB_)")
        if agent in seen:
            raise reader.error(place, f"duplicate agent {agent!r} (also at "
                               f"{_item(path, seen[agent])})")
        seen[agent] = position
    return tuple(agents)


def _read_worlds(reader: _Reader, value: object, path: str
                 ) -> tuple[tuple[str, ...], tuple[str, ...], np.ndarray]:
    """World names, atom keys (sorted) and the valuation matrix."""
    worlds = reader.object(value, path, "an object (world name -> atoms true there)")
    if not worlds:
        raise reader.error(path, "empty; a model needs at least one world")
    names = tuple(worlds)
    if not all(map(_WORLD_NAME.fullmatch, names)):
        bad = next(name for name in names if not _WORLD_NAME.fullmatch(name))
        reason = "is empty" if not bad else "contains white space"
        raise reader.error(path, f"world name {bad!r} {reason} (a world name is any non-empty "
                           "string without white space)")
    if _SURROGATE.search("".join(names)):
        bad = next(name for name in names if _SURROGATE.search(name))
        raise reader.error(path, f"world name {bad!r} is not valid Unicode text (it holds a lone "
                           "surrogate, which has no UTF-8 encoding)")
    flat = _flatten(reader, list(worlds.values()), lambda world: _child(path, names[world]),
                    "an array (the atoms true there)")
    _check_strings(reader, flat, "a string (an atom)")
    key_of = {text: reader.atom_key(text, flat.path(flat.items.index(text)))
              for text in dict.fromkeys(flat.items)}
    atoms = tuple(sorted(set(key_of.values())))
    column_of_key = {key: column for column, key in enumerate(atoms)}
    column_of = {text: column_of_key[key] for text, key in key_of.items()}
    columns = np.fromiter(map(column_of.__getitem__, flat.items), dtype=np.int64,
                          count=len(flat.items))
    rows = np.repeat(np.arange(len(names), dtype=np.int64), flat.lengths)
    repeat = _first_repeat(rows * max(len(atoms), 1) + columns)
    if repeat is not None:
        later, earlier = repeat
        raise reader.error(flat.path(later), f"atom {atoms[columns[later]]!r} listed twice "
                           f"(also at {flat.path(earlier)})")
    valuation = np.zeros((len(names), len(atoms)), dtype=bool)
    valuation[rows, columns] = True
    return names, atoms, valuation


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
            reason = f"{kind} {name!r} listed twice in one block"
        else:
            reason = f"{kind} {name!r} is in two blocks"
        raise reader.error(flat.path(later), f"{reason} (also at {flat.path(earlier)})")
    if members.size < len(index):
        covered = np.zeros(len(index), dtype=bool)
        covered[members] = True
        missing = list(index)[int(np.flatnonzero(~covered)[0])]
        raise reader.error(path, f"{kind} {missing!r} is in no block (the blocks must cover "
                           f"every {kind} exactly once)")
    labels = np.empty(len(index), dtype=np.int64)
    labels[members] = np.repeat(np.arange(len(blocks), dtype=np.int64), flat.lengths)
    return Partition(labels)


def _read_edges(reader: _Reader, value: object, path: str, index: Mapping[str, int],
                kind: str) -> SparseRelation:
    import scipy.sparse as sp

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
    matrix = sp.csr_matrix((np.ones(len(ends), dtype=bool), (ends[:, 0], ends[:, 1])),
                           shape=(n, n))
    return SparseRelation(matrix)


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
            raise reader.error(_child(path, agent), f"unknown agent {agent!r}")
    if required:
        for agent in agents:
            if agent not in relations:
                raise reader.error(path, f"agent {agent!r} has no relation")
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
            raise reader.error(place, f"unknown {kind} {name!r}")
        if index[name] in chosen:
            raise reader.error(place, f"{kind} {name!r} listed twice (also at "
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
                raise reader.error(post_path, f"atom {key!r} assigned twice (as {written[key]!r} "
                                   f"and {text!r})")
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
            raise reader.error(events_path, f"invalid event name {name!r} (event names are "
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


def _read_model_file(reader: _Reader, value: object) -> ModelFile:
    data = reader.object(value, "", "a JSON object (a Kripke model)")
    if "events" in data and "worlds" not in data:
        raise reader.error("", "this is an event model, not a Kripke model (it has 'events' "
                           "and no 'worlds'): give it to del-check with --update, or read it "
                           "with load_event_model")
    reader.keys(data, "", _MODEL_KEYS, _MODEL_REQUIRED)
    agents = _read_agents(reader, data["agents"], "agents")
    names, atoms, valuation = _read_worlds(reader, data["worlds"], "worlds")
    index = {name: position for position, name in enumerate(names)}
    knowledge = _read_relations(reader, data["relations"], "relations", agents, index, "world",
                                required=True)
    belief = {}
    if "beliefs" in data:
        belief = _read_relations(reader, data["beliefs"], "beliefs", agents, index, "world",
                                 required=False)
    designated = _read_designated(reader, data["designated"], "designated", index, "world")
    event_models: dict[str, EventModel] = {}
    if "event_models" in data:
        entries = reader.object(data["event_models"], "event_models",
                                "an object (name -> event model)")
        for name, entry in entries.items():
            if not is_name(name):
                raise reader.error("event_models", f"invalid event model name {name!r} (names "
                                   "are [A-Za-z][A-Za-z0-9_]*, as in formulas [E:e])")
            event_models[name] = _read_event_model(reader, entry, _child("event_models", name),
                                                   agents)
    model = KripkeModel(agents=agents, world_names=names, atoms=atoms, valuation=valuation,
                        knowledge=knowledge, designated=designated, belief=belief)
    return ModelFile(model, event_models)


# -- reading sources -------------------------------------------------------------------------------


def _source_name(source: Source, name: str | None) -> str:
    if name is not None:
        return name
    if isinstance(source, str) and source == "-":
        return "<stdin>"
    if isinstance(source, (str, os.PathLike)):
        return os.fspath(source)
    stream_name = getattr(source, "name", None)
    return stream_name if isinstance(stream_name, str) else "<stream>"


def _read_text(source: Source, display: str) -> str:
    """The text of the source, decoded as UTF-8 (a leading byte-order mark is allowed)."""
    try:
        if isinstance(source, str) and source == "-":
            stream = sys.stdin
            if stream is None:  # the process was started with standard input closed
                raise ModelError(f"{display}: cannot read the file: standard input is closed")
            raw: str | bytes = stream.buffer.read() if hasattr(stream, "buffer") else stream.read()
        elif isinstance(source, (str, os.PathLike)):
            raw = Path(source).read_bytes()
        else:
            raw = source.read()
    except OSError as error:
        raise ModelError(f"{display}: cannot read the file: {error.strerror or error}"
                         ) from None
    except UnicodeDecodeError as error:  # a text stream with a strict decoder
        raise ModelError(f"{display}: not UTF-8 text ({error.reason})") from None
    if isinstance(raw, str):
        return raw
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        column = error.start - (raw.rfind(b"\n", 0, error.start) + 1) + 1
        raise ModelError(f"{display}: line {line}, column {column}: not UTF-8 text (byte "
                         f"0x{raw[error.start]:02x} cannot be decoded)") from None


@contextmanager
def _collection_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector while millions of small lists and strings are made
    (decoding a 2^16-world file is several times faster without its passes)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _integer(text: str) -> int | float:
    """``parse_int`` of the decoder: the integer, or a float for one too long for Python's
    integer conversion limit (4300 digits), which would otherwise escape as a ``ValueError``.
    The format has no numbers, so either is reported as "a number" at its place."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def _decode(text: str, display: str) -> object:
    try:
        with _collection_paused():
            return json.loads(text, object_pairs_hook=_object_from_pairs, parse_int=_integer)
    except json.JSONDecodeError as error:
        raise ModelError(f"{display}: line {error.lineno}, column {error.colno}: "
                         f"malformed JSON: {error.msg}") from None
    except RecursionError:
        raise ModelError(f"{display}: malformed JSON: nested too deeply") from None


def load_model_file(source: Source, *, name: str | None = None) -> ModelFile:
    """Read a model file: its Kripke model and the event models of its ``event_models`` entry.

    ``source`` is a path, an open file or ``"-"`` (standard input); ``name`` is how errors
    name the file (default: the path as given, ``<stdin>`` for ``"-"``). Raises ``ModelError``
    naming the file, the place inside it and what is wrong.
    """
    display = _source_name(source, name)
    text = _read_text(source, display)
    with _collection_paused():
        data = _decode(text, display)
        loaded = _read_model_file(_Reader(display), data)
        del data  # freed by reference counting, before the collector would walk it
    return loaded


def load_model(source: Source, *, name: str | None = None) -> KripkeModel:
    """Read the Kripke model of a model file (its event models are validated, then dropped);
    ``source`` and ``name`` as for ``load_model_file``."""
    return load_model_file(source, name=name).model


def load_event_model(source: Source, *, name: str | None = None) -> EventModel:
    """Read an event-model file (``docs/models.md``, "Event model"); errors as for models."""
    display = _source_name(source, name)
    return _read_event_model(_Reader(display), _decode(_read_text(source, display), display), "")


def model_file_from_dict(data: Mapping[str, Any], *, source: str = "<dict>") -> ModelFile:
    """Validate a decoded model file (a dict as ``json.load`` gives) and build its models;
    errors name ``source`` as the file."""
    with _collection_paused():
        return _read_model_file(_Reader(source), data)


def model_from_dict(data: Mapping[str, Any], *, source: str = "<dict>") -> KripkeModel:
    """The Kripke model of a decoded model file (see ``model_file_from_dict``)."""
    return model_file_from_dict(data, source=source).model


def event_model_from_dict(data: Mapping[str, Any], *, source: str = "<dict>") -> EventModel:
    """Validate a decoded event-model file and build the event model."""
    return _read_event_model(_Reader(source), data, "")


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


def _event_model_text(event_model: EventModel, depth: int) -> str:
    quoted = _quoted(event_model.event_names)
    events = _object_text([(_quote(name), json.dumps(entry, ensure_ascii=False))
                           for name, entry in _event_entries(event_model).items()], depth + 1)
    return _object_text([
        ('"agents"', json.dumps(list(event_model.agents), ensure_ascii=False)),
        ('"events"', events),
        *_relations_members(event_model.agents, event_model.knowledge, event_model.belief,
                            quoted, depth),
        ('"designated"', "[" + ", ".join(quoted[list(event_model.designated)]) + "]"),
    ], depth)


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
    that replaces it only when complete (an error never leaves a half-written file)."""
    if not isinstance(target, (str, os.PathLike)):
        target.write(text)
        return
    if isinstance(target, str) and target == "-":
        sys.stdout.write(text)
        return
    try:
        write_atomically(target, text.encode("utf-8"))
    except OSError as error:
        raise ModelError(f"{os.fspath(target)}: cannot write the file: "
                         f"{error.strerror or error}") from None


def save_model(model: KripkeModel, target: str | os.PathLike | IO[str], *,
               event_models: Mapping[str, EventModel] | None = None) -> None:
    """Write the model (and optional event models) as a model file; loading it gives an equal
    model. ``target`` is a path (written atomically), ``"-"`` (stdout) or a text stream."""
    _write_atomically(dumps_model(model, event_models=event_models), target)


def save_event_model(event_model: EventModel, target: str | os.PathLike | IO[str]) -> None:
    """Write the event model as an event-model file (atomically, as ``save_model``)."""
    _write_atomically(dumps_event_model(event_model), target)
