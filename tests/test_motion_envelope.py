"""Envelope extraction of a total-yaw history against closed forms of synthetic signals."""

import math

import numpy as np
import pytest

from trailblazer.motion.envelope import non_oscillating_tail, yaw_envelope


def _altitude(t):
    """A descending altitude, ft, strictly monotonic in time."""
    return 2.0e5 - 1.0e3 * t


def test_two_mode_epicycle_envelope_is_sum_and_difference_of_the_arms():
    """|K1 e^(i w1 t) + K2 e^(i w2 t)| swings between K1 + K2 and |K1 - K2| (epicyclic
    motion of a spinning body): every refined peak and trough hits those to 5e-5 deg (the
    parabola through three samples 0.1 rad of beat phase apart)."""
    k1, k2, w1, w2 = 3.0, 1.2, 25.0, 4.0
    t = np.arange(0.0, 20.0, 0.005)
    eta = np.abs(k1 * np.exp(1j * w1 * t) + k2 * np.exp(1j * w2 * t))
    env = yaw_envelope(_altitude(t), eta)
    beats = 20.0 * (w1 - w2) / (2.0 * math.pi)
    assert env["max_deg"].size == pytest.approx(beats, abs=1.0)
    np.testing.assert_allclose(env["max_deg"], k1 + k2, atol=5e-5)
    np.testing.assert_allclose(env["min_deg"], k1 - k2, atol=5e-5)


def test_envelope_ends_where_the_oscillation_no_longer_reverses_the_trend():
    """eta = 1 + s t + A e^(-l t) sin(w t): eta' = s + A e^(-l t) sqrt(w^2 + l^2) cos(...),
    so the samples stop turning once A e^(-l t) sqrt(w^2 + l^2) < s, at
    t* = ln(A sqrt(w^2 + l^2) / s) / l. The last turn comes at the last trough of eta'
    before t* (within a period), the tail starts at the earlier of the last maximum and
    minimum (half a period before that) and turns at most once after its start."""
    s, amp, lam, w = 0.05, 0.5, 0.3, 12.0
    t = np.arange(0.0, 40.0, 0.002)
    eta = 1.0 + s * t + amp * np.exp(-lam * t) * np.sin(w * t)
    t_star = math.log(amp * math.hypot(w, lam) / s) / lam
    tail = non_oscillating_tail(_altitude(t), eta)
    t_last = t[tail["start_index"]]
    assert t_star - 1.5 * 2.0 * math.pi / w <= t_last <= t_star
    d = np.diff(tail["total_alpha_deg"])
    assert np.count_nonzero(np.sign(d[1:]) != np.sign(d[:-1])) <= 1
    env = yaw_envelope(_altitude(t), eta)
    first_of_last = max(env["max_altitude_ft"].min(), env["min_altitude_ft"].min())
    assert first_of_last == pytest.approx(_altitude(t_last), abs=1e3 * 0.002)
    assert tail["altitude_ft"][-1] == _altitude(t[-1])


def test_tail_of_a_monotonic_signal_is_all_of_it():
    t = np.linspace(0.0, 1.0, 11)
    tail = non_oscillating_tail(_altitude(t), 2.0 - t)
    assert tail["start_index"] == 0
    np.testing.assert_array_equal(tail["total_alpha_deg"], 2.0 - t)


def test_tail_rejects_mismatched_input():
    with pytest.raises(ValueError, match="equal length"):
        non_oscillating_tail([1.0, 2.0, 3.0], [1.0, 2.0])


def test_dense_envelope_at_80kft_does_not_depend_on_the_output_step():
    """Model 1's reentry: the envelope at 80 000 ft from turning points located on the
    integrator's dense output agrees to 1e-4 deg at output steps of 1, 5 and 10 ms, and with
    the parabola-refined samples of the 1-ms history to 2e-3 deg."""
    import dataclasses
    from pathlib import Path

    from trailblazer.motion.envelope import dense_envelope, envelope_at
    from trailblazer.motion.integrate import simulate
    from trailblazer.motion.outputs import time_history
    from trailblazer.motion.scenario import load_scenario
    from trailblazer.units import FT

    scenario = Path(__file__).resolve().parent.parent / "scenarios" / "trailblazer_model1.toml"
    base = dataclasses.replace(load_scenario(scenario), altitude_floor_m=78000.0 * FT)
    values, sampled = {}, None
    for step in (0.001, 0.005, 0.01):
        result = simulate(dataclasses.replace(base, output_step_s=step), dense=True)
        values[step] = np.array(envelope_at(dense_envelope(result), 80000.0))
        if step == 0.001:
            h = time_history(result)
            sampled = np.array(envelope_at(yaw_envelope(
                h["altitudeMsl_ft"].to_numpy(), h["totalAngleOfAttack_deg"].to_numpy()),
                80000.0))
    for step in (0.005, 0.01):
        np.testing.assert_allclose(values[step], values[0.001], rtol=0, atol=1e-4)
    np.testing.assert_allclose(values[0.001], sampled, rtol=0, atol=2e-3)


def test_summary_of_a_run_that_ends_above_the_altitude_raises_or_gives_nan():
    """A run that stops at 200 000 ft has no envelope at 80 000 ft: ``summary`` raises, or
    with ``nan_outside`` gives NaN there and the same other numbers (largest angle, q)."""
    import math

    import numpy as np
    import pandas as pd
    import pytest

    from trailblazer.motion.envelope import summary

    t = np.linspace(0.0, 20.0, 4001)
    history = pd.DataFrame({"altitudeMsl_ft": 250000.0 - 2500.0 * t,
                            "totalAngleOfAttack_deg": 10.0 + 2.0 * np.sin(2 * np.pi * t),
                            "dynamicPressure_lbf_ft2": 10.0 * t})
    with pytest.raises(ValueError):
        summary(history)
    s = summary(history, nan_outside=True)
    assert math.isnan(s["envelope_max_deg_at"]) and math.isnan(s["envelope_min_deg_at"])
    assert s["max_total_alpha_deg"] == pytest.approx(12.0, abs=1e-6)
    assert s["max_q_lbf_ft2"] == 200.0 and s["max_q_altitude_ft"] == 200000.0
    inside = summary(history, at_altitude_ft=225000.0, nan_outside=True)
    assert inside == summary(history, at_altitude_ft=225000.0)
