"""The architecture's import rules: epiplan -> del_core, never back; inside del_core, syntax
knows nothing of models, models nothing of semantics, semantics nothing of io, render, cli or
examples; the product kernel stands below the checker and the update, and the checker does not
reach up to the update; geometry knows nothing of the simulator; the simulator and the planner
never import each other (both import the contract and the configuration; only the missions and
the command line see both).

Imports inside functions count too, except in a short list of facades: methods that hand a
call over to a higher layer on purpose (``model.check(...)`` runs the checker)."""

from __future__ import annotations

import ast
import fnmatch
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

TOP = ("del_core.io", "del_core.render", "del_core.cli", "del_core.examples")
RULES = [
    ("del_core", ("epiplan",)),
    ("del_core/syntax", ("del_core.models", "del_core.semantics", *TOP)),
    ("del_core/models", ("del_core.semantics", *TOP)),
    ("del_core/semantics", TOP),
    ("del_core/symbolic", TOP),
    ("del_core/planning", TOP),
    ("del_core/semantics/product.py", ("del_core.semantics",)),
    ("del_core/semantics/closure.py", ("del_core.semantics",)),
    ("del_core/semantics/operators.py", ("del_core.semantics.checker", "del_core.semantics.update",
                                         "del_core.semantics.product")),
    ("del_core/semantics/checker.py", ("del_core.semantics.update", "del_core.semantics.explain",
                                       "del_core.semantics.bisimulation")),
    ("epiplan/geometry", ("epiplan.sim", "epiplan.planner", "epiplan.epistemic",
                          "epiplan.missions", "epiplan.contract", "epiplan.config")),
    ("epiplan/epistemic", ("epiplan.geometry", "epiplan.planner", "epiplan.sim",
                           "epiplan.missions")),
    ("epiplan/sim", ("epiplan.planner", "epiplan.epistemic", "epiplan.missions")),
    ("epiplan/planner", ("epiplan.sim", "epiplan.missions")),
    ("epiplan/contract.py", ("epiplan.sim", "epiplan.planner", "epiplan.epistemic",
                             "epiplan.missions", "epiplan.geometry", "epiplan.config")),
    ("epiplan/config.py", ("epiplan.sim", "epiplan.planner", "epiplan.epistemic",
                           "epiplan.missions", "epiplan.geometry", "epiplan.contract")),
    ("epiplan/tasks.py", ("epiplan.sim", "epiplan.planner", "epiplan.epistemic",
                          "epiplan.missions")),
]

FACADES = {
    "del_core/models/kripke.py": ("KripkeModel.check", "KripkeModel.holds_at",
                                  "KripkeModel.worlds_where", "*._repr_*_"),
    "del_core/models/events.py": ("*._repr_*_",),
    "del_core/syntax/formula.py": ("Formula.__str__", "*._repr_*_"),
}
"""Per file, the functions (qualified names, shell patterns) allowed to import upwards."""


def imports_with_scope(path: Path) -> list[tuple[str, str]]:
    """(qualified name of the enclosing function or class, or "", module) for every import."""
    found: list[tuple[str, str]] = []

    def visit(node: ast.AST, scope: tuple[str, ...]) -> None:
        for child in ast.iter_child_nodes(node):
            inner = scope
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                inner = (*scope, child.name)
            elif isinstance(child, ast.Import):
                found.extend((".".join(scope), alias.name) for alias in child.names)
            elif isinstance(child, ast.ImportFrom) and child.module and child.level == 0:
                found.append((".".join(scope), child.module))
            visit(child, inner)

    visit(ast.parse(path.read_text()), ())
    return found


def _is_facade(path: Path, scope: str) -> bool:
    patterns = FACADES.get(str(path.relative_to(ROOT)), ())
    return any(fnmatch.fnmatchcase(scope, pattern) for pattern in patterns)


def _files(target: str) -> list[Path]:
    path = ROOT / target
    return [path] if path.suffix == ".py" else sorted(path.rglob("*.py"))


@pytest.mark.parametrize(("target", "forbidden"), RULES, ids=[rule[0] for rule in RULES])
def test_import_rules(target, forbidden):
    files = _files(target)
    assert files
    offending = [
        f"{path.relative_to(ROOT)}: {scope or '<module>'} imports {name}"
        for path in files
        for scope, name in imports_with_scope(path)
        if any(name == bad or name.startswith(bad + ".") for bad in forbidden)
        and not _is_facade(path, scope)
    ]
    assert offending == []


def test_the_rules_see_imports_inside_functions(tmp_path):
    module = tmp_path / "sample.py"
    module.write_text("import os\nclass A:\n    def f(self):\n        from del_core import io\n")
    assert imports_with_scope(module) == [("", "os"), ("A.f", "del_core")]


def test_every_facade_exists():
    for relative, patterns in FACADES.items():
        scopes = {scope for scope, _ in imports_with_scope(ROOT / relative)}
        for pattern in patterns:
            if "*" not in pattern:
                assert pattern in scopes, f"{relative}: no import in {pattern}"


def test_no_del_core_module_imports_the_package_root():
    """The root re-exports lazily; a module that imported it would load everything again."""
    offending = [
        f"{path.relative_to(ROOT)}: {scope or '<module>'}"
        for path in sorted((ROOT / "del_core").rglob("*.py"))
        if path != ROOT / "del_core" / "__init__.py"
        for scope, name in imports_with_scope(path)
        if name == "del_core"
    ]
    assert offending == []


def test_epiplan_reaches_del_core_through_its_public_names_only():
    offending = [
        f"{path.relative_to(ROOT)} imports {name}"
        for path in sorted((ROOT / "epiplan").rglob("*.py"))
        for _, name in imports_with_scope(path)
        if name.startswith("del_core.")
    ]
    assert offending == []
