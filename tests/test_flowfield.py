"""Bow-shock correlations and the computed flow field of Fig. 4.

References used as the independent side of each assertion:

- Lobb (1964), sphere standoff measured in a ballistic range, correlated as
  Delta / D = 0.41 rho_inf / rho_s (R. K. Lobb, "Experimental measurement of shock
  detachment distance on spheres fired in air at hypervelocities", in *The High
  Temperature Aspects of Hypersonic Flow*, AGARDograph 68, 1964), with the perfect-gas
  normal-shock density ratio in closed form;
- the limits of Billig's fit and of the hyperbola (closed forms);
- pygasflow's Taylor-Maccoll solver for the 9-deg cone;
- plane geometry of the sphere's sonic points and of the straight-ray shadow of the base.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trailblazer.aero import bowshock, panel
from trailblazer.flow import shock
from trailblazer.geometry import outline
from trailblazer.note import bodies, fig4
from trailblazer.note.bodies import configuration_mesh
from trailblazer.note.data import load_values

MACH, GAMMA = 6.8, 1.4


def normal_shock_density_ratio(m, g=1.4):
    return (g + 1.0) * m * m / ((g - 1.0) * m * m + 2.0)


# --- correlations ------------------------------------------------------------------------

@pytest.mark.parametrize("mach", [2.0, 3.0, 4.0, 6.8, 10.0, 15.0, 20.0])
def test_sphere_standoff_agrees_with_lobb_ballistic_range_correlation(mach):
    # Lobb (1964): Delta / R = 0.82 rho_inf / rho_s; Billig's fit lies within 5 % of it
    # over M = 2-20 (largest gap 4.5 % at M = 2).
    lobb = 0.82 / normal_shock_density_ratio(mach)
    assert shock.billig_standoff_ratio(mach) == pytest.approx(lobb, rel=0.05)


def test_billig_limits_and_value_at_test_mach():
    assert shock.billig_standoff_ratio(1e6) == pytest.approx(0.143, rel=1e-9)
    assert shock.billig_vertex_radius_ratio(1e6) == pytest.approx(1.143, rel=1e-6)
    assert shock.billig_standoff_ratio(6.8) == pytest.approx(0.143 * math.exp(3.24 / 46.24),
                                                             rel=1e-12)


def test_hyperbola_has_vertex_curvature_and_asymptotic_slope():
    rc, beta = 1.3, 20.0
    y = 1e-4
    assert shock.billig_shock_offset(y, rc, beta) == pytest.approx(y * y / (2 * rc), rel=1e-6)
    far = np.array([1e4, 1e4 + 1.0])
    s = shock.billig_shock_offset(far, rc, beta)
    slope = (far[1] - far[0]) / (s[1] - s[0])
    assert slope == pytest.approx(math.tan(math.radians(beta)), rel=1e-6)


def test_sonic_inclination_hypersonic_limit():
    # p*/p0 = (2/(g+1))^(g/(g-1)) = 0.5283 for gamma = 1.4 when p_inf/p02 -> 0.
    limit = math.degrees(math.asin(math.sqrt((2 / 2.4) ** 3.5)))
    assert shock.sonic_inclination_deg(1e5) == pytest.approx(limit, abs=1e-4)
    assert limit == pytest.approx(46.62, abs=0.01)


def test_cone_shock_angle_against_pygasflow():
    sw = pytest.importorskip("pygasflow.shockwave")
    ref = float(sw.shock_angle_from_mach_cone_angle(MACH, 9.0, GAMMA)[2])
    assert bowshock.tangent_cone_shock_angle_deg(MACH, 9.0, GAMMA) == pytest.approx(ref,
                                                                                     abs=0.01)


# --- effective nose ----------------------------------------------------------------------

@pytest.mark.parametrize("model", ["model1", "model2"])
@pytest.mark.parametrize("alpha", [0.0, 20.0])
def test_effective_nose_is_the_nose_sphere_while_sonic_points_are_on_it(model, alpha):
    body = bodies.body(model)
    nose = body.nose_radius / body.base_diameter
    est = bowshock.bow_shock(bodies.configuration(model, "body"), alpha, MACH, GAMMA)
    assert est.regime == "nose"
    assert est.effective_nose_radius == pytest.approx(nose, rel=0.002)
    if alpha == 0.0:
        # Billig as published: standoff ahead of the nose tip, asymptote of the 9-deg cone.
        assert est.standoff == pytest.approx(shock.billig_standoff_ratio(MACH) * nose,
                                             rel=0.002)
        assert est.vertex_z == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize(("name", "face_over_base_radius"),
                         [("body", 1.0), ("nozzle", 0.40), ("nozzle_antenna", 0.80)])
def test_base_first_effective_radius_is_face_radius_over_cos_sonic(name, face_over_base_radius):
    # The face that meets the flow at 180 deg: the base, the nozzle exit (0.40 R) or the
    # skirt mouth (lip radius 0.80 R), data/afterbodies.csv; R_eff = r / cos(delta*).
    est = bowshock.bow_shock(bodies.configuration("model1", name), 180.0, MACH, GAMMA)
    sonic = math.radians(shock.sonic_inclination_deg(MACH, GAMMA))
    expected = 0.5 * face_over_base_radius / math.cos(sonic)
    assert est.regime == "face"
    assert est.effective_nose_radius == pytest.approx(expected, rel=0.01)


def test_base_shock_bluntness_order_follows_the_note():
    # Note pp. 7-8: body alone bluntest, body with nozzle least blunt, antenna between.
    for model, alpha in (("model1", 180.0), ("model2", 174.0)):
        blunt = fig4.base_shock_bluntness(model, alpha)
        assert blunt["order"] == "body>nozzle_antenna>nozzle"
    # Base first, each effective nose is the flat face meeting the flow over cos(delta*), so
    # the ratios are the face radii: nozzle exit 0.40 R, the primary antenna's lip 0.80 R.
    after = load_values("afterbodies")
    radii = {k: v["effective_nose_radius_over_base_radius"]
             for k, v in fig4.base_shock_bluntness("model1", 180.0).items() if k != "order"}
    assert radii["nozzle"] / radii["body"] == pytest.approx(
        after["nozzle.exit_radius_over_base_radius"], rel=1e-6)
    assert radii["nozzle_antenna"] / radii["body"] == pytest.approx(
        bodies.ANTENNA.lip_radius_over_base_radius, rel=1e-6)


# --- the shock never crosses the body in any Fig. 4 panel ---------------------------------

def _segments_intersect(p, q):
    """Any proper intersection between polyline p (k, 2) and polygon edges q (m, 2)?"""
    a, b = p[:-1], p[1:]
    c, d = q, np.roll(q, -1, axis=0)

    def orient(u, v, w):
        return ((v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1])
                - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0]))

    A, B = a[:, None, :], b[:, None, :]
    C, D = c[None, :, :], d[None, :, :]
    o1, o2 = orient(A, B, C), orient(A, B, D)
    o3, o4 = orient(C, D, A), orient(C, D, B)
    return bool(np.any((o1 * o2 < 0) & (o3 * o4 < 0)))


def _inside(point, poly):
    x, y = point
    xs, ys = poly[:, 0], poly[:, 1]
    xe, ye = np.roll(xs, -1), np.roll(ys, -1)
    crosses = (ys > y) != (ye > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = xs + (y - ys) * (xe - xs) / (ye - ys)
    return bool(np.count_nonzero(crosses & (x < xc)) % 2)


PANELS = [(m, c, a) for m, rows in fig4.fig4_panels().items() for c, angles in rows
          for a in angles]


@pytest.mark.parametrize(("model", "name", "alpha"), PANELS)
def test_shock_never_crosses_the_body(model, name, alpha):
    table, est = fig4.panel_table(model, name, alpha, MACH, GAMMA, n_nose=120)
    body = table[table.element == "body"][["x", "y"]].to_numpy()[:-1]
    for _, piece in table[table.element == "shock"].groupby("piece"):
        line = piece[["x", "y"]].to_numpy()
        assert not _segments_intersect(line, body)
        assert not any(_inside(pt, body) for pt in line)
    # And every body vertex lies downstream of the shock on its side.
    assert bowshock.shock_clearance(est, body[:, 0], body[:, 1]).min() > 0.0


# --- shielding of the antenna -------------------------------------------------------------

def test_whole_antenna_shielded_at_zero_incidence():
    cfg = bodies.configuration("model1", "nozzle_antenna")
    # The lip lies inside the cone generator's extension: boundary angle > half angle.
    assert cfg.physical_boundary_angle_deg() > cfg.body.half_angle_deg
    mesh = configuration_mesh("model1", "nozzle_antenna", n_around=48, n_along=24)
    assert panel.shielded_fraction(mesh, 0.0, "antenna") == 1.0
    assert panel.shielded_fraction(mesh, 0.0, "nozzle") == 1.0
    assert panel.shielded_fraction(mesh, 40.0, "antenna") < 1.0


def _half_edge_angle_deg(cfg) -> float:
    """Ray angle subtended at the base shoulder by half an outline edge (0.01 D) next to the
    lip along the skirt wall: how far inside the lip the first wetted edge midpoint may lie."""
    d = cfg.body.base_diameter
    an = cfg.antenna
    rise = 0.5 * (an.lip_radius_over_base_radius - an.root_radius_over_base_radius) * d
    run = an.length_over_base_diameter * d
    wall = math.atan2(rise, run)                      # skirt wall to the axis, outward
    to_lip = math.atan2((1 - an.lip_radius_over_base_radius) * 0.5 * d, run)   # inward
    dist = math.hypot((1 - an.lip_radius_over_base_radius) * 0.5 * d, run)
    return math.degrees(0.5 * 0.01 * d * math.sin(wall + to_lip) / dist)


def test_pitch_plane_shadow_exposes_the_lip_at_the_straight_ray_angle():
    # Straight free-stream rays past the base shoulder reach the skirt lip at
    # atan((R - r_lip) / l), i.e. the boundary angle measured from the axis; the outline's
    # edge midpoints see it up to half an edge later.
    cfg = bodies.configuration("model1", "nozzle_antenna")
    onset = cfg.physical_boundary_angle_deg(reference="axis")
    late = _half_edge_angle_deg(cfg)
    shape = outline.pitch_plane_outline(cfg)

    def exposed(alpha):
        reg = outline.surface_regions(shape, alpha)
        return bool(np.any(reg["impact"] & (reg["component"] == "antenna")))

    assert not exposed(onset - 0.5)
    assert exposed(onset + 1.05 * late + 0.05)


# --- input checks --------------------------------------------------------------------------

def test_bad_input_raises_naming_the_value():
    with pytest.raises(ValueError, match="alpha_deg"):
        bowshock.bow_shock(bodies.configuration("model1", "body"), 190.0, MACH)
    with pytest.raises(ValueError, match="mach"):
        bowshock.bow_shock(bodies.configuration("model1", "body"), 0.0, 0.9)
    with pytest.raises(ValueError, match="side"):
        est = bowshock.bow_shock(bodies.configuration("model1", "body"), 0.0, MACH)
        bowshock.shock_line(est, "left", 1.0)
    with pytest.raises(ValueError, match="beta_deg"):
        shock.billig_shock_offset(1.0, 1.0, 95.0)


def test_nose_regime_ends_where_the_windward_flank_turns_subsonic():
    # Closed form: the windward cone generator is inclined by alpha + theta; the subsonic
    # region leaves the nose when that reaches the sonic inclination.
    limit = shock.sonic_inclination_deg(MACH, GAMMA) - 9.0
    body = bodies.configuration("model1", "body")
    assert bowshock.bow_shock(body, limit - 0.5, MACH).regime == "nose"
    assert bowshock.bow_shock(body, limit + 0.5, MACH).regime == "extended"


def test_impact_onset_matches_closed_form_and_rejects_bad_bracket():
    cfg = bodies.configuration("model1", "nozzle_antenna")
    shape = outline.pitch_plane_outline(cfg)
    onset = outline.impact_onset_alpha_deg(shape, "antenna", alpha_max_deg=40.0)
    # Edge midpoints every 0.01 D: the first wetted midpoint lies up to half an edge inside
    # the lip, whose ray angle at the lip's distance from the shoulder is the bound
    exact = cfg.physical_boundary_angle_deg(reference="axis")
    assert exact <= onset <= exact + 1.05 * _half_edge_angle_deg(cfg)
    with pytest.raises(ValueError, match="alpha_max_deg"):
        outline.impact_onset_alpha_deg(shape, "antenna", alpha_max_deg=5.0)
    with pytest.raises(ValueError, match="component"):
        outline.impact_onset_alpha_deg(shape, "fin")
