"""Drinking logicians: the answers for every wish of up to five logicians."""

from __future__ import annotations

from itertools import product

import pytest

from del_core.errors import ModelError
from del_core.examples import drinking_logicians as dl
from del_core.syntax.parser import parse


def test_model_layout() -> None:
    model = dl.initial_model(3, thirsty="110")
    assert model.agents == ("l1", "l2", "l3")
    assert model.atoms == ("beer1", "beer2", "beer3")
    assert model.world_names[model.designated[0]] == "w110"
    assert [model.knowledge[a].n_blocks for a in model.agents] == [2, 2, 2]
    assert model.check("K_l1 beer1 & !Kw_l1 beer2 & K_l3 !beer3")


def test_the_joke() -> None:
    first, second, third = dl.answers(3)
    assert [str(a) for a in (first, second, third)] == [
        "l1: I don't know", "l2: I don't know", "l3: Yes"]
    assert first.model.check("C_{l1,l2,l3} beer1 & !Kw_l2 beer3")
    assert second.model.check("C_{l1,l2,l3} (beer1 & beer2)")
    assert third.model.check(parse("C_{l1,l2,l3} (beer1 & beer2 & beer3)"))
    assert third.model.n_worlds == 1


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_every_wish(n: int) -> None:
    for bits in product("01", repeat=n):
        wish = "".join(bits)
        said = [a.text for a in dl.answers(n, wish)]
        if "0" not in wish:
            expected = [dl.DONT_KNOW] * (n - 1) + [dl.YES]
        else:
            first_sober = wish.index("0")
            expected = [dl.DONT_KNOW] * first_sober + [dl.NO] * (n - first_sober)
        assert said == expected, wish


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: dl.initial_model(0), "positive integer"),
        (lambda: dl.initial_model(3, thirsty="1"), "3 bits"),
        (lambda: dl.initial_model(3, thirsty=[0]), "no logician 0"),
        (lambda: dl.answer_formula(1, "Maybe", 3), "not an answer"),
    ],
)
def test_bad_parameters(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()


