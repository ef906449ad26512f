"""Every standard problem of ``examples/planning/problems.json`` answers with the same plan
length from its mA* file (``problem.txt`` beside the compiled encoding, the entry's goal in
place of the file's) and from the compiled encoding (``initial.json``, ``actions.json``): the
length the literature states.

The search is breadth-first: no heuristic here is admissible (docs/planning.md), so it is the
quickest search whose plans are surely shortest. Cases over about a second are marked slow
(``pytest -m slow``; the slowest, Grapevine with 4 agents ``pl_6``, takes about 7 minutes).
Grapevine with 5 agents ``pl_5`` and ``pl_6`` are beyond breadth-first search in a test (``pl_5``
took 10.5 minutes and 4 GB from the mA* file alone, ``pl_6`` goes a depth further): they search
by A* with the planning-graph heuristic, whose plans have the stated length here but come with
no proof that none is shorter. ``robots_3_3`` is the repository's own toy, not a standard
domain: it has no mA* file and no stated length."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import pytest

from del_core import load_actions, load_model
from del_core.mastar import load_problem
from del_core.planning import plan
from del_core.syntax.parser import parse

PLANNING = Path(__file__).resolve().parents[3] / "examples" / "planning"
PROBLEMS = json.loads((PLANNING / "problems.json").read_text(encoding="utf-8"))
OWN = {"robots_3_3"}
"""Entries of problems.json that are not standard domains."""

STANDARD = {name: entry for name, entry in PROBLEMS.items() if name not in OWN}

A_STAR = {"grapevine_5_pl_5", "grapevine_5_pl_6"}
"""Out of breadth-first search's reach in a test: planned by A* with the planning graph."""

FAST = {"coin_in_the_box_pl_2", "coin_in_the_box_pl_3", "grapevine_3_pl_2",
        "selective_communication_pl_3", "selective_communication_pl_5",
        "selective_communication_pl_5_nested", "selective_communication_pl_6",
        "selective_communication_pl_8", "assembly_line"}
"""Under a second for both encodings (pytest --durations=0 on two cores); the rest is slow."""


def _folder(entry: dict) -> Path:
    return PLANNING / Path(entry["initial"]).parent


@cache
def _mastar(folder: Path):
    problem = load_problem(folder / "problem.txt")
    return problem.initial, problem.actions


@cache
def _compiled(folder: Path):
    return load_model(folder / "initial.json"), load_actions(folder / "actions.json")


CASES = [pytest.param(name, marks=() if name in FAST else (pytest.mark.slow,), id=name)
         for name in STANDARD]


@pytest.mark.parametrize("name", CASES)
def test_plan_lengths_agree_with_the_compiled_encodings(name):
    entry = STANDARD[name]
    folder = _folder(entry)
    options = ({"search": "astar", "heuristic": "planning-graph"} if name in A_STAR
               else {"search": "bfs"})
    lengths = []
    for initial, actions in (_mastar(folder), _compiled(folder)):
        found = plan(initial, actions, entry["goal"], **options)
        assert found is not None and found.replay(initial).check(entry["goal"])
        lengths.append(len(found))
    assert lengths == [entry["plan_length"]] * 2


def test_every_standard_problem_has_an_mastar_file_stating_one_of_its_goals():
    """Each folder's problem.txt exists and its own goal is one of the folder's problems';
    the toy that is left out has no stated length."""
    assert set(PROBLEMS) >= OWN and all(PROBLEMS[name]["plan_length"] is None for name in OWN)
    assert set(FAST) | set(A_STAR) <= set(STANDARD)
    folders: dict[Path, list] = {}
    for entry in STANDARD.values():
        folders.setdefault(_folder(entry), []).append(parse(entry["goal"]))
    assert len(folders) == 6
    for folder, goals in folders.items():
        assert load_problem(folder / "problem.txt").goal in goals, folder.name


def test_the_new_files_read_as_their_domains():
    """Grapevine with 4 agents: 40 actions, 16 worlds, each agent knowing only its secret;
    Assembly Line: 6 actions, 16 worlds, nobody knowing anything, both parts qualifying."""
    initial, actions = _mastar(PLANNING / "grapevine_4")
    assert len(actions) == 40 and len(initial.world_names) == 16
    assert initial.check("B_d sd & !B_a sd & !B_a !sd & C_{a,b,c,d} (at_a_1 & !at_d_2)")
    initial, actions = _mastar(PLANNING / "assembly_line")
    assert [action.name for action in actions] == ["sense_a", "sense_b", "tell_b", "tell_a",
                                                   "act_assemble", "act_res"]
    assert len(initial.world_names) == 16 and len(initial.designated) == 1
    assert initial.check("qualify_a & qualify_b & !assemble & !restart & !B_a qualify_a "
                         "& !B_b !assemble")
