"""Tests of trailblazer.aero.newtonian against closed forms, limits, pygasflow and brute force."""

import numpy as np
import pytest

from trailblazer.aero.newtonian import (
    PressureLaw,
    base_disk,
    body_alone,
    cone_frustum,
    impact_cp,
    ring_integrals,
    sphere_cone_coefficients,
    sphere_segment,
)
from trailblazer.flow.gasdynamics import cp_max

THETA_DEG = 9.0
MODELS = {  # bluntness R_n/R_b and moment centre in base diameters aft of the nose (Table I)
    "model1": (0.660, 0.662),
    "model2": (0.324, 1.252),
}
AIR = PressureLaw.note(6.8, 1.4)
HELIUM = PressureLaw.note(21.2, 5.0 / 3.0)


def model(name, alpha_deg, law=AIR):
    bluntness, xm_d = MODELS[name]
    return body_alone(alpha_deg, half_angle_deg=THETA_DEG, nose_radius=bluntness,
                      base_radius=1.0, moment_center_x=2.0 * xm_d, law=law)


# ---------------------------------------------------------------- brute-force reference
def _profile(bluntness, theta_deg, rb=1.0):
    """Meridian profile segments x(t), r(t), t in [0, 1], written independently."""
    th = np.radians(theta_deg)
    rn = bluntness * rb
    eta0 = np.pi / 2 - th
    xt, rt = rn * (1 - np.sin(th)), rn * np.cos(th)
    length = xt + (rb - rt) / np.tan(th)
    segs = [
        (lambda t: rn - rn * np.cos(eta0 * t), lambda t: rn * np.sin(eta0 * t), "nose"),
        (lambda t: xt + t * (length - xt), lambda t: rt + t * (rb - rt), "cone"),
        (lambda t: length + 0 * t, lambda t: rb * (1 - t), "base"),
    ]
    return segs, length


def brute_force(bluntness, alpha_deg, xm, k_nose, k_cone, k_base, n_t=600, n_phi=900):
    """Midpoint rule over the surface with normals from a numerical cross product."""
    segs, length = _profile(bluntness, THETA_DEG)
    a = np.radians(alpha_deg)
    u = np.array([np.cos(a), 0.0, np.sin(a)])  # free-stream direction, x aft, z up
    phi = (np.arange(n_phi) + 0.5) * 2 * np.pi / n_phi
    dphi = 2 * np.pi / n_phi
    t = (np.arange(n_t) + 0.5) / n_t
    dt = 1.0 / n_t
    h = 1e-6
    force = np.zeros(3)
    moment_y = 0.0
    for (fx, fr, _name), k in zip(segs, (k_nose, k_cone, k_base), strict=True):
        x, r = fx(t), fr(t)
        xp, rp = (fx(t + h) - fx(t - h)) / (2 * h), (fr(t + h) - fr(t - h)) / (2 * h)
        X, PH = np.meshgrid(x, phi, indexing="ij")
        R = np.meshgrid(r, phi, indexing="ij")[0]
        XP = np.meshgrid(xp, phi, indexing="ij")[0]
        RP = np.meshgrid(rp, phi, indexing="ij")[0]
        pts = np.stack([X, R * np.cos(PH), R * np.sin(PH)], axis=-1)
        d_t = np.stack([XP, RP * np.cos(PH), RP * np.sin(PH)], axis=-1)
        d_phi = np.stack([0 * X, -R * np.sin(PH), R * np.cos(PH)], axis=-1)
        nvec = np.cross(d_t, d_phi)
        area = np.linalg.norm(nvec, axis=-1)
        n = nvec / area[..., None]
        # orient outward: away from an interior point on the axis
        inside = np.array([0.5 * length, 0.0, 0.0])
        flip = np.sum(n * (pts - inside), axis=-1) < 0
        n[flip] *= -1
        sin_d = -(n @ u)
        cp = k * np.where(sin_d > 0, sin_d**2, 0.0)
        df = -(cp * area * dt * dphi)[..., None] * n
        force += df.sum(axis=(0, 1))
        moment_y += np.sum(pts[..., 2] * df[..., 0] - (pts[..., 0] - xm) * df[..., 2])
    aref, dref = np.pi, 2.0
    return force[2] / aref, force[0] / aref, moment_y / (aref * dref)


