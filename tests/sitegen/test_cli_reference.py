"""The CLI reference page names every console script, every sub-command and every option."""

from __future__ import annotations

import argparse
import importlib.metadata

import pytest
from sitegen import cli_reference


def _parsers(parser: argparse.ArgumentParser):
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _parsers(sub)


def test_every_console_script_is_on_the_page():
    scripts = {entry.name for entry in importlib.metadata.distribution("epiplan").entry_points
               if entry.group == "console_scripts"}
    assert {name for name, _ in cli_reference.console_scripts()} == scripts


def test_every_command_and_option_is_on_the_page():
    page = cli_reference.page()
    for _, parser in cli_reference.console_scripts():
        for command in _parsers(parser):
            assert f"`{command.prog}`" in page
            for action in command._actions:
                for flag in action.option_strings:
                    assert f"`{flag}" in page, f"{command.prog} {flag}"


def test_a_script_without_a_parser_is_named(monkeypatch):
    entry = importlib.metadata.EntryPoint("tool", "json:loads", "console_scripts")

    class Distribution:
        entry_points = (entry,)

    monkeypatch.setattr(importlib.metadata, "distribution", lambda name: Distribution)
    with pytest.raises(LookupError, match=r"'tool'.*json has no build_parser"):
        cli_reference.console_scripts("anything")
