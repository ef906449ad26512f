"""Validation of decoded model files: places inside a file (``relations.a.partition[1][0]``),
errors that name the file and the place, and the vectorised checks of large arrays of names."""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import chain
from typing import Any

import numpy as np

from del_core.errors import DelError, FormulaSyntaxError, ModelError, NotAnAtomError
from del_core.messages import QUOTED_WIDTH, escaped, quoted, shortened
from del_core.syntax.formula import Formula
from del_core.syntax.parser import atom_key, parse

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
_ATOM_FORMS = "an atom is a name p, a predicate track(A1,p11_2) or an observation A1@A2"


# -- places inside a file and errors naming them ---------------------------------------------------


def _child(path: str, key: str) -> str:
    """The path of ``key`` inside the object at ``path``: ``relations.a``, ``post["A1@A2"]``."""
    if _PLAIN_KEY.fullmatch(key) and len(key) <= QUOTED_WIDTH:
        return f"{path}.{key}" if path else key
    return f"{path}[{escaped(json.dumps(shortened(key), ensure_ascii=False))}]"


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
            raise self.error(path, f"duplicate key {quoted(value.duplicate_key)}")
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
        """A formula or atom that does not parse, with the parser's line, column and caret
        (a long text quoted around the place of the error)."""
        at = error.offset if isinstance(error, FormulaSyntaxError) else None
        return self.error(path, f"{what} {quoted(text, at=at)} does not parse: {error}")

    def atom_key(self, text: str, path: str, what: str = "atom") -> str:
        """The valuation key of an atom's text (``A2 @ A1`` -> ``A1@A2``)."""
        try:
            return atom_key(text)
        except NotAnAtomError:
            raise self.error(path, f"{quoted(text)} is not an atom ({_ATOM_FORMS})") from None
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
                raise reader.error(flat.path(position), f"unknown {kind} {quoted(name)}") from None
        raise
