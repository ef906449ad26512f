"""The parser: every form, alias, precedence rule, name rule and group rule of the language."""

import sys
from pathlib import Path

import pytest

from del_core.errors import FormulaSyntaxError
from del_core.syntax import parser as parser_module
from del_core.syntax.formula import (
    And,
    Announcement,
    AnnouncementDual,
    Atom,
    Believes,
    Bottom,
    CommonBelief,
    CommonKnowledge,
    DistributedKnowledge,
    EventUpdate,
    EventUpdateDual,
    EverybodyKnows,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
)
from del_core.syntax.parser import build_parser, grammar_text, parse, parse_atom

p, q, r, s = Atom("p"), Atom("q"), Atom("r"), Atom("s")


def test_grammar_builds_in_strict_mode():
    """No shift/reduce conflict and no terminal collision (needs the interegular package)."""
    pytest.importorskip("interegular")
    strict = build_parser(strict=True)
    assert strict.parse("<!p->q>r & K_robot_2 E_{a,b} p") == And(
        (AnnouncementDual(Implies(p, q), r), Knows("robot_2", EverybodyKnows(("a", "b"), p)))
    )


def test_the_grammar_used_is_the_grammar_folders_file():
    """Installed, the grammar comes from package data; in a checkout, from grammar/."""
    source = Path(__file__).resolve().parents[3] / "grammar" / "del.lark"
    assert grammar_text() == source.read_text(encoding="utf-8")


def test_parser_is_built_once_per_process():
    assert parser_module._parser() is parser_module._parser()


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("true", Top()),
        ("false", Bottom()),
        ("p", p),
        ("muddy_a", Atom("muddy_a")),
        ("q12", Atom("q12")),
        ("Kw", Atom("Kw")),
        ("K", Atom("K")),
        ("CBx", Atom("CBx")),
        ("notp", Atom("notp")),
        ("truth", Atom("truth")),
        ("track(A1, p11_2)", Predicate("track", ("A1", "p11_2"))),
        ("anchor(A1, p11_1, p12_1)", Predicate("anchor", ("A1", "p11_1", "p12_1"))),
        ("at(A1, 12)", Predicate("at", ("A1", "12"))),
        ("A1 @ A2", Observes("A1", "A2")),
        ("p13_1 @ A1", Observes("A1", "p13_1")),
        ("!p", Not(p)),
        ("p & q", And((p, q))),
        ("p | q", Or((p, q))),
        ("p -> q", Implies(p, q)),
        ("p <-> q", Iff(p, q)),
        ("K_a p", Knows("a", p)),
        ("B_a p", Believes("a", p)),
        ("Kw_a p", KnowsWhether("a", p)),
        ("E_{a,b} p", EverybodyKnows(("a", "b"), p)),
        ("C_{a,b} p", CommonKnowledge(("a", "b"), p)),
        ("D_{a,b} p", DistributedKnowledge(("a", "b"), p)),
        ("CB_{a,b} p", CommonBelief(("a", "b"), p)),
        ("[!p]q", Announcement(p, q)),
        ("<!p>q", AnnouncementDual(p, q)),
        ("[E:e]q", EventUpdate("E", "e", q)),
        ("[E]q", EventUpdate("E", None, q)),
        ("<E:e>q", EventUpdateDual("E", "e", q)),
        ("<E>q", EventUpdateDual("E", None, q)),
    ],
)
def test_every_form(text, expected):
    assert parse(text) == expected


