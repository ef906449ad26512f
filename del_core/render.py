"""Pictures of Kripke models: Graphviz DOT text, and SVG/PNG files.

Worlds are drawn with their name and true atoms, designated worlds with a double border, one
colour per agent; knowledge edges are solid, belief edges dashed. For partitions (S5) the
reflexive loops are left implicit and each block is drawn as undirected edges between its
members. SVG and PNG go through Graphviz's ``dot`` program when it is installed, otherwise
through matplotlib and networkx.

>>> import numpy as np
>>> from del_core.models.kripke import KripkeModel
>>> from del_core.models.relations import Partition
>>> model = KripkeModel(("a",), ("w0", "w1"), ("p",), np.array([[True], [False]]),
...                     {"a": Partition.total(2)}, (0,))
>>> print(to_dot(model).splitlines()[0])
digraph model {
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from del_core.errors import DelError
from del_core.extras import require
from del_core.files import write_atomically
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation

__all__ = ["to_dot", "picture", "render", "RenderError"]

PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf", "#7f7f7f", "#bcbd22")
#: Rendering more worlds than this gives an unreadable picture; refuse with a clear message.
MAX_RENDERED_WORLDS = 400


class RenderError(DelError):
    """A model cannot be drawn to the requested file."""


def _quote(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)


def _edges(relation: Relation) -> tuple[np.ndarray, bool]:
    """The edges to draw and whether they are undirected (partition blocks, no loops)."""
    if isinstance(relation, Partition):
        matrix = relation.to_csr().tocoo()
        keep = matrix.row < matrix.col
        return np.column_stack([matrix.row[keep], matrix.col[keep]]), True
    matrix = relation.to_csr().tocoo()
    return np.column_stack([matrix.row, matrix.col]), False


def _labelled_edges(model: KripkeModel) -> list[tuple[int, int, str, str, bool, bool]]:
    """(source, target, agent, colour, undirected, is_belief) for every drawn edge."""
    out = []
    for index, agent in enumerate(model.agents):
        colour = PALETTE[index % len(PALETTE)]
        kinds = [(model.knowledge[agent], False)]
        if agent in model.belief:
            kinds.append((model.belief[agent], True))
        for relation, is_belief in kinds:
            pairs, undirected = _edges(relation)
            out.extend((int(s), int(t), agent, colour, undirected, is_belief) for s, t in pairs)
    return out


def _world_label(model: KripkeModel, world: int) -> str:
    """The world's name over its true atoms, two atoms a line."""
    atoms = model.true_atoms(world)
    lines = [", ".join(atoms[i:i + 2]) for i in range(0, len(atoms), 2)]
    return "\n".join([model.world_names[world], *lines])


def to_dot(model: KripkeModel) -> str:
    """The model as Graphviz DOT text."""
    designated = set(model.designated)
    lines = ["digraph model {", "  node [shape=ellipse, fontname=Helvetica];",
             "  edge [fontname=Helvetica, fontsize=10];"]
    for world in range(model.n_worlds):
        shape = ", peripheries=2" if world in designated else ""
        lines.append(f"  w{world} [label={_quote(_world_label(model, world))}{shape}];")
    for source, target, agent, colour, undirected, is_belief in _labelled_edges(model):
        style = ["dashed"] if is_belief else []
        attributes = [f"label={_quote(('B ' if is_belief else '') + agent)}",
                      f"color={_quote(colour)}", f"fontcolor={_quote(colour)}"]
        if undirected:
            attributes.append("dir=none")
        if style:
            attributes.append(f"style={style[0]}")
        lines.append(f"  w{source} -> w{target} [{', '.join(attributes)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _draw_with_matplotlib(model: KripkeModel, fmt: str) -> bytes:
    import io

    matplotlib = require("matplotlib", "render",
                         "drawing a model without Graphviz's dot program")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import networkx as nx

    graph = nx.MultiDiGraph()
    graph.add_nodes_from(range(model.n_worlds))
    edges = _labelled_edges(model)
    for source, target, *_ in edges:
        graph.add_edge(source, target)
    positions = nx.spring_layout(nx.Graph(graph), seed=0) if model.n_worlds > 1 else {0: (0, 0)}
    size = max(4.0, min(16.0, 1.5 * np.sqrt(model.n_worlds) + 3))
    figure, axes = plt.subplots(figsize=(size, size))
    for source, target, _agent, colour, undirected, is_belief in edges:
        nx.draw_networkx_edges(
            graph, positions, edgelist=[(source, target)], edge_color=colour, ax=axes,
            style="dashed" if is_belief else "solid", arrows=True,
            arrowstyle="-" if undirected else "-|>", connectionstyle="arc3,rad=0.08",
            node_size=1800,
        )
    designated = set(model.designated)
    nx.draw_networkx_nodes(graph, positions, node_color="white", edgecolors="black",
                           linewidths=[3.0 if w in designated else 1.0 for w in graph.nodes],
                           node_size=1800, ax=axes)
    nx.draw_networkx_labels(graph, positions, {w: _world_label(model, w) for w in graph.nodes},
                            font_size=8, ax=axes)
    handles = [plt.Line2D([], [], color=PALETTE[i % len(PALETTE)], label=agent)
               for i, agent in enumerate(model.agents)]
    axes.legend(handles=handles, loc="upper right", fontsize=8)
    axes.set_axis_off()
    buffer = io.BytesIO()
    figure.savefig(buffer, format=fmt, bbox_inches="tight")
    plt.close(figure)
    return buffer.getvalue()


def picture(model: KripkeModel, path: str | os.PathLike[str]) -> bytes:
    """The bytes ``render`` writes to ``path``: DOT text for ``.dot``, an SVG or PNG image for
    ``.svg`` and ``.png``. Raises ``RenderError`` for any other suffix, or a model too large to
    draw as an image, before anything is drawn.

    >>> import numpy as np
    >>> from del_core.models.relations import Partition
    >>> model = KripkeModel(("a",), ("w0",), (), np.zeros((1, 0)), {"a": Partition.total(1)},
    ...                     (0,))
    >>> picture(model, "model.dot").startswith(b"digraph")
    True
    """
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in (".dot", ".svg", ".png"):
        raise RenderError(f"{target}: cannot render to {suffix or 'a file without suffix'!r}; "
                          "use .dot, .svg or .png")
    if suffix != ".dot" and model.n_worlds > MAX_RENDERED_WORLDS:
        raise RenderError(f"{target}: the model has {model.n_worlds} worlds, too many to draw "
                          f"(at most {MAX_RENDERED_WORLDS}); render to .dot instead")
    dot_text = to_dot(model)
    if suffix == ".dot":
        return dot_text.encode()
    if shutil.which("dot"):
        completed = subprocess.run(["dot", f"-T{suffix[1:]}"], input=dot_text.encode(),
                                   capture_output=True, check=False)
        if completed.returncode != 0:
            raise RenderError(f"{target}: Graphviz failed: {completed.stderr.decode().strip()}")
        return completed.stdout
    return _draw_with_matplotlib(model, suffix[1:])


def render(model: KripkeModel, path: str | os.PathLike[str]) -> Path:
    """Draw the model to ``path``: ``.dot`` (always), ``.svg`` or ``.png``; returns the path.

    The file is written whole or not at all."""
    target = Path(path)
    data = picture(model, target)
    try:
        write_atomically(target, data)
    except OSError as error:
        raise RenderError(f"{target}: cannot write the file: {error.strerror or error}") from None
    return target
