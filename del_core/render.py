"""Pictures of Kripke models and event models: Graphviz DOT text, and SVG/PNG files.

Worlds are drawn with their name and true atoms (events with their name, precondition and
assignments), designated ones with a double border, one
colour per agent; knowledge edges are solid, belief edges dashed. For partitions (S5) the
reflexive loops are left implicit and each block is drawn as undirected edges between its
members. A model whose worlds differ in at most four atoms is laid out as the cube of its
valuations (:mod:`del_core.render_layout`), and the edges of several agents between the same
two nodes are one edge labelled with all of them in DOT. SVG and PNG go through Graphviz
when it is installed, otherwise through matplotlib (outside pyplot: a user's backend is left
alone) and networkx.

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
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from del_core.errors import DelError, OutputError
from del_core.extras import require
from del_core.files import write_atomically
from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, Relation
from del_core.render_layout import merged_edges, valuation_positions

__all__ = ["to_dot", "picture", "render", "svg", "RenderError"]

PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf", "#7f7f7f", "#bcbd22")
#: Rendering more worlds than this gives an unreadable picture; refuse with a clear message.
MAX_RENDERED_WORLDS = 400
#: A DOT file with more edges than this takes minutes and gigabytes to write; counted first.
MAX_DOT_EDGES = 1_000_000
_CUBE_LABEL = 16  # the valuation cube for labels this short (longer ones would overlap there)


class RenderError(DelError):
    """A model cannot be drawn to the requested file."""


def _quote(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)


@dataclass(frozen=True)
class _Drawing:
    """What a picture shows of a Kripke model or an event model: one node per world or event
    (its label, whether designated) and each agent's knowledge and belief relations."""

    kind: str  # "worlds" or "events"
    labels: tuple[str, ...]
    designated: frozenset[int]
    agents: tuple[str, ...]
    knowledge: Mapping[str, Relation]
    belief: Mapping[str, Relation]
    positions: np.ndarray | None = None  # the cube of the valuations, when there is one

    @property
    def size(self) -> int:
        return len(self.labels)


def _drawing(model: KripkeModel | EventModel) -> _Drawing:
    if isinstance(model, EventModel):
        labels = tuple(_event_label(model, event) for event in range(model.n_events))
        return _Drawing("events", labels, frozenset(model.designated), model.agents,
                        model.knowledge, model.belief)
    if isinstance(model, KripkeModel):
        labels = tuple(_world_label(model, world) for world in range(model.n_worlds))
        short = max(len(line) for label in labels for line in label.split("\n")) <= _CUBE_LABEL
        return _Drawing("worlds", labels, frozenset(model.designated), model.agents,
                        model.knowledge, model.belief,
                        valuation_positions(model) if short else None)
    raise RenderError(f"cannot draw {type(model).__name__}: expected a KripkeModel or an "
                      "EventModel")


def _edges(relation: Relation) -> tuple[np.ndarray, bool]:
    """The edges to draw and whether they are undirected (partition blocks, no loops)."""
    if isinstance(relation, Partition):
        matrix = relation.to_csr().tocoo()
        keep = matrix.row < matrix.col
        return np.column_stack([matrix.row[keep], matrix.col[keep]]), True
    matrix = relation.to_csr().tocoo()
    return np.column_stack([matrix.row, matrix.col]), False


