"""The figure-drawing helpers of ``trailblazer.note.figures`` draw what the geometry says."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from trailblazer.note import figures  # noqa: E402
from trailblazer.note.data import load_values  # noqa: E402


@pytest.fixture
def ax():
    fig, axis = plt.subplots()
    yield axis
    plt.close(fig)


def _texts(axis) -> list[str]:
    return [t.get_text() for t in axis.texts]


def test_dimension_line_labels_its_middle_and_the_note_beside_it(ax):
    mid = figures.dimension_line(ax, (0.0, 1.0), (4.0, 3.0), "4.000", offset=(0.5, -0.5),
                                 note=3.9876, note_offset=(0.0, 0.25))
    assert mid == pytest.approx((2.5, 1.5))
    # the arrow is an annotation with no text; then our value, then the note's
    assert _texts(ax) == ["", "4.000", "note: 3.988"]
    assert ax.texts[2].get_position() == pytest.approx((2.5, 1.75))


@pytest.mark.parametrize("model, scale, mount, number", [
    ("model1", "0.117", "rear", "01"), ("model2", "0.102", "nose", "02"),
    ("model1", "0.102", "side", "01")])
def test_model_drawing_is_the_scaled_body_with_its_cg(ax, model, scale, mount, number):
    # Independently of the body classes: the outline's largest radius is half the assumed
    # full-scale base diameter times the model scale, and the c.g. label is Table I's
    # body-diameter position times that diameter, inches.
    models, table1 = load_values("models"), load_values("table1")
    diameter_in = models["full_scale_base_diameter_in"] * float(scale)
    outline = figures.model_drawing(ax, model, scale, mount, number,
                                    load_values("figure_callouts"))
    assert outline["r_in"].max() == pytest.approx(0.5 * diameter_in, rel=1e-12)
    assert outline["x_in"].min() == pytest.approx(0.0, abs=1e-12)
    assert set(outline["mount"]) == {mount} and set(outline["scale"]) == {scale}
    cg_in = table1[f"{model}.cg_body_diameters"] * diameter_in
    assert f"c.g. {cg_in:.3f}" in _texts(ax)
    assert f"{diameter_in:.3f}" in _texts(ax)


def test_model_drawing_writes_the_surviving_callout_beside_its_dimension(ax):
    # Fig. 1(a) keeps the callout c1531, read as the c.g. of the 0.117-scale model 1
    callouts = load_values("figure_callouts")
    figures.model_drawing(ax, "model1", "0.117", "rear", "01", callouts)
    assert f"note: {callouts['fig01a.c1531']:.3f}" in _texts(ax)
