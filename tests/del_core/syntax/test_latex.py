"""The LaTeX printer: spelling of every construct, parentheses as in ASCII, notebooks."""

import pytest
from hypothesis import given

from del_core.syntax.latex import latex_name, to_latex
from del_core.syntax.parser import parse
from del_core.testing.formulas import formulas


@pytest.mark.parametrize(
    ("text", "latex"),
    [
        ("true", r"\top"),
        ("false", r"\bot"),
        ("p", "p"),
        ("muddy_a", r"\mathit{muddy\_a}"),
        ("track(A1, 2)", r"\mathit{track}(\mathit{A1}, 2)"),
        ("A1 @ A2", r"\mathit{A1} \sphericalangle \mathit{A2}"),
        ("!p", r"\neg p"),
        ("p & q & r", r"p \land q \land r"),
        ("p | q", r"p \lor q"),
        ("p -> q", r"p \rightarrow q"),
        ("p <-> q", r"p \leftrightarrow q"),
        ("K_a p", "K_{a} p"),
        ("B_a p", "B_{a} p"),
        ("Kw_a p", r"\mathit{Kw}_{a} p"),
        ("K_robot_2 p", r"K_{\mathit{robot\_2}} p"),
        ("E_{a,b} p", r"E_{\{a,b\}} p"),
        ("C_{b,a} p", r"C_{\{a,b\}} p"),
        ("D_a p", r"D_{\{a\}} p"),
        ("CB_{a,b} p", r"\mathit{CB}_{\{a,b\}} p"),
        ("[!p]q", "[!p]q"),
        ("<!p>q", r"\langle !p\rangle q"),
        ("[E:e]q", "[E:e]q"),
        ("[E]q", "[E]q"),
        ("<E:e>q", r"\langle E:e\rangle q"),
        ("<Ev>q", r"\langle \mathit{Ev}\rangle q"),
        ("K_a (p & !q)", r"K_{a} (p \land \neg q)"),
        ("(p -> q) -> r", r"(p \rightarrow q) \rightarrow r"),
        ("(p & q) & r", r"(p \land q) \land r"),
    ],
)
def test_latex_spelling(text, latex):
    assert to_latex(parse(text)) == latex


def test_repr_latex_for_notebooks():
    assert parse("K_a p")._repr_latex_() == "$K_{a} p$"


def test_latex_names():
    assert latex_name("x") == "x"
    assert latex_name("A1") == r"\mathit{A1}"
    assert latex_name("007") == "007"


def test_latex_of_deep_formulas_is_iterative():
    formula = parse("!" * 20_000 + "p")
    assert to_latex(formula) == r"\neg " * 20_000 + "p"


@given(formulas(agents=("a", "b"), atoms=("p", "track(A1,2)", "A1@A2"), dynamic=True,
                event_models={"E": ("e",)}))
def test_latex_braces_balance(formula):
    latex = to_latex(formula).replace(r"\{", "").replace(r"\}", "")
    depth = 0
    for character in latex:
        depth += {"{": 1, "}": -1}.get(character, 0)
        assert depth >= 0
    assert depth == 0
    assert to_latex(formula).count("(") == to_latex(formula).count(")")
