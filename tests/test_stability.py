"""Tests of trailblazer.aero.stability on tables with known answers and on the exact theory."""

import numpy as np
import pytest

from trailblazer.aero.newtonian import PressureLaw, body_alone
from trailblazer.aero.stability import (
    center_of_pressure_over_diameter,
    cn_max,
    effect_onset_alpha_deg,
    local_maxima_deg,
    order_by_magnitude,
    search_first_exceedance_deg,
    search_maximum,
    search_trims,
    slope_per_rad,
    trim_points,
)
from trailblazer.note import bodies


def test_slope_of_a_sine_table():
    alpha = np.linspace(0, 10, 101)
    values = 3.0 * np.sin(np.radians(alpha))
    assert slope_per_rad(alpha, values) == pytest.approx(3.0, rel=1e-5)
    assert slope_per_rad(alpha, values, at_deg=60.0 / 10) == pytest.approx(
        3.0 * np.cos(np.radians(6.0)), rel=1e-5)


def test_slope_exact_for_parabola():
    alpha = np.array([0.0, 1.0, 3.0, 6.0])
    x = np.radians(alpha)
    assert slope_per_rad(alpha, 2 + 5 * x - 7 * x * x) == pytest.approx(5.0, rel=1e-12)


def test_cn_max_of_a_parabola_between_grid_points():
    alpha = np.arange(0, 181, 5.0)
    cn = 2.0 - 1e-3 * (alpha - 77.3) ** 2
    a, v = cn_max(alpha, cn)
    assert a == pytest.approx(77.3, abs=1e-9)
    assert v == pytest.approx(2.0, abs=1e-12)


def test_trim_points_of_a_sine():
    """Cm = -sin(2 alpha): zeros at 0 (stable), 90 (unstable), 180 (stable)."""
    alpha = np.linspace(0, 180, 37)
    cm = -np.sin(np.radians(2 * alpha))
    trims = trim_points(alpha, cm, atol=1e-12)
    assert [round(t.alpha_deg, 6) for t in trims] == [0.0, 90.0, 180.0]
    assert [t.stable for t in trims] == [True, False, True]
    # one-sided 3-point slope on a 5-deg grid: O(h^2) error, about 1 %
    assert trims[0].cm_slope_per_rad == pytest.approx(-2.0, rel=2e-2)


def test_trim_crossing_interpolated_and_neutral_range():
    alpha = np.arange(0, 181, 1.0)
    cm = np.where(alpha < 170, -0.01 * (alpha - 42.5), 0.0)
    cm[alpha >= 170] = 0.0
    trims = trim_points(alpha, cm)
    assert trims[0].alpha_deg == pytest.approx(42.5, abs=1e-12)
    assert trims[0].stable
    assert trims[-1].neutral and trims[-1].alpha_deg == 170 and trims[-1].alpha_end_deg == 180


def test_center_of_pressure_of_a_point_force():
    """A normal force at x_cp = 1.1 d about x_m = 0.662 d gives back 1.1 d."""
    alpha = np.linspace(1, 30, 30)
    cn = np.sin(np.radians(alpha))
    cm = -(1.1 - 0.662) * cn
    assert np.allclose(center_of_pressure_over_diameter(alpha, cn, cm, 0.662), 1.1)


def test_sharp_cone_theory_cp_and_stability():
    """Exact impact-theory sharp cone: x_cp = (2/3) L / cos^2(theta) (classic result)."""
    theta = np.radians(9.0)
    length = 1.0 / np.tan(theta)  # base radius 1
    alpha = np.array([0.0, 0.01, 0.02])
    law = PressureLaw(2.0, 2.0, 2.0)
    r = body_alone(alpha, half_angle_deg=9.0, nose_radius=0.0, base_radius=1.0,
                   moment_center_x=0.5 * length, law=law)
    cn_a = slope_per_rad(alpha, r.CN)
    cm_a = slope_per_rad(alpha, r.Cm)
    xcp_d = 0.5 * length / 2.0 - cm_a / cn_a
    assert xcp_d * 2.0 == pytest.approx(2 / 3 * length / np.cos(theta) ** 2, rel=1e-6)
    # sharp cone CN slope at 0: 2 cos^2(theta) per radian (impact theory)
    assert cn_a == pytest.approx(2.0 * np.cos(theta) ** 2, rel=1e-6)


