"""Validation of decoded model files: places inside a file (``relations.a.partition[1][0]``)
and errors that name the file and the place (the vectorised checks of large arrays of names,
which need numpy, are :mod:`del_core.io.flat`)."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from del_core.errors import DelError, FormulaSyntaxError, ModelError, NotAnAtomError
from del_core.messages import QUOTED_WIDTH, escaped, quoted, shortened
from del_core.syntax.formula import Formula, is_name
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


def _read_agents(reader: _Reader, value: object, path: str) -> tuple[str, ...]:
    """The agents of a file: names, each once."""
    agents = reader.array(value, path)
    seen: dict[str, int] = {}
    for position, agent in enumerate(agents):
        place = _item(path, position)
        reader.string(agent, place, "a string (an agent name)")
        if not is_name(agent):
            raise reader.error(place, f"invalid agent name {quoted(agent)} (names are "
                               "[A-Za-z][A-Za-z0-9_]*, not a keyword, not beginning with K_, "
                               "B_, Kw_, E_, C_, D_ or CB_)")
        if agent in seen:
            raise reader.error(place, f"duplicate agent {quoted(agent)} (also at "
                               f"{_item(path, seen[agent])})")
        seen[agent] = position
    return tuple(agents)