@pytest.mark.parametrize(
    ("alias", "canonical"),
    [
        ("⊤", "true"),
        ("⊥", "false"),
        ("A1 ∢ A2", "A1 @ A2"),
        ("~p", "!p"),
        ("¬p", "!p"),
        ("not p", "!p"),
        ("p ∧ q", "p & q"),
        ("p and q", "p & q"),
        ("p && q", "p & q"),
        ("p ∨ q", "p | q"),
        ("p or q", "p | q"),
        ("p || q", "p | q"),
        ("p → q", "p -> q"),
        ("p => q", "p -> q"),
        ("p ⇒ q", "p -> q"),
        ("p ↔ q", "p <-> q"),
        ("p <=> q", "p <-> q"),
        ("p ⇔ q", "p <-> q"),
        ("E_a p", "E_{a} p"),
        ("C_a p", "C_{a} p"),
        ("D_a p", "D_{a} p"),
        ("CB_a p", "CB_{a} p"),
        ("not(p)and(q)", "!p & q"),
    ],
)
def test_every_alias_parses_to_the_canonical_node(alias, canonical):
    assert parse(alias) == parse(canonical)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("K_a p & q", And((Knows("a", p), q))),
        ("!K_a p -> q | r", Implies(Not(Knows("a", p)), Or((q, r)))),
        ("p | q & r", Or((p, And((q, r))))),
        ("p & q | r", Or((And((p, q)), r))),
        ("p -> q | r", Implies(p, Or((q, r)))),
        ("p <-> q -> r", Iff(p, Implies(q, r))),
        ("p -> q <-> r", Iff(Implies(p, q), r)),
        ("!p & q", And((Not(p), q))),
        ("[!p]q & r", And((Announcement(p, q), r))),
        ("<!p>q | r", Or((AnnouncementDual(p, q), r))),
        ("[E:e]q -> r", Implies(EventUpdate("E", "e", q), r)),
        ("K_a !p", Knows("a", Not(p))),
        ("!A1 @ A2", Not(Observes("A1", "A2"))),
        ("K_a A1 @ A2 & p", And((Knows("a", Observes("A1", "A2")), p))),
        ("K_a K_b p", Knows("a", Knows("b", p))),
        ("[!p & q]r", Announcement(And((p, q)), r)),
        ("<!p->q>r", AnnouncementDual(Implies(p, q), r)),
        ("<!p<->q>r", AnnouncementDual(Iff(p, q), r)),
        ("p<-><!q>r", Iff(p, AnnouncementDual(q, r))),
        ("<E:e>p <-> q", Iff(EventUpdateDual("E", "e", p), q)),
        ("(p)", p),
        ("((p & q))", And((p, q))),
    ],
)
def test_precedence(text, expected):
    assert parse(text) == expected


def test_implication_and_equivalence_are_right_associative():
    assert parse("p -> q -> r") == Implies(p, Implies(q, r))
    assert parse("(p -> q) -> r") == Implies(Implies(p, q), r)
    assert parse("p <-> q <-> r") == Iff(p, Iff(q, r))
    assert parse("(p <-> q) <-> r") == Iff(Iff(p, q), r)


def test_chains_are_n_ary_and_parenthesised_chains_stay_nested():
    assert parse("p & q & r & s") == And((p, q, r, s))
    assert parse("p | q | r") == Or((p, q, r))
    assert parse("(p & q) & r") == And((And((p, q)), r))
    assert parse("p & (q & r)") == And((p, And((q, r))))
    assert parse("(p | q) | r") == Or((Or((p, q)), r))
    assert parse("p & q and r ∧ s") == And((p, q, r, s))


def test_white_space_is_free():
    assert parse("  K_a\n\t(p&q)  ") == parse("K_a (p & q)")
    assert parse("track ( A1 ,p11_2 )") == Predicate("track", ("A1", "p11_2"))
    assert parse("[ ! p ] q") == Announcement(p, q)
    assert parse("< E : e > q") == EventUpdateDual("E", "e", q)
    assert parse("E_{ a , b }p") == EverybodyKnows(("a", "b"), p)
    assert parse("A1@A2") == Observes("A1", "A2")
    assert parse("p\u00a0&\u2003q") == And((p, q))


def test_agent_follows_the_underscore():
    assert parse("K_robot_2 p") == Knows("robot_2", p)
    assert parse("Kw_A1 p") == KnowsWhether("A1", p)
    assert parse("K_A1 K_A2 p") == Knows("A1", Knows("A2", p))
    assert parse("CB_a_b p") == CommonBelief(("a_b",), p)
    assert parse("K_a(p)") == Knows("a", p)


