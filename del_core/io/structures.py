"""Knowledge-structure files (``docs/models.md``, "Knowledge structure"): validation and
reading (``del_core.io.any_model`` tells the three kinds of model file apart).

A file whose ``format`` is ``knowledge-structure`` holds a vocabulary, a law, each agent's
observables and the actual state; ``belief-structure`` holds, instead of observables, each
agent's relation as a Boolean formula over the vocabulary and its primed copy (``p'``: p in the
state the agent considers possible). Either may add ``beliefs`` (relations for ``B_a``) and
``event_models``. Every problem is a ``ModelError`` naming the file and the place, as for
Kripke models. Building a structure needs the symbolic extra.

>>> from del_core.io.structures import structure_file_from_dict
>>> data = {"format": "knowledge-structure", "agents": ["a"], "vocabulary": ["p", "q"],
...         "law": "p | q", "observables": {"a": ["p"]}, "actual": ["q"]}
>>> structure_file_from_dict(data).structure.check("K_a q & K_a !p")
True
>>> structure_file_from_dict(data | {"actual": ["r"]}, source="s.json")
Traceback (most recent call last):
    ...
del_core.errors.ModelError: s.json: actual[0]: atom 'r' is not in the vocabulary
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from del_core.budget import MAX_VOCABULARY
from del_core.errors import DelError, ModelError
from del_core.io.reading import _read_agents, _read_event_model
from del_core.io.validation import _child, _item, _Reader
from del_core.messages import quoted
from del_core.models.events import EventModel
from del_core.syntax.formula import Formula, is_name

if TYPE_CHECKING:
    from del_core.symbolic.structures import Structure

__all__ = ["FORMATS", "MAX_VOCABULARY", "StructureFile", "structure_file_from_dict",
           "vocabulary_limit"]

FORMATS = ("knowledge-structure", "belief-structure")
"""The values of ``format`` that mark a structure file."""


_KEYS = {
    "knowledge-structure": ("format", "agents", "vocabulary", "law", "observables", "beliefs",
                            "actual", "event_models"),
    "belief-structure": ("format", "agents", "vocabulary", "law", "relations", "beliefs",
                         "actual", "event_models"),
}
_REQUIRED = {
    "knowledge-structure": ("format", "agents", "vocabulary", "law", "observables"),
    "belief-structure": ("format", "agents", "vocabulary", "law", "relations"),
}


@dataclass(frozen=True)
class StructureFile:
    """What a structure file holds: the structure and its event models (name -> model)."""

    structure: Structure
    event_models: Mapping[str, EventModel] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "event_models", MappingProxyType(dict(self.event_models)))


def _atoms(reader: _Reader, value: object, path: str, known: set[str] | None) -> list[str]:
    items = reader.array(value, path, "an array of atoms")
    keys: list[str] = []
    seen: dict[str, int] = {}
    for position, text in enumerate(items):
        place = _item(path, position)
        reader.string(text, place, "a string (an atom)")
        key = reader.atom_key(text, place)
        if known is not None and key not in known:
            raise reader.error(place, f"atom {quoted(key)} is not in the vocabulary")
        if key in seen:
            raise reader.error(place, f"atom {quoted(key)} listed twice (also at "
                               f"{_item(path, seen[key])})")
        seen[key] = position
        keys.append(key)
    return keys


def _boolean(reader: _Reader, formula: Formula, path: str) -> Formula:
    from del_core.syntax.formula import AtomicFormula
    from del_core.syntax.printer import to_text

    boolean = ("Not", "And", "Or", "Implies", "Iff", "Top", "Bottom")
    for node in formula.walk():
        if not (isinstance(node, AtomicFormula) or type(node).__name__ in boolean):
            raise reader.error(path, f"{to_text(node)} is not Boolean (a law or relation may "
                               "use atoms and connectives only)")
    return formula


def _relation(reader: _Reader, value: object, path: str, vocabulary: set[str]) -> Formula:
    """A relation formula; primed atoms ``p'`` are read as the atom ``p__primed``."""
    from del_core.syntax.parser import parse

    text = reader.string(value, path, "a string (a formula over atoms and primed atoms p')")
    try:
        formula = parse(text.replace("'", "__primed"))
    except DelError as error:
        raise reader.syntax_error(path, "relation", text, error) from None
    _boolean(reader, formula, path)
    from del_core.syntax.analysis import atom_keys

    for key in sorted(atom_keys(formula)):
        plain = key.removesuffix("__primed")
        if plain not in vocabulary:
            raise reader.error(path, f"atom {quoted(plain)} is not in the vocabulary")
    return formula


