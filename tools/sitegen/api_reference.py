"""The API reference pages, written from the packages' own public names.

One page per package and per sub-package (``api/del_core.md``, ``api/del_core.syntax.md``, ...):
each public module of it rendered by mkdocstrings (signatures with their types, docstrings),
with only the names the module defines; the names it re-exports link to their definitions, so
each object is documented once. Public means what Griffe calls public: listed in ``__all__``
when the module has one, otherwise not starting with an underscore. A package root that
re-exports lazily computes its ``__all__`` from its table of exports (``_EXPORTS``: name ->
module); the table, read from the source, stands for ``__all__`` then.
"""

from __future__ import annotations

import ast
import json
from collections.abc import Iterator
from pathlib import Path

import griffe

__all__ = ["PACKAGES", "load", "page_path", "pages", "public_modules"]

PACKAGES = ("del_core", "epiplan")
"""The packages the reference covers."""


def load(root: Path) -> dict[str, griffe.Module]:
    """Each package of ``PACKAGES`` as Griffe reads it from the source tree at ``root``
    (nothing is imported), loaded together so that re-exports across them resolve."""
    loader = griffe.GriffeLoader(search_paths=[str(root)])
    packages = {package: loader.load(package) for package in PACKAGES}
    for package in packages.values():
        for module in public_modules(package):
            _read_lazy_exports(module)
    return packages


def _read_lazy_exports(module: griffe.Module) -> None:
    """Give a module without a literal ``__all__`` the names of its ``_EXPORTS`` table."""
    table = module.members.get("_EXPORTS")
    if module.exports is None and table is not None and not table.is_alias:
        module.exports = set(ast.literal_eval(str(table.value)))


def public_modules(module: griffe.Module) -> Iterator[griffe.Module]:
    """``module`` and every public module below it, packages before their modules."""
    yield module
    for sub in sorted(module.modules.values(), key=lambda m: (not m.is_init_module, m.name)):
        if not sub.is_alias and sub.is_public and not sub.name.startswith("_"):
            yield from public_modules(sub)


def page_path(module: griffe.Module) -> str:
    """The page that documents ``module``: its package's page, or its own for a package."""
    package = module if module.is_init_module else module.parent
    return f"api/{package.path}.md"


def _own_and_exported(module: griffe.Module) -> tuple[list[str], list[griffe.Alias]]:
    own, exported = [], []
    for name, member in module.members.items():
        if not member.is_public:
            continue
        if isinstance(member, griffe.Alias):
            if not member.final_target.is_module:  # modules have sections of their own
                exported.append(member)
        elif not member.is_module:
            own.append(name)
    return own, exported


def _section(module: griffe.Module) -> str:
    own, exported = _own_and_exported(module)
    members = json.dumps(own) if own else "false"  # quoted: YAML reads a bare NO as false
    lines = [f"::: {module.path}", "    options:", f"      members: {members}", ""]
    if exported:
        lines += [f"Also importable from `{module.path}`:", "",
                  "| name | defined in |", "|---|---|"]
        for alias in sorted(exported, key=lambda a: a.name):
            target = alias.final_target
            lines.append(f"| [`{alias.name}`][{target.path}] | `{target.parent.path}` |")
        lines.append("")
    return "\n".join(lines)


def pages(root: Path) -> dict[str, str]:
    """Every API page by its path under the docs folder, as Markdown."""
    sections: dict[str, list[str]] = {}
    titles: dict[str, str] = {}
    for package in load(root).values():
        for module in public_modules(package):
            path = page_path(module)
            if module.is_init_module:
                titles[path] = module.path
            sections.setdefault(path, []).append(_section(module))
    return {path: "\n".join([f"# `{titles[path]}`", "", *parts])
            for path, parts in sections.items()}