@pytest.mark.parametrize("name", ["model1", "model2"])
def test_body_alone_matches_brute_force_quadrature(name):
    """Exact result vs an independent surface midpoint rule at 20 angles, to 1e-4."""
    bluntness, xm_d = MODELS[name]
    angles = np.array([0, 4.5, 9, 13, 25, 40, 55, 70, 81, 90, 95, 99, 110, 125, 140,
                       155, 168, 171, 175, 180.0])
    exact = model(name, angles)
    for i, a in enumerate(angles):
        cn, ca, cm = brute_force(bluntness, a, 2 * xm_d, AIR.nose, AIR.cone, AIR.base)
        assert exact.CN[i] == pytest.approx(cn, abs=1e-4), a
        assert exact.CA[i] == pytest.approx(ca, abs=1e-4), a
        assert exact.Cm[i] == pytest.approx(cm, abs=1e-4), a


# ---------------------------------------------------------------- closed forms and limits
def test_flat_disk_at_180_gives_minus_cp_max():
    k = float(cp_max(6.8, 1.4))
    disk = base_disk([180.0, 90.0, 0.0], radius=1.0, ref_area=np.pi, cp_max=k)
    assert disk.CA[0] == pytest.approx(-k, rel=1e-14)
    assert disk.CA[1] == pytest.approx(0.0, abs=1e-15)
    assert disk.CA[2] == 0.0
    assert np.all(disk.CN == 0) and np.all(disk.Cm == 0)


@pytest.mark.parametrize("name", ["model1", "model2"])
def test_body_at_180_sees_only_its_base(name):
    """At 180 deg only the flat base is wetted: CA = -Cp,max, CN = Cm = 0 (p. 5)."""
    r = model(name, [180.0])
    assert r.CA[0] == pytest.approx(-AIR.base, rel=1e-12)
    assert abs(r.CN[0]) < 1e-12 and abs(r.Cm[0]) < 1e-12


def test_hemisphere_limit_gives_half_cp_max():
    """Bluntness 1 with a vanishing half angle: a hemisphere-cylinder nose, CA = Cp,max/2."""
    k = float(cp_max(6.8, 1.4))
    law = PressureLaw(nose=k, cone=2.0, base=k)
    r = body_alone([0.0], half_angle_deg=1e-4, nose_radius=1.0, base_radius=1.0,
                   moment_center_x=0.0, law=law)
    assert r.CA[0] == pytest.approx(k / 2, rel=1e-9)


@pytest.mark.parametrize("name", ["model1", "model2"])
def test_ca_at_zero_alpha_closed_form(name):
    """CA(0) = K/2 (Rn/Rb)^2 (1 - sin^4 theta) + 2 sin^2 theta (1 - (rt/Rb)^2)."""
    bluntness, _ = MODELS[name]
    th = np.radians(THETA_DEG)
    rt = bluntness * np.cos(th)
    expected = (AIR.nose / 2 * bluntness**2 * (1 - np.sin(th) ** 4)
                + 2 * np.sin(th) ** 2 * (1 - rt**2))
    assert model(name, [0.0]).CA[0] == pytest.approx(expected, rel=1e-12)


def test_full_sphere_force_independent_of_alpha():
    """A whole sphere (cap half angle 180 deg): CD = K/2 on its frontal area at any alpha."""
    alpha = np.linspace(0, 180, 19)
    s = sphere_segment(alpha, radius=1.0, cap_half_angle_deg=180.0, center_x=1.0,
                       moment_center_x=1.0, ref_area=np.pi, ref_length=2.0, cp_max=1.8)
    a = np.radians(alpha)
    drag = s.CA * np.cos(a) + s.CN * np.sin(a)
    lift = s.CN * np.cos(a) - s.CA * np.sin(a)
    assert np.allclose(drag, 0.9, atol=1e-10)
    assert np.allclose(lift, 0.0, atol=1e-10)
    assert np.allclose(s.Cm, 0.0, atol=1e-15)


