"""Action files: one action or many, names, agents, executability conditions, errors with
their places, and writing them back."""

from __future__ import annotations

import json

import pytest

from del_core.errors import ModelError
from del_core.examples.planning_domains import coin_in_the_box
from del_core.io import actions_from_dict, dumps_actions, load_actions

EVENT_MODEL = {"agents": ["a", "b"], "events": {"e": {"pre": "p"}},
               "relations": {"a": {"partition": [["e"]]}, "b": {"partition": [["e"]]}},
               "designated": ["e"]}


def test_a_one_action_file_is_named_after_the_file(tmp_path):
    path = tmp_path / "say_p.json"
    path.write_text(json.dumps(EVENT_MODEL | {"agent": "a", "executable": "K_a p"}))
    (action,) = load_actions(path)
    assert (action.name, action.agent, str(action.precondition)) == ("say_p", "a", "K_a p & p")
    (named,) = actions_from_dict(EVENT_MODEL | {"name": "tell"})
    assert (named.name, named.agent) == ("tell", None)


def test_writing_and_reading_back_gives_equal_actions():
    actions = coin_in_the_box().actions
    again = actions_from_dict(json.loads(dumps_actions(actions)))
    assert [(a.name, a.agent, a.executable) for a in again] == [
        (a.name, a.agent, a.executable) for a in actions]
    assert all(a.event_model == b.event_model for a, b in zip(actions, again, strict=True))


@pytest.mark.parametrize(("data", "message"), [
    (EVENT_MODEL, "acts.json: missing key 'name' (the action's name)"),
    ({"actions": {}}, "acts.json: actions: empty; give at least one action"),
    ({"actions": {"x y": EVENT_MODEL}}, "acts.json: actions[\"x y\"]: invalid action name"),
    ({"actions": {"x": EVENT_MODEL | {"name": "y"}}}, "acts.json: actions.x.name: unknown key"),
    ({"actions": {"x": EVENT_MODEL | {"executable": "K_a ("}}},
     "acts.json: actions.x.executable: formula 'K_a (' does not parse"),
    ({"actions": {"x": EVENT_MODEL | {"agent": 3}}},
     "acts.json: actions.x.agent: expected a string (the agent who executes it), got a number"),
    ({"actions": [], "agents": []}, "acts.json: agents: unknown key"),
])
def test_errors_name_the_file_and_the_place(data, message):
    with pytest.raises(ModelError) as caught:
        actions_from_dict(data, source="acts.json")
    assert str(caught.value).startswith(message)
