"""Kripke models and event models check their relations with one function, in one wording,
and every array del_core hands out is read-only under one contract."""

from __future__ import annotations

import numpy as np
import pytest

from del_core.errors import ModelError
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation, readonly
from del_core.semantics.checker import Checker
from del_core.syntax.formula import Atom, Top


def kripke(**changes):
    fields = dict(agents=("a", "b"), world_names=("w0", "w1"), atoms=("p",),
                  valuation=np.array([[True], [False]]),
                  knowledge={"a": Partition.total(2), "b": Partition.total(2)}, designated=(0,))
    fields.update(changes)
    return KripkeModel(**fields)


def event(**changes):
    fields = dict(agents=("a", "b"), event_names=("e0", "e1"), preconditions=(Top(), Top()),
                  postconditions=({}, {}),
                  knowledge={"a": Partition.total(2), "b": Partition.total(2)}, designated=(0,))
    fields.update(changes)
    return EventModel(**fields)


@pytest.mark.parametrize(("build", "unit", "owner"), [(kripke, "worlds", "the model"),
                                                      (event, "events", "the event model")])
def test_both_kinds_of_model_refuse_bad_relations_alike(build, unit, owner):
    with pytest.raises(ModelError, match=rf"^every agent needs exactly one knowledge relation "
                       rf"over {unit}: missing for \['b'\], unknown agents \[\]$"):
        build(knowledge={"a": Partition.total(2)})
    with pytest.raises(ModelError, match=r"^belief relations for unknown agents \['z'\]$"):
        build(belief={"z": Partition.total(2)})
    with pytest.raises(ModelError, match=rf"^belief relation of 'a' has 3 {unit}, {owner} has 2$"):
        build(belief={"a": SparseRelation.from_edges([(0, 1)], 3)})


def test_every_array_handed_out_is_read_only():
    model = kripke()
    checker = Checker(model, {"E": event()})
    product = checker.after_update("E")
    arrays = [model.valuation, model.knowledge["a"].labels, checker.extension(Atom("p")),
              product.world_of, product.event_of,
              SparseRelation.from_edges([(0, 1)], 2).matrix.data]
    assert not any(array.flags.writeable for array in arrays)
    mine = np.arange(3)
    assert readonly(mine) is mine and not mine.flags.writeable
