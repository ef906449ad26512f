"""JSON files of Kripke models and event models (``docs/models.md``): load, validate, save.

Loading validates everything before a model is built, and every problem is a ``ModelError``
whose message names the file (``<stdin>`` for ``-``), the place inside it and what is wrong::

    muddy.json: relations.bob: unknown agent 'bob'
    muddy.json: relations.a.partition[1][0]: world 'w3' is in two blocks (also at ...)
    muddy.json: line 3, column 7: malformed JSON: Expecting ',' delimiter

Every input is read with a size limit (``MAX_INPUT_SIZE``, 256 MiB, unless ``max_input_size``
says otherwise): devices are refused, a pipe that nothing writes to is an error at once, and a
model larger than the size budget (``del_core.Budget``) is refused before it is built.

Loading is vectorised where the files are large: the valuation and the relations are built by
dictionary lookups and numpy, never by Python work per world beyond one lookup, so a file of
2^16 worlds with 16 partitions (30 MB) loads in under a second. Saving writes deterministic,
readable JSON (one world, one block or one edge per line) through a temporary file in the target
folder that replaces the target only once it is complete (a link is followed to the file it
names; a device or a folder is refused). Nothing is ever evaluated or
unpickled: atoms and formulas go through the formula parser.

The package reads in three steps, one module each: ``sources`` (a path, an open file or ``-``,
decoded as JSON), ``validation`` (places in the file, errors naming them) and ``reading``
(models from decoded JSON); ``writing`` writes model files and the JSON the command line prints.

>>> import json
>>> from del_core.io import model_from_dict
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

from typing import TYPE_CHECKING

from del_core.lazy import lazy_attributes

# Each public name and the module of the package that defines it (loaded on first use, so that
# reading a model does not load the writers).
_EXPORTS = {
    "actions_from_dict": "actions",
    "dumps_actions": "actions",
    "load_actions": "actions",
    "save_actions": "actions",
    "ModelFile": "reading",
    "event_model_from_dict": "reading",
    "load_event_model": "reading",
    "load_model": "reading",
    "load_model_file": "reading",
    "model_file_from_dict": "reading",
    "model_from_dict": "reading",
    "MAX_INPUT_SIZE": "sources",
    "Source": "sources",
    "dumps_event_model": "writing",
    "dumps_model": "writing",
    "event_model_to_dict": "writing",
    "model_to_dict": "writing",
    "save_event_model": "writing",
    "save_model": "writing",
    "StructureFile": "structures",
    "load_structure": "structures",
    "load_structure_file": "structures",
    "structure_file_from_dict": "structures",
    "dumps_structure": "structure_writing",
    "save_structure": "structure_writing",
    "structure_to_dict": "structure_writing",
}

if TYPE_CHECKING:
    from del_core.io.actions import actions_from_dict, dumps_actions, load_actions, save_actions
    from del_core.io.reading import (
        ModelFile,
        event_model_from_dict,
        load_event_model,
        load_model,
        load_model_file,
        model_file_from_dict,
        model_from_dict,
    )
    from del_core.io.sources import MAX_INPUT_SIZE, Source
    from del_core.io.structure_writing import dumps_structure, save_structure, structure_to_dict
    from del_core.io.structures import (
        StructureFile,
        load_structure,
        load_structure_file,
        structure_file_from_dict,
    )
    from del_core.io.writing import (
        dumps_event_model,
        dumps_model,
        event_model_to_dict,
        model_to_dict,
        save_event_model,
        save_model,
    )

__all__ = [
    "MAX_INPUT_SIZE",
    "actions_from_dict",
    "dumps_actions",
    "load_actions",
    "save_actions",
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
    "StructureFile",
    "load_structure",
    "load_structure_file",
    "structure_file_from_dict",
    "structure_to_dict",
    "dumps_structure",
    "save_structure",
]

__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS, globals())
