"""The coefficient figures of notebooks 07 and 07b draw and tabulate exactly what they are given."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from trailblazer.aero.newtonian import PressureLaw, sphere_cone_coefficients  # noqa: E402
from trailblazer.note import bodies, plots  # noqa: E402

CONFIGS = ("body", "nozzle", "nozzle_antenna")


def _curves(spread=True, cm_low=-0.3):
    """Curves of both models: the exact theory on coarse grids, made-up panel lines."""
    law = PressureLaw.note(6.0, 1.4)
    theory, helium, panel, bands = {}, {}, {}, {}
    alpha = np.linspace(0.0, 180.0, 19)
    for m in bodies.MODELS:
        body, xm = bodies.body(m), bodies.moment_center_x(m)
        theory[m] = sphere_cone_coefficients(body, np.linspace(0.0, 180.0, 37), law=law,
                                             moment_center_x=xm)
        helium[m] = sphere_cone_coefficients(body, np.linspace(0.0, 50.0, 11), law=law,
                                             moment_center_x=xm)
        panel[m] = {c: {"alpha_deg": alpha, "CN": np.sin(np.radians(alpha)) * (i + 1),
                        "CA": np.cos(np.radians(alpha)),
                        "Cm": cm_low * np.sin(np.radians(alpha / 2)) * (i + 1) / 3}
                    for i, c in enumerate(CONFIGS)}
        bands[m] = {c: {"alpha_deg": alpha, **{f"{q}_{end}": panel[m][c][q] + d
                                               for q in ("CN", "CA", "Cm")
                                               for end, d in (("min", -0.1), ("max", 0.1))}}
                    for c in CONFIGS}
    empty = pd.DataFrame(columns=["model", "configuration", "medium", "source", "alpha_deg",
                                  "CN", "CA", "Cm", "figure"])
    return plots.CoefficientCurves(theory, helium, panel, bands if spread else {}, empty)


def test_figure_table_holds_every_point_with_the_band_last():
    curves = _curves()
    table = curves.figure_table("panel 4x2")
    per_model = 37 + 11 + 3 * 19
    assert len(table) == 2 * per_model + 2 * 3 * 2 * 19
    assert list(table.source[:37]) == ["exact Newtonian theory"] * 37
    np.testing.assert_array_equal(table.CN[:37], curves.theory["model1"].CN)
    nozzle = table[(table.model == "model2") & (table.configuration == "nozzle")
                   & (table.source == "panel 4x2")]
    np.testing.assert_array_equal(nozzle.Cm, curves.panel["model2"]["nozzle"]["Cm"])
    band = table.iloc[2 * per_model:]
    assert set(band.source) == {f"{plots.SPREAD_LABEL}, minimum", f"{plots.SPREAD_LABEL}, maximum"}
    assert len(_curves(spread=False).figure_table("panel 4x2")) == 2 * per_model


def test_coefficient_figure_draws_the_given_curves_and_calls_annotate_per_model():
    curves = _curves()
    seen = []

    def annotate(ax, m):
        seen.append(m)
        ax.set_ylim(-1.0, 4.0)

    fig = plots.draw_coefficient_figure(curves, "CN", 5, annotate=annotate, ylabel="CN",
                                        title="Fig. 5", tag_at="lower left")
    axes = fig.axes
    assert seen == list(bodies.MODELS)
    theory_line, helium_line, *panel_lines = axes[1].get_lines()
    np.testing.assert_array_equal(theory_line.get_ydata(), curves.theory["model2"].CN)
    np.testing.assert_array_equal(helium_line.get_xdata(), curves.helium["model2"].alpha_deg)
    np.testing.assert_array_equal(panel_lines[2].get_ydata(),
                                  curves.panel["model2"]["nozzle_antenna"]["CN"])
    assert axes[0].get_ylim() == (-1.0, 4.0) and axes[0].get_xlim() == (0.0, 180.0)
    assert [t.get_text() for t in axes[1].texts] == ["(b) Model 2"]
    assert axes[1].texts[0].get_position() == (0.01, 0.015)
    # the legend under the axes names the band once, with one patch per configuration
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels.count(plots.SPREAD_LABEL) == 1
    plt.close(fig)


def test_legend_room_grows_with_the_band():
    assert _curves(spread=True).legend_room > _curves(spread=False).legend_room


def test_mark_angle_draws_a_dotted_line_at_the_stated_angle():
    fig, ax = plt.subplots()
    plots.mark_angle(ax, 37.5, "stated", side="left")
    (line,) = ax.get_lines()
    assert list(line.get_xdata()) == [37.5, 37.5] and line.get_linestyle() == ":"
    (label,) = ax.texts
    assert label.get_text() == "stated" and label.get_ha() == "right"
    plt.close(fig)


@pytest.mark.parametrize("cm_low", [-0.3, -1.05, -2.5])
def test_cm_against_cn_axis_reaches_the_lowest_curve_in_steps_of_0_2(cm_low):
    curves = _curves(cm_low=cm_low)
    # the panel lines reach their lowest Cm at 60 deg (the limit): cm_low sin(30 deg)
    lowest = min(cm_low * 0.5, *(float(np.min(curves.theory[m].Cm[:13]))
                                 for m in bodies.MODELS))
    fig = plots.draw_cm_against_cn(curves, 60.0, {"model1": (1.6, np.arange(0, 1.61, 0.4)),
                                                  "model2": (2.4, np.arange(0, 2.41, 0.8))},
                                   title="Fig. 8")
    bottom, top = fig.axes[0].get_ylim()
    assert top == 0.2
    if lowest > -0.6:
        assert bottom == pytest.approx(-0.6)
    else:   # the next multiple of 0.2 below the lowest point
        assert bottom <= lowest < bottom + 0.2
        assert bottom / 0.2 == pytest.approx(round(bottom / 0.2))
    # the panel curve stops at 60 deg: 7 of the 19 points every 10 deg
    panel_line = fig.axes[5].get_lines()[2]
    assert len(panel_line.get_xdata()) == 7
    assert list(fig.axes[4].get_xticks()) == pytest.approx([0.8, 1.6, 2.4])
    plt.close(fig)


def _study():
    rows = []
    for m in bodies.MODELS:
        for c in CONFIGS:
            for rule, order in (("fraction", 2.0), ("centroid", 1.0)):
                for n in (24, 48, 96):
                    for key in ("CN", "CA", "Cm"):
                        rows.append({"model": m, "configuration": c, "rule": rule,
                                     "n_around": n, "n_faces": n * n, "coefficient": key,
                                     "max_abs_error": (24 / n) ** order * 0.1})
    return pd.DataFrame(rows)


def test_error_grid_reference_line_falls_as_one_over_the_facet_count():
    study = _study()
    titles = {(m, c): f"{m} {c}" for m in bodies.MODELS for c in CONFIGS}
    fig = plots.draw_error_grid(study, titles, figure_n_around=48, error_floor=0.005,
                                floor_label="floor", title="grid")
    ax = fig.axes[4]   # model 2 with nozzle
    reference = next(line for line in ax.get_lines() if line.get_linestyle() == "--")
    n = np.array([576.0, 2304.0, 9216.0])
    np.testing.assert_allclose(reference.get_ydata(), 0.1 * 576.0 / n)
    # second order in the facet size h ~ N^-1/2 is exactly 1/N: the fraction rule's points
    fraction_ca = ax.get_lines()[1]
    np.testing.assert_allclose(fraction_ca.get_ydata(), reference.get_ydata())
    verticals = [line for line in ax.get_lines() if list(line.get_xdata()) == [2304, 2304]]
    assert len(verticals) == 1
    assert ax.get_title() == "model2 nozzle"
    plt.close(fig)


def test_onset_study_puts_the_extrapolation_right_of_the_finest_mesh():
    onset = pd.DataFrame([{"model": m, "n_around": n, "antenna_onset_alpha_deg": 19.0,
                           "antenna_onset_centroid_rule_alpha_deg": 19.0 + 24.0 / n}
                          for m in bodies.MODELS for n in (24, 48, 96)])
    fig = plots.draw_onset_study(onset, {"model1": 19.0, "model2": 19.0},
                                 {"model1": "model 1", "model2": "model 2"},
                                 bands={"air": (15.0, 20.0), "helium": (17.0, 22.0)},
                                 boundary_deg=13.0, free_stream_bound_deg=19.0, title="onset")
    ax = fig.axes[0]
    stars = [line for line in ax.get_lines() if line.get_marker() == "*"]
    assert [list(s.get_xdata()) for s in stars] == [[96 * 1.6], [96 * 1.6]]
    assert list(ax.get_xticks()) == [24, 48, 96]
    assert ax.get_ylim() == (8.0, 30.0)
    plt.close(fig)
