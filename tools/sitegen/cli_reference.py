"""The command-line reference page, written from the argument parsers themselves.

Every console script of the ``epiplan`` distribution is listed; its module must offer
``build_parser()``, so a new command line appears on the page without anyone writing it.

>>> import argparse
>>> parser = argparse.ArgumentParser(prog="tool", description="Do one thing.")
>>> _ = parser.add_argument("--depth", metavar="N", help="search N levels (default %(default)s)",
...                         default=3)
>>> print(parser_markdown(parser, level=2))
## `tool`
<BLANKLINE>
Do one thing.
<BLANKLINE>
    usage: tool [-h] [--depth N]
<BLANKLINE>
| argument | meaning |
|---|---|
| `-h`, `--help` | show this help message and exit |
| `--depth N` | search N levels (default 3) |
<BLANKLINE>
"""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata
from collections.abc import Iterator

__all__ = ["DISTRIBUTION", "console_scripts", "page", "parser_markdown"]

DISTRIBUTION = "epiplan"
"""The distribution whose console scripts the page documents."""


def console_scripts(distribution: str = DISTRIBUTION) -> list[tuple[str, argparse.ArgumentParser]]:
    """Each console script of ``distribution`` with its parser, sorted by name.

    Raises ``LookupError`` naming the script when its module has no ``build_parser()``."""
    scripts = []
    for entry in importlib.metadata.distribution(distribution).entry_points:
        if entry.group != "console_scripts":
            continue
        module = importlib.import_module(entry.module)
        build = getattr(module, "build_parser", None)
        if build is None:
            raise LookupError(f"console script {entry.name!r} ({entry.value}): "
                              f"{entry.module} has no build_parser() for the CLI reference")
        scripts.append((entry.name, build()))
    return sorted(scripts, key=lambda item: item[0])


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _help(action: argparse.Action, parser: argparse.ArgumentParser) -> str:
    # The format specifiers argparse documents for help strings: %(prog)s and the action's
    # own attributes, such as %(default)s.
    text = action.help or ""
    if "%" in text:
        text = text % {**vars(action), "prog": parser.prog}
    if action.choices is not None and not isinstance(action, argparse._SubParsersAction):
        text += f" (one of {', '.join(f'`{choice}`' for choice in action.choices)})"
    return text


def _flags(action: argparse.Action) -> str:
    if not action.option_strings:
        return f"`{action.metavar or action.dest}`"
    metavar = action.metavar if action.nargs != 0 else None
    if metavar is None and action.nargs != 0:
        metavar = action.dest.upper()
    suffix = f" {metavar}" if metavar else ""
    if action.nargs in ("+", "*"):
        suffix += " ..."
    return ", ".join(f"`{flag}{suffix}`" if flag == action.option_strings[-1] else f"`{flag}`"
                     for flag in action.option_strings)


def _subcommands(parser: argparse.ArgumentParser) -> Iterator[argparse.ArgumentParser]:
    for action in parser._actions:  # argparse keeps its actions in this documented-by-use list
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.values()


def parser_markdown(parser: argparse.ArgumentParser, level: int) -> str:
    """One command as Markdown: a heading, its description, its usage, a table of its
    arguments, then each sub-command one level deeper."""
    lines = [f"{'#' * level} `{parser.prog}`", ""]
    if parser.description:
        lines += [" ".join(parser.description.split()), ""]
    usage = parser.format_usage().strip()
    lines += ["    " + line for line in usage.splitlines()]
    lines += ["", "| argument | meaning |", "|---|---|"]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._choices_actions:
                lines.append(f"| `{choice.dest}` | {_cell(choice.help or '')} |")
            continue
        if action.help == argparse.SUPPRESS:
            continue
        lines.append(f"| {_flags(action)} | {_cell(_help(action, parser))} |")
    lines.append("")
    if parser.epilog:
        lines += [" ".join(parser.epilog.split()), ""]
    for sub in _subcommands(parser):
        lines.append(parser_markdown(sub, level + 1))
    return "\n".join(lines)


def page(distribution: str = DISTRIBUTION) -> str:
    """The whole CLI reference page."""
    parts = ["# Command-line reference", "",
             "Written from the argument parsers when the site is built, so it lists every "
             "option the commands accept. [cli.md](cli.md) explains what they do, with "
             "examples.", ""]
    for _, parser in console_scripts(distribution):
        parts.append(parser_markdown(parser, level=2))
    return "\n".join(parts)