def test_groups_are_sets_printed_sorted():
    assert parse("C_{b,a,a} p") == parse("C_{a,b} p") == CommonKnowledge(("a", "b"), p)
    assert parse("E_{a} p") == parse("E_a p")
    assert str(parse("D_{c, a, b, a} p")) == "D_{a,b,c} p"


def test_observability_atoms_are_symmetric():
    assert parse("A2 @ A1") == parse("A1 @ A2")
    assert parse("A2 @ A1").key == "A1@A2"


def test_predicate_arguments_are_names_or_integers():
    assert parse("track(A1, 007)").args == ("A1", "007")
    assert parse("h(x)").key == "h(x)"


@pytest.mark.parametrize(
    "text",
    [
        "K_ p",
        "K_K_a p",
        "track(K_a)",
        "A1 @ Kw_b",
        "[E_x]p",
        "E_{C_a} p",
        "[true]p",
        "A1 @ not",
        "track(or)",
        "E_{and} p",
        "K_not p",
        "[E:false]p",
        "1p",
        "_p",
        "[~p]q",
        "E_{} p",
    ],
)
def test_name_rules_are_enforced(text):
    with pytest.raises(FormulaSyntaxError):
        parse(text)


def test_parse_atom_reads_valuation_keys():
    assert parse_atom("track(A1,p11_2)") == Predicate("track", ("A1", "p11_2"))
    assert parse_atom("A2@A1") == Observes("A1", "A2")
    assert parse_atom(" p ") == p
    with pytest.raises(FormulaSyntaxError, match="expected an atom"):
        parse_atom("p & q")


def test_parse_rejects_non_text():
    with pytest.raises(TypeError):
        parse(b"p")


DEPTH = 10_000


DEEP_TEXTS = {
    "negations": "!" * DEPTH + "p",
    "tilde negations": "~" * DEPTH + "p",
    "parentheses": "(" * DEPTH + "p" + ")" * DEPTH,
    "negated parentheses": "!(" * DEPTH + "p" + ")" * DEPTH,
    "knowledge": "K_a " * DEPTH + "p",
    "common knowledge": "C_{a,b} " * DEPTH + "p",
    "announcements": "[!p]" * DEPTH + "q",
    "announced announcements": "<!" * DEPTH + "p" + ">q" * DEPTH,
    "event updates": "[E:e]" * DEPTH + "p",
    "implication chain": " -> ".join(["p"] * DEPTH),
    "equivalence chain": " <-> ".join(["p"] * DEPTH),
    "left-nested conjunctions": "(" * DEPTH + "p" + " & q)" * DEPTH,
}


@pytest.mark.parametrize("text", DEEP_TEXTS.values(), ids=DEEP_TEXTS.keys())
def test_deep_input_parses_and_prints_without_recursion(text):
    formula = parse(text)
    again = parse(str(formula))
    assert again == formula
    assert hash(again) == hash(formula)
    assert repr(again) == repr(formula)


def test_deep_input_beyond_the_recursion_limit_is_fine():
    depth = sys.getrecursionlimit() * 10
    formula = parse("!" * depth + "p")
    assert str(formula) == "!" * depth + "p"


def test_large_chain_parses():
    text = " & ".join(f"(K_a p{index} | !q{index})" for index in range(5000))
    assert len(text) > 100_000
    formula = parse(text)
    assert isinstance(formula, And)
    assert len(formula.operands) == 5000
    assert parse(str(formula)) == formula


def test_unclosed_deep_input_gives_a_syntax_error():
    with pytest.raises(FormulaSyntaxError, match=r"unclosed '\('"):
        parse("(" * DEPTH + "p")
    with pytest.raises(FormulaSyntaxError, match="expected a formula after '!'"):
        parse("!" * DEPTH)
