"""The study's batched runs against the adaptive engine (independent formulation)."""

from dataclasses import replace

import numpy as np
import pytest

from trailblazer.motion.envelope import envelope_at, yaw_envelope
from trailblazer.motion.integrate import IntegratorSettings, simulate
from trailblazer.motion.outputs import time_history
from trailblazer.note.flight import flight_conditions
from trailblazer.note.study import trajectories
from trailblazer.note.study.batch import case_from_simulation, run_batch
from trailblazer.note.study.register import primary_point

FLOOR_FT = 78000.0


@pytest.fixture(scope="module")
def pair():
    """Engine (DOP853, rtol 1e-9, body axes) and batch (RK4, 4 ms, non-rolling axes) runs of
    the primary reading, model 1 damped and undamped, to 78 000 ft."""
    point = primary_point()
    engine, cases = {}, []
    for damped in (True, False):
        sim = trajectories.simulation(point, "model1", damped, floor_ft=FLOOR_FT)
        sim = replace(sim, output_step_s=0.004, integrator=IntegratorSettings(
            rtol=1e-9, atol_position_m=1e-3, atol_velocity_m_s=1e-6, atol_attitude=1e-10,
            atol_rate_rad_s=1e-9))
        engine[damped] = time_history(simulate(sim))
        cases.append(case_from_simulation(sim))
    records = run_batch(cases, floor_ft=FLOOR_FT, thresholds_deg=(10.0,))
    return engine, dict(zip((True, False), records, strict=True))


@pytest.mark.parametrize("damped", [True, False])
def test_envelope_at_80kft_matches_the_engine(pair, damped):
    """Tolerance 0.01 deg: a twentieth of the note's 0.2-deg tolerance on the damped value."""
    engine, batch = pair
    h = engine[damped]
    ours = np.array(envelope_at(batch[damped].envelope(), 80000.0))
    ref = np.array(envelope_at(yaw_envelope(h["altitudeMsl_ft"].to_numpy(),
                                            h["totalAngleOfAttack_deg"].to_numpy()), 80000.0))
    np.testing.assert_allclose(ours, ref, atol=0.01)


def test_speed_dynamic_pressure_and_largest_angle_match_the_engine(pair):
    engine, batch = pair
    h, rec = engine[True], batch[True]
    fc = flight_conditions(h)
    c = rec.coarse
    # at the same instants the two integrations agree to 1e-6 ...
    for t in (2.0, 5.0, 7.0, 9.0):
        i, j = np.argmin(abs(fc["time_s"] - t)), np.argmin(abs(c["time_s"] - t))
        assert c["speed_ft_s"][j] == pytest.approx(fc["speed_ft_s"][i], rel=1e-6)
        assert c["altitude_ft"][j] == pytest.approx(fc["altitude_ft"][i], rel=1e-6)
    # ... and the 0.1-s coarse history interpolated at 100 000 ft is within 5 ft/s, 1 % of
    # the 3 % tolerance of the note's 15 900 ft/s (claim C22)
    ref = np.interp(1e5, fc["altitude_ft"][::-1], fc["speed_ft_s"][::-1])
    assert np.interp(1e5, c["altitude_ft"][::-1], c["speed_ft_s"][::-1]) == pytest.approx(
        ref, abs=5.0)
    assert c["dynamic_pressure_lbf_ft2"].max() == pytest.approx(
        h["dynamicPressure_lbf_ft2"].max(), rel=2e-3)    # 0.1 s coarse sampling of the peak
    assert rec.max_total_alpha_deg == pytest.approx(h["totalAngleOfAttack_deg"].max(),
                                                    abs=1e-6)
    assert rec.status == "ground" and rec.final_altitude_ft == pytest.approx(FLOOR_FT)


def test_exposure_altitude_is_the_last_sample_above_the_angle(pair):
    engine, batch = pair
    h = engine[True]
    above = h["altitudeMsl_ft"].to_numpy()[h["totalAngleOfAttack_deg"].to_numpy() > 10.0]
    assert batch[True].exposure_altitude_ft[10.0] == pytest.approx(above.min(), abs=100.0)


