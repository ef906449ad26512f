"""The documentation site's MkDocs hooks (``mkdocs.yml``): they add the pages and pictures
made at build time (see :mod:`sitegen`)."""

from __future__ import annotations

import logging
from pathlib import Path

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.structure.files import File, Files, InclusionLevel
from mkdocs.structure.pages import Page
from sitegen import api_reference, cli_reference, pictures, repository_files

_LOG = logging.getLogger("mkdocs.hooks.site")  # mkdocs shows its loggers' INFO lines
_PAGES: dict[str, int] = {}  # the pages to build, and how many have been read


def _root(config: MkDocsConfig) -> Path:
    return Path(config.config_file_path).resolve().parent


def on_config(config: MkDocsConfig) -> MkDocsConfig:
    """Register the ``picture`` code block with pymdownx.superfences."""
    superfences = config.mdx_configs.setdefault("pymdownx.superfences", {})
    fences = superfences.setdefault("custom_fences", [])
    if not any(entry.get("name") == "picture" for entry in fences):
        fences.append({"name": "picture", "class": "picture", "format": pictures.fence})
    return config


def on_files(files: Files, config: MkDocsConfig) -> Files:
    """Add the API pages, the CLI reference and the copies of linked repository files."""
    root = _root(config)
    for path, text in api_reference.pages(root).items():
        files.append(File.generated(config, path, content=text))
    files.append(File.generated(config, "cli-reference.md", content=cli_reference.page()))
    docs = Path(config.docs_dir)
    for path in sorted(repository_files.linked_files(docs, docs.glob("*.md"))):
        files.append(File.generated(config, f"{repository_files.FOLDER}/{path}",
                                    abs_src_path=str(root / path),
                                    inclusion=InclusionLevel.NOT_IN_NAV))
    _PAGES.clear()
    _PAGES.update(total=len(files.documentation_pages()), read=0)
    _LOG.info("building %d pages (API reference, pictures drawn now: about half a minute)",
              _PAGES["total"])
    return files


def on_page_markdown(markdown: str, page: Page, **kwargs: object) -> str:
    """Point links to repository files at the site's copies (and say which page is read)."""
    _PAGES["read"] = _PAGES.get("read", 0) + 1
    _LOG.info("page %d of %d: %s", _PAGES["read"], _PAGES.get("total", 0), page.file.src_uri)
    return repository_files.relinked(markdown, page.file.src_uri)
