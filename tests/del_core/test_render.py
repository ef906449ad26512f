"""Pictures of models: DOT text, and SVG/PNG through Graphviz or, without it, matplotlib."""

from __future__ import annotations

import shutil
import sys

import numpy as np
import pytest

from del_core.extras import MissingExtraError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition, SparseRelation
from del_core.render import MAX_RENDERED_WORLDS, RenderError, picture, render, to_dot


def small_model() -> KripkeModel:
    return KripkeModel(
        ("a", "b"), ("w0", "w1", "w2"), ("p", "q"), np.array([[1, 0], [0, 1], [1, 1]]),
        {"a": Partition.from_blocks([[0, 1], [2]], 3),
         "b": SparseRelation.from_edges([(0, 2), (2, 2), (1, 1)], 3)},
        (0,), belief={"a": SparseRelation.from_edges([(0, 1), (1, 1), (2, 2)], 3)})


def test_dot_marks_designated_worlds_atoms_agents_and_beliefs():
    dot = to_dot(small_model())
    assert 'w0 [label="w0\\np", peripheries=2, pos="2.400,0.000!"];' in dot
    assert 'w2 [label="w2\\np, q", pos="2.400,2.400!"];' in dot
    # A partition block is one undirected edge, its reflexive loops left implicit.
    assert 'w0 -> w1 [label="a", color="#1f77b4", fontcolor="#1f77b4", dir=none];' in dot
    assert "w0 -> w0" not in dot and "w2 -> w2 [label=\"a\"" not in dot
    # Sparse relations keep their loops; beliefs are dashed.
    assert 'w2 -> w2 [label="b"' in dot
    assert 'w0 -> w1 [label="B a"' in dot and "style=dashed" in dot


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_matplotlib_fallback_without_graphviz(monkeypatch, suffix):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    data = picture(small_model(), f"model{suffix}")
    assert data.startswith(b"\x89PNG") if suffix == ".png" else b"<svg" in data


