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


def all_imports(path: Path) -> set[str]:
    """Modules imported anywhere in the file, inside functions too."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def test_no_del_core_module_imports_the_package_root():
    """The root re-exports lazily; a module that imported it would load everything again."""
    offending = [
        str(path.relative_to(ROOT))
        for path in sorted((ROOT / "del_core").rglob("*.py"))
        if path.name != "__init__.py" or path.parent != ROOT / "del_core"
        if "del_core" in all_imports(path)
    ]
    assert offending == []
