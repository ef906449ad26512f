"""Sum and product: 2352 pairs, then 145, 86 and 1: (4, 13); other bounds against sets."""

from __future__ import annotations

from collections import defaultdict

import pytest

from del_core.errors import ModelError, UpdateError
from del_core.examples import sum_and_product as sp
from del_core.semantics.update import announce


def simulated_sizes(bound: int) -> tuple[list[int], list[tuple[int, int]]]:
    """The conversation computed with sets of pairs and nothing of the library."""
    pairs = {(x, y) for x in range(2, bound) for y in range(x + 1, bound) if x + y <= bound}

    def alike(worlds, key):
        groups = defaultdict(set)
        for world in worlds:
            groups[key(world)].add(world)
        return lambda world: groups[key(world)]

    def total(world):
        return world[0] + world[1]

    def product(world):
        return world[0] * world[1]

    sizes = [len(pairs)]
    same_product = alike(pairs, product)
    product_knows = {w for w in pairs if len(same_product(w)) == 1}
    same_sum = alike(pairs, total)
    pairs = {w for w in pairs if not same_sum(w) & product_knows}
    sizes.append(len(pairs))
    same_product = alike(pairs, product)
    pairs = {w for w in pairs if len(same_product(w)) == 1}
    sizes.append(len(pairs))
    same_sum = alike(pairs, total)
    pairs = {w for w in pairs if len(same_sum(w)) == 1}
    sizes.append(len(pairs))
    return sizes, sorted(pairs)


def library_sizes(bound: int) -> list[int]:
    model = sp.initial_model(bound, actual=None)
    sizes = [model.n_worlds]
    for statement in sp.statements(model):
        try:
            model = announce(model, statement)
        except UpdateError:
            sizes.append(0)
            break
        sizes.append(model.n_worlds)
    return sizes + [0] * (4 - len(sizes))


def test_model_layout() -> None:
    model = sp.initial_model()
    assert model.n_worlds == 2352
    assert model.agents == ("S", "P")
    assert model.knowledge["S"].n_blocks == 96  # sums 5 .. 100
    assert model.world_names[model.designated[0]] == "(4,13)"
    assert model.true_atoms(model.designated[0]) == ("x(4)", "y(13)")
    assert model.check("!Kw_P x(4) & !Kw_S y(13)")
    assert model.holds_at("(2,3)", sp.knows_pair("P", model))


def test_the_classic_conversation() -> None:
    models = list(sp.conversation())
    assert [m.n_worlds for m in models] == [2352, 145, 86, 1]
    first, said_one, said_two, said_three = models
    assert first.check(sp.statements(first)[0])
    assert not said_one.check(sp.knows_pair("S", said_one))
    assert said_two.check(sp.knows_pair("P", said_two))
    assert said_three.world_names == ("(4,13)",)
    assert said_three.check("K_S x(4) & K_S y(13) & K_P x(4) & K_P y(13)")
    assert sp.solutions() == [(4, 13)]


@pytest.mark.parametrize("bound", [10, 40, 62, 65, 77, 100, 130])
def test_other_bounds_agree_with_sets(bound: int) -> None:
    sizes, left = simulated_sizes(bound)
    assert library_sizes(bound) == sizes
    assert sp.solutions(bound) == left


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: sp.initial_model(4), "at least 5"),
        (lambda: sp.initial_model(100, actual=(13, 4)), "not a pair"),
        (lambda: sp.initial_model(20, actual=(4, 17)), "not a pair"),
    ],
)
def test_bad_parameters(call, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        call()


