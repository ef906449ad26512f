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
from del_core.io.sources import MAX_INPUT_SIZE, Source
from del_core.io.validation import _child, _item, _read_agents, _Reader
from del_core.messages import quoted
from del_core.syntax.formula import Formula, is_name

if TYPE_CHECKING:
    from dd.cudd import Function

    from del_core.models.events import EventModel
    from del_core.symbolic.structures import Structure

__all__ = ["FORMATS", "MAX_VOCABULARY", "StructureFile", "load_structure",
           "load_structure_file", "structure_file_from_dict", "vocabulary_limit"]

FORMATS = ("knowledge-structure", "belief-structure")
"""The values of ``format`` that mark a structure file."""


_KEYS = {
    "knowledge-structure": ("format", "agents", "vocabulary", "hidden", "order", "law",
                            "observables", "beliefs", "actual", "designated", "event_models",
                            "bdd"),
    "belief-structure": ("format", "agents", "vocabulary", "hidden", "order", "law",
                         "relations", "beliefs", "actual", "designated", "event_models", "bdd"),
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
    from del_core.syntax.primed import parse_primed

    text = reader.string(value, path, "a string (a formula over atoms and primed atoms p')")
    try:
        formula = parse_primed(text)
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
        what, each = (("atoms", "atom") if where != "hidden"
                      else ("atoms and hidden variables", "atom or hidden variable"))
        raise reader.error(where, f"{count:,} {what}, more than the limit of {limit:,} (each "
                           f"{each} is two BDD variables; del-check --max-vocabulary N, or "
                           "max_vocabulary=N, raises it)")


def _reserved(reader: _Reader, names: list[str], path: str) -> None:
    """Refuse a name that ends in ``__primed``: relations spell the primed copy p' so."""
    for position, name in enumerate(names):
        if name.endswith("__primed"):
            raise reader.error(_item(path, position), f"{quoted(name)} ends in __primed, "
                               "which is reserved (relations read p' as p__primed)")


class _Functions:
    """How one file's functions are read: formulas over the vocabulary, the hidden labels and
    (in relations) their primed twins, or rows of the file's node table."""

    def __init__(self, reader: _Reader, data: Mapping[str, Any], vocabulary: list[str],
                 hidden: list[str]) -> None:
        from del_core.symbolic.manager import declare, primed

        _reserved(reader, vocabulary, "vocabulary")
        _reserved(reader, hidden, "hidden")
        declare(vocabulary)
        secret = _placed_hidden(reader, data, vocabulary, hidden)
        self.reader = reader
        self.hidden = secret
        self.names = dict(zip(vocabulary, vocabulary, strict=True)) | dict(
            zip(hidden, secret, strict=True))
        self.twins = self.names | {primed(name): primed(variable)
                                   for name, variable in self.names.items()}
        self.nodes = []
        if "bdd" in data:
            from del_core.symbolic.function_json import read_nodes

            try:
                self.nodes = read_nodes(data["bdd"], self.twins)
            except ModelError as error:
                place, _, reason = str(error).partition(": ")
                raise reader.error(place, reason) from None

    def law(self, value: object, path: str) -> Function:
        """A formula over the variables (``law``, ``designated``)."""
        if isinstance(value, dict):
            from del_core.symbolic.manager import manager

            function = self._row(value, path)
            twins = sorted(manager().support(function) - set(self.names.values()))
            if twins:
                shown = {variable: name for name, variable in self.twins.items()}
                raise self.reader.error(path, f"row {value.get('bdd')} uses "
                                        f"{shown.get(twins[0], twins[0])!r}, a primed copy "
                                        "(only relations and beliefs may)")
            return function
        from del_core.symbolic.boolean import boolean_function
        from del_core.syntax.analysis import atom_keys

        formula = _boolean(self.reader, self.reader.formula(value, path), path)
        outside = sorted(atom_keys(formula) - set(self.names))
        if outside:
            raise self.reader.error(path, f"atom {quoted(outside[0])} is not in the vocabulary")
        return boolean_function(formula, frozenset(self.names), self.names)

    def relation(self, value: object, path: str) -> Function:
        """A formula over the variables and their primed twins (relations, beliefs)."""
        if isinstance(value, dict):
            return self._row(value, path)
        from del_core.symbolic.boolean import boolean_function

        formula = _relation(self.reader, value, path, set(self.names))
        plain = {name.replace("'", "__primed"): variable
                 for name, variable in self.twins.items()}
        return boolean_function(formula, frozenset(plain), plain)

    def _row(self, value: object, path: str) -> Function:
        from del_core.symbolic.function_json import read_function

        try:
            return read_function(value, self.nodes, self.twins, path)
        except ModelError as error:
            place, _, reason = str(error).partition(": ")
            raise self.reader.error(place, reason) from None


def _placed_hidden(reader: _Reader, data: Mapping[str, Any], vocabulary: list[str],
                   hidden: list[str]) -> tuple[str, ...]:
    """Fresh variables for the hidden labels, each placed right below the variable before it
    in ``order`` (the order the file was written in), or last without ``order``."""
    from del_core.symbolic.manager import fresh_names, fresh_names_near

    if "order" not in data:
        return fresh_names("h", len(hidden))
    order = _atoms(reader, data["order"], "order", set(vocabulary) | set(hidden))
    if len(order) != len(vocabulary) + len(hidden):
        raise reader.error("order", "must list every atom of the vocabulary and every hidden "
                           "label once")
    placed: dict[str, str] = {}
    atoms = set(vocabulary)
    previous: str | None = None
    for name in order:
        if name in atoms:
            previous = name
            continue
        anchor = placed.get(previous, previous) if previous is not None else None
        placed[name] = fresh_names_near("h", [anchor])[0]
        previous = name
    return tuple(placed[label] for label in hidden)


def _agent_entries(reader: _Reader, data: Mapping[str, Any], key: str, agents: tuple[str, ...],
                   required: bool) -> dict[str, Any]:
    """The object ``key`` (agent -> entry), every agent named known, each agent present when
    ``required``."""
    if key not in data:
        return {}
    what = {"observables": "atoms", "relations": "formula", "beliefs": "formula"}[key]
    entries = reader.object(data[key], key, f"an object (agent -> {what})")
    for agent in entries:
        if agent not in agents:
            raise reader.error(_child(key, agent), f"unknown agent {agent!r}")
    if required:
        for agent in agents:
            if agent not in entries:
                raise reader.error(key, f"agent {agent!r} has no {key[:-1]}")
    return dict(entries)


def _hidden_labels(reader: _Reader, data: Mapping[str, Any], known: set[str]) -> list[str]:
    """The hidden variables' labels: plain names, none of them an atom of the vocabulary."""
    if "hidden" not in data:
        return []
    labels = _atoms(reader, data["hidden"], "hidden", None)
    for position, label in enumerate(labels):
        if label in known or not is_name(label):
            raise reader.error(_item("hidden", position), f"{quoted(label)} is "
                               + ("an atom of the vocabulary" if label in known
                                  else "not a plain name ([A-Za-z][A-Za-z0-9_]*)"))
    return labels


def _designated(reader: _Reader, data: Mapping[str, Any], functions: _Functions,
                known: set[str], law: Function) -> Function:
    """The designated states: ``actual`` (one state of the vocabulary), ``designated`` (a
    function) or, without either, every state of the law."""
    from del_core.symbolic.manager import manager, state_cube

    if "actual" in data and "designated" in data:
        raise reader.error("designated", "give actual or designated, not both")
    if "designated" in data:
        designated = functions.law(data["designated"], "designated") & law
        if designated == manager().false:
            raise reader.error("designated", "no state of the law is designated")
        return designated
    if "actual" not in data:
        return law
    if functions.hidden:
        raise reader.error("actual", "a structure with hidden variables names its designated "
                           "states by designated")
    true = set(_atoms(reader, data["actual"], "actual", known))
    cube = state_cube({name: name in true for name in functions.names})
    if (cube & law) == manager().false:
        raise reader.error("actual", f"the state where exactly {sorted(true)} hold does not "
                           "satisfy the law")
    return cube


def _read_structure_file(reader: _Reader, data: Mapping[str, Any], max_vocabulary: int
                         ) -> StructureFile:
    kind = data["format"]
    reader.keys(data, "", _KEYS[kind], _REQUIRED[kind])
    if isinstance(data["vocabulary"], list):
        vocabulary_limit(reader, len(data["vocabulary"]), max_vocabulary)
    if isinstance(data.get("hidden"), list) and isinstance(data["vocabulary"], list):
        vocabulary_limit(reader, len(data["vocabulary"]) + len(data["hidden"]), max_vocabulary,
                         "hidden")
    from del_core.extras import require

    require("dd.cudd", "symbolic", "a knowledge-structure file")
    from del_core.symbolic.manager import manager
    from del_core.symbolic.structures import BeliefStructure, KnowledgeStructure

    agents = _read_agents(reader, data["agents"], "agents")
    vocabulary = _atoms(reader, data["vocabulary"], "vocabulary", None)
    known = set(vocabulary)
    hidden = _hidden_labels(reader, data, known)
    functions = _Functions(reader, data, vocabulary, hidden)
    law = functions.law(data["law"], "law")
    if law == manager().false:
        shown = data["law"] if isinstance(data["law"], str) else "the law"
        raise reader.error("law", f"{shown} is unsatisfiable (the structure would have no "
                           "world)")
    per_agent = "observables" if kind == "knowledge-structure" else "relations"
    entries = _agent_entries(reader, data, per_agent, agents, required=True)
    belief = {agent: functions.relation(value, _child("beliefs", agent)) for agent, value
              in _agent_entries(reader, data, "beliefs", agents, required=False).items()}
    designated = _designated(reader, data, functions, known, law)
    event_models: dict[str, EventModel] = {}
    if "event_models" in data:  # the Kripke-model reader (and numpy) only for event models
        from del_core.io.reading import _read_event_models

        event_models = _read_event_models(reader, data, agents)
    variables = vocabulary + hidden
    if kind == "knowledge-structure":
        observables = {agent: [functions.names[name] for name in _atoms(
            reader, entries[agent], _child("observables", agent), set(variables))]
            for agent in agents}
        structure: Structure = KnowledgeStructure(
            vocabulary, law, observables, hidden=functions.hidden, designated=designated,
            belief=belief)
    else:
        relations = {agent: functions.relation(entries[agent], _child("relations", agent))
                     for agent in agents}
        structure = BeliefStructure(vocabulary, law, relations, hidden=functions.hidden,
                                    designated=designated, belief=belief)
    return StructureFile(structure, event_models)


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


def load_structure_file(source: Source, *, name: str | None = None,
                        max_input_size: int = MAX_INPUT_SIZE,
                        max_vocabulary: int = MAX_VOCABULARY) -> StructureFile:
    """Read a structure file (a path, an open file or ``-``): the structure and its event
    models; errors as for ``structure_file_from_dict``, naming ``name`` or the path."""
    from del_core.io.sources import _read_json

    display, data = _read_json(source, name, max_input_size)
    return structure_file_from_dict(data, source=display, max_vocabulary=max_vocabulary)


def load_structure(source: Source, *, name: str | None = None,
                   max_input_size: int = MAX_INPUT_SIZE,
                   max_vocabulary: int = MAX_VOCABULARY) -> Structure:
    """The structure of a structure file (``save_structure`` writes them)."""
    return load_structure_file(source, name=name, max_input_size=max_input_size,
                               max_vocabulary=max_vocabulary).structure
