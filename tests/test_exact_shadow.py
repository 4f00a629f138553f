"""Tests of the exact-shadow reference integrator (trailblazer.aero.exact_shadow).

It is the oracle of the afterbody panel results, so it is checked against things that do not
involve it: the exact body-alone theory (trailblazer.aero.newtonian, a different integration of
the same surface), a cylinder behind a disc integrated here by hand, the base-first axial
force added up from projected areas, and the straight-line shadow boundary of the lip.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from trailblazer.aero.exact_shadow import coefficients
from trailblazer.aero.newtonian import PressureLaw, sphere_cone_coefficients
from trailblazer.geometry.shapes import Segment
from trailblazer.note.bodies import body, configuration, moment_center_x

AIR = PressureLaw.note(6.8, 1.4)


@pytest.mark.parametrize("model", ["model1", "model2"])
def test_body_alone_equals_exact_theory(model):
    # Convex body: no ray meets the body, so the integral must equal the closed-form rings of
    # trailblazer.aero.newtonian (Gauss in arc length there, adaptive here).
    b = body(model)
    xm = moment_center_x(model)
    alpha = np.array([0.0, 5.0, 9.0, 20.0, 45.0, 76.7, 90.0, 120.0, 150.0, 171.0, 180.0])
    exact = sphere_cone_coefficients(b, alpha, law=AIR, moment_center_x=xm)
    r = coefficients(configuration(model, "body"), alpha, AIR.nose, xm, b.base_area,
                     b.base_diameter, n_phi=64, tol=1e-7)
    for key in ("CN", "CA", "Cm"):
        np.testing.assert_allclose(r[key], exact[key], atol=1e-6)


def _disc_and_cylinder():
    # A disc of radius 1 and thickness 0.1, then a cylinder of radius 0.5 and length 2.
    return [
        Segment("line", (0.0, 0.0), (0.0, 1.0), "impact", "disc"),
        Segment("line", (0.0, 1.0), (0.1, 1.0), "impact", "disc"),
        Segment("line", (0.1, 1.0), (0.1, 0.5), "impact", "disc"),
        Segment("line", (0.1, 0.5), (2.1, 0.5), "impact", "cylinder"),
        Segment("line", (2.1, 0.5), (2.1, 0.0), "impact", "end"),
    ]


def _cylinder_cn_by_hand(alpha_deg):
    # At distance s behind the disc the point at beta from the windward ray sees past the
    # rim when 0.25 + s t cos(beta) + s^2 t^2 >= 1 (t = tan alpha), i.e. |beta| <= acos(c),
    # c = (0.75 - s^2 t^2) / (s t). Impact law on the cylinder (n_x = 0):
    # CN = (2 sin^2 alpha r / S) integral of 2 (sin b - sin^3 b / 3) ds, S = pi.
    t = math.tan(math.radians(alpha_deg))

    def ring(s):
        c = (0.75 - (s * t) ** 2) / (s * t)
        b = min(math.acos(min(1.0, max(-1.0, c))), 0.5 * math.pi)  # and facing the flow
        return 2.0 * (math.sin(b) - math.sin(b) ** 3 / 3.0)

    edge = (math.sqrt(0.75 + 0.25) - 0.5) / t  # first s at which the windward ray sees past
    value = quad(ring, edge, 2.0, limit=200)[0] if edge < 2.0 else 0.0
    return 2.0 * math.sin(math.radians(alpha_deg)) ** 2 * 0.5 * value / math.pi


@pytest.mark.parametrize("alpha", [10.0, 20.0, 30.0, 45.0, 60.0, 75.0])
def test_cylinder_behind_disc_matches_hand_integral(alpha):
    r = coefficients(_disc_and_cylinder(), alpha, 2.0, 0.0, math.pi, 1.0, n_phi=64, tol=1e-7)
    assert r["components"]["cylinder"]["CN"] == pytest.approx(_cylinder_cn_by_hand(alpha),
                                                              abs=2e-6)


@pytest.mark.parametrize("reading", ["primary", "cone"])
def test_base_first_axial_force_from_projected_areas(reading):
    # At 180 deg every flat face sees the flow face-on unless a face aft of it is in the way:
    # the base inside the nozzle exit radius is behind the exit disc, the base between the
    # skirt root and the lip radius behind the skirt. The skirt's inner wall, inclined at the
    # flare angle, takes 2 sin^2(flare) on its projected annulus; the nozzle wall and the
    # skirt's outer wall face away. In units of the base area:
    from trailblazer.note.study import afterbody

    m = "model1"
    b = body(m)
    config = (configuration(m, "nozzle_antenna") if reading == "primary"
              else afterbody.configuration(m, "cone", 0.8))
    segs = config.segments()
    nozzle_exit = next(s.start[1] for s in segs if s.component == "nozzle" and s.law == "modified")
    lip_out, lip_in = next((s.start[1], s.end[1]) for s in segs
                           if s.component == "antenna" and s.law == "modified")
    inner_root = [s for s in segs if s.component == "antenna"][-1].end[1]
    flare = math.radians(config.antenna.flare_angle_deg)
    rho = [x / b.base_radius for x in (nozzle_exit, inner_root, lip_in, lip_out)]
    # exit disc, base from the exit radius to the skirt, lip, base outside the lip
    flat = rho[0] ** 2 + (rho[1] ** 2 - rho[0] ** 2) + (rho[3] ** 2 - rho[2] ** 2) + (
        1.0 - rho[3] ** 2)
    wall = 2.0 * math.sin(flare) ** 2 * (rho[2] ** 2 - rho[1] ** 2)
    expected = -(AIR.nose * flat + wall)
    xm = moment_center_x(m)
    r = coefficients(config, 180.0, AIR.nose, xm, b.base_area, b.base_diameter, n_phi=64,
                     tol=1e-7)
    assert r["CA"] == pytest.approx(expected, abs=1e-6)
    if reading == "cone":   # the 0.524 D skirt of the first fidelity audit: its hand value
        assert expected == pytest.approx(-1.2127, abs=5e-4)
    # With the nozzle alone the exit disc and the base around it make up the whole base disc
    # seen face-on: exactly the body alone's -Cp,max.
    r = coefficients(configuration(m, "nozzle"), 180.0, AIR.nose, xm, b.base_area,
                     b.base_diameter, n_phi=64, tol=1e-7)
    assert r["CA"] == pytest.approx(-AIR.nose, abs=1e-6)


@pytest.mark.parametrize("model", ["model1", "model2"])
def test_antenna_first_loaded_at_the_straight_line_boundary(model):
    # The lip first sees the free stream past the base shoulder at atan((R - r_lip) / l).
    bound = configuration(model, "nozzle_antenna").physical_boundary_angle_deg("axis")
    b = body(model)
    r = coefficients(configuration(model, "nozzle_antenna"), [bound - 0.05, bound + 0.1],
                     AIR.nose, moment_center_x(model), b.base_area, b.base_diameter,
                     n_phi=64, tol=1e-8)
    cn = r["components"]["antenna"]["CN"]
    assert cn[0] == 0.0
    assert cn[1] > 0.0


def test_bad_input():
    config = configuration("model1", "body")
    with pytest.raises(ValueError, match="alpha_deg"):
        coefficients(config, 190.0, 1.8, 1.0, 2.0, 1.6)
    with pytest.raises(ValueError, match="cp_max"):
        coefficients(config, 10.0, 2.5, 1.0, 2.0, 1.6)
    with pytest.raises(ValueError, match="n_phi"):
        coefficients(config, 10.0, 1.8, 1.0, 2.0, 1.6, n_phi=8)
    with pytest.raises(ValueError, match="ref_area"):
        coefficients(config, 10.0, 1.8, 1.0, 0.0, 1.6)
    off_axis = [Segment("arc", (0.0, 1.0), (1.0, 2.0), "modified", "torus", center=(1.0, 1.0))]
    with pytest.raises(ValueError, match="axis"):
        coefficients(off_axis, 10.0, 1.8, 1.0, 2.0, 1.6)


def test_reference_remembers_each_angle_bitwise():
    """exact_shadow.Reference gives, for repeated and new angles in any order, exactly the
    numbers of a fresh coefficients() call (each angle is integrated independently)."""
    from trailblazer.aero.exact_shadow import Reference, coefficients
    from trailblazer.note import bodies

    config = bodies.configuration("model1", "nozzle_antenna")
    b = bodies.body("model1")
    args = (1.8, bodies.moment_center_x("model1"), b.base_area, b.base_diameter)
    ref = Reference(config, *args, n_phi=32)
    first = ref([170.0, 180.0])
    again = ref(np.array([180.0, 175.0, 170.0]))
    fresh = coefficients(config, np.array([180.0, 175.0, 170.0]), *args, n_phi=32)
    for key in ("CN", "CA", "Cm", "error_estimate"):
        np.testing.assert_array_equal(again[key], fresh[key])
        np.testing.assert_array_equal(first[key], fresh[key][[2, 0]])
    assert ref(172.5)["Cm"].shape == (1,)


def test_compiled_quadratic_roots_by_hand():
    # The compiled root solver of the ray hits against the roots worked by hand: distinct,
    # double, none, linear (a below 1e-14), and a small root that the textbook formula
    # would lose to cancellation (t^2 + 1e8 t + 1: roots -1e-8 (1 + 1e-16 ...) and -1e8).
    from trailblazer.aero.exact_rays import _roots

    assert sorted(_roots(1.0, -3.0, 2.0)) == [1.0, 2.0]
    assert sorted(_roots(2.0, 0.0, -8.0)) == [-2.0, 2.0]
    assert _roots(1.0, -2.0, 1.0) == (1.0, 1.0)
    assert all(math.isnan(t) for t in _roots(1.0, 2.0, 5.0))
    t1, t2 = _roots(1e-20, 2.0, -4.0)
    assert t1 == 2.0 and math.isnan(t2)
    small = [t for t in _roots(1.0, 1e8, 1.0) if abs(t) < 1.0]
    assert small[0] == pytest.approx(-1e-8, rel=1e-15)


def test_ray_hits_of_a_hemisphere_and_disc_by_hand():
    # Outline: the quarter arc about (1, 0) of radius 1 from the nose (0, 0) to (1, 1), then
    # the flat disc x = 1 back to the axis: a hemisphere, flat face aft. Rays decided by hand.
    from trailblazer.aero.exact_rays import RevolvedSurface, SurfaceSet, _hidden

    segments = [Segment("arc", (0.0, 0.0), (1.0, 1.0), "modified", "nose", center=(1.0, 0.0)),
                Segment("line", (1.0, 1.0), (1.0, 0.0), "modified", "base")]
    outline = SurfaceSet([RevolvedSurface(s) for s in segments], 1e-9)
    rays = [  # origin (x, y, z), direction (dx, dz), hidden
        ((3.0, 0.5, 0.0), (-1.0, 0.0), True),    # meets the disc at radius 0.5
        ((3.0, 0.5, 0.0), (1.0, 0.0), False),    # leaves the body behind
        ((3.0, 1.2, 0.0), (-1.0, 0.0), False),   # passes outside the disc's rim
        ((-1.0, 0.3, 0.4), (1.0, 0.0), True),    # meets the cap at x = 1 - sqrt(0.75)
        ((-1.0, 0.3, 0.4), (-1.0, 0.0), False),  # away from the nose
        ((0.5, 0.0, -2.0), (0.0, 1.0), True),    # crosses the cap at x = 0.5
        ((1.5, 0.0, -2.0), (0.0, 1.0), False),   # meets the full sphere aft of the cap only
        ((1.0 + 1e-3, 0.2, 0.0), (-0.6, 0.8), True),  # just aft of the disc, into it
    ]
    p = np.array([r[0] for r in rays])
    d = np.array([r[1] for r in rays])
    got = _hidden(outline, p[:, 0], p[:, 1], p[:, 2], d[:, 0], d[:, 1], 1e-9)
    np.testing.assert_array_equal(got, [r[2] for r in rays])