def test_body_alone_theory_trims():
    """Theory: stable trim at 0 only, neutral (Cm = 0) once only the base is wetted."""
    alpha = np.linspace(0, 180, 361)
    law = PressureLaw.note(6.8, 1.4)
    for bluntness, xm_d in ((0.660, 0.662), (0.324, 1.252)):
        r = body_alone(alpha, half_angle_deg=9.0, nose_radius=bluntness, base_radius=1.0,
                       moment_center_x=2 * xm_d, law=law)
        trims = trim_points(alpha, r.Cm)
        assert trims[0].alpha_deg == 0.0 and trims[0].stable
        assert trims[-1].neutral
        # Closed form: for alpha >= 180 - 9 = 171 deg the cone is shadowed and only the base
        # (force through the axis) is wetted, so Cm is exactly 0 there and nonzero at 170.5.
        # trim_points returns the first grid point of the zero run; 171 is on this 0.5-deg
        # grid, so the answer is exact (in general it is within one grid step above the start).
        assert trims[-1].alpha_deg == pytest.approx(171.0, abs=1e-12)
        assert trims[-1].alpha_end_deg == 180.0


@pytest.mark.parametrize("bad", [[0.0, 1.0], [0.0, 2.0, 1.0], [0.0, np.nan, 2.0]])
def test_bad_tables_raise(bad):
    with pytest.raises(ValueError):
        cn_max(bad, np.zeros(len(bad)))


def test_effect_onset_interpolates_first_exceedance():
    alpha = np.arange(0, 91, 10.0)
    ref = np.zeros_like(alpha)
    other = np.where(alpha > 30, 0.01 * (alpha - 30), 0.0)
    # |other - ref| = 0.05 at alpha = 35 exactly (linear between 30 and 40)
    assert effect_onset_alpha_deg(alpha, ref, other, 0.05) == pytest.approx(35.0)
    assert np.isnan(effect_onset_alpha_deg(alpha, ref, ref, 0.05))


def test_order_by_magnitude():
    assert order_by_magnitude({"nozzle": -1.2, "body": -1.8, "nozzle_antenna": -1.5}) == (
        "body>nozzle_antenna>nozzle")


def test_local_maxima_finds_a_hump_only():
    alpha = np.linspace(0, 180, 181)
    smooth = -np.sin(np.radians(alpha))  # minimum at 90 deg, no hump
    assert local_maxima_deg(alpha, smooth, 60, 90) == []
    hump = smooth + 0.2 * np.exp(-(((alpha - 75.0) / 4.0) ** 2))
    found = local_maxima_deg(alpha, hump, 60, 90)
    assert len(found) == 1 and abs(found[0] - 75.0) < 2.0


def test_theory_has_no_pitch_up_between_60_and_90_deg():
    alpha = np.linspace(0, 180, 361)
    for bluntness, xm_d in ((0.660, 0.662), (0.324, 1.252)):
        r = body_alone(alpha, half_angle_deg=9.0, nose_radius=bluntness, base_radius=1.0,
                       moment_center_x=2 * xm_d, law=PressureLaw.note(6.8, 1.4))
        assert local_maxima_deg(alpha, r.Cm, 60, 90) == []


