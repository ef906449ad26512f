"""The vectorised checks of large arrays of names in model files: lists of lists flattened
once, checked at C speed, with a loop only to name the place of an error. Apart from
:mod:`del_core.io.validation` so that reading a structure file does not import numpy."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import chain
from typing import Any

import numpy as np

from del_core.io.validation import _item, _Reader
from del_core.messages import quoted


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
