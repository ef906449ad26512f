"""The prebuilt parser tables match the grammar: made from its text, with its terminals and
rules, and they answer every text (formula or error message) as the grammar's parser does."""

from __future__ import annotations

import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import FormulaSyntaxError
from del_core.syntax import _parser_tables, parse_errors, tables
from del_core.syntax import parser as parser_module
from del_core.syntax.formula import (
    And,
    Announcement,
    Atom,
    CommonKnowledge,
    EventUpdateDual,
    Implies,
    Knows,
    Not,
)
from del_core.testing.formulas import formula_texts

TEXTS = [
    "K_a p & q", "p ∧ ¬q", "C_{b,a,a} p", "[!p] K_a p", "<E:e> q", "[E:e] K_a p",
    "track(A1, p11_2) -> A1 @ A2", "Kw_robot_2 p <-> !B_a q", "D_{a,b} (p | q)",
    "p &", "(p & q", "p)", "p q", "(p q)", "K_ p", "K_{a} p", "E_{} p", "[~p]q", "A1 @ K_a",
    "[true]p", "track()", "p - q", "", "   ", "K_not p", "p\n&\n", "CB_{a} p", "!!!p",
]


def _answer(text: str) -> str:
    try:
        return repr(parser_module.parse(text))
    except FormulaSyntaxError as error:
        return f"error: {error}"


def _answers_with(monkeypatch: pytest.MonkeyPatch, parser, texts) -> list[str]:
    with monkeypatch.context() as patch:
        patch.setattr(parser_module, "_parser", lambda: parser)
        parse_errors._terminal_names.cache_clear()
        parse_errors._relexer.cache_clear()
        answers = [_answer(text) for text in texts]
    parse_errors._terminal_names.cache_clear()
    parse_errors._relexer.cache_clear()
    return answers


def test_the_written_tables_are_current():
    assert tables.stale_reasons() == [], "run: python -m del_core.syntax.tables"


def test_parse_uses_the_prebuilt_tables():
    assert parser_module._prebuilt_parser() is not None
    code = ("import lark\n"
            "def refuse(*args, **kwargs):\n    raise AssertionError('grammar analysed')\n"
            "lark.Lark.__init__ = refuse\n"
            "from del_core.syntax.parser import parse\n"
            "print(parse('K_a p & q'))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=False)
    assert (result.returncode, result.stdout) == (0, "K_a p & q\n"), result.stderr


def test_prebuilt_and_grammar_parsers_answer_alike(monkeypatch):
    prebuilt = parser_module._prebuilt_parser()
    built = parser_module.build_parser()
    assert tables.outline(prebuilt) == tables.outline(built)
    assert _answers_with(monkeypatch, prebuilt, TEXTS) == _answers_with(monkeypatch, built, TEXTS)


_BUILT = parser_module.build_parser()
_PREBUILT = parser_module._prebuilt_parser()
_NOISE = st.text(alphabet="pqaK_BCEDw&|!~()[]<>:@,{}-=>1 ", max_size=24)


@settings(max_examples=60)
@given(st.lists(formula_texts(agents=("a", "b"), atoms=("p", "q"), dynamic=True) | _NOISE,
                min_size=1, max_size=5))
def test_drawn_texts_get_the_same_answers(texts):
    with pytest.MonkeyPatch.context() as monkeypatch:
        assert (_answers_with(monkeypatch, _PREBUILT, texts)
                == _answers_with(monkeypatch, _BUILT, texts))


def test_tables_of_another_lark_or_that_do_not_load_fall_back_to_the_grammar(monkeypatch):
    monkeypatch.setattr(_parser_tables, "LARK_VERSION", "0.0")
    assert parser_module._prebuilt_parser() is None
    assert tables.stale_reasons() == [f"made by Lark 0.0, Lark {tables.lark.__version__} is "
                                      "installed"]
    monkeypatch.undo()
    monkeypatch.setattr(_parser_tables, "TABLES", "{}")
    assert parser_module._prebuilt_parser() is None
    assert "this Lark cannot load them" in tables.stale_reasons()


def test_under_another_lark_version_the_parser_is_built_from_the_grammar(monkeypatch):
    monkeypatch.setattr(_parser_tables, "LARK_VERSION", "0.0")
    builds = []
    build = parser_module.build_parser
    monkeypatch.setattr(parser_module, "build_parser", lambda: builds.append(1) or build())
    parser_module._parser.cache_clear()
    try:
        assert parser_module._prebuilt_parser() is None
        assert parser_module.parse("K_a p & !q") == And((Knows("a", Atom("p")), Not(Atom("q"))))
        assert parser_module.parse("[!p]C_{a,b} q -> <E:e>r") == Implies(
            Announcement(Atom("p"), CommonKnowledge(("a", "b"), Atom("q"))),
            EventUpdateDual("E", "e", Atom("r")))
        with pytest.raises(FormulaSyntaxError, match="line 1"):
            parser_module.parse("p &")
        assert builds == [1]
    finally:
        parser_module._parser.cache_clear()


def test_a_changed_grammar_makes_the_tables_stale(monkeypatch):
    monkeypatch.setattr(_parser_tables, "GRAMMAR_SHA256", "0" * 64)
    assert tables.stale_reasons() == ["the grammar changed since they were made"]


def test_the_tables_decode_to_what_lark_serialised():
    data, memo = tables.decode(_parser_tables.TABLES)
    assert set(data) >= {"parser", "rules", "options"} and all(isinstance(k, int) for k in memo)


def test_the_command_checks_and_writes_the_tables(tmp_path, monkeypatch, capsys):
    assert tables.main(["--check"]) == 0
    assert capsys.readouterr().out.endswith(": current\n")
    target = tmp_path / "_parser_tables.py"
    monkeypatch.setattr(tables, "TABLES_FILE", target)
    assert tables.main([]) == 0
    namespace: dict[str, object] = {}
    exec(compile(target.read_text(), str(target), "exec"), namespace)
    assert namespace["GRAMMAR_SHA256"] == _parser_tables.GRAMMAR_SHA256
    assert namespace["LARK_VERSION"] == _parser_tables.LARK_VERSION
    monkeypatch.setattr(_parser_tables, "GRAMMAR_SHA256", "0" * 64)
    assert tables.main(["--check"]) == 1
    assert "the grammar changed" in capsys.readouterr().out
