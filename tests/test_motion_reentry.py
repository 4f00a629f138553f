"""The note's motion study: Table I consistency, fast-vs-full envelope, flight conditions."""

import numpy as np
import pytest

from trailblazer.motion.envelope import envelope_at, yaw_envelope
from trailblazer.motion.integrate import simulate
from trailblazer.motion.outputs import time_history
from trailblazer.note import reentry
from trailblazer.note.conditions import cn_slope_factor
from trailblazer.note.flight import flight_conditions


def test_table1_decode_gives_15_deg_and_the_same_cone_for_both_bodies():
    """Independent check of the decode: tan(alpha) = 5435/20285 -> 15.00 deg; the yawing
    velocities -1.90 and -0.645 rad/s put the angular momentum 4.99 deg off the axis of
    either body (tan theta = I_t r / (I_x p)), a common design value of ~5 deg."""
    m1, m2 = reentry.table1_inputs("model1"), reentry.table1_inputs("model2")
    assert m1.total_alpha_deg == pytest.approx(15.0, abs=0.01)
    assert m1.speed_ft_s == pytest.approx(21000.0, rel=1e-4)
    assert m1.cone_half_angle_deg == pytest.approx(m2.cone_half_angle_deg, abs=0.01)
    assert m1.cone_half_angle_deg == pytest.approx(5.0, abs=0.02)


@pytest.fixture(scope="module")
def model1_runs():
    inputs = reentry.table1_inputs("model1")
    theory = reentry.theory_aero_table("model1")
    aero = reentry.motion_aero(inputs, reentry.line_aero_table(
        theory, cn_slope_factor("model1")), theory["base_diameter_ft"])
    out = {}
    for label, rtol in (("full", 1e-8), ("fast", 1e-6)):
        sim = reentry.reentry_simulation(inputs, aero, altitude_floor_ft=78000.0, rtol=rtol)
        out[label] = time_history(simulate(sim))
    return out


def test_fast_envelope_within_two_percent_of_full(model1_runs):
    values = {}
    for label, history in model1_runs.items():
        env = yaw_envelope(history["altitudeMsl_ft"], history["totalAngleOfAttack_deg"])
        values[label] = np.array(envelope_at(env, 80000.0))
    np.testing.assert_allclose(values["fast"], values["full"], rtol=0.02)


def test_speed_and_mach_at_100kft_match_the_note(model1_runs):
    """p. 5: model 1 at 100 000 ft flies at about 15 900 ft/s, M = 16.0 (2 % tolerance)."""
    fc = flight_conditions(model1_runs["full"])
    h = fc["altitude_ft"][::-1]
    assert np.interp(1e5, h, fc["speed_ft_s"][::-1]) == pytest.approx(15900.0, rel=0.02)
    assert np.interp(1e5, h, fc["mach"][::-1]) == pytest.approx(16.0, rel=0.02)


def test_precession_cone_of_initial_state():
    inputs = reentry.table1_inputs("model1")
    theory = {"alpha_deg": np.array([0.0, 30.0]), "CA": np.array([0.42, 0.5]),
              "CN": np.array([0.0, 0.5]), "xcp_over_diameter": np.array([0.8, 0.9])}
    sim = reentry.reentry_simulation(inputs, reentry.motion_aero(inputs, theory, 1.625))
    cone = reentry.precession_cone(sim)
    assert cone["total_alpha_deg"] == pytest.approx(15.0, abs=0.01)
    assert cone["flight_path_from_vertical_deg"] == pytest.approx(np.degrees(0.461), abs=1e-6)
    # Torque-free closed form from the Table I tokens: tan(theta) = I_t |r| / (I_x |p|).
    closed_form = np.degrees(np.arctan2(0.863 * 1.90, 0.215 * 87.4))
    assert cone["cone_half_angle_deg"] == pytest.approx(closed_form, abs=1e-6)
    assert cone["alpha_max_deg"] == pytest.approx(15.0, abs=0.01)


