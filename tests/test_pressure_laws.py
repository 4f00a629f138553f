"""Selectable pressure laws (flow.local_inclination, aero.pressure_laws, aero.body_laws).

Every law is checked against an independent value:

- tangent cone: a sharp cone at alpha = 0 under the tangent-cone law has CA equal to the
  Taylor-Maccoll surface pressure coefficient of pygasflow 1.4.1 (air) and of
  ``gasdynamics.cone_flow`` (any gamma); the hypersonic small-angle limit
  2 (g+1)(g+7)/(g+3)^2 theta^2;
- tangent wedge: the oblique-shock pressure of pygasflow's shock solver; the closed-form
  shock angle against the root-found one; the hypersonic limit (g+1) theta^2;
- Prandtl-Meyer: pygasflow's isentropic solver (Mach number from the Prandtl-Meyer angle,
  pressure ratio); the vacuum limit -2 / (gamma M^2) exactly;
- base pressure: Cp = -1/M^2 (Hoerner's rule as written in flow.baseflow);
- every law reduces to the note's where it should: the note's combination is bit-identical
  to aero.newtonian.body_alone and to the panel's pressure step, the quadrature reproduces
  the closed forms, an expansion law changes nothing while no surface faces away from the
  flow, and the tangent laws fall back to the modified law above detachment;
- the quadrature of a leeward law against scipy's adaptive quadrature.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from trailblazer.aero import body_laws as bl
from trailblazer.aero import newtonian as nt
from trailblazer.aero import pressure_laws as pl
from trailblazer.flow import gasdynamics as gd
from trailblazer.flow import local_inclination as li
from trailblazer.note import bodies, conditions

AIR = conditions.medium("air")
MACH, GAMMA = AIR.mach, AIR.gamma
ALPHA = np.linspace(0.0, 180.0, 37)


def law_set(name):
    return pl.LawSet.preset(name, MACH, GAMMA)


def sharp_cone(alpha_deg, laws, half_angle_deg=9.0):
    return bl.body_alone_laws(alpha_deg, half_angle_deg=half_angle_deg, nose_radius=0.0,
                              base_radius=1.0, moment_center_x=2.0, laws=laws)


def model(m, alpha_deg, laws):
    return bl.sphere_cone_laws(bodies.body(m), alpha_deg, laws=laws,
                               moment_center_x=bodies.moment_center_x(m))


# --- tangent cone ---------------------------------------------------------------------

@pytest.mark.parametrize("half_angle_deg", [5.0, 9.0, 20.0, 40.0])
def test_tangent_cone_sharp_cone_at_zero_equals_pygasflow_taylor_maccoll(half_angle_deg):
    solvers = pytest.importorskip("pygasflow.solvers")
    ref = solvers.conical_shockwave_solver(MACH, "theta_c", half_angle_deg, gamma=GAMMA,
                                           to_dict=True)
    cp_ref = (ref["pc_pu"] - 1.0) / (0.5 * GAMMA * MACH**2)
    r = sharp_cone([0.0], law_set("tangent_cone"), half_angle_deg)
    # Sharp cone at alpha = 0: uniform surface pressure, projected area = base area.
    assert r.CA[0] == pytest.approx(cp_ref, rel=2e-6)
    assert abs(r.CN[0]) < 1e-15 and abs(r.Cm[0]) < 1e-15


@pytest.mark.parametrize("mach,gamma", [(MACH, GAMMA), (AIR.mach * 3.0, 1.4),
                                        (conditions.medium("helium").mach, 5.0 / 3.0)])
def test_tangent_cone_table_equals_direct_taylor_maccoll(mach, gamma):
    top = li.max_cone_angle(mach, gamma)
    for deg in (1.0, 9.0, 25.0, 45.0):
        direct = gd.cone_flow(mach, math.radians(deg), gamma).surface_pressure_coefficient
        assert li.tangent_cone_cp(math.radians(deg), mach, gamma) == pytest.approx(
            direct, abs=1e-8)
    # The table covers the whole weak branch: the last attached cone is above the wedge's.
    assert top > li.max_wedge_angle(mach, gamma)


def test_tangent_cone_hypersonic_small_angle_limit():
    # Cp / theta^2 -> 2 (g+1)(g+7)/(g+3)^2 for M theta >> 1 (pygasflow's tangent-cone
    # formula, Anderson 2006 sec. 4.3); at M sin(theta) = 12 within 3 %.
    newton = pytest.importorskip("pygasflow.atd.newton.pressures")
    theta = math.radians(4.0)
    mach = 12.0 / math.sin(theta)
    ref = newton.pressure_coefficient_tangent_cone(theta, 1.4)
    assert li.tangent_cone_cp(theta, mach, 1.4) == pytest.approx(ref, rel=0.03)


def test_max_cone_angle_matches_taylor_maccoll_fold():
    # At the largest cone angle the weak and strong conical solutions meet: a cone 0.05 deg
    # below it has a solution, and cone_flow (bracket up to the wedge detachment) finds none
    # above the wedge-detachment cone, so compare with the fold found by a plain scan.
    mach, gamma = MACH, GAMMA
    betas = np.radians(np.linspace(70.0, 78.0, 81))
    thetas = [gd._cone_angle_for_shock(mach, b, gamma)[0] for b in betas]
    assert li.max_cone_angle(mach, gamma) == pytest.approx(max(thetas), abs=2e-5)


# --- tangent wedge --------------------------------------------------------------------

@pytest.mark.parametrize("theta_deg", [0.5, 5.0, 9.0, 20.0, 35.0, 42.0])
def test_tangent_wedge_equals_pygasflow_oblique_shock(theta_deg):
    solvers = pytest.importorskip("pygasflow.solvers")
    ref = solvers.shockwave_solver("mu", MACH, "theta", theta_deg, gamma=GAMMA, to_dict=True)
    cp_ref = (ref["pr"] - 1.0) / (0.5 * GAMMA * MACH**2)
    assert li.tangent_wedge_cp(math.radians(theta_deg), MACH, GAMMA) == pytest.approx(
        cp_ref, rel=1e-7)
    beta = li.oblique_shock_angle_weak(MACH, math.radians(theta_deg), GAMMA)
    assert math.degrees(beta) == pytest.approx(ref["beta"], abs=1e-7)


def test_closed_form_shock_angle_equals_root_find_down_to_tiny_deflections():
    for mach, gamma in ((2.0, 1.4), (MACH, GAMMA), (20.0, 5.0 / 3.0)):
        top = li.max_wedge_angle(mach, gamma)
        theta = np.concatenate([[0.0, 1e-9, 1e-6, 1e-3], np.linspace(0.01, 0.999 * top, 9)])
        ours = li.oblique_shock_angle_weak(mach, theta, gamma)
        ref = np.array([gd.oblique_shock_angle(mach, t, gamma) for t in theta])
        assert np.max(np.abs(ours - ref)) < 1e-9


def test_tangent_wedge_sharp_cone_at_zero_and_hypersonic_limit():
    solvers = pytest.importorskip("pygasflow.solvers")
    ref = solvers.shockwave_solver("mu", MACH, "theta", 9.0, gamma=GAMMA, to_dict=True)
    cp_ref = (ref["pr"] - 1.0) / (0.5 * GAMMA * MACH**2)
    assert sharp_cone([0.0], law_set("tangent_wedge")).CA[0] == pytest.approx(cp_ref, rel=1e-7)
    newton = pytest.importorskip("pygasflow.atd.newton.pressures")
    theta = math.radians(3.0)
    mach = 30.0 / math.sin(theta)
    limit = newton.pressure_coefficient_tangent_wedge(theta, 1.4)
    assert li.tangent_wedge_cp(theta, mach, 1.4) == pytest.approx(limit, rel=0.02)


def test_tangent_laws_above_detachment_modified_rule_and_continuous_bridge():
    modified = pl.LawSet.preset("tangent_cone", MACH, GAMMA, detached="modified")
    bridge = law_set("tangent_cone")
    for law, top in (("tangent_cone", li.max_cone_angle(MACH, GAMMA)),
                     ("tangent_wedge", li.max_wedge_angle(MACH, GAMMA))):
        s = np.sin(np.array([top + 0.01, 1.2, 0.5 * np.pi]))
        assert pl.windward_cp(law, s, modified) == pytest.approx(modified.cp_max * s * s,
                                                                 rel=1e-15)
        # The bridge starts from the attached value at detachment (continuous) and reaches the
        # stagnation value at 90 deg.
        attached = (li.tangent_cone_cp if law == "tangent_cone" else li.tangent_wedge_cp)(
            top, MACH, GAMMA)
        assert pl.windward_cp(law, np.sin(top + 1e-9), bridge) == pytest.approx(attached,
                                                                               abs=1e-7)
        assert pl.windward_cp(law, 1.0, bridge) == pytest.approx(bridge.cp_max, rel=1e-14)
    with pytest.raises(ValueError, match="LawSet.detached must be one of"):
        pl.LawSet.preset("tangent_cone", MACH, GAMMA, detached="newton")


# --- Prandtl-Meyer, vacuum, base ---------------------------------------------------------

@pytest.mark.parametrize("mach,turn_deg", [(2.0, 10.0), (3.0, 20.0), (MACH, 5.0),
                                           (MACH, 30.0)])
def test_prandtl_meyer_cp_against_pygasflow(mach, turn_deg):
    isen = pytest.importorskip("pygasflow.isentropic")
    nu1 = isen.prandtl_meyer_angle(mach, 1.4)
    m2 = float(isen.m_from_prandtl_meyer_angle(nu1 + turn_deg, 1.4))
    ratio = float(isen.pressure_ratio(m2, 1.4) / isen.pressure_ratio(mach, 1.4))
    cp_ref = (ratio - 1.0) / (0.7 * mach**2)
    assert li.prandtl_meyer_cp(math.radians(turn_deg), mach, 1.4) == pytest.approx(
        cp_ref, rel=1e-7)


def test_prandtl_meyer_vacuum_limit_and_continuity():
    top = li.max_expansion_turn(MACH, GAMMA)
    vac = -2.0 / (GAMMA * MACH**2)
    assert li.vacuum_cp(MACH, GAMMA) == pytest.approx(vac, rel=1e-15)
    assert li.prandtl_meyer_cp(np.array([top, 1.0, 0.5 * np.pi, np.pi]), MACH, GAMMA) == (
        pytest.approx(vac, rel=1e-15))
    assert li.prandtl_meyer_cp(top * (1 - 1e-9), MACH, GAMMA) == pytest.approx(vac, abs=1e-9)
    assert li.prandtl_meyer_cp(0.0, MACH, GAMMA) == pytest.approx(0.0, abs=1e-15)
    # nu_max - nu(M) from NACA 1135's closed form for gamma = 1.4: 130.454 deg - nu(M).
    assert math.degrees(top) == pytest.approx(130.454 - math.degrees(
        gd.prandtl_meyer_angle(MACH, 1.4)), abs=1e-3)


def test_prandtl_meyer_table_equals_the_exact_relation():
    turn = np.linspace(0.0, li.max_expansion_turn(MACH, GAMMA), 997)[1:-1] * 0.99931
    assert li.prandtl_meyer_cp(turn, MACH, GAMMA) == pytest.approx(
        li._prandtl_meyer_cp_exact(turn, MACH, GAMMA), abs=1e-9)


def test_vectorised_inverse_prandtl_meyer_equals_root_find():
    for gamma in (1.4, 5.0 / 3.0):
        nu = np.radians([0.0, 1e-4, 1.0, 26.38, 60.0, 85.0])
        assert li.prandtl_meyer_mach(nu, gamma) == pytest.approx(
            gd.inverse_prandtl_meyer(nu, gamma), rel=1e-12)


def test_expansion_and_base_laws_change_only_the_base_while_nothing_faces_away():
    # For alpha < 9 deg every point of the nose cap and frustum faces the flow: the leeward
    # law acts on the base alone (CN and Cm unchanged), where PM from the free stream turns
    # by 90 - alpha > nu_max - nu(M): vacuum, dCA = +2/(gamma M^2); the base rule adds 1/M^2.
    alpha = np.array([0.0, 2.0, 5.0, 8.5])
    for m in bodies.MODELS:
        note = model(m, alpha, law_set("note"))
        for name, dca in (("prandtl_meyer", 2.0 / (GAMMA * MACH**2)),
                          ("base_pressure", 1.0 / MACH**2)):
            r = model(m, alpha, law_set(name))
            assert r.CN == pytest.approx(note.CN, abs=1e-13)
            assert r.Cm == pytest.approx(note.Cm, abs=1e-13)
            assert r.CA - note.CA == pytest.approx(np.full(alpha.shape, dca), rel=1e-12)


def test_base_pressure_is_the_windward_law_above_90_deg():
    alpha = np.array([95.0, 135.0, 180.0])
    r = model("model1", alpha, law_set("base_pressure"))
    note = model("model1", alpha, law_set("note"))
    assert r.CA == pytest.approx(note.CA, rel=1e-15)


# --- reduction to the note's law ------------------------------------------------------

@pytest.mark.parametrize("m", bodies.MODELS)
def test_note_law_set_is_bit_identical_to_newtonian_body_alone(m):
    alpha = np.linspace(0.0, 180.0, 181)
    ref = nt.sphere_cone_coefficients(bodies.body(m), alpha,
                                      law=nt.PressureLaw.note(MACH, GAMMA),
                                      moment_center_x=bodies.moment_center_x(m))
    ours = model(m, alpha, pl.LawSet.note(MACH, GAMMA))
    for q in ("CN", "CA", "Cm"):
        assert np.array_equal(ours[q], ref[q])
    mod = nt.sphere_cone_coefficients(bodies.body(m), alpha,
                                      law=nt.PressureLaw.modified(MACH, GAMMA),
                                      moment_center_x=bodies.moment_center_x(m))
    ours = model(m, alpha, law_set("modified"))
    for q in ("CN", "CA", "Cm"):
        assert np.array_equal(ours[q], mod[q])


@pytest.mark.parametrize("m", bodies.MODELS)
def test_quadrature_reproduces_the_closed_forms(m):
    body = bodies.body(m)
    laws = pl.LawSet.note(MACH, GAMMA)
    theta = math.radians(body.half_angle_deg)
    rn, rb = body.nose_radius, body.base_radius
    common = dict(moment_center_x=bodies.moment_center_x(m), ref_area=math.pi * rb**2,
                  ref_length=2 * rb)
    cap = dict(radius=rn, cap_half_angle_deg=90.0 - body.half_angle_deg, center_x=rn)
    cone = dict(half_angle_deg=body.half_angle_deg, x_start=rn * (1 - math.sin(theta)),
                r_start=rn * math.cos(theta), r_end=rb)
    for ours, ref in (
            (bl.nose_coefficients(ALPHA, laws=laws, **cap, **common),
             nt.sphere_segment(ALPHA, cp_max=laws.cp_max, **cap, **common)),
            (bl.frustum_coefficients(ALPHA, laws=laws, **cone, **common),
             nt.cone_frustum(ALPHA, cp_max=2.0, **cone, **common))):
        for q in ("CN", "CA", "Cm"):
            assert ours[q] == pytest.approx(ref[q], abs=1e-13)


def test_ring_moments_equal_closed_form_ring_integrals():
    theta = math.radians(9.0)
    alpha = np.radians(np.linspace(0.0, 180.0, 19))
    a, b = math.sin(theta) * np.cos(alpha), math.cos(theta) * np.sin(alpha)
    laws = pl.LawSet.note(MACH, GAMMA)
    q0, q1 = bl.ring_moments(a, b, "frustum", laws)
    p0, p1 = nt.ring_integrals(a, b)
    assert q0 == pytest.approx(2.0 * p0, abs=1e-13)
    assert q1 == pytest.approx(2.0 * p1, abs=1e-13)


# --- quadrature of the non-Newtonian laws against scipy ----------------------------------

@pytest.mark.parametrize("name,alpha_deg", [("prandtl_meyer", 30.0), ("prandtl_meyer", 120.0),
                                            ("tangent_cone", 60.0), ("tangent_wedge", 40.0)])
def test_frustum_ring_quadrature_against_scipy_quad(name, alpha_deg):
    laws = law_set(name)
    theta, alpha = math.radians(9.0), math.radians(alpha_deg)
    a, b = math.sin(theta) * math.cos(alpha), math.cos(theta) * math.sin(alpha)
    law = laws.frustum

    def cp(phi):
        s = a - b * math.sin(phi)
        if s > 0:
            return float(pl.windward_cp(law.windward, s, laws))
        return float(pl.leeward_cp(law.leeward, s, laws))

    breaks = [p for p in np.linspace(0, 2 * np.pi, 721)]
    ref0 = sum(integrate.quad(cp, lo, hi, epsabs=1e-13)[0] for lo, hi in
               zip(breaks[:-1], breaks[1:], strict=True))
    ref1 = sum(integrate.quad(lambda p: cp(p) * math.sin(p), lo, hi, epsabs=1e-13)[0]
               for lo, hi in zip(breaks[:-1], breaks[1:], strict=True))
    q0, q1 = bl.ring_moments(a, b, "frustum", laws, n_nodes=24)
    assert float(q0) == pytest.approx(ref0, abs=2e-7)
    assert float(q1) == pytest.approx(ref1, abs=2e-7)


def test_nose_quadrature_converges_with_nodes():
    # Prandtl-Meyer on the leeward cap: doubling both Gauss rules changes nothing at 1e-10.
    laws = law_set("prandtl_meyer")
    body = bodies.body("model1")
    rn, rb = body.nose_radius, body.base_radius
    kw = dict(radius=rn, cap_half_angle_deg=90.0 - body.half_angle_deg, center_x=rn,
              moment_center_x=0.0, ref_area=math.pi * rb**2, ref_length=2 * rb, laws=laws)
    coarse = bl.nose_coefficients(ALPHA, n_nodes=32, n_ring_nodes=24, **kw)
    fine = bl.nose_coefficients(ALPHA, n_nodes=64, n_ring_nodes=48, **kw)
    for q in ("CN", "CA"):
        assert coarse[q] == pytest.approx(fine[q], abs=1e-10)


def test_prandtl_meyer_leeward_suction_raises_cn_by_the_leeward_integral():
    # Sharp cone at 90 deg: the windward half (phi in (pi, 2 pi)) keeps 2 sin^2 delta; the
    # lee half (phi in (0, pi), sin(delta) = -cos(t) sin(phi)) adds the PM suction
    # CN = -cos(t) I1 Q1_lee / A, with Q1_lee integrated here by scipy from the flow module
    # alone (split where the turn reaches the vacuum limit).
    t = math.radians(9.0)
    b = math.cos(t)
    top = li.max_expansion_turn(MACH, GAMMA)
    phi1 = math.asin(math.sin(top) / b)

    def lee(phi):
        return li.prandtl_meyer_cp(math.asin(b * math.sin(phi)), MACH, GAMMA) * math.sin(phi)

    q1 = sum(integrate.quad(lee, lo, hi, epsabs=1e-14)[0]
             for lo, hi in ((0.0, phi1), (phi1, math.pi - phi1), (math.pi - phi1, math.pi)))
    slant = 1.0 / math.sin(t)
    i1 = 0.5 * math.sin(t) * slant**2
    expected = -math.cos(t) * i1 * q1 / math.pi
    pm = sharp_cone([90.0], law_set("prandtl_meyer"))
    note = sharp_cone([90.0], law_set("note"))
    assert pm.CN[0] - note.CN[0] == pytest.approx(expected, rel=1e-8)
    assert expected > 0.0


# --- law sets, bad combinations -------------------------------------------------------

@pytest.mark.parametrize("kind,law,match", [
    ("nose", pl.SurfaceLaw("tangent_cone"), "not allowed on surface kind 'nose'"),
    ("flat", pl.SurfaceLaw("tangent_wedge"), "not allowed on surface kind 'flat'"),
    ("frustum", pl.SurfaceLaw("impact", "base_pressure"), "leeward law 'base_pressure'"),
    ("nose", pl.SurfaceLaw("modified", "zero", "base_pressure"), "wake law 'base_pressure'"),
])
def test_bad_combinations_are_refused(kind, law, match):
    with pytest.raises(ValueError, match=match):
        pl.LawSet(MACH, GAMMA, **{kind: law})


@pytest.mark.parametrize("kwargs,match", [
    (dict(windward="prandtl_meyer"), "SurfaceLaw.windward must be one of"),
    (dict(windward="modified", leeward="tangent_cone"), "SurfaceLaw.leeward must be one of"),
    (dict(windward="modified", wake="prandtl_meyer"), "SurfaceLaw.wake must be one of"),
])
def test_expansion_as_impact_law_and_impact_as_shadow_law_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pl.SurfaceLaw(**kwargs)


def test_bad_free_stream_and_preset_are_refused():
    with pytest.raises(ValueError, match="mach must be > 1"):
        pl.LawSet.preset("note", 0.8, GAMMA)
    with pytest.raises(ValueError, match="preset must be one of"):
        pl.LawSet.preset("busemann", MACH, GAMMA)
    with pytest.raises(ValueError, match="laws must be a pressure_laws.LawSet"):
        bl.body_alone_laws([0.0], half_angle_deg=9.0, nose_radius=0.5, base_radius=1.0,
                           moment_center_x=1.0, laws=nt.PressureLaw(1.8, 2.0, 1.8))
    with pytest.raises(ValueError, match="delta_rad must be in"):
        li.tangent_cone_cp(math.radians(80.0), MACH, GAMMA)


# --- the panel interface ----------------------------------------------------------------

@pytest.fixture(scope="module")
def panel_case():
    panel = pytest.importorskip("trailblazer.aero.panel")
    mesh = bodies.configuration_mesh("model1", "nozzle_antenna", n_around=24, n_along=12)
    geometry = panel.face_geometry(mesh)
    alpha = np.array([0.0, 20.0, 75.0, 150.0, 180.0])
    s = -(panel.flow_direction(alpha) @ geometry.normal.T)
    wet = panel.wetted_mask(geometry, alpha)
    kinds = pl.panel_kinds(geometry.law, geometry.component, geometry.normal)
    return panel, geometry, alpha, s, wet, kinds


def test_surface_cp_with_the_note_laws_equals_the_panel_pressure(panel_case):
    panel, geometry, alpha, s, wet, kinds = panel_case
    laws = pl.LawSet.note(MACH, GAMMA)
    # The centroid shadow rule loads whole faces by the wetted mask ...
    ref = panel.pressure_coefficients(geometry, alpha, laws.cp_max, shadow="centroid")
    np.testing.assert_allclose(pl.surface_cp(s, kinds, wet, laws), ref, rtol=1e-15, atol=0.0)
    # ... the default (visible-fraction) rule the visible part of each face.
    fraction, _ = panel.visible_fraction(geometry, alpha)
    ref = panel.pressure_coefficients(geometry, alpha, laws.cp_max)
    np.testing.assert_allclose(pl.surface_cp_fraction(s, kinds, fraction, laws), ref,
                               rtol=1e-15, atol=0.0)


def test_panel_kinds_cover_the_parts_with_their_areas(panel_case):
    _, geometry, _, _, _, kinds = panel_case
    body = bodies.body("model1")
    rn, rb = body.nose_radius, body.base_radius
    eta0 = math.radians(90.0 - body.half_angle_deg)
    cap = 2 * math.pi * rn**2 * (1 - math.cos(eta0))
    base = math.pi * rb**2
    assert geometry.area[kinds == "nose"].sum() == pytest.approx(cap, rel=0.02)
    on_body = np.isin(geometry.component, pl.BODY_COMPONENTS)
    assert set(kinds[on_body]) == {"nose", "frustum", "flat"}
    assert set(kinds[~on_body]) == {"afterbody_frustum", "afterbody_flat"}
    # The base annulus left by the afterbody roots is at most the base disk.
    assert 0.0 < geometry.area[kinds == "flat"].sum() <= base * (1 + 1e-9)


def test_surface_cp_applies_leeward_and_wake_laws_where_they_belong(panel_case):
    _, _, _, s, wet, kinds = panel_case
    laws = law_set("modified_pm_base")
    cp = pl.surface_cp(s, kinds, wet, laws)
    lee = s <= 0.0
    kind_grid = np.broadcast_to(kinds, s.shape)
    pm = lee & np.isin(kind_grid, ("nose", "frustum"))
    assert cp[pm] == pytest.approx(li.prandtl_meyer_cp(-np.arcsin(s[pm]), MACH, GAMMA),
                                   rel=1e-14)
    hidden = ~lee & ~wet
    assert hidden.any()
    assert cp[hidden & (kind_grid != "nose") & (kind_grid != "frustum")] == pytest.approx(
        -1.0 / MACH**2, rel=1e-14)
    assert cp[wet] == pytest.approx(laws.cp_max * s[wet] ** 2, rel=1e-15)


def test_surface_cp_refuses_mismatched_shapes_and_unknown_kinds(panel_case):
    _, _, _, s, wet, kinds = panel_case
    laws = pl.LawSet.note(MACH, GAMMA)
    with pytest.raises(ValueError, match="wetted must have the shape"):
        pl.surface_cp(s, kinds, wet[0], laws)
    bad = kinds.copy()
    bad[0] = "fin"
    with pytest.raises(ValueError, match="kinds must be in"):
        pl.surface_cp(s, bad, wet, laws)


def test_partly_visible_faces_mix_lit_and_wake_laws_by_area(panel_case):
    _, _, _, s, wet, kinds = panel_case
    laws = law_set("base_pressure")
    facing = s > 0.0
    assert np.array_equal(pl.surface_cp_fraction(s, kinds, facing.astype(float), laws),
                          pl.surface_cp(s, kinds, facing, laws))
    half = pl.surface_cp_fraction(s, kinds, np.full(s.shape, 0.5), laws)
    lit = pl.surface_cp(s, kinds, facing, laws)
    dark = pl.surface_cp(s, kinds, np.zeros(s.shape, bool), laws)
    assert half[facing] == pytest.approx(0.5 * (lit[facing] + dark[facing]), rel=1e-15)
    assert np.array_equal(half[~facing], lit[~facing])
    with pytest.raises(ValueError, match="visible_fraction must be in"):
        pl.surface_cp_fraction(s, kinds, np.full(s.shape, 1.5), laws)


# --- the panel method under every preset against the exact body-alone theory -----------

PANEL_ALPHA = np.array([0.0, 10.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0])


@pytest.fixture(scope="module")
def panel_bodies():
    from trailblazer.aero import panel
    from trailblazer.geometry.mesh import PANEL_MESH

    laws = [law_set(n) for n in pl.PRESETS]
    out = {}
    for m in bodies.MODELS:
        b = bodies.body(m)
        geometry = panel.face_geometry(bodies.configuration_mesh(m, "body", *PANEL_MESH))
        args = (bodies.moment_center_x(m), b.base_area, b.base_diameter)
        out[m] = {rule: panel.coefficients_by_law(geometry, PANEL_ALPHA, laws, *args,
                                                  shadow=rule)
                  for rule in ("fraction", "centroid")}
    return out


@pytest.mark.parametrize("m", bodies.MODELS)
@pytest.mark.parametrize("name", list(pl.PRESETS))
def test_panel_under_each_law_matches_the_exact_body_alone_theory(panel_bodies, m, name):
    # The figure mesh (PANEL_MESH) against the exact theory of aero.body_laws, the error
    # measure of tests/test_panel.py (largest error over alpha relative to the peak): the
    # 0.5 % target of the note's law holds for every law (worst measured 0.19 %, the
    # tangent wedge's Cm; CA 0.13 % for all, the faceted nose). The body alone is convex:
    # both shadow rules give the same loads.
    from trailblazer.aero.convergence import max_relative_error

    exact = model(m, PANEL_ALPHA, law_set(name))
    for rule in ("fraction", "centroid"):
        errors = max_relative_error(panel_bodies[m][rule][name], exact)
        assert max(errors.values()) < 5e-3, (rule, errors)


def test_panel_spread_brackets_every_law_and_matches_the_exact_spread():
    # The band of Figs. 5-7 on the body alone: the spread of the exact theory over the laws
    # (aero.body_laws), to the same 0.5 % of each coefficient's peak as each law alone.
    from trailblazer.note import law_study

    alpha = np.array([0.0, 20.0, 60.0, 100.0, 140.0, 180.0])
    spread = law_study.panel_spread("model2", "body", alpha)
    exact = np.array([[getattr(model("model2", alpha, law_set(n)), q) for n in pl.PRESETS]
                      for q in ("CN", "CA", "Cm")])
    for i, q in enumerate(("CN", "CA", "Cm")):
        peak = np.abs(exact[i]).max()
        assert np.abs(spread[f"{q}_min"] - exact[i].min(axis=0)).max() < 5e-3 * peak
        assert np.abs(spread[f"{q}_max"] - exact[i].max(axis=0)).max() < 5e-3 * peak
        values = np.array([spread["by_law"][n][q] for n in pl.PRESETS])
        assert np.array_equal(spread[f"{q}_min"], values.min(axis=0))


def test_afterbody_effects_of_the_note_law_are_the_panel_default():
    # The note's law through afterbody_effects equals the default panel method (laws=None)
    # at the same angles: maxima on the grid, |CA| at the given angle.
    from trailblazer.aero import panel
    from trailblazer.note import law_study

    mesh = (24, 12)
    effects = law_study.afterbody_effects("model1", 180.0, mesh=mesh, peak_range_deg=(70, 90),
                                          step_deg=5.0)["note"]
    b = bodies.body("model1")
    args = (law_set("note").cp_max, bodies.moment_center_x("model1"), b.base_area,
            b.base_diameter)
    grid = np.arange(70.0, 90.1, 5.0)
    cn = {c: panel.coefficients(bodies.configuration_mesh("model1", c, *mesh), grid, *args)["CN"]
          for c in ("body", "nozzle_antenna")}
    assert effects["cn_max_body"] == cn["body"].max()
    assert effects["alpha_cn_max_nozzle_antenna_deg"] == grid[np.argmax(cn["nozzle_antenna"])]
    assert effects["cn_max_increase_percent"] == pytest.approx(
        100 * (cn["nozzle_antenna"].max() / cn["body"].max() - 1), rel=1e-12)
    ca = panel.coefficients(bodies.configuration_mesh("model1", "nozzle", *mesh), 180.0, *args)
    assert effects["abs_ca"]["nozzle"] == abs(ca["CA"])
