"""SMCDEL input: the grammar has no conflicts, formulas translate as the table in
docs/symbolic.md says, and the answers are those of SMCDEL's semantics."""

from __future__ import annotations

import pytest
from lark import Lark

from del_core.io.smcdel import _grammar_text, smcdel_from_text
from del_core.syntax.parser import parse


def test_the_grammar_builds_strictly():
    Lark(_grammar_text(), parser="lalr", lexer="contextual", strict=True)


def read(formula: str, obs: str = "alice: 1 bob: 2 carol: 3"):
    text = f"VARS 1,2,3 LAW Top OBS {obs} VALID? {formula}"
    return smcdel_from_text(text).queries[0].formula


@pytest.mark.parametrize(("smcdel", "ours"), [
    ("Top & Bot", "true & false"),
    ("~ 1 & Not 2 | not 3", "!p1 & !p2 | !p3"),
    ("1 | 2 & 3", "(p1 | p2) & p3"),  # & and | bind alike, to the left
    ("1 -> 2 -> 3", "(p1 -> p2) -> p3"),
    ("1 -> 2 iff 3", "(p1 -> p2) <-> p3"),
    ("AND (1, 2, 3)", "p1 & p2 & p3"),
    ("OR (1)", "p1"),
    ("XOR (1, 2, 3)", "!(!(p1 <-> p2) <-> p3)"),
    ("ONEOF (1, 2)", "p1 & !p2 | !p1 & p2"),
    ("alice knows that 2 & 3", "K_alice p2 & p3"),
    ("K bob ~ 1", "K_bob !p1"),
    ("~ alice knows whether 1 & 2", "!Kw_alice p1 & p2"),
    ("alice knows whether (1, 2)", "Kw_alice p1 & Kw_alice p2"),
    ("(alice, bob) comknow that 3", "C_{alice,bob} p3"),
    ("alice, bob comknow whether 3", "C_{alice,bob} p3 | C_{alice,bob} !p3"),
    ("(carol, bob) distknow whether 1", "D_{bob,carol} p1 | D_{bob,carol} !p1"),
    ("[! 1 | 2] carol knows that 3 & 1", "([!p1 | p2]K_carol p3) & p1"),
    ("< ! 1 > 2", "<!p1>p2"),
    ("[?! 1] 2", "[!p1]p2 & [!!p1]p2"),
    ("<?! 1> 2", "<!p1>p2 | <!!p1>p2"),
])
def test_formulas_translate_as_the_table_says(smcdel, ours):
    assert read(smcdel) == parse(ours)


def test_answers_follow_the_semantics_of_the_structure():
    text = """
    -- a card is dealt to alice or bob; each sees whether they hold it, carol sees both
    VARS 1, 2   LAW ONEOF (1, 2)
    OBS alice: 1   bob: 2   carol: 1, 2
    TRUE? {1} alice knows that 1 & bob knows that 1 & (alice, bob) comknow that (1 | 2)
    VALID? [?! 1] (alice, bob) comknow whether 1
    VALID? alice knows whether 2
    WHERE? ~ 2
    """
    read_in = smcdel_from_text(text)
    structure = read_in.structure
    answers = [structure.holds_at(q.state, q.formula) if q.kind == "TRUE?"
               else structure.valid(q.formula) for q in read_in.queries[:3]]
    assert answers == [True, True, True]
    assert structure.n_worlds == 2
    from del_core.symbolic.checker import SymbolicChecker

    assert SymbolicChecker(structure).worlds_where(read_in.queries[3].formula) == ("w10",)


def test_a_state_outside_the_law_is_refused():
    with pytest.raises(Exception, match="TRUE\\? state w11 does not satisfy the law"):
        smcdel_from_text("VARS 1,2 LAW ONEOF (1,2) OBS a: 1 TRUE? {1,2} 1")
