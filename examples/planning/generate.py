"""Write the standard planning domains of del_core.examples.planning_domains as files for
``del-plan``: per domain and size a folder with ``initial.json`` (the initial model) and
``actions.json`` (every action), and ``problems.json``, the index of every problem (its files,
goal, and the plan length the literature states).

    python examples/planning/generate.py [FOLDER]      (default: this file's folder)

The files depend on del_core alone and come out the same on every run.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from del_core.examples.planning_domains import (
    assembly_line,
    coin_in_the_box,
    grapevine,
    robots_anchor,
    selective_communication,
)
from del_core.io import dumps_actions, dumps_model

HERE = Path(__file__).resolve().parent

#: (folder, the problems sharing its initial model and actions), one entry per domain size.
DOMAINS = [
    ("coin_in_the_box", [coin_in_the_box(goal) for goal in
                         ("pl_2", "pl_3", "pl_5", "pl_6", "pl_7")]),
    *[(f"grapevine_{n}", [grapevine(n, goal) for goal in
                          ("pl_2", "pl_3", "pl_4", "pl_5", "pl_6")]) for n in (3, 4, 5)],
    ("selective_communication", [selective_communication(goal) for goal in
                                 ("pl_3", "pl_5", "pl_5_nested", "pl_6", "pl_8")]),
    ("assembly_line", [assembly_line()]),
    ("robots", [robots_anchor()]),
]


def generate(folder: Path) -> None:
    """Write every domain's files and the index into ``folder``."""
    index = {}
    for name, problems in DOMAINS:
        target = folder / name
        target.mkdir(parents=True, exist_ok=True)
        first = problems[0]
        (target / "initial.json").write_text(dumps_model(first.initial), encoding="utf-8")
        (target / "actions.json").write_text(dumps_actions(first.actions), encoding="utf-8")
        for problem in problems:
            index[problem.name] = {"initial": f"{name}/initial.json",
                                   "actions": f"{name}/actions.json",
                                   "goal": str(problem.goal),
                                   "plan_length": problem.plan_length,
                                   "source": problem.source}
    (folder / "problems.json").write_text(json.dumps(index, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    generate(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
