"""Aerodynamic models of the motion engine against their defining formulas."""

import math

import numpy as np
import pytest

from trailblazer.atmosphere.tabulated import AmbientState
from trailblazer.motion.aero import AxisymmetricTableAero, RateDamping, total_angle_of_attack

AIR = AmbientState(220.0, 50.0, 1e-3, 300.0)


def _table(cmq=-3.0):
    return AxisymmetricTableAero(
        alpha_deg=(0.0, 10.0, 30.0), ca=(0.4, 0.45, 0.6), cn=(0.0, 0.3, 1.0),
        xcp_over_diameter=(0.9, 0.9, 1.0), xcg_over_diameter=0.662, diameter_m=0.5,
        reference_area_m2=0.2, reference_length_m=0.3, cmq_per_rad=cmq)


def test_table_force_and_restoring_moment_in_pitch_plane():
    aero = _table()
    speed, alpha = 3000.0, math.radians(10.0)
    v = (speed * math.cos(alpha), 0.0, speed * math.sin(alpha))
    force, moment = aero.forces_and_moments(v, (0.0, 0.0, 0.0), AIR)
    qs = 0.5 * AIR.density_kg_m3 * speed**2 * 0.2
    np.testing.assert_allclose(force, [-qs * 0.45, 0.0, -qs * 0.3], rtol=1e-12)
    # normal force 0.3 q S acting (0.9 - 0.662) d aft of the c.g.: nose-down (restoring)
    assert moment[1] == pytest.approx(-qs * 0.3 * (0.9 - 0.662) * 0.5, rel=1e-12)
    assert moment[0] == 0.0 and moment[2] == 0.0


def test_table_is_axisymmetric():
    aero = _table(cmq=0.0)
    speed, alpha, phi = 2500.0, math.radians(20.0), 0.7
    v_pitch = (speed * math.cos(alpha), 0.0, speed * math.sin(alpha))
    v_roll = (speed * math.cos(alpha), speed * math.sin(alpha) * math.sin(phi),
              speed * math.sin(alpha) * math.cos(phi))
    f0, m0 = aero.forces_and_moments(v_pitch, (0, 0, 0), AIR)
    f1, m1 = aero.forces_and_moments(v_roll, (0, 0, 0), AIR)
    assert np.linalg.norm(f1) == pytest.approx(np.linalg.norm(f0), rel=1e-12)
    assert np.linalg.norm(m1) == pytest.approx(np.linalg.norm(m0), rel=1e-12)
    assert f1[0] == pytest.approx(f0[0], rel=1e-12)
    assert total_angle_of_attack(v_roll) == pytest.approx(alpha, rel=1e-12)


def test_pitch_damping_formula():
    aero = _table(cmq=-3.0)
    speed = 2000.0
    _, moment = aero.forces_and_moments((speed, 0.0, 0.0), (5.0, 0.2, -0.1), AIR)
    qsl = 0.5 * AIR.density_kg_m3 * speed**2 * 0.2 * 0.3
    expected = qsl * -3.0 * 0.3 / (2 * speed)
    np.testing.assert_allclose(moment, [0.0, expected * 0.2, expected * -0.1], rtol=1e-12)


def test_table_rejects_angle_above_grid_and_bad_input():
    with pytest.raises(ValueError, match="above the aerodynamic table"):
        _table().coefficients(31.0)
    with pytest.raises(ValueError, match="cmq_per_rad"):
        _table(cmq=2.0)


def test_nesc_brick_damping():
    """brick_aero.dml: Cl = Clp p b / 2V etc.; moments q S (b Cl, c Cm, b Cn)."""
    aero = RateDamping(reference_area_m2=0.02, span_m=0.1, chord_m=0.2)
    v, w = np.array([30.0, 40.0, 0.0]), np.array([0.1, 0.2, 0.3])
    _, moment = aero.forces_and_moments(v, w, AIR)
    speed = 50.0
    q = 0.5 * AIR.density_kg_m3 * speed**2
    expected = [q * 0.02 * 0.1 * (-1 * 0.1 * 0.1 / (2 * speed)),
                q * 0.02 * 0.2 * (-1 * 0.2 * 0.2 / (2 * speed)),
                q * 0.02 * 0.1 * (-1 * 0.3 * 0.1 / (2 * speed))]
    np.testing.assert_allclose(moment, expected, rtol=1e-12)
