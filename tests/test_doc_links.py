"""Docs and READMEs link only to files in the repository, and every relative link resolves."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted({ROOT / "README.md", *ROOT.glob("docs/*.md"), *ROOT.glob("*/README.md")})
LINK = re.compile(r"\]\(([^)\s]+)\)")


def _generated(path: Path) -> bool:
    """A page the site makes when it is built (tools/site_hooks.py): the CLI reference, or the
    API page of a package; the strict site build checks links to them."""
    if not path.is_relative_to(ROOT / "docs"):
        return False
    page = path.relative_to(ROOT / "docs").as_posix()
    if page == "cli-reference.md":
        return True
    package = page.removeprefix("api/").removesuffix(".md")
    return page.startswith("api/") and (ROOT / package.replace(".", "/") / "__init__.py").is_file()


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_links_stay_inside_the_repository(page):
    for target in LINK.findall(page.read_text()):
        path = target.split("#", 1)[0]
        assert "://" not in target, f"{page.name}: links outside the repository: {target}"
        resolved = (page.parent / path).resolve()
        assert resolved.is_relative_to(ROOT), f"{page.name}: {target} leaves the repository"
        assert resolved.exists() or _generated(resolved), f"{page.name}: {target} does not exist"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_page_points_at_files_outside_the_repository(page):
    assert "shared/spec" not in page.read_text()
