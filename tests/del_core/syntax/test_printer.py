"""The canonical ASCII printer: spacing, fewest parentheses, round trips, formula nodes."""

import pytest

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
from del_core.syntax.parser import parse
from del_core.syntax.printer import Level, precedence, to_text

p, q, r, s = Atom("p"), Atom("q"), Atom("r"), Atom("s")


@pytest.mark.parametrize(
    ("formula", "text"),
    [
        (Top(), "true"),
        (Bottom(), "false"),
        (Atom("muddy_a"), "muddy_a"),
        (Predicate("track", ("A1", "p11_2")), "track(A1, p11_2)"),
        (Predicate("at", ("A1", 12)), "at(A1, 12)"),
        (Observes("A2", "A1"), "A1 @ A2"),
        (Not(p), "!p"),
        (And((p, q, r)), "p & q & r"),
        (Or((p, q)), "p | q"),
        (Implies(p, q), "p -> q"),
        (Iff(p, q), "p <-> q"),
        (Knows("a", p), "K_a p"),
        (Believes("robot_2", p), "B_robot_2 p"),
        (KnowsWhether("a", p), "Kw_a p"),
        (EverybodyKnows(("b", "a"), p), "E_{a,b} p"),
        (CommonKnowledge("a", p), "C_{a} p"),
        (DistributedKnowledge(("a", "b"), p), "D_{a,b} p"),
        (CommonBelief(("a", "b", "a"), p), "CB_{a,b} p"),
        (Announcement(p, q), "[!p]q"),
        (AnnouncementDual(p, q), "<!p>q"),
        (EventUpdate("E", "e", q), "[E:e]q"),
        (EventUpdate("E", None, q), "[E]q"),
        (EventUpdateDual("E", "e", q), "<E:e>q"),
        (EventUpdateDual("E", None, q), "<E>q"),
    ],
)
def test_every_form_prints_canonically(formula, text):
    assert to_text(formula) == text
    assert str(formula) == text
    assert parse(text) == formula


@pytest.mark.parametrize(
    ("text", "printed"),
    [
        ("(p & q) | r", "p & q | r"),
        ("p | (q & r)", "p | q & r"),
        ("(p | q) & r", "(p | q) & r"),
        ("(p & q) & r", "(p & q) & r"),
        ("p & (q & r)", "p & (q & r)"),
        ("(p | q) | r", "(p | q) | r"),
        ("p -> (q -> r)", "p -> q -> r"),
        ("(p -> q) -> r", "(p -> q) -> r"),
        ("p <-> (q <-> r)", "p <-> q <-> r"),
        ("(p <-> q) <-> r", "(p <-> q) <-> r"),
        ("(p -> q) <-> r", "p -> q <-> r"),
        ("p -> (q <-> r)", "p -> (q <-> r)"),
        ("(p <-> q) -> r", "(p <-> q) -> r"),
        ("(p | q) -> (r & s)", "p | q -> r & s"),
        ("!(p & q)", "!(p & q)"),
        ("(!p) & q", "!p & q"),
        ("!(!p)", "!!p"),
        ("K_a (p & q)", "K_a (p & q)"),
        ("(K_a p) & q", "K_a p & q"),
        ("K_a (!p)", "K_a !p"),
        ("K_a (K_b p)", "K_a K_b p"),
        ("!(K_a p) -> (q | r)", "!K_a p -> q | r"),
        ("[!(p & q)](r | s)", "[!p & q](r | s)"),
        ("[!(p -> q)]r", "[!p -> q]r"),
        ("<!(p <-> q)>(r)", "<!p <-> q>r"),
        ("([!p]q) & r", "[!p]q & r"),
        ("[E:e](!q)", "[E:e]!q"),
        ("<E>(p | q)", "<E>(p | q)"),
        ("(A1 @ A2) & !(A1 @ A3)", "A1 @ A2 & !A1 @ A3"),
        ("K_a (A1 @ A2)", "K_a A1 @ A2"),
        ("E_{a,b} (C_{b} p)", "E_{a,b} C_{b} p"),
        ("(true)", "true"),
        ("¬(p ∧ q) ∨ ⊥", "!(p & q) | false"),
    ],
)
def test_fewest_parentheses(text, printed):
    formula = parse(text)
    assert to_text(formula) == printed
    assert parse(printed) == formula


def test_nested_conjunction_in_a_chain_keeps_its_parentheses():
    formula = And((p, And((q, r)), s))
    assert to_text(formula) == "p & (q & r) & s"
    assert parse(to_text(formula)) == formula


def test_the_dual_of_an_announcement_containing_arrows_round_trips():
    for text in ("<!p->q>r", "<!p<->q>r", "p<-><!q>r", "<E:e>p <-> q", "<!<!p>q>r"):
        formula = parse(text)
        assert parse(to_text(formula)) == formula


def test_valuation_keys_have_no_spaces():
    assert parse("track( A1 , p11_2 )").key == "track(A1,p11_2)"
    assert parse("A2 @ A1").key == "A1@A2"
    assert Atom("p").key == "p"


def test_precedence_levels():
    assert precedence(Iff(p, q)) is Level.EQUIVALENCE
    assert precedence(Implies(p, q)) is Level.IMPLICATION
    assert precedence(Or((p, q))) is Level.DISJUNCTION
    assert precedence(And((p, q))) is Level.CONJUNCTION
    assert precedence(Knows("a", p)) is Level.PREFIX
    assert precedence(Announcement(p, q)) is Level.PREFIX
    assert precedence(Observes("a", "b")) is Level.ATOMIC


def test_printing_is_iterative():
    formula = p
    for index in range(20_000):
        formula = Knows("a", formula) if index % 2 else And((formula, q))
    text = to_text(formula)
    assert text.startswith("K_a (") and text.count("(") == 10_000
    assert parse(text) == formula


def test_to_text_rejects_what_is_not_a_formula():
    with pytest.raises(TypeError):
        to_text("p")


def test_nodes_are_values():
    assert Knows("a", p & ~q) == Knows("a", And((p, Not(q))))
    assert hash(parse("K_a p & q")) == hash(And((Knows("a", p), q)))
    assert len({parse("C_{b,a} p"), parse("C_{a,b} p"), parse("C_a p")}) == 2
    assert parse("p -> q") == (p >> q)
    assert (p | q) == Or((p, q))
    assert Atom("p") != Atom("q")
    assert And((p, q)) != Or((p, q))
    assert And((p, q)) != And((p, q, q))
    assert Atom("p") != "p"
    assert repr(parse("C_{a} [E]p")) == "CommonKnowledge(('a',), EventUpdate('E', None, Atom('p')))"


def test_nodes_are_immutable():
    formula = Knows("a", p)
    with pytest.raises(AttributeError):
        formula.agent = "b"


def test_nodes_support_match():
    match parse("K_a (p & q)"):
        case Knows(agent, And(operands)):
            assert (agent, operands) == ("a", (p, q))
        case _:
            pytest.fail("Knows did not match")


@pytest.mark.parametrize(
    "build",
    [
        lambda: Atom("K_a"),
        lambda: Atom("not"),
        lambda: Atom("1p"),
        lambda: Knows("", p),
        lambda: EverybodyKnows((), p),
        lambda: And((p,)),
        lambda: Or(()),
        lambda: Predicate("h", ()),
        lambda: Predicate("h", ("a b",)),
        lambda: Observes("A1", "C_x"),
        lambda: EventUpdate("E", "not", p),
    ],
)
def test_constructors_reject_invalid_fields(build):
    with pytest.raises(ValueError):
        build()
