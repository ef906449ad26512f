"""The loaders that tell the kinds of file apart: a Kripke-model file, a structure file
(``"format"`` key) and SMCDEL input (first word ``VARS``); an event-model file and a symbolic
event-model file (``"format"`` key). An explicit model's
file imports nothing of the symbolic backend: the structure and SMCDEL readers are imported
only for a file that needs them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from del_core.budget import MAX_VOCABULARY, Budget
from del_core.io.sources import (
    MAX_INPUT_SIZE,
    Source,
    _collection_paused,
    _decode,
    _read_json,
    _read_text,
    _source_name,
)
from del_core.io.validation import _Reader

if TYPE_CHECKING:
    from del_core.io.reading import ModelFile

__all__ = ["load_any_event_model", "load_any_model_file"]


def _is_smcdel(text: str) -> bool:
    """Whether the text is SMCDEL input: its first word, after comments, is ``VARS``."""
    for line in text.splitlines():
        stripped = line.split("--", 1)[0].strip()
        if stripped:
            return stripped.startswith("VARS")
    return False


def load_any_model_file(source: Source, *, name: str | None = None,
                        max_input_size: int = MAX_INPUT_SIZE, budget: Budget | None = None,
                        max_vocabulary: int | None = None) -> object:
    """Read a Kripke-model file (a ``ModelFile``), a structure file (a ``StructureFile``) or
    SMCDEL input (an ``SmcdelInput``), told apart by their content; the limits as for
    ``load_model_file``, and at most ``max_vocabulary`` atoms in a structure (default
    ``del_core.budget.MAX_VOCABULARY``)."""
    display = _source_name(source, name)
    text = _read_text(source, display, max_input_size)
    if _is_smcdel(text):
        from del_core.io.smcdel import smcdel_from_text

        return smcdel_from_text(text, source=display, max_vocabulary=max_vocabulary)
    with _collection_paused():
        data = _decode(text, display)
        reader = _Reader(display)
        if isinstance(data, Mapping) and "format" in data:
            from del_core.io.structures import structure_file_from_dict

            return structure_file_from_dict(data, source=display, max_vocabulary=(
                MAX_VOCABULARY if max_vocabulary is None else max_vocabulary))
        from del_core.io.reading import _read_model_file

        loaded: ModelFile = _read_model_file(reader, data, budget or Budget())
        del data
    return loaded


def load_any_event_model(source: Source, *, name: str | None = None,
                         max_input_size: int = MAX_INPUT_SIZE) -> object:
    """Read an event-model file (an ``EventModel``) or a symbolic event-model file (a
    ``SymbolicEventModel``: its ``format`` is ``knowledge-transformer`` or
    ``belief-transformer``), told apart by their content."""
    display, data = _read_json(source, name, max_input_size)
    if isinstance(data, Mapping) and "format" in data:
        from del_core.io.symbolic_events import symbolic_event_model_from_dict

        return symbolic_event_model_from_dict(data, source=display)
    from del_core.io.reading import _read_event_model

    return _read_event_model(_Reader(display), data, "")