def test_without_graphviz_or_matplotlib_the_error_names_the_render_extra(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'epiplan\[render\]'"):
        picture(small_model(), "model.svg")


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz's dot is not installed")
def test_graphviz_when_installed():
    assert b"<svg" in picture(small_model(), "model.svg")


def test_graphviz_failure_is_a_render_error(monkeypatch):
    class Failed:
        returncode, stdout, stderr = 1, b"", b"syntax error in line 1"

    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/dot")
    monkeypatch.setattr("del_core.render.subprocess.run", lambda *args, **kwargs: Failed())
    with pytest.raises(RenderError, match="Graphviz failed: syntax error"):
        picture(small_model(), "model.png")


def test_too_many_worlds_to_draw_but_dot_is_fine():
    n = MAX_RENDERED_WORLDS + 1
    model = KripkeModel(("a",), tuple(f"w{i}" for i in range(n)), (), np.zeros((n, 0)),
                        {"a": Partition.identity(n)}, (0,))
    with pytest.raises(RenderError, match="too many to draw"):
        picture(model, "big.png")
    assert picture(model, "big.dot").startswith(b"digraph")


def test_render_writes_the_file_and_reports_unwritable_folders(tmp_path):
    target = render(small_model(), tmp_path / "m.dot")
    assert target.read_bytes().startswith(b"digraph")
    with pytest.raises(RenderError, match="cannot write"):
        render(small_model(), tmp_path / "missing" / "m.dot")


# -- event models, notebooks, and the matplotlib picture ------------------------------------------


def small_event_model():
    from del_core.models.event_builders import factual_change_event, observed_action_event

    return observed_action_event(factual_change_event({"p": "!p"}, ("a", "b")), "a")


def test_dot_of_an_event_model_shows_preconditions_and_assignments():
    dot = to_dot(small_event_model())
    assert dot.startswith("digraph event_model {")
    assert 'w0 [label="e\\npre: true\\np := !p", peripheries=2];' in dot
    assert 'w1 [label="skip\\npre: true"];' in dot
    assert 'w0 -> w1 [label="B b"' in dot and "style=dashed" in dot


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_an_event_model_is_drawn_without_graphviz_too(monkeypatch, suffix):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    data = picture(small_event_model(), f"event{suffix}")
    assert data.startswith(b"\x89PNG") if suffix == ".png" else b"<svg" in data


@pytest.mark.parametrize("build", [small_model, small_event_model], ids=["kripke", "event"])
def test_notebooks_show_models_as_pictures(build):
    model = build()
    assert "<svg" in model._repr_svg_()
    bundle = model._repr_mimebundle_()
    assert bundle["text/plain"] == repr(model) and "<svg" in bundle["image/svg+xml"]


def test_a_model_that_cannot_be_drawn_shows_its_text(monkeypatch):
    big = KripkeModel(("a",), tuple(f"w{i}" for i in range(MAX_RENDERED_WORLDS + 1)), (),
                      np.zeros((MAX_RENDERED_WORLDS + 1, 0)),
                      {"a": Partition.total(MAX_RENDERED_WORLDS + 1)}, (0,))
    assert big._repr_svg_() is None and list(big._repr_mimebundle_()) == ["text/plain"]
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert small_model()._repr_mimebundle_() == {"text/plain": repr(small_model())}


def _figure_of(model):
    import matplotlib

    matplotlib.use("Agg")
    from del_core import render

    return render._figure(render._drawing(model))


def test_the_matplotlib_picture_reads():
    import matplotlib.pyplot as plt
    from matplotlib.patches import Ellipse

    from del_core.render import _LOOP_PIXELS

    model = small_model()
    figure, artists = _figure_of(model)
    try:
        figure.canvas.draw()
        # Designated worlds get the double ring, and only they.
        assert set(artists["rings"]) == set(model.designated) == {0}
        # Each edge carries its agent, "B a" on belief edges.
        labels = sorted(text.get_text() for text in artists["edge_labels"])
        assert labels == sorted(["a", "b", "b", "b", "B a", "B a", "B a"])
        # Names fit in their boxes, and the legend stays off every box.
        legend = artists["legend"].get_window_extent()
        for world, text in artists["nodes"].items():
            box = text.get_bbox_patch().get_window_extent()
            assert box.contains(*text.get_window_extent().p0)
            assert box.contains(*text.get_window_extent().p1)
            assert not box.overlaps(legend), model.world_names[world]
        # Loops are small circles beside their node.
        loops = [patch for patch in figure.axes[0].patches if isinstance(patch, Ellipse)]
        assert len(loops) == 4  # b at w1 and w2, B a at w1 and w2
        for loop in loops:
            extent = loop.get_window_extent()
            assert extent.width == pytest.approx(2 * _LOOP_PIXELS, abs=1.5)
            assert extent.height == pytest.approx(2 * _LOOP_PIXELS, abs=1.5)
    finally:
        plt.close(figure)


def test_svg_text_stays_text(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    svg = picture(small_model(), "model.svg").decode()
    assert ">w0<" in svg.replace("\n", "") or "w0</text>" in svg
    assert svg.count("<text") >= 3


def test_a_dot_file_with_millions_of_edges_is_refused_before_it_is_written():
    """A 3,000-world model in one block has 4.5 million edges: counted from its blocks, and
    refused at once with the limit named; one just under the limit is drawn."""
    from del_core.render import MAX_DOT_EDGES

    names = tuple(f"w{i}" for i in range(3000))
    big = KripkeModel(("a",), names, (), np.zeros((3000, 0)), {"a": Partition.total(3000)}, (0,))
    with pytest.raises(RenderError, match=r"has 4,498,500 edges to draw, more than 1,000,000"):
        picture(big, "big.dot")
    small = KripkeModel(("a",), names[:10], (), np.zeros((10, 0)), {"a": Partition.total(10)},
                        (0,))
    assert picture(small, "small.dot").count(b" -> ") == 45 <= MAX_DOT_EDGES


def muddy_children(n: int = 3) -> KripkeModel:
    from del_core.examples.muddy_children import initial_model

    return initial_model(n)


def test_worlds_that_differ_in_few_atoms_stand_on_the_cube_of_their_valuations():
    from del_core.render_layout import valuation_positions

    model = muddy_children()
    points = valuation_positions(model)
    assert points is not None and len({tuple(p) for p in points.round(6)}) == 8
    for world, name in enumerate(model.world_names):  # w101: m0 and m2 true
        bits = [int(model.valuation[world, k]) for k in range(3)]
        expected = bits[0] * np.array([1.0, 0.0]) + bits[1] * np.array([0.0, 1.0]) + (
            bits[2] * np.array([0.55, 0.4]))
        assert np.allclose(points[world], expected), name
    dot = to_dot(model)
    assert "layout=neato" in dot and dot.count('!"]') == 8
    # two worlds with one valuation, or five varying atoms: no cube
    twins = KripkeModel(("a",), ("u", "v"), ("p",), np.array([[1], [1]]),
                        {"a": Partition.total(2)}, (0,))
    assert valuation_positions(twins) is None
    assert valuation_positions(muddy_children(5)) is None
    assert "layout=neato" not in to_dot(muddy_children(5))


def test_edges_of_several_agents_between_the_same_worlds_are_one_labelled_edge():
    model = KripkeModel(
        ("a", "b"), ("w0", "w1"), ("p",), np.array([[1], [0]]),
        {"a": Partition.total(2), "b": Partition.total(2)}, (0,),
        belief={"a": SparseRelation.from_edges([(0, 0), (1, 0)], 2),
                "b": SparseRelation.from_edges([(0, 0), (1, 1)], 2)})
    dot = to_dot(model)
    assert 'w0 -> w1 [label="a, b", color="#1f77b4:#d62728", fontcolor="#333333", ' \
           'dir=none];' in dot
    assert 'w0 -> w0 [label="B a, B b", color="#1f77b4:#d62728"' in dot
    assert dot.count("w0 -> w0") == 1 and 'w1 -> w1 [label="B b", color="#d62728"' in dot


def test_matplotlib_loop_labels_of_one_world_do_not_overlap():
    model = KripkeModel(
        ("a", "b", "c"), ("w0", "w1"), ("p",), np.array([[1], [0]]),
        {agent: SparseRelation.from_edges([(0, 0), (1, 1)], 2) for agent in "abc"}, (0,))
    figure, artists = _figure_of(model)
    figure.canvas.draw()
    boxes = [text.get_window_extent() for text in artists["edge_labels"]]
    assert len(boxes) == 6
    for i, first in enumerate(boxes):
        for second in boxes[i + 1:]:
            assert not first.overlaps(second)


def test_drawing_without_graphviz_leaves_pyplot_and_the_backend_alone(monkeypatch):
    import matplotlib
    import matplotlib.pyplot as plt

    monkeypatch.setattr(shutil, "which", lambda name: None)
    backend, figures = matplotlib.get_backend(), plt.get_fignums()
    assert picture(muddy_children(), "muddy.png").startswith(b"\x89PNG")
    assert matplotlib.get_backend() == backend and plt.get_fignums() == figures
