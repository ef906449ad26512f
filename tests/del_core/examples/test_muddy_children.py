"""Muddy children: the model, the formulas and the round-by-round protocol."""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np
import pytest
from reference_semantics import extension as reference_extension

from del_core.errors import ModelError
from del_core.examples import muddy_children as mc
from del_core.io import load_model
from del_core.semantics.update import announce
from del_core.syntax.parser import parse

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def muddy_sets(n: int) -> list[frozenset[int]]:
    return [frozenset(c) for k in range(1, n + 1) for c in combinations(range(n), k)]


def test_model_layout() -> None:
    model = mc.initial_model(4, muddy=[0, 3])
    assert model.agents == ("c0", "c1", "c2", "c3")
    assert model.atoms == ("m0", "m1", "m2", "m3")
    assert model.n_worlds == 16
    assert model.world_names[0] == "w0000" and model.world_names[5] == "w0101"
    assert model.world_names[model.designated[0]] == "w1001"
    for w, name in enumerate(model.world_names):
        assert model.true_atoms(w) == tuple(f"m{i}" for i, bit in enumerate(name[1:]) if bit == "1")
    # c1 cannot tell w0000 from w0100, and nothing else from w0000.
    assert model.knowledge["c1"].successors(0).tolist() == [0, 4]


def test_three_children_equal_the_spec_file() -> None:
    expected = load_model(EXAMPLES / "muddy3.json")
    assert mc.initial_model(3, muddy="110") == expected


def test_formulas_print_as_the_spec_writes_them() -> None:
    assert str(mc.at_least_one_muddy(3)) == "m0 | m1 | m2"
    assert mc.nobody_knows(3) == parse("!Kw_c0 m0 & !Kw_c1 m1 & !Kw_c2 m2")
    assert mc.muddy_children_know([0, 1], 3) == parse("K_c0 m0 & K_c1 m1")
    assert mc.at_least_one_muddy(1) == parse("m0")
    assert mc.nobody_knows(1) == parse("!Kw_c0 m0")


def test_spec_round_after_the_father() -> None:
    model = mc.initial_model(3, muddy="110")
    model = announce(announce(model, mc.at_least_one_muddy(3)), mc.nobody_knows(3))
    assert model.check("K_c0 m0 & K_c1 m1")
    assert not model.check("K_c2 m2")
    assert model.worlds_where("K_c2 m2") == ("w011", "w101")


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_exactly_after_k_minus_one_rounds_every_muddy_child_knows(n: int) -> None:
    for muddy in muddy_sets(n):
        rounds = list(mc.protocol(n, muddy))
        k = len(muddy)
        assert len(rounds) == k, (n, sorted(muddy))
        knows = mc.muddy_children_know(muddy, n)
        for model in rounds[:-1]:
            assert model.check(mc.nobody_knows(n))
            assert not any(model.check(f"K_c{i} m{i}") for i in muddy)
        last = rounds[-1]
        assert last.check(knows)
        # The clean children learn only one round later.
        for i in set(range(n)) - muddy:
            assert not last.check(f"Kw_c{i} m{i}")


def test_after_r_rounds_the_worlds_with_more_than_r_muddy_remain() -> None:
    n = 4
    rounds = list(mc.protocol(n))
    assert len(rounds) == n
    for r, model in enumerate(rounds):
        expected = sorted(name for name in mc.initial_model(n).world_names
                          if name.count("1") > r)
        assert sorted(model.world_names) == expected


def test_nobody_knows_agrees_with_the_reference_evaluator() -> None:
    model = announce(mc.initial_model(4, "0110"), mc.at_least_one_muddy(4))
    for formula in (mc.nobody_knows(4), mc.muddy_children_know("0110", 4)):
        fast = np.asarray(model.worlds_where(formula))
        slow = [name for name, holds in zip(model.world_names,
                                            reference_extension(model, formula), strict=True)
                if holds]
        assert fast.tolist() == slow


def test_sixteen_children_two_muddy() -> None:
    rounds = list(mc.protocol(16, muddy=[3, 11]))
    assert len(rounds) == 2
    assert rounds[0].n_worlds == 2**16 - 1
    assert rounds[1].check(mc.muddy_children_know([3, 11], 16))


def test_eighteen_children_build() -> None:
    model = mc.initial_model(18, muddy=[0, 17])
    assert model.n_worlds == 2**18
    assert model.world_names[model.designated[0]] == "w1" + "0" * 16 + "1"
    assert model.knowledge["c17"].n_blocks == 2**17


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: mc.initial_model(0), "positive integer"),
        (lambda: mc.initial_model(3, muddy="11"), "3 bits"),
        (lambda: mc.initial_model(3, muddy=[3]), "no child 3"),
        (lambda: next(mc.protocol(3, muddy=[])), "no child is muddy"),
        (lambda: mc.muddy_children_know("000", 3), "no muddy child"),
    ],
)
def test_bad_parameters_raise_model_errors(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()


