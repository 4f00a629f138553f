"""Sphere-cone geometry, afterbodies and the physical boundary angle against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from trailblazer.geometry import shapes as g
from trailblazer.note import bodies

BODIES = [pytest.param(bodies.MODEL1, id="model1"), pytest.param(bodies.MODEL2, id="model2")]


@pytest.mark.parametrize("b", BODIES)
def test_tangency_point_is_on_sphere_and_cone(b):
    # The tangency point lies on the nose sphere and the sphere's radius there is normal to
    # the cone generator (independent of the stored formulas).
    xc, rn = b.nose_center_x, b.nose_radius
    xt, rt = b.tangency_x, b.tangency_radius
    assert math.hypot(xt - xc, rt) == pytest.approx(rn, rel=1e-12)
    generator = np.array([math.cos(b.half_angle), math.sin(b.half_angle)])
    radius = np.array([xt - xc, rt])
    assert float(generator @ radius) == pytest.approx(0.0, abs=1e-12 * rn)


@pytest.mark.parametrize("b", BODIES)
def test_length_from_virtual_apex(b):
    # The cone through the tangency point meets the axis at the virtual apex x_a; a sharp
    # cone of base radius R from that apex has length R / tan(theta).
    x_apex = b.tangency_x - b.tangency_radius / math.tan(b.half_angle)
    assert b.length == pytest.approx(x_apex + b.base_radius / math.tan(b.half_angle), rel=1e-12)
    # distance from the nose centre to the cone line equals the nose radius
    assert (b.nose_center_x - x_apex) * math.sin(b.half_angle) == pytest.approx(
        b.nose_radius, rel=1e-12)


def test_length_over_diameter_values():
    # 1.3774 body diameters for bluntness 0.660 (READING-NOTES cross-check), 2.2833 for 0.324.
    assert bodies.MODEL1.length / bodies.MODEL1.base_diameter == pytest.approx(1.3774, abs=5e-5)
    assert bodies.MODEL2.length / bodies.MODEL2.base_diameter == pytest.approx(2.2833, abs=5e-5)
    assert bodies.MODEL1.nose_radius / bodies.MODEL1.base_radius == pytest.approx(0.660)
    assert bodies.MODEL2.nose_radius / bodies.MODEL2.base_radius == pytest.approx(0.324)


def test_sharp_cone_limit():
    b = g.SphereCone(9.0, 1e-9, 2.0)
    assert b.length == pytest.approx(1.0 / math.tan(math.radians(9.0)), rel=1e-8)
    assert b.volume == pytest.approx(math.pi * b.length / 3.0, rel=1e-8)


@pytest.mark.parametrize("b", BODIES)
def test_volume_and_area_against_quadrature(b):
    xt, length = b.tangency_x, b.length
    vol = sum(quad(lambda x: math.pi * b.radius_at(x) ** 2, a, c, limit=200)[0]
              for a, c in ((0.0, xt), (xt, length)))
    assert b.volume == pytest.approx(vol, rel=1e-9)
    # wetted area: sphere zone 2 pi r_n h (Archimedes) + cone lateral by quadrature + base
    cone = quad(lambda x: 2 * math.pi * b.radius_at(x) / math.cos(b.half_angle), xt, length)[0]
    assert b.surface_area == pytest.approx(
        2 * math.pi * b.nose_radius * xt + cone + math.pi * b.base_radius**2, rel=1e-9)


@pytest.mark.parametrize(
    "kwargs, text",
    [
        ({"bluntness": 0.0}, "bluntness"),
        ({"bluntness": 1.0}, "bluntness"),
        ({"bluntness": 1.5}, "1.5"),
        ({"bluntness": float("nan")}, "nan"),
        ({"half_angle_deg": 0.0}, "half_angle_deg"),
        ({"half_angle_deg": 95.0}, "95"),
        ({"base_diameter": -1.0}, "-1.0"),
        ({"base_diameter": 0.0}, "base_diameter"),
    ],
)
def test_invalid_geometry_raises(kwargs, text):
    args = {"half_angle_deg": 9.0, "bluntness": 0.5, "base_diameter": 1.0} | kwargs
    with pytest.raises(ValueError, match=text):
        g.SphereCone(**args)


def test_invalid_choices_raise():
    with pytest.raises(ValueError, match="model3"):
        bodies.body("model3")
    with pytest.raises(ValueError, match="0.5"):
        bodies.body("model1", "0.5")
    with pytest.raises(ValueError, match="antenna"):
        g.Configuration(bodies.MODEL1, None, bodies.ANTENNA)
    with pytest.raises(ValueError, match="inner radius"):
        g.Configuration(bodies.MODEL1, g.Nozzle(0.3, 0.9, 0.4), bodies.ANTENNA)


def test_scales_and_moment_centre():
    full_in = bodies.FULL_SCALE_BASE_DIAMETER_FT * 12.0
    assert bodies.body("model1", "0.117").base_diameter == pytest.approx(0.117 * full_in)
    assert bodies.body("model2", "0.102").base_diameter == pytest.approx(0.102 * full_in)
    # Table I: 0.662 and 1.252 body diameters, i.e. 48 % and 55 % of the lengths
    m1, m2 = bodies.MODEL1, bodies.MODEL2
    assert bodies.moment_center_x("model1") / m1.length == pytest.approx(0.4806, abs=5e-4)
    assert bodies.moment_center_x("model2") / m2.length == pytest.approx(0.5483, abs=5e-4)


def test_callout_readings():
    # Reading A (READING-NOTES): 2.692 in = model 1 length at 0.102 scale -> 1.954 in, 19.16 in.
    d_a = bodies.implied_full_scale_diameter_in(2.692, "model1", "0.102", "length")
    assert d_a * 0.102 == pytest.approx(1.954, abs=5e-4)
    # Reading B: two independent model 2 callouts agree within 0.4 %.
    d_b1 = bodies.implied_full_scale_diameter_in(5.221, "model2", "0.117", "length")
    d_b2 = bodies.implied_full_scale_diameter_in(1.986, "model2", "0.102", "base_diameter")
    assert d_b1 == pytest.approx(d_b2, rel=4e-3)
    assert bodies.FULL_SCALE_BASE_DIAMETER_FT * 12 == pytest.approx(0.5 * (d_b1 + d_b2), abs=0.05)


def test_physical_boundary_angle_and_inverse():
    cfg = bodies.configuration("model1", "nozzle_antenna")
    # circular by construction: the skirt length was solved for 19.8 deg taken as an angle of
    # attack (the register's primary reading), so the cone-surface measure adds the half angle
    assert cfg.physical_boundary_angle_deg("axis") == pytest.approx(19.8, abs=1e-9)
    assert cfg.physical_boundary_angle_deg() == pytest.approx(19.8 + 9.0, abs=1e-9)
    # independent geometry: angle of the line shoulder -> lip, plus the 9-deg cone direction
    big_r, length = cfg.body.base_radius, cfg.body.length
    x_lip = length + bodies.ANTENNA.length_over_base_diameter * cfg.body.base_diameter
    r_lip = bodies.ANTENNA.lip_radius_over_base_radius * big_r
    assert cfg.physical_boundary_angle_deg("axis") == pytest.approx(
        math.degrees(math.atan((big_r - r_lip) / (x_lip - length))), rel=1e-12)
    ell = g.skirt_length_for_boundary_angle(19.8, 9.0, 0.8)
    assert g.boundary_angle_deg(9.0, 0.8, ell) == pytest.approx(19.8, abs=1e-12)
    assert math.isnan(bodies.configuration("model1", "body").physical_boundary_angle_deg())


def test_boundary_angle_sensitivity_matches_finite_difference():
    rho, lam, h = 0.8, 0.524, 1e-6
    sens = g.boundary_angle_sensitivity(rho, lam)
    d_rho = (g.boundary_angle_deg(9, rho + h, lam) - g.boundary_angle_deg(9, rho - h, lam)) / 2 / h
    d_lam = (g.boundary_angle_deg(9, rho, lam + h) - g.boundary_angle_deg(9, rho, lam - h)) / 2 / h
    assert sens["d_angle_d_lip_radius_over_base_radius_deg"] == pytest.approx(d_rho, rel=1e-6)
    assert sens["d_angle_d_lip_length_over_base_diameter_deg"] == pytest.approx(d_lam, rel=1e-6)


def test_profile_ends_on_axis_and_matches_radius():
    x, r = bodies.MODEL1.profile(50)
    assert r[0] == 0.0 and r[-1] == 0.0 and x[-1] == pytest.approx(bodies.MODEL1.length)
    assert np.allclose(bodies.MODEL1.radius_at(x[:-1]), r[:-1], atol=1e-12)


@pytest.mark.parametrize("rho", [1.5, 1.0, 0.0, -0.2])
def test_boundary_angle_rejects_lip_radius_outside_base(rho):
    with pytest.raises(ValueError, match=r"lip_radius_over_base_radius must be in \(0, 1\)"):
        g.boundary_angle_deg(9.0, rho, 0.5)
    with pytest.raises(ValueError, match=r"lip_radius_over_base_radius must be in \(0, 1\)"):
        g.boundary_angle_sensitivity(rho, 0.5)


def test_boundary_angle_array_input_checked_elementwise():
    # Closed form theta + atan((1 - rho) / (2 lam)) for the good element; one bad element raises.
    assert g.boundary_angle_deg(9.0, np.array([0.5]), 0.5)[0] == pytest.approx(
        9.0 + math.degrees(math.atan(0.5)), abs=1e-12)
    with pytest.raises(ValueError, match="lip_radius_over_base_radius"):
        g.boundary_angle_deg(9.0, np.array([0.5, 1.5]), 0.5)