def test_order_by_magnitude_ties_within_rtol():
    values = {"body": -1.8204, "nozzle": -1.7593, "nozzle_antenna": -1.393}
    assert order_by_magnitude(values) == "body>nozzle>nozzle_antenna"
    assert order_by_magnitude(values, rtol=0.05) == "body=nozzle>nozzle_antenna"
    # inside a tie the input order is kept, whichever is larger
    swapped = {"body": -1.80, "nozzle": -1.85, "nozzle_antenna": -1.2}
    assert order_by_magnitude(swapped, rtol=0.05) == "body=nozzle>nozzle_antenna"
    with pytest.raises(ValueError, match="rtol"):
        order_by_magnitude(values, rtol=1.0)


def _vectorised(f):
    return lambda a: f(np.asarray(a, dtype=float))


def test_search_maximum_of_sin2_is_45_deg_off_grid():
    """A parabola peaking between scan points, and sin(2 alpha) peaking at 45 deg."""
    f = _vectorised(lambda a: 1.0 - 1e-3 * (a - 77.3456) ** 2)
    a, v = search_maximum(f, 40.0, 130.0, step_deg=2.0, xatol_deg=1e-5)
    assert a == pytest.approx(77.3456, abs=1e-4)
    assert v == pytest.approx(1.0, abs=1e-9)
    # closed form: d/da [sin(2a)] = 0 at a = 45 deg
    a, v = search_maximum(_vectorised(lambda a: np.sin(np.radians(2 * a))), 0, 90, 5.0, 1e-6)
    assert a == pytest.approx(45.0, abs=1e-4) and v == pytest.approx(1.0, abs=1e-10)


def test_search_maximum_independent_of_scan_step():
    f = _vectorised(lambda a: np.sin(np.radians(a)) ** 2 * np.cos(np.radians(a - 60)))
    results = [search_maximum(f, 30, 130, step, 1e-6)[0] for step in (0.5, 1.0, 2.0, 5.0)]
    assert max(results) - min(results) < 1e-4


def test_search_first_exceedance_on_a_ramp_and_a_jump():
    ramp = _vectorised(lambda a: np.where(a > 30, 0.01 * (a - 30), 0.0))
    assert search_first_exceedance_deg(ramp, 0.05, 0, 90, 1.0, 1e-8) == pytest.approx(35.0)
    step = _vectorised(lambda a: np.where(a >= 17.321, 0.1, 0.0))
    assert search_first_exceedance_deg(step, 0.02, 0, 90, 2.0, 1e-6) == pytest.approx(
        17.321, abs=1e-5)
    assert np.isnan(search_first_exceedance_deg(step, 0.5, 0, 90))
    assert search_first_exceedance_deg(step, -1.0, 0, 90) == 0.0


def test_search_first_exceedance_stops_at_the_first_exceedance():
    """The chunked scan evaluates nothing far beyond the crossing and finds the same root."""
    seen = []

    def ramp(a):
        a = np.atleast_1d(np.asarray(a, dtype=float))
        seen.extend(a.tolist())
        return np.where(a > 30, 0.01 * (a - 30), 0.0)

    assert search_first_exceedance_deg(ramp, 0.05, 0, 180, 1.0, 1e-8) == pytest.approx(35.0)
    assert max(seen) < 40.0          # a whole-interval scan would have evaluated 180 deg


def test_search_trims_of_minus_sin_2alpha():
    """Cm = -sin(2 alpha): stable at 0 and 180, unstable at 90, slope -2 per rad."""
    f = _vectorised(lambda a: -np.sin(np.radians(2 * a)))
    trims = search_trims(f, 0, 180, step_deg=7.0, atol=1e-12)
    assert [round(t.alpha_deg, 6) for t in trims] == [0.0, 90.0, 180.0]
    assert [t.stable for t in trims] == [True, False, True]
    assert trims[1].cm_slope_per_rad == pytest.approx(2.0, rel=1e-5)
    assert trims[0].cm_slope_per_rad == pytest.approx(-2.0, rel=1e-5)


