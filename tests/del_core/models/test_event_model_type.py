"""EventModel validates what it is given and names the problem."""

from __future__ import annotations

import pytest

from del_core.errors import ModelError, UnknownAgentError
from del_core.models.events import EventModel
from del_core.models.relations import Partition, SparseRelation
from del_core.syntax.formula import Atom, Bottom, Top


def event_model(**changes):
    fields = dict(agents=("a",), event_names=("e0", "e1"), preconditions=(Atom("p"), Top()),
                  postconditions=({"q": Bottom()}, {}), knowledge={"a": Partition.total(2)},
                  designated=(0,))
    fields.update(changes)
    return EventModel(**fields)


@pytest.mark.parametrize(("changes", "message"), [
    ({"event_names": ("e0", "e0")}, "duplicate event names"),
    ({"agents": ("a", "a")}, "duplicate agent names"),
    ({"preconditions": (Top(),)}, "one precondition and one postcondition map"),
    ({"knowledge": {}}, "every agent needs exactly one knowledge relation"),
    ({"belief": {"z": Partition.total(2)}}, "unknown agents \\['z'\\]"),
    ({"knowledge": {"a": Partition.total(3)}}, "has 3 events, the event model has 2"),
    ({"designated": ()}, "at least one designated event"),
    ({"designated": (5,)}, "designated event out of range"),
])
def test_invalid_event_models_are_refused(changes, message):
    with pytest.raises(ModelError, match=message):
        event_model(**changes)


def test_lookups_and_redesignation():
    model = event_model(belief={"a": SparseRelation.from_edges([(0, 1), (1, 1)], 2)})
    assert model.event("e1") == 1 and model.n_events == 2
    with pytest.raises(ModelError, match="unknown event 'e9'"):
        model.event("e9")
    with pytest.raises(UnknownAgentError, match="unknown agent 'b'"):
        model.knowledge_relation("b")
    assert model.belief_relation("a") != model.knowledge_relation("a")
    moved = model.with_designated(["e1"])
    assert moved.designated == (1,) and moved != model
    assert moved.with_designated([0]) == model
    assert repr(model) == "EventModel(agents=['a'], events=['e0', 'e1'], designated=['e0'])"