def test_with_initial_state_keeps_speed_and_sets_total_angle():
    import math

    from trailblazer.note.reentry import table1_inputs, with_initial_state

    base = table1_inputs("model1")
    changed = with_initial_state(base, total_alpha_deg=10.0, roll_rate_rad_s=-50.0)
    assert changed.speed_ft_s == pytest.approx(base.speed_ft_s, rel=1e-12)
    assert math.degrees(math.atan2(changed.pitch_plane_velocity_ft_s,
                                   changed.longitudinal_velocity_ft_s)) == pytest.approx(10.0)
    assert changed.roll_rate_rad_s == -50.0 and changed.cmq_per_rad == base.cmq_per_rad
    with pytest.raises(ValueError, match="total_alpha_deg"):
        with_initial_state(base, total_alpha_deg=45.0)


def _synthetic_envelope(width_of_altitude):
    """Envelope points every 1000 ft from 240 000 ft down with a given width, centre 5 deg."""
    h = np.arange(240000.0, 0.0, -1000.0)
    w = width_of_altitude(h)
    return {"max_altitude_ft": h, "max_deg": 5.0 + w / 2, "min_altitude_ft": h - 500.0,
            "min_deg": 5.0 - w / 2}


def test_neck_is_the_width_minimum_that_reopens():
    """A parabolic width with its vertex at 84 000 ft: the neck is found within a grid step."""
    from trailblazer.note.flight import envelope_neck

    env = _synthetic_envelope(lambda h: 1.0 + ((h - 84000.0) / 40000.0) ** 2)
    neck = envelope_neck(env)
    assert neck["neck_altitude_ft"] == pytest.approx(84000.0, abs=500.0)
    assert neck["neck_width_deg"] == pytest.approx(1.0, abs=1e-3)
    # the width keeps shrinking to the end of the run: no neck
    assert envelope_neck(_synthetic_envelope(lambda h: h / 1e5))["neck_altitude_ft"] is None


def test_neck_needs_a_visible_reopening():
    """Width 0.2 deg at the neck: a reopening of 0.03 deg (< NECK_REOPENING_DEG) is not a
    neck, 0.1 deg is; width 2 deg: 0.1 deg (< 10 % of the width) is not, 0.5 deg is."""
    from trailblazer.note.flight import (
        NECK_REOPENING_DEG,
        NECK_REOPENING_FRACTION,
        envelope_neck,
    )

    def bump(base, depth):
        return lambda h: base + depth * np.minimum(1.0, np.abs(h - 70000.0) / 20000.0) + h / 1e7

    assert 0.03 < NECK_REOPENING_DEG < 0.1 and 0.1 < NECK_REOPENING_FRACTION * 2.0 < 0.5
    for base, shallow, deep in ((0.2, 0.03, 0.1), (2.0, 0.1, 0.5)):
        assert envelope_neck(_synthetic_envelope(bump(base, shallow)))["neck_altitude_ft"] is None
        neck = envelope_neck(_synthetic_envelope(bump(base, deep)))
        assert neck["neck_altitude_ft"] == pytest.approx(70000.0, abs=500.0)


def test_reynolds_from_state_equals_the_layered_ardc_numbers():
    """The study's Re/ft (tabulated state + Sutherland) against flight.reynolds_per_ft."""
    from trailblazer.atmosphere.tabulated import ARDC1959
    from trailblazer.note.flight import reynolds_per_ft, reynolds_per_ft_from_state
    from trailblazer.units import FT

    atmosphere = ARDC1959()
    for altitude_ft in (20000.0, 64000.0, 130000.0):
        s = atmosphere(altitude_ft * FT)
        ours = reynolds_per_ft_from_state(s.density_kg_m3, s.temperature_K, 10000.0)
        assert ours == pytest.approx(float(reynolds_per_ft(altitude_ft, 10000.0)), rel=1e-4)


