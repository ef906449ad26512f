"""A name written with a reserved modal prefix where an atom stands (``CB_x & p``, ``p & K_a``)
reads as a modality with its formula missing; the message also says why it is not a name,
as it already does where a name is expected (``p @ K_a``)."""

from __future__ import annotations

import pytest

from del_core.errors import FormulaSyntaxError
from del_core.syntax.parser import parse


@pytest.mark.parametrize("text, token, prefix", [
    ("CB_x & p", "CB_x", "CB_"),
    ("p & K_a", "K_a", "K_"),
    ("(D_x) | q", "D_x", "D_"),
    ("Kw_done -> p", "Kw_done", "Kw_"),
])
def test_modal_prefix_used_as_a_name(text, token, prefix):
    with pytest.raises(FormulaSyntaxError) as caught:
        parse(text)
    reason = caught.value.reason
    assert reason.startswith(f"expected a formula after '{token}'")
    assert f"if '{token}' is meant as a name: names may not begin with the modal prefix " \
           f"'{prefix}'" in reason


def test_no_hint_when_a_formula_is_simply_missing():
    with pytest.raises(FormulaSyntaxError) as caught:
        parse("p & ")
    assert "modal prefix" not in caught.value.reason
    with pytest.raises(FormulaSyntaxError) as caught:
        parse("C_{a,b}")
    assert "modal prefix" not in caught.value.reason
    # Alone, a modality is taken to be missing its formula.
    with pytest.raises(FormulaSyntaxError) as caught:
        parse("K_a")
    assert caught.value.reason == "expected a formula after 'K_a'"
