"""The figure-drawing helpers of ``trailblazer.note.figures`` draw what the geometry says."""

from __future__ import annotations

from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from trailblazer.note import bodies, fig4, figures  # noqa: E402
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
    if mount == "nose":     # Fig. 2(c)'s printed angle of the nose sting, 9.00 deg (OCR)
        assert "sting 9.00 deg off\nnose centre line" in _texts(ax)


def test_model_drawing_writes_the_surviving_callout_beside_its_dimension(ax):
    # Fig. 1(a) keeps the callout c1531, read as the c.g. of the 0.117-scale model 1
    callouts = load_values("figure_callouts")
    figures.model_drawing(ax, "model1", "0.117", "rear", "01", callouts)
    assert f"note: {callouts['fig01a.c1531']:.3f}" in _texts(ax)


def test_projection_keeps_lengths_and_depth_points_at_the_viewer():
    # The screen frame is orthonormal: a unit vector along each body axis keeps its length
    # over the three screen components, and the three are mutually orthogonal.
    sx, sy, depth = figures.project(np.eye(3))
    frame = np.stack([sx, sy, depth])
    assert frame @ frame.T == pytest.approx(np.eye(3), abs=1e-12)
    # the viewer is beside the body (-y), slightly ahead (-x) and above (+z)
    assert depth[1] < 0 and depth[0] < 0 and depth[2] > 0


def test_view_limits_of_a_segment_and_the_scale_bar_length(ax):
    # Two points one foot apart along the screen's right-hand axis: the screen extent is 1 ft,
    # padded by the margin times that extent on each side.
    right, _, _ = figures.project(np.eye(3))
    points = np.stack([np.zeros(3), right])   # the screen-right direction in body axes
    mesh = SimpleNamespace(vertices=points)
    (x0, x1), (y0, y1) = figures.view_limits([mesh], margin=0.1)
    assert x1 - x0 == pytest.approx(1.2, rel=1e-12)
    assert y1 - y0 == pytest.approx(0.2, abs=1e-12)
    left, end = figures.scale_bar(ax, ((x0, x1), (y0, y1)), length_ft=1.0)
    assert end - left == pytest.approx(1.0) and left == pytest.approx(x0 + 0.048)


def test_rendering_of_a_closed_body_draws_about_half_its_faces(ax):
    # A closed convex mesh seen from any direction shows the faces whose normal points at
    # the viewer: about half of them.
    mesh = bodies.configuration_mesh("model1", "body", 48, 24)
    drawn = figures.render_mesh(ax, mesh, "body", figures.view_limits([mesh]))
    assert 0.4 < drawn / len(mesh.faces) < 0.6
    assert len(ax.collections) == 1 and ax.get_title() == "body"


def _panel(shock_x, body_x0):
    """A synthetic Fig. 4 panel: a vertical shock line at x = shock_x and a unit square body
    from x = body_x0, body diameters."""
    shock = pd.DataFrame({"element": "shock", "piece": 0, "x": [shock_x, shock_x],
                          "y": [-2.0, 2.0]})
    sq = np.array([(0, -0.5), (1, -0.5), (1, 0.5), (0, 0.5), (0, -0.5)], dtype=float)
    body = pd.DataFrame({"element": "body", "piece": 0, "x": body_x0 + sq[:, 0],
                         "y": sq[:, 1]})
    return pd.concat([shock, body], ignore_index=True)


def test_shock_meets_body_when_the_lines_cross_or_nearly_touch():
    assert fig4.shock_meets_body(_panel(0.5, 0.0))            # crosses the square
    assert not fig4.shock_meets_body(_panel(-0.3, 0.0))       # 0.3 d ahead of it
    # a vertex of the shock 0.01 d from a corner of the body: within the clearance
    near = _panel(-0.01, 0.0)
    near.loc[near.element == "shock", "y"] = [-0.5, -2.0]
    assert fig4.shock_meets_body(near)
    assert not fig4.shock_meets_body(near, clearance=0.005)
    assert not fig4.shock_meets_body(_panel(0.5, 0.0)[lambda d: d.element == "body"])


def test_fig4_panel_frames_a_failed_estimate_in_red(ax):
    assert figures.fig4_panel(ax, _panel(0.5, 0.0), 30.0, 2.0, 2.0) is True
    assert matplotlib.colors.to_hex(ax.spines["left"].get_edgecolor()) == "#c00000"
    # the view is centred on the body: the square's centre is (0.5, 0)
    assert ax.get_xlim() == pytest.approx((-1.5, 2.5))
    assert any("30" in t for t in _texts(ax))


