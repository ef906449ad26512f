"""Collection for ``pytest --doctest-modules del_core epiplan``: a module that needs an extra
whose library is not installed is skipped, not failed (the base install has no Hypothesis,
shapely or cvxpy)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent

NEEDS = {
    "del_core/testing": "hypothesis",  # testing extra
    "del_core/symbolic": "dd",  # symbolic extra
    "del_core/io/structures.py": "dd",  # symbolic extra: the examples build structures
    "del_core/io/smcdel.py": "dd",  # symbolic extra
    "del_core/cli/symbolic.py": "dd",  # symbolic extra
    "tests/del_core/symbolic": "dd",  # symbolic extra
    "tests/del_core/cli/test_symbolic_backend.py": "dd",  # symbolic extra
    "epiplan/testing.py": "hypothesis",  # testing extra
    "epiplan/sim": "shapely",  # planner extra
    "epiplan/sim/env.py": "pettingzoo",  # planner extra
    "epiplan/geometry/assignment.py": "cvxpy",  # planner extra: the model's examples
    "tools": "mkdocs",  # docs extra: the site's build-time modules
    "tests/sitegen": "mkdocs",  # docs extra
    "tests/test_site.py": "mkdocs",  # docs extra
}
"""Files and folders, and the optional library whose absence skips them."""


def missing_extra(path: Path) -> str | None:
    """The optional library ``path`` needs and that is not installed, or None."""
    for needer, library in NEEDS.items():
        if path.is_relative_to(ROOT / needer) and importlib.util.find_spec(library) is None:
            return library
    return None


def pytest_ignore_collect(collection_path: Path, config) -> bool | None:
    return True if missing_extra(collection_path) else None