def test_ring_integrals_against_numerical_quadrature():
    phi = (np.arange(200000) + 0.5) * 2 * np.pi / 200000
    for a, b in [(0.3, 0.0), (-0.2, 0.0), (0.1, 0.5), (-0.1, 0.5), (0.7, 0.2), (-0.7, 0.2),
                 (0.0, 1.0)]:
        f = np.maximum(a - b * np.sin(phi), 0) ** 2
        p0, p1 = ring_integrals(a, b)
        assert p0 == pytest.approx(f.mean() * 2 * np.pi, abs=1e-9)
        assert p1 == pytest.approx((f * np.sin(phi)).mean() * 2 * np.pi, abs=1e-9)


def test_sharp_cone_against_pygasflow_0_to_85_deg():
    """Bluntness -> 0: CN, CA of the impact-theory sharp cone agree with pygasflow."""
    newton = pytest.importorskip("pygasflow.atd.newton.sharp_cone")
    alpha = np.linspace(0.0, 85.0, 86)
    with np.errstate(invalid="ignore"):
        ref = newton.sharp_cone_solver(1.0, np.radians(THETA_DEG), np.radians(alpha), 0.0,
                                       to_dict=True)
    for bluntness in (0.0, 1e-7):
        ours = body_alone(alpha, half_angle_deg=THETA_DEG, nose_radius=bluntness,
                          base_radius=1.0, moment_center_x=0.0, law=PressureLaw(2.0, 2.0, 2.0))
        assert np.allclose(ours.CN, ref["CN"], atol=1e-9)
        assert np.allclose(ours.CA, ref["CA"], atol=1e-9)


def test_sharp_cone_center_of_pressure_closed_form():
    """Sharp impact-theory cone: x_cp = (2/3) l / cos^2(theta) from the apex (any alpha
    below theta_c + 90 deg while only the cone is loaded)."""
    th = np.radians(THETA_DEG)
    length = 1.0 / np.tan(th)
    alpha = np.array([1.0, 5.0, 9.0, 30.0, 60.0, 85.0])
    c = cone_frustum(alpha, half_angle_deg=THETA_DEG, x_start=0.0, r_start=0.0, r_end=1.0,
                     moment_center_x=0.0, ref_area=np.pi, ref_length=2.0)
    xcp = -c.Cm / c.CN * 2.0
    assert np.allclose(xcp, 2.0 / 3.0 * length / np.cos(th) ** 2, rtol=1e-12)


def test_small_alpha_is_linear_and_odd():
    """CN and Cm are odd and CA even about alpha = 0 to first order (axisymmetry)."""
    r = model("model1", [0.0, 1e-3, 2e-3])
    assert r.CN[2] == pytest.approx(2 * r.CN[1], rel=1e-5)
    assert r.Cm[2] == pytest.approx(2 * r.Cm[1], rel=1e-5)
    assert r.CA[1] - r.CA[0] == pytest.approx(0.25 * (r.CA[2] - r.CA[0]), rel=1e-3, abs=1e-14)


@pytest.mark.parametrize("name", ["model1", "model2"])
@pytest.mark.parametrize("edge", [THETA_DEG, 90.0 - THETA_DEG, 90.0, 90.0 + THETA_DEG,
                                  180.0 - THETA_DEG])
def test_continuity_across_shadow_transitions(name, edge):
    """Every coefficient and every component is continuous where a part enters the shadow."""
    eps = 1e-7
    r = model(name, [edge - eps, edge, edge + eps])
    for part in [r, *r.components.values()]:
        for key in ("CN", "CA", "Cm"):
            v = part[key]
            assert abs(v[0] - v[1]) < 1e-5 and abs(v[2] - v[1]) < 1e-5, (part, key)


