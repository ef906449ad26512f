"""The documentation site builds with warnings as errors (``mkdocs build --strict``: a dead
link or anchor, a page left out of the nav, a picture that cannot be drawn or a docstring
mkdocstrings cannot read fails it), every page is in the nav, and the API reference documents
every public name of del_core and epiplan."""

from __future__ import annotations

import importlib
import inspect
import os
import pkgutil
import subprocess
import sys
from pathlib import Path

import mkdocs.config
import mkdocs.exceptions
import pytest
import yaml
from mkdocs.commands.build import build
from mkdocstrings import Inventory

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("del_core", "epiplan")


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The site, built once, as ``mkdocs build --strict`` builds it."""
    out = tmp_path_factory.mktemp("site")
    completed = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=600, check=False,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert completed.returncode == 0, completed.stderr[-4000:]
    return out


def _nav_pages(entries) -> list[str]:
    pages = []
    for entry in entries:
        value = next(iter(entry.values())) if isinstance(entry, dict) else entry
        pages += _nav_pages(value) if isinstance(value, list) else [value]
    return pages


def test_every_page_of_docs_is_in_the_nav():
    nav = _nav_pages(yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"])
    missing = sorted(page.name for page in (ROOT / "docs").glob("*.md") if page.name not in nav)
    assert not missing, f"add these pages to the nav of mkdocs.yml: {missing}"


def test_the_site_has_every_page_and_the_generated_ones(site):
    nav = _nav_pages(yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"])
    for page in nav:
        built = site / ("index.html" if page == "index.md" else page[:-3] + "/index.html")
        assert built.is_file(), page
    assert (site / "repository" / "grammar" / "del.lark").is_file()


def _public_names(module) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:
        names = [name for name, value in vars(module).items() if not name.startswith("_")
                 and getattr(value, "__module__", None) == module.__name__]
    return [name for name in names if not inspect.ismodule(getattr(module, name))]


def _public_modules():
    for package in PACKAGES:
        root = importlib.import_module(package)
        yield root
        for info in pkgutil.walk_packages(root.__path__, f"{package}."):
            if not any(part.startswith("_") for part in info.name.split(".")):
                yield importlib.import_module(info.name)


def test_the_api_reference_documents_every_public_name(site):
    with (site / "objects.inv").open("rb") as file:
        documented = set(Inventory.parse_sphinx(file))
    missing = []
    for module in _public_modules():
        for name in _public_names(module):
            value = getattr(module, name)
            if inspect.isclass(value):
                path = f"{value.__module__}.{value.__qualname__}"
            elif inspect.isfunction(value):  # by name: strategies are wrapped by Hypothesis
                path = f"{value.__module__}.{value.__name__}"
            else:  # a constant: documented where it is defined, perhaps re-exported here
                path = f"{module.__name__}.{name}"
                if path not in documented and any(item.endswith(f".{name}")
                                                  and item.startswith(module.__name__)
                                                  for item in documented):
                    continue
            if path not in documented:
                missing.append(f"{module.__name__}.{name} ({path})")
    assert not missing, missing


def _mini_site(tmp_path: Path, page: str) -> mkdocs.config.defaults.MkDocsConfig:
    """A two-page site of its own with the project's validation settings and theme."""
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "index.md").write_text("# Home\n\n## A heading\n")
    (docs / "page.md").write_text(page)
    settings = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    config = {"site_name": "t", "nav": ["index.md", "page.md"], "strict": True,
              "validation": settings["validation"], "theme": settings["theme"]}
    (tmp_path / "mkdocs.yml").write_text(yaml.safe_dump(config))
    return mkdocs.config.load_config(config_file=str(tmp_path / "mkdocs.yml"))


@pytest.mark.parametrize("link", ["[gone](missing.md)", "[gone](index.md#no-such-heading)",
                                  "[gone](#nowhere)", "![gone](img/missing.png)"])
def test_a_dead_internal_link_fails_the_build(tmp_path, link):
    with pytest.raises(mkdocs.exceptions.Abort):
        build(_mini_site(tmp_path, f"# Page\n\n{link}\n"))


def test_a_live_link_builds(tmp_path):
    build(_mini_site(tmp_path, "# Page\n\n[home](index.md#a-heading)\n"))
    assert (tmp_path / "site" / "page" / "index.html").is_file()
