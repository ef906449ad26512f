"""Event models whose pre- or postconditions use [E:e] of themselves (directly or through
another event model) have no product: the checker says so by name instead of recursing until
Python gives up (del-check used to report "the input is nested too deeply")."""

from __future__ import annotations

import json

import numpy as np
import pytest

from del_core.cli import main
from del_core.errors import ModelError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.checker import Checker
from del_core.syntax.parser import parse


def _model() -> KripkeModel:
    return KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
                       {"a": Partition.total(2)}, designated=(0,))


def _event_model(pre: str, post: dict[str, str] | None = None) -> EventModel:
    return EventModel(agents=("a",), event_names=("e",), preconditions=(parse(pre),),
                      postconditions=({k: parse(v) for k, v in (post or {}).items()},),
                      knowledge={"a": Partition.total(1)}, designated=(0,))


def test_a_precondition_that_uses_its_own_event_model():
    checker = Checker(_model(), {"E": _event_model("[E:e]p")})
    with pytest.raises(ModelError, match=r"event model 'E' .*itself.*E -> E"):
        checker.extension("[E]p")


def test_a_postcondition_that_uses_its_own_event_model():
    checker = Checker(_model(), {"E": _event_model("true", {"q": "<E>p"})})
    with pytest.raises(ModelError, match=r"'E'.*itself"):
        checker.extension("<E:e>q")


def test_two_event_models_that_use_each_other():
    checker = Checker(_model(), {"E": _event_model("[F]p"), "F": _event_model("K_a [E]p")})
    with pytest.raises(ModelError, match=r"E -> F -> E"):
        checker.extension("[E]p")


def test_an_event_model_may_use_another_one():
    checker = Checker(_model(), {"E": _event_model("[F]p"), "F": _event_model("p")})
    # [F]p holds at w0 (p) and vacuously at w1 (pre p false): E happens everywhere.
    assert checker.extension("<E>p").tolist() == [True, False]


def test_del_check_names_the_cycle(tmp_path, capsys):
    model = tmp_path / "circular.json"
    model.write_text(json.dumps({
        "agents": ["a"], "worlds": {"w": ["p"]}, "relations": {"a": {"partition": [["w"]]}},
        "designated": ["w"],
        "event_models": {"E": {"agents": ["a"], "events": {"e": {"pre": "[E:e]p"}},
                               "relations": {"a": {"partition": [["e"]]}},
                               "designated": ["e"]}}}))
    status = main([str(model), "[E:e]p"])
    captured = capsys.readouterr()
    assert (status, captured.out) == (2, "")
    assert "itself" in captured.err and "nested too deeply" not in captured.err