def test_batch_rejects_other_planets_and_aero():
    from trailblazer.motion.planet import WGS84_J2

    sim = trajectories.simulation(primary_point(), "model1", True)
    with pytest.raises(ValueError, match="spherical, non-rotating"):
        case_from_simulation(replace(sim, planet=WGS84_J2))
    with pytest.raises(ValueError, match="step_s"):
        run_batch([case_from_simulation(sim)], step_s=1.0)


def test_a_non_finite_run_ends_alone_and_leaves_its_neighbours_unchanged():
    """A NaN in one state ends that run as 'non-finite'; the other runs of the batch give
    exactly (bit for bit) what they give alone: each trajectory follows its own arithmetic."""
    point = primary_point()
    good = trajectories.batch_case(point, "model1", True)
    y0 = good.y0.copy()
    y0[4] = np.nan
    bad = replace(good, y0=y0)
    together = run_batch([bad, good], duration_s=2.0, thresholds_deg=(10.0,))
    alone = run_batch([good], duration_s=2.0, thresholds_deg=(10.0,))[0]
    assert together[0].status == "non-finite"
    assert together[1].status == alone.status == "time limit"
    for key, values in alone.coarse.items():
        assert together[1].coarse[key].tobytes() == values.tobytes(), key
    assert together[1].max_deg.tobytes() == alone.max_deg.tobytes()


def _mixed_batch():
    """Both atmospheres, both models, runs that reach the time limit, land (through the slow
    step), leave the table, start non-finite or overflow in the first step."""
    point = primary_point()
    a = trajectories.batch_case(point, "model1", True)
    b = trajectories.batch_case({**point, "atmosphere": "us1976"}, "model2", True)
    c = trajectories.batch_case(point, "model1", False)

    def moved(case, dh_ft=0.0, **values):
        y0 = case.y0.copy()
        y0[:3] *= 1.0 + dh_ft * 0.3048 / np.linalg.norm(y0[:3])
        for name, value in values.items():
            y0[int(name[1:])] = value
        return replace(case, y0=y0)

    return [a, b, c, moved(a, 0.0, i11=3.0), moved(a, 0.0, i4=np.nan),
            moved(b, 0.0, i3=1e200), moved(a, -48500.0), moved(b, -49000.0),
            moved(b, 0.0, i11=1.0, i12=1.0), moved(c, 0.0, i11=10.0, i12=10.0)]


def test_mixed_batch_ends_each_run_by_its_own_cause_and_envelopes_grow(monkeypatch):
    """A mixed batch: each run ends by its own cause (time limit, non-finite start or
    overflow, landing through the slow step, leaving the table), and envelope lists that
    must grow (capacity 2) hold the same points as roomy ones."""
    import trailblazer.motion.batch as batch

    cases = _mixed_batch()
    kwargs = {"duration_s": 2.0, "floor_ft": 2.0e5, "slow_below_ft": 2.01e5,
              "thresholds_deg": (3.0, 10.0), "coarse_step_s": 0.05}
    roomy = batch.run_batch(cases, **kwargs)
    monkeypatch.setattr(batch, "_EXTREMA_CAPACITY", 2)
    grown = batch.run_batch(cases, **kwargs)
    assert [r.status for r in roomy] == ["time limit"] * 4 + ["non-finite"] * 2 + [
        "ground"] * 2 + ["left table"] * 2
    assert max(r.max_deg.size for r in grown) > 2 and max(r.min_deg.size for r in grown) > 2
    for x, y in zip(roomy, grown, strict=True):
        assert x.status == y.status
        for name in ("max_altitude_ft", "max_deg", "min_altitude_ft", "min_deg"):
            np.testing.assert_allclose(getattr(x, name), getattr(y, name), rtol=1e-12)
