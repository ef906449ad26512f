"""The planning problems in examples/planning/ are what their generator writes from del_core,
and their index lists every problem with its goal and stated plan length."""

from __future__ import annotations

import json
import runpy
from pathlib import Path

import pytest

from del_core.io import dumps_actions, dumps_model, load_actions, load_model
from del_core.syntax.parser import parse

ROOT = Path(__file__).resolve().parents[3]
FOLDER = ROOT / "examples" / "planning"
GENERATOR = runpy.run_path(str(FOLDER / "generate.py"))
SMALL = [(name, problems) for name, problems in GENERATOR["DOMAINS"]
         if name in ("coin_in_the_box", "selective_communication", "assembly_line", "robots",
                     "grapevine_3")]


@pytest.mark.parametrize(("name", "problems"), SMALL, ids=[name for name, _ in SMALL])
def test_the_files_are_up_to_date(name, problems):
    first = problems[0]
    assert (FOLDER / name / "initial.json").read_text() == dumps_model(first.initial)
    assert (FOLDER / name / "actions.json").read_text() == dumps_actions(first.actions)


def test_the_index_lists_every_problem_and_its_files_load():
    index = json.loads((FOLDER / "problems.json").read_text())
    expected = {problem.name for _, problems in GENERATOR["DOMAINS"] for problem in problems}
    assert set(index) == expected
    for entry in index.values():
        assert (FOLDER / entry["initial"]).is_file() and (FOLDER / entry["actions"]).is_file()
        parse(entry["goal"])
    robots = index["robots_3_3"]
    model = load_model(FOLDER / robots["initial"])
    actions = load_actions(FOLDER / robots["actions"])
    assert model.n_worlds == 27 and [a.name for a in actions] == [
        "meet_1", "advance_1", "meet_2", "advance_2"]