@pytest.mark.parametrize("name", ["model1", "model2"])
def test_components_sum_and_shadow_limits(name):
    alpha = np.linspace(0, 180, 181)
    r = model(name, alpha)
    parts = r.components
    for key in ("CN", "CA", "Cm"):
        total = sum(p[key] for p in parts.values())
        assert np.allclose(total, r[key], atol=1e-15)
    # base wetted only above 90 deg; cone windward ray faces the flow while alpha < 180 - theta
    assert np.all(parts["base"].CA[alpha <= 90] == 0)
    assert np.all(parts["base"].CA[alpha > 90] < 0)
    assert np.all(np.abs(parts["cone"].CN[alpha >= 180 - THETA_DEG]) < 1e-12)
    assert np.all(parts["cone"].CN[(alpha > 0) & (alpha < 180 - THETA_DEG)] > 0)
    # nose cap (normals within 81 deg of -x) is fully shadowed beyond 90 + 81 deg
    assert np.all(np.abs(parts["nose"].CA[alpha >= 171]) < 1e-12)


def test_helium_law_scales_nose_and_base_only():
    a = np.linspace(0, 56, 15)
    air, he = model("model1", a, AIR), model("model1", a, HELIUM)
    ratio = HELIUM.nose / AIR.nose
    assert np.allclose(he.components["nose"].CN, ratio * air.components["nose"].CN)
    assert np.allclose(he.components["cone"].CN, air.components["cone"].CN)


def test_sphere_cone_adapter_reads_attributes():
    class Body:
        half_angle_deg, nose_radius, base_radius = 9.0, 0.66, 1.0

    a = sphere_cone_coefficients(Body(), [20.0], law=AIR, moment_center_x=1.324)
    b = model("model1", [20.0])
    assert a.CN[0] == b.CN[0] and a.Cm[0] == b.Cm[0]


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("alpha", [-0.1, 180.5, np.nan, [0.0, 200.0]])
def test_bad_alpha_raises(alpha):
    with pytest.raises(ValueError, match="alpha_deg"):
        model("model1", alpha)


@pytest.mark.parametrize("mach,gamma,word", [(1.0, 1.4, "mach"), (0.5, 1.4, "mach"),
                                             (6.8, 1.0, "gamma"), (6.8, 0.9, "gamma"),
                                             (np.nan, 1.4, "mach"), (6.8, np.nan, "gamma")])
def test_bad_gas_raises(mach, gamma, word):
    with pytest.raises(ValueError, match=word):
        PressureLaw.note(mach, gamma)


def test_bad_geometry_raises():
    with pytest.raises(ValueError, match="half_angle_deg"):
        body_alone([0.0], half_angle_deg=95.0, nose_radius=0.5, base_radius=1.0,
                   moment_center_x=1.0, law=AIR)
    with pytest.raises(ValueError, match="nose_radius"):
        body_alone([0.0], half_angle_deg=9.0, nose_radius=1.5, base_radius=1.0,
                   moment_center_x=1.0, law=AIR)
    with pytest.raises(ValueError, match="base_radius"):
        body_alone([0.0], half_angle_deg=9.0, nose_radius=0.5, base_radius=-1.0,
                   moment_center_x=1.0, law=AIR)


@pytest.mark.parametrize("bad", [3.0, 0.0, -1.0])
def test_impact_cp_rejects_cp_max_outside_newtonian_limit(bad):
    # Same bound as panel.pressure_coefficients: 0 < cp_max <= 2.
    with pytest.raises(ValueError, match=r"cp_max must be in \[1e-12, 2.0\]"):
        impact_cp(0.5, bad)
    assert impact_cp(0.5, 2.0) == pytest.approx(0.5)  # 2 sin^2, sin = 0.5