def test_search_trims_neutral_ranges():
    """A neutral range is stable only when the moments on both sides restore towards it."""
    restoring = _vectorised(lambda a: np.where(a < 178.5, 0.01 * np.sin(np.radians(a)), 0.0))
    last = search_trims(restoring, 90, 180, 1.0)[-1]
    assert last.neutral and last.stable and last.alpha_end_deg == 180.0
    # the body-alone theory: Cm < 0 up to 180 - theta, then 0: neutral and not stable
    alpha = np.linspace(0, 180, 361)
    law = PressureLaw.note(6.8, 1.4)
    for bluntness, xm_d in ((0.660, 0.662), (0.324, 1.252)):
        def cm(a, bluntness=bluntness, xm_d=xm_d):
            return body_alone(a, half_angle_deg=9.0, nose_radius=bluntness, base_radius=1.0,
                              moment_center_x=2 * xm_d, law=law).Cm
        trims = search_trims(cm, 0, 180, 1.0, atol=1e-9)
        table = trim_points(alpha, cm(alpha), atol=1e-9)
        assert trims[0].alpha_deg == 0.0 and trims[0].stable
        assert trims[-1].neutral and not trims[-1].stable
        assert trims[-1].alpha_deg == pytest.approx(table[-1].alpha_deg, abs=1.0)
        assert [t.stable for t in trims] == [t.stable for t in table]


@pytest.mark.parametrize("kwargs", [dict(lo_deg=-1.0, hi_deg=90.0),
                                    dict(lo_deg=0.0, hi_deg=181.0),
                                    dict(lo_deg=50.0, hi_deg=50.0),
                                    dict(lo_deg=0.0, hi_deg=90.0, step_deg=0.0)])
def test_search_bad_intervals_raise(kwargs):
    with pytest.raises(ValueError):
        search_maximum(_vectorised(np.sin), **kwargs)


def test_search_maximum_on_panel_body_matches_exact_theory():
    """On the convex body alone the panel maximum of CN is the exact one within faceting error."""
    from trailblazer.aero import panel
    from trailblazer.aero.newtonian import sphere_cone_coefficients

    law = PressureLaw.note(6.8, 1.4)
    b = bodies.body("model1")
    xm = bodies.moment_center_x("model1")
    faces = panel.face_geometry(bodies.configuration_mesh("model1", "body", 48, 24))

    def cn_panel(a):
        return panel.coefficients(faces, a, law.nose, xm, b.base_area, b.base_diameter)["CN"]

    def cn_exact(a):
        return sphere_cone_coefficients(b, a, law=law, moment_center_x=xm).CN

    a_panel, v_panel = search_maximum(cn_panel, 30, 130, 2.0, 1e-3)
    a_exact, v_exact = search_maximum(cn_exact, 30, 130, 2.0, 1e-4)
    assert a_panel == pytest.approx(a_exact, abs=0.1)
    assert v_panel == pytest.approx(v_exact, rel=2e-3)
    # and the exact search agrees with the parabola refinement of a fine exact table
    alpha = np.linspace(60, 95, 351)
    assert a_exact == pytest.approx(cn_max(alpha, cn_exact(alpha))[0], abs=1e-3)


def test_local_maxima_requires_lo_below_hi():
    alpha = np.linspace(0, 180, 37)
    with pytest.raises(ValueError, match="hi_deg must be > lo_deg"):
        local_maxima_deg(alpha, np.sin(np.radians(alpha)), lo_deg=5, hi_deg=1)
    # sin has its only maximum at 90 deg (closed form).
    assert local_maxima_deg(alpha, np.sin(np.radians(alpha)), 1, 179) == [90.0]


def test_order_by_magnitude_requires_a_value():
    with pytest.raises(ValueError, match="values must hold at least one"):
        order_by_magnitude({})
    with pytest.raises(ValueError, match="values\\['body'\\] must be finite"):
        order_by_magnitude({"body": float("nan")})
    assert order_by_magnitude({"body": -1.0}) == "body"
