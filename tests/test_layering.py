"""The architecture's import rules: epiplan -> del_core, never back; inside del_core, syntax
knows nothing of models and models nothing of semantics (at import time); geometry knows
nothing of the simulator."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def top_level_imports(path: Path) -> set[str]:
    """Modules imported at module level (imports inside functions are lazy facades)."""
    names: set[str] = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


RULES = [
    ("del_core", ("epiplan",)),
    ("del_core/syntax", ("del_core.models", "del_core.semantics", "del_core.io")),
    ("del_core/models", ("del_core.semantics", "del_core.io")),
    ("epiplan/geometry", ("epiplan.sim", "epiplan.planner", "epiplan.epistemic")),
    ("epiplan/epistemic", ("epiplan.geometry", "epiplan.planner", "epiplan.sim")),
]


@pytest.mark.parametrize(("folder", "forbidden"), RULES, ids=[rule[0] for rule in RULES])
def test_import_rules(folder, forbidden):
    files = sorted((ROOT / folder).rglob("*.py"))
    assert files
    offending = [
        f"{path.relative_to(ROOT)} imports {name}"
        for path in files
        for name in top_level_imports(path)
        if any(name == bad or name.startswith(bad + ".") for bad in forbidden)
    ]
    assert offending == []


def test_epiplan_reaches_del_core_through_its_public_names_only():
    offending = [
        f"{path.relative_to(ROOT)} imports {name}"
        for path in sorted((ROOT / "epiplan").rglob("*.py"))
        for name in top_level_imports(path)
        if name.startswith("del_core.")
    ]
    assert offending == []
