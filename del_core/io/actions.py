"""Action files for planning (``docs/planning.md``): event models with a name and the agent
who executes them.

A file holds one action or many:

- one action: an event-model file (``docs/models.md``) with three optional members more,
  ``"name"`` (default: the file's name without its extension), ``"agent"`` (who executes
  it: one of its agents) and ``"executable"`` (a formula that must hold at the designated
  worlds for the action to be applicable; default ``true``);
- many: ``{"actions": {"NAME": {event model, optional "agent", "executable"}, ...}}``, in
  file order.

Errors name the file and the place, as for models: ``acts.json: actions.peek.agent: unknown
agent 'c' (the event model's agents: a, b)``.

>>> import json
>>> text = '''{"actions": {"say_p": {"agent": "a", "agents": ["a", "b"],
...     "events": {"e": {"pre": "p"}}, "relations": {"a": {"partition": [["e"]]},
...     "b": {"partition": [["e"]]}}, "designated": ["e"]}}}'''
>>> [(action.name, action.agent) for action in actions_from_dict(json.loads(text))]
[('say_p', 'a')]
>>> actions_from_dict(json.loads(text.replace('"a", "b"]', '"b"]')), source="acts.json")
Traceback (most recent call last):
    ...
del_core.errors.ModelError: acts.json: actions.say_p.relations.a: unknown agent 'a'
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import PurePath
from typing import IO, Any

from del_core.errors import PlanningError
from del_core.io.reading import _read_event_model
from del_core.io.sources import MAX_INPUT_SIZE, Source, _decode, _read_text, _source_name
from del_core.io.validation import _child, _Reader
from del_core.io.writing import (
    _check_event_model,
    _event_model_members,
    _object_text,
    _quote,
    _write_atomically,
)
from del_core.messages import listed, quoted
from del_core.planning.actions import Action
from del_core.syntax.formula import Top

__all__ = ["actions_from_dict", "dumps_actions", "load_actions", "save_actions"]

_ACTION_KEYS = ("name", "agent", "executable")


def _read_action(reader: _Reader, value: object, path: str, name: str | None) -> Action:
    data = reader.object(value, path, "an object (an action: an event model and its agent)")
    if "name" in data and path:
        raise reader.error(_child(path, "name"), "unknown key (an action of 'actions' is named "
                           "by its key)")
    if "name" in data:
        name = reader.string(data["name"], "name", "a string (the action's name)")
    if name is None:
        raise reader.error(path, "missing key 'name' (the action's name)")
    model = _read_event_model(reader, {k: v for k, v in data.items() if k not in _ACTION_KEYS},
                              path)
    agent = None
    if "agent" in data:
        place = _child(path, "agent")
        agent = reader.string(data["agent"], place, "a string (the agent who executes it)")
        if agent not in model.agents:
            raise reader.error(place, f"unknown agent {quoted(agent)} (the event model's "
                               f"agents: {listed(model.agents)})")
    executable = (reader.formula(data["executable"], _child(path, "executable"))
                  if "executable" in data else Top())
    try:
        return Action(name, model, agent, executable)
    except PlanningError as error:
        raise reader.error(path or "name", str(error)) from None


def _read_actions(reader: _Reader, value: object, default_name: str | None
                  ) -> tuple[Action, ...]:
    data = reader.object(value, "", "a JSON object (an action, or {\"actions\": {...}})")
    if "actions" not in data:
        return (_read_action(reader, data, "", default_name),)
    reader.keys(data, "", ("actions",), ("actions",))
    entries = reader.object(data["actions"], "actions", "an object (action name -> action)")
    if not entries:
        raise reader.error("actions", "empty; give at least one action")
    return tuple(_read_action(reader, entry, _child("actions", name), name)
                 for name, entry in entries.items())


def load_actions(source: Source, *, name: str | None = None,
                 max_input_size: int = MAX_INPUT_SIZE) -> tuple[Action, ...]:
    """The actions of an action file (path, open file or ``"-"``); ``name`` is how errors
    name it. A one-action file without ``"name"`` is named after the file (``peek.json``:
    ``peek``). Errors and the size limit as for models (``ModelError``)."""
    display = _source_name(source, name)
    text = _read_text(source, display, max_input_size)
    stem = PurePath(os.fspath(source)).stem if isinstance(source, (str, os.PathLike)) else None
    return _read_actions(_Reader(display), _decode(text, display),
                         None if stem in (None, "-") else stem)


def actions_from_dict(data: Mapping[str, Any], *, source: str = "<dict>",
                      name: str | None = None) -> tuple[Action, ...]:
    """The actions of a decoded action file; ``name`` names a one-action file without
    ``"name"``."""
    return _read_actions(_Reader(source), data, name)


def dumps_actions(actions: Sequence[Action]) -> str:
    """The text of an action file holding ``actions`` (``{"actions": ...}``), deterministic,
    one event, block or edge per line."""
    members = []
    for action in actions:
        _check_event_model(action.event_model)
        extra = [('"agent"', _quote(action.agent))] if action.agent is not None else []
        if not isinstance(action.executable, Top):
            extra.append(('"executable"', _quote(str(action.executable))))
        members.append((_quote(action.name), _object_text(
            [*extra, *_event_model_members(action.event_model, 2)], 2)))
    return _object_text([('"actions"', _object_text(members, 1))], 0) + "\n"


def save_actions(actions: Sequence[Action], target: str | os.PathLike | IO[str]) -> None:
    """Write an action file (atomically, as ``save_model``)."""
    _write_atomically(dumps_actions(actions), target)