def _edge_count(drawing: _Drawing) -> int:
    """How many edges the drawing has, counted without listing them (a partition's blocks of
    k worlds give k (k - 1) / 2 each)."""
    total = 0
    for agent in drawing.agents:
        for relation in (drawing.knowledge[agent], drawing.belief.get(agent)):
            if isinstance(relation, Partition):
                sizes = np.bincount(relation.labels).astype(np.int64)
                total += int((sizes * (sizes - 1) // 2).sum())
            elif relation is not None:
                total += int(relation.to_csr().nnz)
    return total


def _labelled_edges(drawing: _Drawing) -> list[tuple[int, int, str, str, bool, bool]]:
    """(source, target, agent, colour, undirected, is_belief) for every drawn edge."""
    out = []
    for index, agent in enumerate(drawing.agents):
        colour = PALETTE[index % len(PALETTE)]
        kinds = [(drawing.knowledge[agent], False)]
        if agent in drawing.belief:
            kinds.append((drawing.belief[agent], True))
        for relation, is_belief in kinds:
            pairs, undirected = _edges(relation)
            out.extend((int(s), int(t), agent, colour, undirected, is_belief) for s, t in pairs)
    return out


def _world_label(model: KripkeModel, world: int) -> str:
    """The world's name over its true atoms, two atoms a line."""
    atoms = model.true_atoms(world)
    lines = [", ".join(atoms[i:i + 2]) for i in range(0, len(atoms), 2)]
    return "\n".join([model.world_names[world], *lines])


def _event_label(event_model: EventModel, event: int) -> str:
    """The event's name, its precondition and its assignments, one a line."""
    lines = [event_model.event_names[event], f"pre: {event_model.preconditions[event]}"]
    lines += [f"{atom} := {formula}"
              for atom, formula in sorted(event_model.postconditions[event].items())]
    return "\n".join(lines)


def _edge_label(agent: str, is_belief: bool) -> str:
    return ("B " if is_belief else "") + agent


_DOT_INCHES = 2.4  # a unit of the valuation cube, in Graphviz's inches


def to_dot(model: KripkeModel | EventModel) -> str:
    """The model (a Kripke model or an event model) as Graphviz DOT text; a model with a
    valuation cube pins its worlds there (``pos``, drawn by neato)."""
    drawing = _drawing(model)
    lines = [f"digraph {'model' if drawing.kind == 'worlds' else 'event_model'} {{",
             "  node [shape=ellipse, fontname=Helvetica];",
             "  edge [fontname=Helvetica, fontsize=10];"]
    if drawing.positions is not None:
        lines.append("  graph [layout=neato, splines=true];")
    for node, label in enumerate(drawing.labels):
        shape = ", peripheries=2" if node in drawing.designated else ""
        if drawing.positions is not None:
            x, y = _DOT_INCHES * drawing.positions[node]
            shape += f', pos="{x:.3f},{y:.3f}!"'
        lines.append(f"  w{node} [label={_quote(label)}{shape}];")
    for source, target, agents, colours, undirected, is_belief in merged_edges(
            _labelled_edges(drawing)):
        text = ", ".join(_edge_label(agent, is_belief) for agent in agents)
        attributes = [f"label={_quote(text)}", f"color={_quote(':'.join(colours))}",
                      f"fontcolor={_quote(colours[0] if len(colours) == 1 else '#333333')}"]
        if undirected:
            attributes.append("dir=none")
        if is_belief:
            attributes.append("style=dashed")
        lines.append(f"  w{source} -> w{target} [{', '.join(attributes)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


_FONT_SIZE = 9
_RING_PIXELS = 3.0  # how far the double ring of a designated node stands outside its box
_LOOP_PIXELS = 7.0  # the radius of a loop on screen: loops stay small beside their node


def _figure(drawing: _Drawing):
    """The matplotlib figure of a drawing, and its artists by role (for tests): ``nodes`` (the
    boxed label of each node), ``rings`` (the outer box of each designated node), ``edge_labels``
    and ``legend``.

    Nodes are boxes that fit their labels; designated nodes get a second, outer box (the
    double ring); every edge carries its agent (``B a`` for a belief edge) in the agent's colour,
    beside the curve; loops are small circles at the box's corner; the legend stands outside
    the drawing, right of it.
    """
    edges = _labelled_edges(drawing)
    figure, axes, points, span = _canvas(drawing, edges)
    nodes = {}
    for node, label in enumerate(drawing.labels):
        x, y = points[node]
        nodes[node] = axes.text(x, y, label, ha="center", va="center", fontsize=_FONT_SIZE,
                                zorder=4, bbox={"boxstyle": "round,pad=0.4", "fc": "white",
                                                "ec": "black", "lw": 1.0})
    _fit_boxes(figure, axes, list(nodes.values()), margin=0.08 * span)
    boxes = _Boxes(axes, points, nodes, axes.transData.inverted())
    boxes.add_rings(sorted(drawing.designated))
    edge_labels = [boxes.draw_edge(*edge) for edge in edges]
    return figure, {"nodes": nodes, "rings": boxes.rings, "edge_labels": edge_labels,
                    "legend": _legend(axes, drawing)}


def _canvas(drawing: _Drawing, edges: list):
    """The figure, its axes, the nodes' positions (the valuation cube, or a spring layout) and
    the layout's span: a figure sized for a grid of about sqrt(n) labels a side, with room
    between them."""
    import networkx as nx
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if drawing.positions is not None:
        positions = dict(enumerate(drawing.positions))
    else:
        graph = nx.Graph()
        graph.add_nodes_from(range(drawing.size))
        graph.add_edges_from((s, t) for s, t, *_ in edges if s != t)
        positions = (nx.spring_layout(graph, seed=0, k=2.0 / np.sqrt(drawing.size))
                     if drawing.size > 1 else {0: np.zeros(2)})
    # Room for the labels: a grid of about sqrt(n) boxes a side, each as wide as the widest
    # label and as tall as the tallest, with as much space again between them.
    lines = [label.split("\n") for label in drawing.labels]
    widest = max(len(line) for label in lines for line in label)
    tallest = max(len(label) for label in lines)
    across = np.sqrt(drawing.size)
    width = min(24.0, max(4.0, across * 2.0 * (0.075 * widest + 0.3)))
    height = min(24.0, max(4.0, across * 2.0 * (0.17 * tallest + 0.3)))
    figure = Figure(figsize=(width, height))
    FigureCanvasAgg(figure)  # its own canvas: no pyplot, no backend switch
    axes = figure.add_subplot()
    points = np.array([positions[node] for node in range(drawing.size)], dtype=float)
    low, high = points.min(axis=0), points.max(axis=0)
    span = float(max(high - low)) or 1.0
    margin = 0.25 * span
    axes.set_xlim(low[0] - margin, high[0] + margin)
    axes.set_ylim(low[1] - margin, high[1] + margin)
    axes.set_axis_off()
    return figure, axes, points, span


class _Boxes:
    """The node boxes on the axes (with the rings of designated nodes), and the edges drawn
    between their borders."""

    def __init__(self, axes, points: np.ndarray, nodes: dict, to_data) -> None:
        self.axes, self.points, self.nodes, self.to_data = axes, points, nodes, to_data
        self.rings: dict = {}
        self.pair_count: dict[tuple[int, int], int] = {}

    def add_rings(self, designated: list[int]) -> None:
        """The double ring of a designated node: a second box, a few pixels outside the first."""
        from matplotlib.patches import FancyBboxPatch

        for node in designated:
            inner = self.nodes[node].get_bbox_patch().get_window_extent()
            (x0, y0), (x1, y1) = self.to_data.transform(
                [(inner.x0 - _RING_PIXELS, inner.y0 - _RING_PIXELS),
                 (inner.x1 + _RING_PIXELS, inner.y1 + _RING_PIXELS)])
            self.rings[node] = self.axes.add_patch(FancyBboxPatch(
                (x0, y0), x1 - x0, y1 - y0, boxstyle="round,pad=0,rounding_size=0.01",
                mutation_aspect=(y1 - y0) / max(x1 - x0, 1e-12), fc="white", ec="black",
                lw=1.0, zorder=3))

    def outer_box(self, node: int):
        """The node's outermost box (its ring if designated), in display units."""
        if node in self.rings:
            return self.rings[node].get_window_extent()
        return self.nodes[node].get_bbox_patch().get_window_extent()

    def corner(self, node: int) -> np.ndarray:
        """The top right corner of the node's outer box, in data units."""
        box = self.outer_box(node)
        return self.to_data.transform((box.x1, box.y1))

    def border(self, node: int, towards: np.ndarray) -> np.ndarray:
        """Where the line from the node's centre to ``towards`` leaves its (outer) box."""
        box = self.to_data.transform(self.outer_box(node))
        half = np.abs(box[1] - box[0]) / 2
        direction = towards - self.points[node]
        scale = min((half[k] / abs(direction[k]) for k in (0, 1) if direction[k] != 0),
                    default=0.0)
        return self.points[node] + min(scale, 1.0) * direction

    def draw_edge(self, source: int, target: int, agent: str, colour: str, undirected: bool,
                  is_belief: bool):
        """Draw one edge (a loop, or a curve bent apart from its parallel edges) and return
        its label."""
        style = "--" if is_belief else "-"
        text = _edge_label(agent, is_belief)
        if source == target:
            return self._draw_loop(source, colour, style, text)
        axes, points = self.axes, self.points
        key = (min(source, target), max(source, target))
        seen = self.pair_count.get(key, 0)
        self.pair_count[key] = seen + 1
        # Parallel edges of one pair bend apart: +r, -r, +2r, ... (sides fixed by the pair).
        rad = 0.18 * (1 + seen // 2) * (1 if seen % 2 == 0 else -1)
        rad = rad if source < target else -rad
        start = self.border(source, points[target])
        end = self.border(target, points[source])
        curve = {"shrinkA": 0, "shrinkB": 0, "connectionstyle": f"arc3,rad={rad}"}
        axes.annotate("", xy=end, xytext=start, zorder=1,
                      arrowprops={**curve, "arrowstyle": "-", "linestyle": style, "lw": 1.2,
                                  "color": colour})
        if not undirected:  # a solid head (a dashed one would hardly show)
            axes.annotate("", xy=end, xytext=start, zorder=1,
                          arrowprops={**curve, "arrowstyle": "-|>", "lw": 0.0, "ec": "none",
                                      "fc": colour, "mutation_scale": 14})
        # The middle of the quadratic curve lies half of rad beside the chord's middle.
        offset = 0.5 * rad * np.array([end[1] - start[1], start[0] - end[0]])
        where = (start + end) / 2 + offset
        return axes.text(where[0], where[1], text, color=colour, ha="center", va="center",
                         fontsize=_FONT_SIZE - 1, zorder=5,
                         bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none",
                               "alpha": 0.8})

    def _draw_loop(self, node: int, colour: str, style: str, text: str):
        """A small circle (round on screen: its radius in data units per axis) at the box's
        top right corner, the next loop of the node above it, each label right of its loop
        (so that labels never run into one another); returns its label."""
        from matplotlib.patches import Ellipse

        seen = self.pair_count.get((node, node), 0)
        self.pair_count[(node, node)] = seen + 1
        rx, ry = np.abs(self.to_data.transform((_LOOP_PIXELS, _LOOP_PIXELS))
                        - self.to_data.transform((0.0, 0.0)))
        centre = self.corner(node) + np.array([rx * 0.6, ry * 2.4 * seen])
        self.axes.add_patch(Ellipse(tuple(centre), 2 * rx, 2 * ry, fill=False, ec=colour,
                                    ls=style, lw=1.0, zorder=2))
        return self.axes.text(centre[0] + 1.3 * rx, centre[1], text, color=colour,
                              va="center", fontsize=_FONT_SIZE - 1, zorder=5)


def _legend(axes, drawing: _Drawing):
    """The agents' colours (and the dashes of belief), outside the drawing, right of it."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=PALETTE[i % len(PALETTE)], label=agent)
               for i, agent in enumerate(drawing.agents)]
    if any(agent in drawing.belief for agent in drawing.agents):
        handles.append(Line2D([], [], color="black", ls="--", label="belief (B)"))
    return axes.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                       borderaxespad=0.0, fontsize=_FONT_SIZE, frameon=False)


def _fit_boxes(figure, axes, texts, margin: float) -> None:
    """Widen the axes until every boxed label lies inside them (boxes have a size in points,
    so they shrink in data units as the limits grow): what is outside, the legend, stays off
    the nodes."""
    for _ in range(3):
        figure.canvas.draw()
        to_data = axes.transData.inverted()
        corners = np.array([to_data.transform(text.get_bbox_patch().get_window_extent())
                            for text in texts]).reshape(-1, 2)
        (x0, x1), (y0, y1) = axes.get_xlim(), axes.get_ylim()
        low = corners.min(axis=0) - margin
        high = corners.max(axis=0) + margin
        if low[0] >= x0 and low[1] >= y0 and high[0] <= x1 and high[1] <= y1:
            return
        axes.set_xlim(min(x0, low[0]), max(x1, high[0]))
        axes.set_ylim(min(y0, low[1]), max(y1, high[1]))
    figure.canvas.draw()


def _draw_with_matplotlib(drawing: _Drawing, fmt: str) -> bytes:
    import io

    matplotlib = require("matplotlib", "render",
                         "drawing a model without Graphviz's dot program")
    with matplotlib.rc_context({"svg.fonttype": "none"}):  # SVG text stays text
        figure, _ = _figure(drawing)
        buffer = io.BytesIO()
        figure.savefig(buffer, format=fmt, bbox_inches="tight")
    return buffer.getvalue()


def picture(model: KripkeModel | EventModel, path: str | os.PathLike[str]) -> bytes:
    """The bytes ``render`` writes to ``path``: DOT text for ``.dot``, an SVG or PNG image for
    ``.svg`` and ``.png``, of a Kripke model or an event model. Raises ``RenderError`` for any
    other suffix, or a model too large to draw as an image, before anything is drawn.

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
    drawing = _drawing(model)
    if suffix != ".dot" and drawing.size > MAX_RENDERED_WORLDS:
        raise RenderError(f"{target}: the model has {drawing.size} {drawing.kind}, too many to "
                          f"draw (at most {MAX_RENDERED_WORLDS}); render to .dot instead")
    edges = _edge_count(drawing)
    if edges > MAX_DOT_EDGES:
        raise RenderError(f"{target}: the model has {edges:,} edges to draw, more than "
                          f"{MAX_DOT_EDGES:,} (del_core.render.MAX_DOT_EDGES)")
    dot_text = to_dot(model)
    if suffix == ".dot":
        return dot_text.encode()
    if shutil.which("dot"):
        completed = subprocess.run(["dot", f"-T{suffix[1:]}"], input=dot_text.encode(),
                                   capture_output=True, check=False)
        if completed.returncode != 0:
            raise RenderError(f"{target}: Graphviz failed: {completed.stderr.decode().strip()}")
        return completed.stdout
    return _draw_with_matplotlib(drawing, suffix[1:])


def render(model: KripkeModel | EventModel, path: str | os.PathLike[str]) -> Path:
    """Draw the model to ``path``: ``.dot`` (always), ``.svg`` or ``.png``; returns the path.

    The file is written whole or not at all."""
    target = Path(path)
    data = picture(model, target)
    try:
        write_atomically(target, data)
    except OutputError as error:
        raise RenderError(str(error)) from None
    return target


def svg(model: KripkeModel | EventModel) -> str | None:
    """The model as SVG text, for notebooks (``_repr_svg_``), or None when it cannot be drawn
    here: too large, or neither Graphviz nor matplotlib is installed."""
    try:
        return picture(model, "model.svg").decode("utf-8")
    except DelError:
        return None