def test_fig4_panel_of_a_clear_shock_is_not_framed(ax):
    assert figures.fig4_panel(ax, _panel(-0.3, 0.0), 0.0, 2.0, 2.0) is False
    assert not any("fails" in t for t in _texts(ax))


def test_fig4_plate_has_one_panel_per_photograph_angle():
    # model 1's rows of Fig. 4 (data/fig4_panels.csv): every angle gets a drawn panel, the
    # empty cells of a short row are hidden, and a failed panel is one whose shock meets
    # the body.
    rows = fig4.fig4_panels()["model1"]
    tables, shocks = [], []
    for configuration, angles in rows:
        for alpha in angles:
            table, est = fig4.panel_table("model1", configuration, alpha, n_nose=20)
            tables.append(table)
            shocks.append({"model": "model1", "configuration": configuration,
                           "alpha_deg": alpha, "raised": est.raised_upper or est.raised_lower})
    panels, summary = pd.concat(tables, ignore_index=True), pd.DataFrame(shocks)
    fig, failed = figures.fig4_plate("model1", panels, summary, "plate")
    try:
        shown = [a for a in fig.axes if a.axison]
        assert len(shown) == sum(len(angles) for _, angles in rows)
        # the red frames are exactly the panels where the shock meets the body (model 1 has
        # one: with nozzle and antenna at 147 deg), no more and no fewer
        meets = {(c, a) for c, angles in rows for a in angles
                 if fig4.shock_meets_body(panels[(panels.configuration == c)
                                                 & (panels.alpha_deg == a)])}
        assert meets and set(failed) == meets
        assert meets == {("nozzle_antenna", 147.0)}
        assert fig.get_suptitle() == "plate"
    finally:
        plt.close(fig)


def _tornado_result(primary):
    """A one-statement study result: the model 1 speed statement, primary value ``primary``,
    accepted between 15 000 and 16 000 ft/s."""
    result = {"summary": {"m1_speed_100kft": {
        "accepted_interval": [15000.0, 16000.0], "claim_id": "C99",
        "description": "model 1 speed at 100 000 ft", "unit": "ft/s"}},
        "tornado": {"m1_speed_100kft": {"primary": primary}}}
    rows = pd.DataFrame([
        {"statement": "m1_speed_100kft", "parameter": "cn_reading", "reading": "ratio",
         "value": 15100.0, "primary_value": primary},
        # a change far below a thousandth of the tolerance: left out
        {"statement": "m1_speed_100kft", "parameter": "cn_reading", "reading": "literal",
         "value": 15500.0 + 1e-6, "primary_value": primary},
        {"statement": "m1_speed_100kft", "parameter": "cn_reading", "reading": "literal",
         "value": None, "primary_value": primary}])
    return result, rows


def test_tornado_panel_draws_one_bar_per_reading_that_moves_the_value(ax):
    from trailblazer.note.study.register import reading_words

    result, rows = _tornado_result(15500.0)
    drawn = figures.tornado_panel(ax, "m1_speed_100kft", result, rows)
    assert list(drawn["value"]) == [15100.0]
    bars = [line for line in ax.lines if line.get_linewidth() == 5]
    assert len(bars) == 1
    assert list(bars[0].get_xdata()) == [15500.0, 15100.0]
    assert matplotlib.colors.to_hex(bars[0].get_color()) == matplotlib.colors.to_hex("C3")
    assert [t.get_text() for t in ax.get_yticklabels()] == [reading_words("cn_reading",
                                                                          "ratio")]
    # the view spans the accepted interval and the bar, padded by 8 % of that span
    left, right = ax.get_xlim()
    assert (left, right) == pytest.approx((15000.0 - 80.0, 16000.0 + 80.0))
    assert ax.get_title().startswith("C99: model 1 speed")


def test_tornado_panel_without_a_primary_value_says_so(ax):
    result, rows = _tornado_result(None)
    drawn = figures.tornado_panel(ax, "m1_speed_100kft", result, rows)
    assert drawn.empty and _texts(ax) == ["no value at the primary reading"]


def test_tornado_legend_names_the_four_marks():
    fig = plt.figure()
    try:
        legend = figures.tornado_legend(fig)
        assert len(legend.get_texts()) == 4
        assert "raises" in legend.get_texts()[0].get_text()
    finally:
        plt.close(fig)
