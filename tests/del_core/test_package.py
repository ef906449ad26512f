"""The package root: every public name re-exported lazily (PEP 562), and a quick start."""

from __future__ import annotations

import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

import del_core

ROOT = Path(__file__).resolve().parents[2]
MUDDY = ROOT / "examples" / "muddy3.json"


def _loaded_after(code: str) -> set[str]:
    """The top-level packages in sys.modules after running ``code`` in a fresh interpreter."""
    probe = code + "\nimport sys\nprint(' '.join(sorted(sys.modules)))"
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True, cwd=ROOT)
    return set(result.stdout.splitlines()[-1].split())


def test_all_and_the_table_agree_and_name_each_export_once():
    source = (ROOT / "del_core" / "__init__.py").read_text()
    assert len(del_core.__all__) == len(set(del_core.__all__))
    assert set(del_core.__all__) == set(del_core._EXPORTS)
    for name in del_core._EXPORTS:  # the table's line is the one place a name stands
        assert len(re.findall(rf"[\"']{name}[\"']", source)) == 1, name


@pytest.mark.parametrize("name", del_core.__all__)
def test_every_public_name_is_the_object_its_module_defines(name):
    module = importlib.import_module(del_core._EXPORTS[name])
    assert getattr(del_core, name) is getattr(module, name)


def test_star_import_and_dir_list_every_public_name():
    namespace: dict[str, object] = {}
    exec("from del_core import *", namespace)
    assert set(del_core.__all__) <= set(namespace)
    assert set(del_core.__all__) <= set(dir(del_core))
    assert del_core.__version__


def test_star_import_on_the_base_install_leaves_out_the_symbolic_names():
    # dd made unimportable, as on an install without the symbolic extra
    code = ("import sys\n"
            "sys.modules['dd'] = None\n"
            "namespace = {}\n"
            "exec('from del_core import *', namespace)\n"
            "import del_core\n"
            "symbolic = {'BeliefStructure', 'KnowledgeStructure', 'SymbolicChecker', "
            "'to_explicit', 'to_symbolic'}\n"
            "assert not symbolic & set(del_core.__all__), del_core.__all__\n"
            "assert not symbolic & set(namespace)\n"
            "assert {'Knows', 'KripkeModel', 'check', 'parse'} <= set(namespace)\n"
            "assert set(del_core.__all__) | symbolic == set(del_core._EXPORTS)\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=ROOT, check=False)
    assert result.returncode == 0, result.stderr


def test_submodules_and_unknown_names():
    assert del_core.io.load_model is del_core.load_model
    assert del_core.semantics.checker.Checker is del_core.Checker
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        del_core.no_such_name  # noqa: B018
    assert not hasattr(del_core, "_private")


def test_importing_the_package_loads_nothing_else():
    loaded = _loaded_after("import del_core")
    assert not {"numpy", "scipy", "lark", "networkx"} & loaded
    assert {name for name in loaded if name.startswith("del_core.")} == {"del_core._version"}


def test_one_name_loads_only_what_it_needs():
    loaded = _loaded_after("from del_core import Knows, DelError")
    assert "del_core.syntax.formula" in loaded
    assert not {"numpy", "scipy", "lark", "del_core.io", "del_core.semantics"} & loaded


def test_del_check_on_partitions_loads_no_scipy_sparse():
    # (common knowledge does: its components come from scipy.sparse.csgraph)
    code = ("from del_core.cli import main\n"
            f"assert main([{str(MUDDY)!r}, '--announce', 'm0 | m1 | m2', '--minimize', "
            "'K_c0 m0', 'E_{c0,c1} (m0 | m1 | m2)', '[!m0] K_c1 m0', '--worlds']) == 1")
    loaded = _loaded_after(code)
    assert "scipy" not in loaded and "scipy.sparse" not in loaded


def test_help_loads_neither_lark_nor_numpy_nor_scipy():
    code = ("from del_core.cli import main\n"
            "import contextlib, io\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['--help']) == 0")
    assert not {"lark", "numpy", "scipy"} & _loaded_after(code)


def test_a_sparse_relation_loads_scipy_only_for_its_scipy_matrix():
    code = ("from del_core.models.relations import SparseRelation\n"
            "import numpy as np, sys\n"
            "relation = SparseRelation.from_edges([(0, 1)], 2).restrict([1, 0])\n"
            "assert relation.diamond(np.array([True, False])).tolist() == [False, True]\n"
            "assert 'scipy.sparse' not in sys.modules")
    assert "scipy.sparse" not in _loaded_after(code)
    assert "scipy.sparse" in _loaded_after(code + "\nrelation.matrix")


def test_reading_a_model_loads_no_writer():
    code = (f"from del_core.io import load_model\nload_model({str(MUDDY)!r})")
    assert "del_core.io.writing" not in _loaded_after(code)
