"""Optional libraries: one clear error naming the extra, and doctests skipped without it."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from del_core.errors import DelError
from del_core.extras import MissingExtraError, require

ROOT = Path(__file__).resolve().parents[2]


def test_require_returns_the_module():
    assert require("json", "render", "a test").__name__ == "json"


def test_a_missing_library_names_its_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(MissingExtraError) as caught:
        require("matplotlib", "render", "del_core.render")
    error = caught.value
    assert str(error) == ("del_core.render needs matplotlib, which the 'render' extra installs: "
                          "pip install 'epiplan[render]'")
    assert isinstance(error, DelError) and isinstance(error, ModuleNotFoundError)
    assert error.name == "matplotlib"


def test_a_missing_dependency_inside_an_installed_library_is_not_hidden(tmp_path, monkeypatch):
    (tmp_path / "broken_library.py").write_text("import no_such_inner_module\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(ModuleNotFoundError) as caught:
        require("broken_library", "render", "a test")
    assert not isinstance(caught.value, MissingExtraError)
    assert caught.value.name == "no_such_inner_module"


def test_testing_without_hypothesis_names_the_testing_extra():
    code = ("import sys; sys.modules['hypothesis'] = None\n"
            "try:\n    import del_core.testing\n"
            "except Exception as error:\n    print(type(error).__name__, error)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout == ("MissingExtraError del_core.testing needs hypothesis, which the "
                             "'testing' extra installs: pip install 'epiplan[testing]'\n")


def _root_conftest():
    spec = importlib.util.spec_from_file_location("root_conftest", ROOT / "conftest.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_doctest_collection_skips_modules_whose_extra_is_missing(monkeypatch):
    conftest = _root_conftest()
    testing = ROOT / "del_core" / "testing" / "formulas.py"
    assert conftest.missing_extra(testing) is None  # the test extra installs everything
    present = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name: None if name == "hypothesis" else present(name))
    assert conftest.missing_extra(testing) == "hypothesis"
    assert conftest.missing_extra(ROOT / "del_core" / "syntax" / "parser.py") is None
