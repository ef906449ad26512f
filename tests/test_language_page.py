"""docs/language.md against grammar/del.lark: every rule of the grammar that builds a formula
has its rows, every operator and alias the grammar accepts is written in them, and every
example parses and has the value the page gives it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from lark import Lark
from lark.lexer import PatternRE, PatternStr

from del_core import Checker, load_event_model, load_model, parse

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "language.md"
GRAMMAR = ROOT / "grammar" / "del.lark"
MODELS = {"muddy3": "examples/muddy3.json", "two_robots": "examples/two_robots.json"}
EVENT_MODELS = {"Mirror": "examples/mirror.json"}
"""What the page says its examples are checked on."""


def _cells(line: str) -> list[str]:
    return [cell.strip().replace("\\|", "|")
            for cell in re.split(r"(?<!\\)\|", line.strip().strip("|"))]


def _rows() -> list[dict[str, str]]:
    lines = PAGE.read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("| rule |"))
    header = _cells(lines[start])
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append(dict(zip(header, _cells(line), strict=True)))
    return rows


def _code(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def _spellings() -> dict[str, set[str]]:
    """For each named rule of the grammar (``-> name``), the literal operators it accepts,
    through the operator rules it uses (``_and: "&" | "∧" ...``), and the prefixes of the
    modality tokens (``K_``, ``Kw_``, ...)."""
    grammar = Lark(GRAMMAR.read_text(encoding="utf-8"), parser="lalr")
    patterns = {terminal.name: terminal.pattern for terminal in grammar.terminals}
    literals: dict[str, set[str]] = {}
    for rule in grammar.rules:
        if rule.origin.name.startswith("_") and not rule.origin.name.startswith("__"):
            for symbol in rule.expansion:
                if isinstance(patterns.get(symbol.name), PatternStr):
                    literals.setdefault(rule.origin.name, set()).add(patterns[symbol.name].value)
    spellings: dict[str, set[str]] = {}
    for rule in grammar.rules:
        if not rule.alias:
            continue
        found = spellings.setdefault(rule.alias, set())
        for symbol in rule.expansion:
            pattern = patterns.get(symbol.name)
            if isinstance(pattern, PatternStr):
                found.add(pattern.value)
            elif isinstance(pattern, PatternRE) and symbol.name.endswith("MODALITY"):
                prefixes = re.match(r"\(\?:([^)]*)\)_", pattern.value).group(1)
                found.update(f"{prefix}_" for prefix in prefixes.split("|"))
            elif symbol.name in literals and symbol.name not in ("_agents", "_arguments"):
                found.update(literals[symbol.name])
    return spellings


def test_every_named_rule_of_the_grammar_has_rows_and_no_other():
    assert {row["rule"].strip("`") for row in _rows()} == set(_spellings())


@pytest.mark.parametrize("rule", sorted(_spellings()))
def test_every_operator_and_alias_is_written(rule):
    written = " ".join(row["written"] + " " + row["also written"]
                       for row in _rows() if row["rule"] == f"`{rule}`")
    missing = {spelling for spelling in _spellings()[rule] if spelling not in written}
    assert not missing, f"{rule}: the page does not write {sorted(missing)}"


def test_each_written_form_and_alias_parses():
    for row in _rows():
        for text in _code(row["written"]) + _code(row["also written"]):
            parse(text.replace("φ", "p").replace("ψ", "q"))


@pytest.mark.parametrize("row", _rows(), ids=lambda row: row["example"])
def test_the_examples_have_the_values_shown(row):
    model = load_model(ROOT / MODELS[row["on"]])
    events = {name: load_event_model(ROOT / path) for name, path in EVENT_MODELS.items()}
    (text,) = _code(row["example"])
    assert Checker(model, events).check(parse(text)) is (row["value"] == "true"), text
