"""The installed package works from any folder: the grammar ships inside the wheel."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MUDDY = ROOT / "examples" / "muddy3.json"
SHIPPED = ("pyproject.toml", "README.md", "del_core", "epiplan", "grammar")


def _run(command: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=300,
                          check=False)


def test_installed_command_runs_from_an_empty_folder(tmp_path):
    command = shutil.which("del-check")
    assert command is not None, "del-check is not on PATH: install the project first"
    result = _run([command, str(MUDDY), "m0 | m1 | m2", "K_c0 m0"], cwd=tmp_path)
    assert (result.returncode, result.stdout, result.stderr) == (1, "true\nfalse\n", "")


def test_module_entry_points(tmp_path):
    result = _run([sys.executable, "-m", "del_core", str(MUDDY), "m0"], cwd=tmp_path)
    assert (result.returncode, result.stdout) == (0, "true\n")
    result = _run([sys.executable, "-m", "epiplan", "--help"], cwd=tmp_path)
    assert result.returncode == 0 and "epiplan" in result.stdout


def _copy_source(tmp_path: Path) -> Path:
    source = tmp_path / "source"
    source.mkdir()
    for name in SHIPPED:
        origin = ROOT / name
        if origin.is_dir():
            shutil.copytree(origin, source / name,
                            ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        else:
            shutil.copy(origin, source / name)
    return source




BASE = {"epiplan", "lark", "numpy", "scipy", "networkx"}
"""The base install: the project and what del_core needs."""
INSTALLER = {"pip", "setuptools", "wheel"}
"""What a fresh virtual environment may hold before anything is installed."""


def test_the_base_install_alone_runs_del_check(tmp_path):
    """``pip install .`` (not editable) with its dependencies, into a fresh environment that
    borrows nothing: it holds only the base distributions, the package finds its grammar and
    its type marks in the wheel, not in the (deleted) source tree, and del-check runs there."""
    source = _copy_source(tmp_path)
    venv = tmp_path / "venv"
    created = _run([sys.executable, "-m", "venv", str(venv)], tmp_path)
    assert created.returncode == 0, created.stderr
    python = str(venv / "bin" / "python")
    # --no-compile: byte-compiling every module of scipy and networkx takes half the install,
    # and the few modules del-check imports are compiled when it first imports them.
    installed = _run([python, "-m", "pip", "install", "--quiet", "--no-compile", str(source)],
                     tmp_path)
    assert installed.returncode == 0, installed.stderr
    shutil.rmtree(source)
    listed = _run([python, "-c", "import importlib.metadata as m, json; "
                   "print(json.dumps(sorted(d.metadata['Name'].lower() "
                   "for d in m.distributions())))"], tmp_path)
    assert set(json.loads(listed.stdout)) - INSTALLER == BASE
    empty = tmp_path / "empty"
    empty.mkdir()
    where = _run([python, "-c", "import del_core, importlib.resources as r; "
                  "print(del_core.__file__); "
                  "print(r.files('del_core.grammar').joinpath('del.lark').is_file()); "
                  "print(all(r.files(p).joinpath('py.typed').is_file() "
                  "for p in ('del_core', 'epiplan')))"], empty)
    assert where.returncode == 0, where.stderr
    module_file, grammar_found, typed = where.stdout.split()
    assert Path(module_file).is_relative_to(venv) and grammar_found == typed == "True"
    result = _run([str(venv / "bin" / "del-check"), str(MUDDY), "K_c0 m0 | !K_c0 m0",
                   "K_c0 ("], empty)
    assert result.returncode == 2 and result.stdout == ""
    assert "line 1, column" in result.stderr
    result = _run([str(venv / "bin" / "del-check"), str(MUDDY), "--announce", "m0 | m1 | m2",
                   "K_c2 m2", "--worlds"], empty)
    assert (result.returncode, result.stdout, result.stderr) == (1, "K_c2 m2\tw001\n", "")
    result = _run([python, "-c", "import del_core.testing"], empty)
    assert result.returncode == 1
    assert "pip install 'epiplan[testing]'" in result.stderr.splitlines()[-1]
    result = _run([python, "-c", "import epiplan.sim"], empty)
    assert "pip install 'epiplan[planner]'" in result.stderr.splitlines()[-1]
    result = _run([python, "-c", "import numpy as np; from epiplan.geometry.assignment import "
                   "solve_assignment; print(solve_assignment(np.array([[1.0, 2.0], "
                   "[3.0, 1.0]])).owners.tolist())"], empty)
    assert (result.returncode, result.stdout) == (0, "[0, 1]\n"), result.stderr


def test_every_package_on_disk_is_listed_for_the_wheel():
    """pyproject.toml lists the packages by hand (the grammar folder is mapped): a package left
    out would work in an editable install and be missing from a real one."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10: the planner extra's tomli
        import tomli as tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "packages"]) - {"del_core.grammar"}
    on_disk = {".".join(path.parent.relative_to(ROOT).parts)
               for top in ("del_core", "epiplan") for path in (ROOT / top).rglob("__init__.py")}
    assert on_disk == listed