def _turning_history(omega=0.02, p_deg_s=-5000.0, moment=3.0):
    """Velocity turning in a plane at omega rad/s, constant spin, constant transverse moment."""
    import pandas as pd

    t = np.linspace(0.0, 10.0, 2001)
    speed = 1000.0
    return pd.DataFrame({
        "time": t, "altitudeMsl_ft": 5e4 - speed * t,
        "eiVelocity_ft_s_X": speed * np.cos(omega * t),
        "eiVelocity_ft_s_Y": speed * np.sin(omega * t), "eiVelocity_ft_s_Z": 0.0 * t,
        "bodyAngularRateWrtEi_deg_s_Roll": np.full(t.size, p_deg_s),
        "aero_bodyMoment_ftlbf_M": np.full(t.size, 0.6 * moment),
        "aero_bodyMoment_ftlbf_N": np.full(t.size, 0.8 * moment),
        "totalAngleOfAttack_deg": 1.0 + 0.1 * np.sin(3.0 * t) * np.exp(-t),
        "dynamicPressure_lbf_ft2": 100.0 + t})


def test_gyroscopic_balance_is_ix_p_omega():
    """A velocity turning at 0.02 rad/s under a spin of 5000 deg/s needs I_x p Omega =
    2 x 87.27 x 0.02 = 3.49 ft lbf; the transverse moment is sqrt(M^2 + N^2)."""
    out = reentry.gyroscopic_balance(_turning_history(), 2.0)
    expected = 2.0 * np.radians(5000.0) * 0.02
    np.testing.assert_allclose(out["spin_turning_moment_ftlbf"], expected, rtol=1e-6)
    np.testing.assert_allclose(out["aero_moment_ftlbf"], 3.0, rtol=1e-12)
    with pytest.raises(ValueError, match="roll_inertia"):
        reentry.gyroscopic_balance(_turning_history(), 0.0)


def test_envelope_figure_rows_hold_envelope_tail_and_q():
    """The Fig. 11 rows: envelope points of yaw_envelope, q thinned to about max_points, and
    the monotonic tail after the last extremum ending at the run's last sample."""
    h = _turning_history()
    rows = reentry.envelope_figure_rows({"damped": h}, "damped", max_points=100)
    by = {}
    for r in rows:
        by.setdefault(r["quantity"], []).append(r)
    env = yaw_envelope(h["altitudeMsl_ft"], h["totalAngleOfAttack_deg"])
    assert [r["value"] for r in by["max_total_yaw_deg"]] == list(env["max_deg"])
    assert len(by["dynamic_pressure_lbf_ft2"]) == pytest.approx(100, abs=1)
    tail = by["total_yaw_no_oscillation_deg"]
    assert tail[-1]["altitude_ft"] == h["altitudeMsl_ft"].iloc[-1]
    # the tail starts at the earlier of the last max and min (refined within a sample, 5 ft)
    assert tail[0]["altitude_ft"] == pytest.approx(max(env["max_altitude_ft"].min(),
                                                       env["min_altitude_ft"].min()), abs=5.0)
    with pytest.raises(ValueError, match="q_case"):
        reentry.envelope_figure_rows({"damped": h}, "undamped")


def test_envelope_ends_of_a_decayed_oscillation_on_a_steady_yaw():
    """The synthetic run: a decaying 3 rad/s wobble on 1 deg, the velocity turning at
    0.02 rad/s under a moment equal to I_x p Omega: the tail's moment ratio is 1 (steady
    yaw of repose) and the tail holds the run's last sample."""
    h = _turning_history(moment=2.0 * np.radians(5000.0) * 0.02)
    ends = reentry.envelope_ends(h, 2.0, min_alpha_deg=0.5)
    assert ends["repose_ratio_min"] == pytest.approx(1.0, rel=1e-6)
    assert ends["repose_ratio_max"] == pytest.approx(1.0, rel=1e-6)
    assert ends["tail_start_altitude_ft"] == pytest.approx(
        max(ends["last_max_altitude_ft"], ends["last_min_altitude_ft"]), abs=5.0)
    assert ends["final_altitude_ft"] == h["altitudeMsl_ft"].iloc[-1]
    assert reentry.envelope_ends(h, 2.0, min_alpha_deg=5.0)["repose_ratio_min"] is None
