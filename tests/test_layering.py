"""The architecture's import rules: epiplan -> del_core, never back; inside del_core, syntax
knows nothing of models, models nothing of semantics, semantics nothing of io, render, cli or
examples; the product kernel stands below the checker and the update, and the checker does not
reach up to the update; geometry knows nothing of the simulator; the simulator and the planner
never import each other (both import the contract and the configuration; only the missions,
the IR-SIM bridge and the command line see both), and the IR-SIM bridge uses nothing of the
builtin simulator but its scenarios.

Imports inside functions count too, except in a short list of facades: methods that hand a
call over to a higher layer on purpose (``model.check(...)`` runs the checker).

No two modules of del_core or epiplan import each other, directly or through others (imports
inside functions count here as well, the facades' hand-overs apart); no hand-written module is
longer than 450 lines, no function longer than 80."""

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
                                         "del_core.semantics.product",
                                         "del_core.semantics.model_checker")),
    ("del_core/semantics/checker.py", ("del_core.semantics.update", "del_core.semantics.explain",
                                       "del_core.semantics.bisimulation",
                                       "del_core.semantics.bisimilarity")),
    ("del_core/semantics/model_checker.py", ("del_core.semantics.update",
                                             "del_core.semantics.explain",
                                             "del_core.semantics.bisimulation")),
    ("epiplan/geometry", ("epiplan.sim", "epiplan.planner", "epiplan.epistemic",
                          "epiplan.missions", "epiplan.contract", "epiplan.config")),
    ("epiplan/epistemic", ("epiplan.geometry", "epiplan.planner", "epiplan.sim",
                           "epiplan.missions")),
    ("epiplan/sim", ("epiplan.planner", "epiplan.epistemic", "epiplan.missions",
                     "epiplan.irsim_bridge")),
    ("epiplan/planner", ("epiplan.sim", "epiplan.missions", "epiplan.irsim_bridge")),
    # IR-SIM stands where the builtin simulator stands: the bridge reads scenarios, never the
    # builtin world's queries, lidar, motion, truth or env, nor the builtin driver
    ("epiplan/irsim_bridge", ("epiplan.sim.world", "epiplan.sim.lidar", "epiplan.sim.truth",
                              "epiplan.sim.env", "epiplan.missions.mission",
                              "epiplan.missions.recording", "epiplan.geometry.kinematics")),
    ("epiplan/missions/records.py", ("epiplan.sim",)),
    ("epiplan/missions/measures.py", ("epiplan.sim",)),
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
    "del_core/syntax/propositional.py": ("Formula.__str__", "*._repr_*_", "as_formula"),
    "del_core/symbolic/structure_base.py": ("Structure.check", "Structure.valid",
                                           "Structure.holds_at"),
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
    if not path.is_relative_to(ROOT):
        return False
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


# -- import cycles and sizes ----------------------------------------------------------------

PACKAGES = ("del_core", "epiplan")

MAX_MODULE_LINES = 450
MAX_FUNCTION_LINES = 80

GENERATED_MARKER = "# Generated by "
"""The first line of a generated module (parser tables...): the size checks skip it."""


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    """Every module of the two packages, by dotted name."""
    return {_module_name(path): path for package in PACKAGES
            for path in sorted((ROOT / package).rglob("*.py"))}


def _imported_modules(name: str, path: Path, known: set[str]) -> set[str]:
    """The modules of ``known`` that module ``name`` imports, anywhere in it (inside functions
    too, except the facades' hand-overs), relative imports resolved; ``from package import
    module`` counts as the module."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def resolve(node: ast.Import | ast.ImportFrom) -> list[str]:
        if isinstance(node, ast.Import):
            return [alias.name for alias in node.names]
        base = node.module or ""
        if node.level:
            anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
            base = ".".join([*anchor, *([base] if base else [])])
        return [base, *(f"{base}.{alias.name}" for alias in node.names)]

    def visit(node: ast.AST, scope: tuple[str, ...]) -> None:
        for child in ast.iter_child_nodes(node):
            inner = scope
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                inner = (*scope, child.name)
            elif (isinstance(child, (ast.Import, ast.ImportFrom))
                  and not _is_facade(path, ".".join(scope))):
                for target in resolve(child):
                    while target and target not in known:
                        target = target.rpartition(".")[0]
                    if target and target != name:
                        found.add(target)
            visit(child, inner)

    visit(ast.parse(path.read_text()), ())
    return found


def import_cycles(package: str) -> list[list[str]]:
    """The strongly connected components of more than one module in the import graph of the
    two packages that hold a module of ``package``, each sorted."""
    import networkx as nx

    modules = _modules()
    known = set(modules)
    graph = nx.DiGraph()
    for name, path in modules.items():
        graph.add_node(name)
        graph.add_edges_from((name, target) for target in _imported_modules(name, path, known))
    return sorted(sorted(component) for component in nx.strongly_connected_components(graph)
                  if len(component) > 1
                  and any(m == package or m.startswith(package + ".") for m in component))


@pytest.mark.parametrize("package", PACKAGES)
def test_no_import_cycles(package):
    assert import_cycles(package) == []


def test_the_cycle_check_sees_imports_inside_functions(tmp_path):
    module = tmp_path / "sample.py"
    module.write_text("from . import b\ndef f():\n    from del_core.syntax.formula import Atom\n")
    known = {"del_core.syntax", "del_core.syntax.formula", "del_core.syntax.b"}
    assert _imported_modules("del_core.syntax.a", module, known) == {
        "del_core.syntax", "del_core.syntax.b", "del_core.syntax.formula"}


def _generated(path: Path) -> bool:
    with path.open() as file:
        return file.readline().startswith(GENERATED_MARKER)


def _hand_written() -> list[Path]:
    return [path for package in PACKAGES for path in sorted((ROOT / package).rglob("*.py"))
            if not _generated(path)]


HAND_WRITTEN = _hand_written()
_MODULE_IDS = [str(path.relative_to(ROOT)) for path in HAND_WRITTEN]


@pytest.mark.parametrize("path", HAND_WRITTEN, ids=_MODULE_IDS)
def test_no_module_is_too_long(path):
    lines = len(path.read_text().splitlines())
    assert lines <= MAX_MODULE_LINES, f"{path.relative_to(ROOT)}: {lines} lines"


@pytest.mark.parametrize("path", HAND_WRITTEN, ids=_MODULE_IDS)
def test_no_function_is_too_long(path):
    offending = [
        f"{path.relative_to(ROOT)}:{node.lineno}: {node.name}: {lines} lines"
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        and (lines := node.end_lineno - node.lineno + 1) > MAX_FUNCTION_LINES
    ]
    assert offending == []


def test_generated_modules_are_marked():
    from del_core.syntax.tables import GENERATED_MARKER as WRITTEN
    from del_core.syntax.tables import TABLES_FILE, tables_source

    assert WRITTEN == GENERATED_MARKER and tables_source().startswith(GENERATED_MARKER)
    assert _generated(TABLES_FILE)
