"""Converters between Kripke models and networkx graphs, for drawing and graph algorithms.

``to_networkx`` gives a ``MultiDiGraph`` whose nodes are the world names (in world order) with
the attributes ``atoms`` (the true atoms, a tuple of valuation keys) and ``designated`` (bool),
and one edge w -> v per agent a and relation kind with w R v: key ``(a, kind)``, attributes
``agent=a`` and ``kind="knowledge"`` or ``"belief"``. Belief edges are present only for agents
with an explicit belief relation; a partition gives every pair of its blocks, loops included.
The graph attributes ``agents`` and ``belief_agents`` keep what edges alone cannot say, so
``from_networkx(to_networkx(model)) == model``.

``from_networkx`` reads such a graph back, and also plain graphs: an edge without an ``agent``
attribute belongs to every agent, an edge without ``kind`` is knowledge, an undirected edge goes
both ways. Relations that come out as equivalences are stored as partitions.

>>> from del_core.models.builders import from_observations
>>> model = from_observations({"a": ["p"], "b": []}, ["p"], actual={"p"})
>>> graph = to_networkx(model)
>>> graph.nodes["w1"]
{'atoms': ('p',), 'designated': True}
>>> sorted((u, v) for u, v, agent in graph.edges(data="agent") if agent == "a")
[('w0', 'w0'), ('w1', 'w1')]
>>> from_networkx(graph) == model
True
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import TYPE_CHECKING

import numpy as np

from del_core.errors import DelError, ModelError
from del_core.models.frames import equivalence_partition
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Relation, SparseRelation
from del_core.syntax.parser import atom_key

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["to_networkx", "from_networkx", "KINDS"]

#: The relation kinds an edge may carry.
KINDS = ("knowledge", "belief")


def to_networkx(model: KripkeModel) -> nx.MultiDiGraph:
    """The model as a multigraph: worlds as nodes, one labelled edge per agent, kind and pair.

    Sizes: a partition block of k worlds gives k² edges, so this is for models whose relations
    have up to a few million pairs (drawing, exporting, graph algorithms).
    """
    import networkx as nx  # optional heavy import, only where it is needed

    graph = nx.MultiDiGraph(agents=tuple(model.agents),
                            belief_agents=tuple(a for a in model.agents if a in model.belief))
    designated = model.designated_mask
    for world, name in enumerate(model.world_names):
        graph.add_node(name, atoms=model.true_atoms(world), designated=bool(designated[world]))
    names = model.world_names
    for agent in model.agents:
        relations = [("knowledge", model.knowledge[agent])]
        if agent in model.belief:
            relations.append(("belief", model.belief[agent]))
        for kind, relation in relations:
            pairs = relation.to_csr().tocoo()
            order = np.lexsort((pairs.col, pairs.row))
            attributes = {"agent": agent, "kind": kind}
            graph.add_edges_from((names[w], names[v], (agent, kind), attributes)
                                 for w, v in zip(pairs.row[order].tolist(),
                                                 pairs.col[order].tolist(), strict=True))
    return graph


def _atom_key(text: object, node: Hashable) -> str:
    if not isinstance(text, str):
        raise ModelError(f"node {node!r}: atom {text!r} is not a string")
    try:
        return atom_key(text)
    except DelError as error:
        raise ModelError(f"node {node!r}: {text!r} is not an atom: {error}") from None


def _graph_agents(graph: nx.Graph, agents: Iterable[str] | None) -> tuple[str, ...]:
    if agents is not None:
        return tuple(agents)
    if "agents" in graph.graph:
        return tuple(graph.graph["agents"])
    labelled = {agent for _, _, agent in graph.edges(data="agent") if agent is not None}
    return tuple(sorted(labelled))


def _edge_pairs(graph: nx.Graph, members: tuple[str, ...], position: dict[Hashable, int]
                ) -> dict[tuple[str, str], tuple[list[int], list[int]]]:
    """Per (agent, kind), the rows and columns of its relation's entries: each edge's ends
    (both ways in an undirected graph), for its agent or, without one, for every agent."""
    pairs: dict[tuple[str, str], tuple[list[int], list[int]]] = {
        (agent, kind): ([], []) for agent in members for kind in KINDS}
    for u, v, data in graph.edges(data=True):
        kind = data.get("kind", "knowledge")
        if kind not in KINDS:
            raise ModelError(f"edge {u!r} -> {v!r}: unknown kind {kind!r} (expected knowledge "
                             "or belief)")
        agent = data.get("agent")
        if agent is not None and agent not in members:
            raise ModelError(f"edge {u!r} -> {v!r}: unknown agent {agent!r} (the agents: "
                             f"{', '.join(members) or 'none'})")
        ends = [(position[u], position[v])]
        if not graph.is_directed():
            ends.append((position[v], position[u]))
        for owner in (members if agent is None else (agent,)):
            rows, columns = pairs[(owner, kind)]
            for w, x in ends:
                rows.append(w)
                columns.append(x)
    return pairs


def _designated_worlds(graph: nx.Graph, nodes: list[Hashable], position: dict[Hashable, int],
                       designated: Iterable[Hashable] | None) -> list[int]:
    """The designated worlds: the given nodes, else those marked ``designated``, else all."""
    if designated is not None:
        chosen = []
        for node in designated:
            if node not in position:
                raise ModelError(f"designated: {node!r} is not a node of the graph")
            chosen.append(position[node])
    else:
        chosen = [k for k, node in enumerate(nodes) if graph.nodes[node].get("designated")]
        chosen = chosen or list(range(len(nodes)))
    return chosen


def from_networkx(graph: nx.Graph, agents: Iterable[str] | None = None,
                  designated: Iterable[Hashable] | None = None) -> KripkeModel:
    """A Kripke model from a graph: nodes are worlds (named ``str(node)``, in node order),
    the node attribute ``atoms`` lists the atoms true there, and edges are accessibility.

    ``agents`` defaults to the graph attribute ``agents``, else the ``agent`` labels on edges.
    An edge w -> v with ``agent=a`` and ``kind="knowledge"`` (the default) or ``"belief"``
    puts (w, v) in that relation of a; an edge without ``agent`` is in every agent's relation.
    Agents listed in the graph attribute ``belief_agents``, or with a belief edge, get an
    explicit belief relation. ``designated`` (nodes) defaults to the nodes whose attribute
    ``designated`` is true, else every world.

    >>> import networkx as nx
    >>> graph = nx.Graph([("sun", "rain")])
    >>> graph.add_edges_from([("sun", "sun"), ("rain", "rain")])
    >>> graph.nodes["sun"]["atoms"] = ["dry"]
    >>> model = from_networkx(graph, agents=["a"], designated=["sun"])
    >>> model.knowledge["a"], model.world_names[model.designated[0]]
    (Partition(blocks=[[0, 1]]), 'sun')
    """
    import scipy.sparse as sp

    nodes = list(graph.nodes)
    names = tuple(str(node) for node in nodes)
    if len(set(names)) != len(names):
        raise ModelError("two nodes have the same name (str(node)); world names must differ")
    position = {node: k for k, node in enumerate(nodes)}
    members = _graph_agents(graph, agents)
    pairs = _edge_pairs(graph, members, position)
    n = len(names)

    def relation(agent: str, kind: str) -> Relation:
        rows, columns = pairs[(agent, kind)]
        matrix = sp.csr_matrix((np.ones(len(rows), dtype=bool), (rows, columns)), shape=(n, n))
        sparse = SparseRelation(matrix)
        partition = equivalence_partition(sparse)
        return sparse if partition is None else partition

    believers = set(graph.graph.get("belief_agents", ())) | {
        agent for agent in members if pairs[(agent, "belief")][0]}
    true_keys = [{_atom_key(atom, node) for atom in graph.nodes[node].get("atoms", ())}
                 for node in nodes]
    atoms = tuple(sorted(set().union(*true_keys)))
    valuation = np.array([[atom in keys for atom in atoms] for keys in true_keys],
                         dtype=bool).reshape(n, len(atoms))
    chosen = _designated_worlds(graph, nodes, position, designated)
    return KripkeModel(
        agents=members,
        world_names=names,
        atoms=atoms,
        valuation=valuation,
        knowledge={agent: relation(agent, "knowledge") for agent in members},
        designated=tuple(chosen),
        belief={agent: relation(agent, "belief") for agent in members if agent in believers},
    )
