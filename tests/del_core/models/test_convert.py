"""networkx converters: the graph's shape and the round trip."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
import pytest
from hypothesis import given

from del_core.convert import from_networkx, to_networkx
from del_core.errors import ModelError
from del_core.io import load_model
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.testing import kripke_models

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_graph_of_the_two_robots():
    model = load_model(EXAMPLES / "two_robots.json")
    graph = to_networkx(model)
    assert isinstance(graph, nx.MultiDiGraph)
    assert list(graph.nodes) == ["ok", "fail", "met"]
    assert graph.graph == {"agents": ("A1", "A2"), "belief_agents": ("A1",)}
    assert graph.nodes["fail"]["designated"] and not graph.nodes["ok"]["designated"]
    assert "A1@A2" in graph.nodes["met"]["atoms"]
    knowledge_a1 = sorted((u, v) for u, v, key in graph.edges(keys=True)
                          if key == ("A1", "knowledge"))
    assert knowledge_a1 == [("fail", "fail"), ("fail", "ok"), ("met", "met"), ("ok", "fail"),
                            ("ok", "ok")]
    belief_a1 = sorted((u, v) for u, v, data in graph.edges(data=True)
                       if data == {"agent": "A1", "kind": "belief"})
    assert belief_a1 == [("fail", "ok"), ("met", "met"), ("ok", "ok")]
    assert not any(data["kind"] == "belief" and data["agent"] == "A2"
                   for _, _, data in graph.edges(data=True))
    assert graph.number_of_edges() == 5 + 3 + 3


def test_round_trip_of_the_examples():
    for name in ("muddy3", "sally_start", "two_robots"):
        model = load_model(EXAMPLES / f"{name}.json")
        back = from_networkx(to_networkx(model))
        assert back == model
        assert set(back.belief) == set(model.belief)


@given(kripke_models(frames="mixed", separate_beliefs=True, belief_frames="mixed",
                     atoms=("p", "track(A1,p11_2)", "A1@A2")))
def test_round_trip(model):
    back = from_networkx(to_networkx(model))
    assert back == model
    assert set(back.belief) == set(model.belief)


@given(kripke_models(frames="s5", max_worlds=5))
def test_equivalences_come_back_as_partitions(model):
    back = from_networkx(to_networkx(model))
    assert all(isinstance(back.knowledge[agent], Partition) for agent in back.agents)


def test_an_explicit_empty_belief_relation_survives():
    model = KripkeModel(("a",), ("w0", "w1"), (), np.zeros((2, 0)), {"a": Partition.total(2)},
                        (0,), belief={"a": SparseRelation.from_edges([], 2)})
    back = from_networkx(to_networkx(model))
    assert back == model and back.belief["a"].edge_count() == 0


def test_a_plain_undirected_graph():
    graph = nx.path_graph(3)
    graph.add_edges_from((k, k) for k in range(3))
    graph.nodes[0]["atoms"] = ["p", "A2 @ A1"]
    model = from_networkx(graph, agents=["a", "b"], designated=[0])
    assert model.world_names == ("0", "1", "2")
    assert model.atoms == ("A1@A2", "p")
    assert model.designated == (0,)
    for agent in ("a", "b"):
        relation = model.knowledge[agent]
        assert isinstance(relation, SparseRelation)  # 0-1-2 is not transitive
        assert relation.edges().tolist() == [[0, 0], [0, 1], [1, 0], [1, 1], [1, 2], [2, 1],
                                             [2, 2]]
    assert model.check("K_a (p | !p)") and not model.check("K_a p")


def test_agents_from_edge_labels_and_designated_defaults():
    graph = nx.MultiDiGraph()
    graph.add_edge("u", "v", agent="b")
    graph.add_edge("v", "u", agent="a", kind="belief")
    model = from_networkx(graph)
    assert model.agents == ("a", "b")
    assert model.designated == (0, 1)
    assert model.knowledge["a"].edge_count() == 0
    assert model.belief["a"].edges().tolist() == [[1, 0]]
    assert "b" not in model.belief


@pytest.mark.parametrize(("build", "message"), [
    (lambda g: g.add_edge("u", "v", agent="z"), "unknown agent 'z'"),
    (lambda g: g.add_edge("u", "v", agent="a", kind="desire"), "unknown kind 'desire'"),
    (lambda g: g.add_node("u", atoms=["K_a p"]), "'K_a p' is not an atom"),
    (lambda g: g.add_node("u", atoms=[3]), "atom 3 is not a string"),
    (lambda g: g.add_nodes_from([1, "1"]), "two nodes have the same name"),
])
def test_bad_graphs(build, message):
    graph = nx.MultiDiGraph(agents=("a",))
    build(graph)
    with pytest.raises(ModelError, match=message):
        from_networkx(graph)


def test_unknown_designated_node():
    graph = nx.DiGraph([("u", "u")])
    with pytest.raises(ModelError, match="'x' is not a node"):
        from_networkx(graph, agents=["a"], designated=["x"])