def vocabulary_limit(reader: _Reader, count: int, limit: int, where: str = "vocabulary"
                     ) -> None:
    """Refuse a vocabulary of more than ``limit`` atoms, naming the limit and the flag."""
    if count > limit:
        raise reader.error(where, f"{count:,} atoms, more than the limit of {limit:,} (each "
                           "atom is two BDD variables; del-check --max-vocabulary N, or "
                           "max_vocabulary=N, raises it)")


def _read_structure_file(reader: _Reader, data: Mapping[str, Any], max_vocabulary: int
                         ) -> StructureFile:
    kind = data["format"]
    reader.keys(data, "", _KEYS[kind], _REQUIRED[kind])
    if isinstance(data["vocabulary"], list):
        vocabulary_limit(reader, len(data["vocabulary"]), max_vocabulary)
    from del_core.extras import require

    require("dd.cudd", "symbolic", "a knowledge-structure file")
    from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure

    agents = _read_agents(reader, data["agents"], "agents")
    vocabulary = _atoms(reader, data["vocabulary"], "vocabulary", None)
    known = set(vocabulary)
    law = _boolean(reader, reader.formula(data["law"], "law"), "law")
    from del_core.syntax.analysis import atom_keys

    outside = sorted(atom_keys(law) - known)
    if outside:
        raise reader.error("law", f"atom {quoted(outside[0])} is not in the vocabulary")
    per_agent = "observables" if kind == "knowledge-structure" else "relations"
    entries = reader.object(data[per_agent], per_agent, "an object (agent -> "
                            f"{'atoms' if per_agent == 'observables' else 'formula'})")
    for agent in entries:
        if agent not in agents:
            raise reader.error(_child(per_agent, agent), f"unknown agent {agent!r}")
    for agent in agents:
        if agent not in entries:
            raise reader.error(per_agent, f"agent {agent!r} has no {per_agent[:-1]}")
    beliefs: dict[str, Formula] = {}
    if "beliefs" in data:
        given = reader.object(data["beliefs"], "beliefs", "an object (agent -> formula)")
        for agent, value in given.items():
            if agent not in agents:
                raise reader.error(_child("beliefs", agent), f"unknown agent {agent!r}")
            beliefs[agent] = _relation(reader, value, _child("beliefs", agent), known)
    actual = (_atoms(reader, data["actual"], "actual", known) if "actual" in data else None)
    event_models: dict[str, EventModel] = {}
    if "event_models" in data:
        models = reader.object(data["event_models"], "event_models",
                               "an object (name -> event model)")
        for name, entry in models.items():
            if not is_name(name):
                raise reader.error("event_models", f"invalid event model name {name!r} (names "
                                   "are [A-Za-z][A-Za-z0-9_]*, as in formulas [E:e])")
            event_models[name] = _read_event_model(reader, entry, _child("event_models", name),
                                                   agents)
    try:
        belief = {agent: _relation_text(formula) for agent, formula in beliefs.items()}
        if kind == "knowledge-structure":
            observables = {agent: _atoms(reader, entries[agent], _child("observables", agent),
                                         known) for agent in agents}
            structure: Structure = KnowledgeStructure(vocabulary, law, observables, actual,
                                                      belief=belief)
        else:
            relations = {agent: _relation_text(_relation(reader, entries[agent],
                                                         _child("relations", agent), known))
                         for agent in agents}
            structure = BeliefStructure(vocabulary, law, relations, actual, belief=belief)
    except ModelError as error:
        message = str(error)
        if message.startswith(f"{reader.source}: "):
            raise  # the reader's own error, which names the file already
        place, _, reason = message.partition(": ")
        if place in ("law", "actual"):
            raise reader.error(place, reason) from None
        raise reader.error("", message) from None
    return StructureFile(structure, event_models)


def _relation_text(formula: Formula) -> str:
    return str(formula).replace("__primed", "'")


def structure_file_from_dict(data: Mapping[str, Any], *, source: str = "<dict>",
                             max_vocabulary: int = MAX_VOCABULARY) -> StructureFile:
    """Validate a decoded structure file and build its structure; errors name ``source``. A
    vocabulary of more than ``max_vocabulary`` atoms is refused before any BDD is built."""
    reader = _Reader(source)
    reader.object(data, "", "a JSON object (a knowledge structure)")
    kind = data.get("format")
    if kind not in FORMATS:
        raise reader.error("format", f"expected one of {', '.join(map(repr, FORMATS))}, got "
                           f"{kind!r}")
    return _read_structure_file(reader, data, max_vocabulary)
