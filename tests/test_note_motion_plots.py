"""Notebook 08's helpers: the sensitivity rows, the run results and the Figs. 9-11 drawings."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from trailblazer.motion.integrate import SimulationError  # noqa: E402
from trailblazer.note import motion_plots, reentry  # noqa: E402


def _history(mean=5.0, amplitude=3.0, growth_per_ft=0.0):
    """A made-up run: the total angle oscillates about ``mean`` with an amplitude of
    ``amplitude + growth_per_ft * h`` (deg) at altitude h (ft)."""
    h = np.linspace(250000.0, 0.0, 200001)
    swing = amplitude + growth_per_ft * h
    return pd.DataFrame({"altitudeMsl_ft": h,
                         "totalAngleOfAttack_deg": mean + swing * np.cos(2 * np.pi * h / 5e3),
                         "dynamicPressure_lbf_ft2": 1e3 * np.exp(-((h - 6e4) / 3e4) ** 2)})


def test_sensitivity_row_reads_the_envelope_at_80000_ft():
    # the swing grows by 1 deg per 100 000 ft, so only the envelope read at 80 000 ft is
    # 5 +- 3.8 deg; the largest angle is at the top, 5 + 3 + 2.5 deg
    row = reentry.sensitivity_row("model1", "baseline",
                                  lambda: _history(growth_per_ft=1e-5))
    assert row["status"] == "ok" and row["variant"] == "baseline"
    assert row["envelope_max_deg_80kft"] == pytest.approx(8.8, abs=1e-3)
    assert row["envelope_min_deg_80kft"] == pytest.approx(1.2, abs=1e-3)
    assert row["max_total_alpha_deg"] == pytest.approx(10.5, abs=1e-6)


@pytest.mark.parametrize("exc", [SimulationError("density below zero"),
                                 ValueError("total angle 31 deg above the aerodynamic table")])
def test_an_engine_stop_gives_a_row_of_nan_with_its_reason(exc):
    def fly():
        raise exc

    row = reentry.sensitivity_row("model2", "swap", fly)
    assert math.isnan(row["envelope_max_deg_80kft"]) and math.isnan(row["max_total_alpha_deg"])
    assert row["status"] == f"stopped: {exc}"[:120] and row["model"] == "model2"


def test_any_other_error_is_raised():
    def fly():
        raise ValueError("a bad input")

    with pytest.raises(ValueError, match="a bad input"):
        reentry.sensitivity_row("model1", "x", fly)


def test_run_results_pick_the_names_in_order_and_read_the_80000_ft_envelope():
    s = {"envelope_max_deg_at": 1.5, "envelope_min_deg_at": 0.5, "max_total_alpha_deg": 15.0,
         "final_altitude_ft": 10.0, "neck_width_deg": 0.2}
    out = reentry.run_results(s, ("final_altitude_ft", "envelope_max_deg_80kft",
                                  "envelope_min_deg_80kft"))
    assert list(out.items()) == [("final_altitude_ft", 10.0), ("envelope_max_deg_80kft", 1.5),
                                 ("envelope_min_deg_80kft", 0.5)]
    with pytest.raises(KeyError):
        reentry.run_results(s, ("max_q_lbf_ft2",))


def _tables():
    a = np.arange(0.0, 30.1, 2.5)
    theory = {m: {"alpha_deg": a, "CA": 1.0 + 0 * a, "CN": k * np.radians(a),
                  "xcp_over_diameter": 0.5 + 0 * a} for m, k in (("model1", 2.0), ("model2", 3.0))}
    lines = {m: {**t, "CN": 0.5 * t["CN"]} for m, t in theory.items()}
    return lines, theory


def test_fig10_rows_and_lines_are_the_tables_fed_to_the_engine():
    lines, theory = _tables()
    rows = motion_plots.aero_line_rows(lines, theory)
    assert len(rows) == 2 * 13
    m2 = rows[rows.model == "model2"]
    np.testing.assert_allclose(m2.CN, 0.5 * m2.CN_theory)
    fig = motion_plots.draw_aero_lines(lines, theory, {"model1": "M1", "model2": "M2"},
                                       styles={"model1": "-", "model2": "--"}, note="n",
                                       title="Fig. 10")
    cn_axes = fig.axes[1]
    assert [line.get_label() for line in cn_axes.get_lines()] == [
        "M1: fed to the engine", "M1: theory as is", "M2: fed to the engine",
        "M2: theory as is"]
    np.testing.assert_allclose(cn_axes.get_lines()[3].get_ydata(), theory["model2"]["CN"])
    assert cn_axes.get_xlim() == (0.0, 30.0) and not fig.axes[3].axison
    plt.close(fig)


def test_fig9_projects_the_vectors_on_the_pitch_plane():
    s = 1 / math.sqrt(2)
    cone = {"up": np.array([0.0, 0.0, 1.0]), "velocity": np.array([s, 0.0, -s]),
            "body_axis": np.array([1.0, 0.0, 0.0]), "momentum": np.array([s, 0.0, -s]),
            "cone_half_angle_deg": 0.0}
    fig, data = motion_plots.draw_precession_cone(cone, title="t", suptitle="s")
    tips = data.set_index("item")
    # velocity 45 deg below the horizontal, in the direction of flight
    assert tips.loc["velocity", "horizontal"] == pytest.approx(s)
    assert tips.loc["velocity", "vertical"] == pytest.approx(-s)
    assert tips.loc["body axis", "horizontal"] == pytest.approx(1.0)
    # a cone of zero half angle is the momentum's tip, every tenth of 181 points kept
    ring = data[data.item == "cone"]
    assert len(ring) == 19
    np.testing.assert_allclose(ring.horizontal, s, atol=1e-12)
    np.testing.assert_allclose(ring.vertical, -s, atol=1e-12)
    plt.close(fig)


def test_fig11_axes_follow_the_given_q_range_and_floor():
    h = np.linspace(2.4e5, 1e4, 50)
    data = pd.DataFrame(
        [{"case": c, "quantity": q, "altitude_ft": x, "value": v}
         for c in ("damped", "undamped")
         for q, v in (("max_total_yaw_deg", 6.0), ("min_total_yaw_deg", 2.0))
         for x in h] + [{"case": "damped", "quantity": "dynamic_pressure_lbf_ft2",
                         "altitude_ft": x, "value": 5e3} for x in h])
    fig = motion_plots.draw_envelope_figure(
        data, {"damped": "-", "undamped": "--"}, {"damped": "Cmq = -1", "undamped": "Cmq = 0"},
        floor_ft=1e4, floor_text="10 000", boundary_deg=13.0, q_axis_max_lbf_ft2=12e3,
        title="Fig. 11")
    ax, top = fig.axes[0], fig.axes[1]
    assert top.get_xlim() == (0.0, 12e3)
    assert list(top.get_xticks()) == list(range(0, 12001, 2000))
    assert ax.get_ylim() == (0.0, 24e4) and ax.get_xlim() == (0.0, 20.0)
    floor = [line for line in ax.get_lines() if list(line.get_ydata()) == [1e4, 1e4]]
    assert len(floor) == 1 and floor[0].get_label() == "end of the runs, 10 000 ft"
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "max total yaw, Cmq = -1" in labels and "dynamic pressure (Cmq of Table I)" in labels
    # the plotted data are the given rows: the damped maximum at 6 deg and q at 5e3 on the top
    # axis, both against the given altitudes
    (maximum,) = [line for line in ax.get_lines() if line.get_label() == "max total yaw, Cmq = -1"]
    np.testing.assert_array_equal(maximum.get_xdata(), 6.0)
    np.testing.assert_array_equal(maximum.get_ydata(), h)
    (q,) = [line for line in top.get_lines()
            if line.get_label() == "dynamic pressure (Cmq of Table I)"]
    np.testing.assert_array_equal(q.get_xdata(), 5e3)
    np.testing.assert_array_equal(q.get_ydata(), h)
    plt.close(fig)
