"""Tests of the Newtonian panel method and its ray-cast shadowing (trailblazer.aero.panel).

Every number is checked against something independent: closed forms (sphere, flat disk,
cube, two disks), another library (pygasflow's sharp cone, Wells and Armstrong 1962), the
exact body-alone theory of trailblazer.aero.newtonian, and the geometric free-stream shadow
boundary of trailblazer.geometry.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trailblazer.aero.newtonian import PressureLaw, sphere_cone_coefficients
from trailblazer.aero.panel import (
    coefficients,
    face_geometry,
    flow_direction,
    max_relative_error,
    onset_alpha_deg,
    pressure_coefficients,
    richardson_extrapolate,
    wetted_mask,
)
from trailblazer.geometry.mesh import TriMesh
from trailblazer.geometry.raycast import occluded
from trailblazer.note.bodies import body, configuration, configuration_mesh, moment_center_x

CP_MAX = 1.8  # any value in (0, 2]: the closed forms scale with it
ALPHA = np.array([0.0, 5.0, 20.0, 45.0, 70.0, 90.0, 110.0, 135.0, 160.0, 175.0, 180.0])


# --- small test meshes (surfaces of revolution about x, faces counter-clockwise outside) ---

def revolve_profile(x, r, law, component, n_around=64):
    """Mesh of the surface swept by the profile (x, r) about the x axis, listed nose to base.

    Points with r = 0 become single poles. Faces are outward for a profile that runs with
    the solid on its right (nose to base on the outside, base back to the axis).
    """
    x = np.asarray(x, dtype=float)
    r = np.where(np.abs(np.asarray(r, dtype=float)) < 1e-12, 0.0, np.asarray(r, dtype=float))
    phi = 2.0 * np.pi * np.arange(n_around) / n_around
    vertices, rings = [], []
    for xi, ri in zip(x, r, strict=True):
        if ri == 0.0:
            rings.append(np.full(n_around, len(vertices)))
            vertices.append((xi, 0.0, 0.0))
        else:
            rings.append(len(vertices) + np.arange(n_around))
            vertices.extend((xi, ri * np.cos(p), ri * np.sin(p)) for p in phi)
    faces = []
    for lo, hi in zip(rings[:-1], rings[1:], strict=True):
        lo1, hi1 = np.roll(lo, -1), np.roll(hi, -1)
        for tri in (np.column_stack([lo, lo1, hi1]), np.column_stack([lo, hi1, hi])):
            keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
            faces.append(tri[keep])
    faces = np.vstack(faces)
    return TriMesh(np.array(vertices), faces, np.full(len(faces), law),
                   np.full(len(faces), component))


def merge(*meshes):
    offset, vertices, faces, law, comp = 0, [], [], [], []
    for m in meshes:
        vertices.append(m.vertices)
        faces.append(m.faces + offset)
        law.append(m.law)
        comp.append(m.component)
        offset += len(m.vertices)
    return TriMesh(np.vstack(vertices), np.vstack(faces), np.concatenate(law),
                   np.concatenate(comp))


def sphere(radius=1.0, n_around=128, n_along=64, center_x=1.0):
    eta = np.linspace(0.0, np.pi, n_along + 1)
    return revolve_profile(center_x - radius * np.cos(eta), radius * np.sin(eta),
                           "modified", "sphere", n_around)


def disk(radius, x, component, n_around=64, n_rings=8, facing="forward"):
    """Flat disk in the plane x = const; normal -x ("forward") or +x ("aft")."""
    r = np.linspace(0.0, radius, n_rings + 1)
    if facing == "aft":
        r = r[::-1]
    return revolve_profile(np.full_like(r, x), r, "modified", component, n_around)


def polygon_area(radius, n_around):
    """Area of the regular n-gon inscribed in a circle (the meshed disk)."""
    return 0.5 * n_around * radius**2 * math.sin(2.0 * math.pi / n_around)


def cube(side=1.0):
    """Axis-aligned cube [0, s]^3 - s/2 in y, z, impact law, 12 outward triangles."""
    h = side / 2.0
    v = np.array([[x, y, z] for x in (0.0, side) for y in (-h, h) for z in (-h, h)])
    # vertex index = 4 ix + 2 iy + iz
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    faces = []
    for a, b, c, d in quads:
        faces += [(a, b, c), (a, c, d)]
    faces = np.array(faces)
    # orient outward: normal . (centroid - centre) > 0
    centre = np.array([h, 0.0, 0.0])
    p = v[faces]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    flip = np.einsum("ij,ij->i", n, p.mean(axis=1) - centre) < 0
    faces[flip] = faces[flip][:, ::-1]
    return TriMesh(v, faces, np.full(12, "impact"), np.full(12, "cube"))


# --- closed forms ---

def test_flow_direction_convention():
    # alpha = 0: from the nose to the base (+x); 90 deg: +z; 180 deg: onto the base (-x).
    np.testing.assert_allclose(flow_direction(0.0), [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(flow_direction(90.0), [0.0, 0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(flow_direction(180.0), [-1.0, 0.0, 0.0], atol=1e-15)


def test_sphere_drag_is_half_cp_max_and_no_lift_at_every_alpha():
    # Modified Newtonian sphere: the wetted hemisphere gives CD = Cp,max / 2 on pi R^2,
    # along the flow at every alpha; in body axes CA = CD cos(alpha), CN = CD sin(alpha).
    m = sphere()
    r = coefficients(m, ALPHA, CP_MAX, 1.0, np.pi, 2.0)
    a = np.radians(ALPHA)
    drag = r["CA"] * np.cos(a) + r["CN"] * np.sin(a)
    lift = r["CN"] * np.cos(a) - r["CA"] * np.sin(a)
    # faceting: 128 x 64 facets give about 6e-4 relative error
    np.testing.assert_allclose(drag, CP_MAX / 2.0, rtol=2e-3)
    np.testing.assert_allclose(lift, 0.0, atol=2e-3 * CP_MAX)
    np.testing.assert_allclose(r["Cm"], 0.0, atol=1e-4)  # pressure acts through the centre
    np.testing.assert_allclose(r["wetted_fraction"], 0.5, atol=0.02)


def test_hemisphere_ca_at_zero_and_flat_face_at_180():
    # Hemisphere nose (x in [0, 1]) closed by a flat disk facing aft at x = 1.
    eta = np.linspace(0.0, np.pi / 2.0, 49)
    n = 128
    cap = revolve_profile(1.0 - np.cos(eta), np.sin(eta), "modified", "cap", n)
    base = disk(1.0, 1.0, "base", n_around=n, facing="aft")
    m = merge(cap, base)
    r = coefficients(m, [0.0, 120.0, 180.0], CP_MAX, 0.5, np.pi, 2.0)
    assert r["CA"][0] == pytest.approx(CP_MAX / 2.0, rel=2e-3)
    assert r["CN"][0] == pytest.approx(0.0, abs=1e-12)
    # flat disk: CA = -Cp,max cos^2(alpha) on the polygon area, exactly
    s = polygon_area(1.0, n)
    base_ca = np.array(r["components"]["base"]["CA"]) * np.pi / s
    np.testing.assert_allclose(base_ca[1:], -CP_MAX * np.cos(np.radians([120.0, 180.0]))**2,
                               rtol=1e-12)
    np.testing.assert_allclose(r["components"]["base"]["CN"], 0.0, atol=1e-12)
    assert r["components"]["cap"]["wetted_fraction"][2] == 0.0


def test_forward_disk_alone_closed_form():
    # One-sided disk, normal -x: CA = Cp,max cos^2(alpha) for alpha < 90 deg, 0 beyond.
    n = 96
    m = disk(0.5, 0.0, "disk", n_around=n)
    s = polygon_area(0.5, n)
    r = coefficients(m, ALPHA, CP_MAX, 0.0, s, 1.0)
    a = np.radians(ALPHA)
    expected = np.where(ALPHA < 90.0, CP_MAX * np.cos(a) ** 2, 0.0)
    np.testing.assert_allclose(r["CA"], expected, atol=1e-12)
    np.testing.assert_allclose(r["CN"], 0.0, atol=1e-12)


@pytest.mark.parametrize(("alpha", "ca", "cn"), [(0.0, 2.0, 0.0), (45.0, 1.0, 1.0),
                                                (90.0, 0.0, 2.0), (135.0, -1.0, 1.0)])
def test_cube_face_on_and_edge_on(alpha, ca, cn):
    # Impact law on a unit cube, reference area one face. Face-on: Cp = 2 on one face.
    # At 45 deg two faces each see sin^2(delta) = 1/2, Cp = 1.
    r = coefficients(cube(), alpha, 2.0, 0.5, 1.0, 1.0)
    assert r["CA"] == pytest.approx(ca, abs=1e-12)
    assert r["CN"] == pytest.approx(cn, abs=1e-12)
    assert r["Cm"] == pytest.approx(0.0, abs=1e-12)  # forces through the centre


def test_sharp_cone_matches_pygasflow():
    # Another library: pygasflow's Newtonian sharp cone (Wells and Armstrong 1962, NASA TR
    # R-127, the note's ref. 6), impact law, reference area pi Rb^2.
    from pygasflow.atd.newton import sharp_cone_solver

    theta = math.radians(10.0)
    length = 1.0 / math.tan(theta)
    x = np.linspace(0.0, length, 61)
    cone = revolve_profile(x, x * math.tan(theta), "impact", "cone", 192)
    base = disk(1.0, length, "base", n_around=192, facing="aft")
    # over the whole range: beyond 90 deg the base meets the flow first, the cone's lee
    # grows, and at 180 - theta and beyond the cone is wholly in the lee (CN = CA = 0)
    alpha = np.array([0.0, 5.0, 10.0, 20.0, 40.0, 60.0, 80.0, 90.0, 100.0, 120.0, 135.0,
                      150.0, 165.0, 170.0, 175.0, 180.0])
    r = coefficients(merge(cone, base), alpha, CP_MAX, 0.0, np.pi, 1.0)
    with np.errstate(all="ignore"):
        ref = sharp_cone_solver(1.0, theta, np.radians(alpha), to_dict=True)
    np.testing.assert_allclose(r["components"]["cone"]["CN"], ref["CN"], atol=1e-3)
    np.testing.assert_allclose(r["components"]["cone"]["CA"], ref["CA"], atol=1e-3)


def test_sharp_cone_small_alpha_closed_form():
    # Impact theory, alpha <= theta: CN = cos^2(theta) sin(2 alpha),
    # CA = 2 sin^2(theta) + sin^2(alpha) (1 - 3 sin^2(theta)) (e.g. Bertin, Hypersonic
    # Aerothermodynamics, 1994, sect. 6.3).
    theta = math.radians(15.0)
    length = 1.0 / math.tan(theta)
    x = np.linspace(0.0, length, 41)
    cone = revolve_profile(x, x * math.tan(theta), "impact", "cone", 256)
    alpha = np.array([0.0, 5.0, 10.0, 15.0])
    r = coefficients(cone, alpha, CP_MAX, 0.0, np.pi, 1.0)
    a = np.radians(alpha)
    s2 = math.sin(theta) ** 2
    np.testing.assert_allclose(r["CN"], math.cos(theta) ** 2 * np.sin(2 * a), atol=2e-4)
    np.testing.assert_allclose(r["CA"], 2 * s2 + np.sin(a) ** 2 * (1 - 3 * s2), atol=2e-4)


# --- shadowing ---

def two_disks(n_rings=8):
    big = disk(1.0, 0.0, "big", n_around=96, n_rings=8)
    small = disk(0.3, 1.0, "small", n_around=96, n_rings=n_rings)
    return merge(big, small)


def test_small_disk_behind_big_disk_is_shadowed_at_zero_and_loaded_at_60():
    m = two_disks()
    r = coefficients(m, [0.0, 60.0], CP_MAX, 0.0, np.pi, 1.0)
    small = r["components"]["small"]
    assert small["CA"][0] == 0.0 and small["wetted_fraction"][0] == 0.0
    # At 60 deg every upstream ray from the small disk passes outside the big one
    # (|z - tan 60| >= tan 60 - 0.3 > 1), so it is fully loaded: Cp,max cos^2(60) A / S.
    assert small["wetted_fraction"][1] == pytest.approx(1.0)
    expected = CP_MAX * 0.25 * polygon_area(0.3, 96) / np.pi
    assert small["CA"][1] == pytest.approx(expected, rel=1e-12)
    # the big disk is never shadowed
    np.testing.assert_allclose(r["components"]["big"]["wetted_fraction"], 1.0)
    # without shadowing the small disk is loaded at 0 deg as well
    r0 = coefficients(m, 0.0, CP_MAX, 0.0, np.pi, 1.0, shadowing=False)
    assert r0["components"]["small"]["CA"] == pytest.approx(
        CP_MAX * polygon_area(0.3, 96) / np.pi, rel=1e-12)


def test_two_disk_onset_converges_to_closed_form():
    # The first small-disk point that sees past the big disk's rim is its edge at -z:
    # tan(alpha) = (1 - 0.3) / 1, alpha* = 34.99 deg. Face centroids lie inside the edge,
    # so the centroid rule's onset is above alpha* and approaches it as the rings get finer.
    exact = math.degrees(math.atan(0.7))
    coarse = onset_alpha_deg(two_disks(4), "small", tol_deg=1e-3, shadow="centroid")
    fine = onset_alpha_deg(two_disks(32), "small", tol_deg=1e-3, shadow="centroid")
    assert exact < fine < coarse
    assert fine - exact < 0.1 * (coarse - exact) + 0.05
    assert fine == pytest.approx(exact, abs=0.3)
    # The fraction rule tests vertices; the rim vertex at -z of both 96-gons lies on the
    # true rims, so the onset is the closed form on any ring count (to the bisection tol).
    for n_rings in (4, 8):
        assert onset_alpha_deg(two_disks(n_rings), "small", tol_deg=1e-3) == pytest.approx(
            exact, abs=2e-3)


def _lens_area(r1, r2, d):
    """Area common to two circles of radii r1, r2 with centres d apart (closed form)."""
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r2 - r1):
        return math.pi * min(r1, r2) ** 2
    a = (r1 * r1 * math.acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1))
         + r2 * r2 * math.acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2)))
    return a - 0.5 * math.sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2))


@pytest.mark.parametrize("alpha", [38.0, 42.0, 46.0])
def test_partly_shadowed_disk_converges_at_second_order(alpha):
    # The small disk 1 behind the big one sees past it where y^2 + (z - tan alpha)^2 > 1: the
    # hidden part is the lens of the small disk (r = 0.3) and a unit circle tan(alpha) away.
    visible = 1.0 - _lens_area(0.3, 1.0, math.tan(math.radians(alpha))) / (math.pi * 0.09)
    errors = []
    for n_around, n_rings in ((64, 4), (128, 8), (256, 16)):
        m = merge(disk(1.0, 0.0, "big", n_around=n_around, n_rings=n_rings),
                  disk(0.3, 1.0, "small", n_around=n_around, n_rings=n_rings))
        r = coefficients(m, alpha, CP_MAX, 0.0, np.pi, 1.0)
        errors.append(abs(r["components"]["small"]["wetted_fraction"] - visible))
    assert errors[2] < 2e-4
    assert errors[0] / errors[1] > 3.0 and errors[1] / errors[2] > 3.0  # ratio 4: h^2


def test_raycast_single_triangle():
    # A ray along +x from points behind a triangle in the plane x = 1.
    verts = np.array([[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 0.0, 1.0]])
    faces = np.array([[0, 1, 2]])
    pts = np.array([[0.0, 0.2, 0.2],    # behind, inside the projection: hit
                    [0.0, 0.8, 0.8],    # outside the triangle's projection: miss
                    [2.0, 0.2, 0.2]])   # beyond the triangle (ray goes away): miss
    np.testing.assert_array_equal(occluded(pts, [1.0, 0.0, 0.0], verts, faces),
                                  [True, False, False])


def test_shadowing_changes_nothing_on_a_convex_body():
    m = configuration_mesh("model1", "body", 48, 24)
    on = coefficients(m, ALPHA, CP_MAX, 0.3, 2.0, 1.6)
    off = coefficients(m, ALPHA, CP_MAX, 0.3, 2.0, 1.6, shadowing=False)
    for key in ("CN", "CA", "Cm"):
        np.testing.assert_array_equal(on[key], off[key])


def test_afterbody_shadowing_matches_brute_force_ray_casting():
    # The grid-accelerated ray casting against a plain all-pairs Moller-Trumbore loop.
    m = configuration_mesh("model2", "nozzle_antenna", 24, 12)
    g = face_geometry(m)
    v0, v1, v2 = (g.vertices[g.faces[:, k]] for k in range(3))
    e1, e2 = v1 - v0, v2 - v0
    for alpha in (0.0, 15.0, 40.0, 100.0, 170.0):
        d = -flow_direction(alpha)
        facing = -(g.normal @ -d) > 0.0
        idx = np.nonzero(facing)[0]
        fast = occluded(g.centroid[idx], d, g.vertices, g.faces, self_faces=idx)
        brute = np.zeros(len(idx), dtype=bool)
        pvec = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, pvec)
        ok = np.abs(det) > 1e-14
        for k, i in enumerate(idx):
            tvec = g.centroid[i] - v0
            u = np.einsum("ij,ij->i", tvec, pvec) / np.where(ok, det, 1.0)
            qvec = np.cross(tvec, e1)
            v = (qvec @ d) / np.where(ok, det, 1.0)
            t = np.einsum("ij,ij->i", e2, qvec) / np.where(ok, det, 1.0)
            hit = ok & (u >= -1e-9) & (v >= -1e-9) & (u + v <= 1 + 1e-9) & (t > 1e-9)
            hit[i] = False
            brute[k] = hit.any()
        np.testing.assert_array_equal(fast, brute)


# --- symmetry ---

def test_fore_aft_symmetric_cylinder():
    # A cylinder with two flat ends, moment centre at mid-length: mirroring x maps alpha to
    # 180 - alpha, so CN(180 - a) = CN(a), CA(180 - a) = -CA(a), Cm(180 - a) = -Cm(a).
    n = 64
    front = disk(0.5, 0.0, "end", n_around=n)
    wall = revolve_profile(np.linspace(0.0, 2.0, 9), np.full(9, 0.5), "impact", "wall", n)
    back = disk(0.5, 2.0, "end", n_around=n, facing="aft")
    m = merge(front, wall, back)
    alpha = np.linspace(0.0, 180.0, 37)
    r = coefficients(m, alpha, CP_MAX, 1.0, 1.0, 1.0)
    mirror = coefficients(m, 180.0 - alpha, CP_MAX, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(mirror["CN"], r["CN"], atol=1e-12)
    np.testing.assert_allclose(mirror["CA"], -r["CA"], atol=1e-12)
    np.testing.assert_allclose(mirror["Cm"], -r["Cm"], atol=1e-12)


@pytest.mark.parametrize("config", ["body", "nozzle_antenna"])
def test_axisymmetric_bodies_have_no_normal_force_at_0_and_180(config):
    m = configuration_mesh("model1", config, 48, 24)
    r = coefficients(m, [0.0, 180.0], CP_MAX, 0.5, 2.0, 1.6)
    np.testing.assert_allclose(r["CN"], 0.0, atol=1e-12)
    np.testing.assert_allclose(r["Cm"], 0.0, atol=1e-12)


# --- the body alone against the exact theory ---

@pytest.mark.parametrize("model", ["model1", "model2"])
def test_body_alone_matches_exact_theory_and_converges(model):
    b = body(model)
    xm = moment_center_x(model)
    law = PressureLaw.note(6.8, 1.4)
    alpha = np.linspace(0.0, 180.0, 37)
    exact = sphere_cone_coefficients(b, alpha, law=law, moment_center_x=xm)
    errors = []
    for n_around, n_along in ((48, 24), (96, 48)):
        m = configuration_mesh(model, "body", n_around, n_along)
        r = coefficients(m, alpha, law.nose, xm, b.base_area, b.base_diameter)
        errors.append(max(np.abs(r[k] - exact[k]).max() / np.abs(exact[k]).max()
                          for k in ("CN", "CA", "Cm")))
    assert errors[1] < 5e-3  # the 0.5 % target at the figure mesh
    assert errors[0] / errors[1] > 3.0  # second order in the facet size (ratio 4)


def test_signs_match_newtonian_module():
    b = body("model1")
    xm = moment_center_x("model1")
    law = PressureLaw.note(6.8, 1.4)
    alpha = np.array([5.0, 60.0, 120.0])
    exact = sphere_cone_coefficients(b, alpha, law=law, moment_center_x=xm)
    r = coefficients(configuration_mesh("model1", "body"), alpha, law.nose, xm, b.base_area,
                     b.base_diameter)
    for key in ("CN", "CA", "Cm"):
        np.testing.assert_array_equal(np.sign(r[key]), np.sign(exact[key]))
    assert r["CA"][0] > 0 and r["CN"][0] > 0 and r["Cm"][0] < 0  # drag, lift, stable


# --- afterbodies against the exact shadow ---

# Angles where the afterbody loads change character: the first antenna load (10.8 deg), the
# CN maxima (75-90 deg), the base-first shadows of nozzle and skirt (150-180 deg) and the
# near-neutral moments of model 1 with nozzle and antenna (170-180 deg).
EXACT_ALPHA = np.array([0.0, 10.8, 15.0, 20.0, 45.0, 75.0, 78.0, 80.0, 85.0, 90.0, 120.0,
                        147.0, 150.0, 160.0, 170.0, 172.0, 174.0, 176.0, 178.0, 180.0])


@pytest.mark.parametrize("model", ["model1", "model2"])
@pytest.mark.parametrize("config", ["nozzle", "nozzle_antenna"])
def test_afterbody_matches_exact_shadow_on_the_figure_mesh(model, config):
    # The oracle integrates the smooth surface with analytic ray hits
    # (trailblazer.aero.exact_shadow,
    # its own tests check it by hand); at n_phi = 128 it misses lit arcs narrower than its
    # azimuth step by at most 1e-4 (against n_phi = 1024, worst case model 1 with nozzle and
    # antenna near 115-130 deg). The target of issue 15: within 0.5 % or 0.005, whichever is
    # larger, on the mesh of Figs. 5-8.
    from trailblazer.aero.exact_shadow import coefficients as exact_coefficients
    from trailblazer.geometry.mesh import PANEL_MESH

    b = body(model)
    xm = moment_center_x(model)
    law = PressureLaw.note(6.8, 1.4)
    args = (law.nose, xm, b.base_area, b.base_diameter)
    exact = exact_coefficients(configuration(model, config), EXACT_ALPHA, *args, n_phi=128,
                               tol=1e-5)
    r = coefficients(configuration_mesh(model, config, *PANEL_MESH), EXACT_ALPHA, *args)
    for key in ("CN", "CA", "Cm"):
        allowed = np.maximum(5e-3 * np.abs(exact[key]), 5e-3) - 1e-4
        assert np.all(np.abs(r[key] - exact[key]) <= allowed), key
    # The centroid rule fails the same target (the audit's 15 % in CA at 180 deg with the
    # antenna): the shadow rule, not the mesh, was the problem.
    old = coefficients(configuration_mesh(model, config, *PANEL_MESH), [180.0], *args,
                       shadow="centroid")
    assert abs(old["CA"][0] - exact["CA"][-1]) > 5e-3 * abs(exact["CA"][-1])


def test_near_base_moments_of_the_figure_mesh_keep_the_exact_signs():
    # Model 1 with the register's primary antenna, 166-179 deg: the exact Cm is small and
    # negative throughout (no stable trim near 180 deg, the basis of claim C81); the figure
    # mesh must give the same signs, i.e. be accurate to a few 1e-4 there, far better than
    # the 0.005 target.
    from trailblazer.aero.exact_shadow import coefficients as exact_coefficients
    from trailblazer.geometry.mesh import PANEL_MESH

    b = body("model1")
    xm = moment_center_x("model1")
    law = PressureLaw.note(6.8, 1.4)
    alpha = np.array([166.0, 170.0, 172.0, 175.0, 176.0, 178.0, 179.0])
    args = (law.nose, xm, b.base_area, b.base_diameter)
    exact = exact_coefficients(configuration("model1", "nozzle_antenna"), alpha, *args,
                               n_phi=64, tol=1e-6)
    r = coefficients(configuration_mesh("model1", "nozzle_antenna", *PANEL_MESH), alpha, *args)
    np.testing.assert_array_equal(np.sign(r["Cm"]), np.sign(exact["Cm"]))
    np.testing.assert_array_equal(np.sign(exact["Cm"]), -np.ones(alpha.size))
    np.testing.assert_allclose(r["Cm"], exact["Cm"], atol=3e-4)


# --- antenna onset ---

@pytest.mark.parametrize("model", ["model1", "model2"])
def test_antenna_onset_approaches_free_stream_shadow_boundary(model):
    # Newtonian shadowing follows straight free-stream lines: the flare lip first sees the
    # flow past the base shoulder at alpha = atan((R - r_lip) / (x_lip - L)), the geometry
    # module's boundary angle measured from the axis (19.8 deg with the register's primary
    # antenna). Centroids lie inside the lip, so the centroid rule's onset is above it and
    # closes in on it as the mesh is refined.
    bound = configuration(model, "nozzle_antenna").physical_boundary_angle_deg("axis")
    onsets = [onset_alpha_deg(configuration_mesh(model, "nozzle_antenna", n, n // 2),
                              "antenna", tol_deg=1e-3, shadow="centroid") for n in (48, 96, 192)]
    assert bound < onsets[2] < onsets[1] < onsets[0]
    # The centroid lag is half a facet, so the error halves with each refinement (first
    # order): the Richardson extrapolation 2 o(192) - o(96) must land on the boundary. The
    # 0.278 D skirt has about half the facets along it of the 0.524 D skirt of the cone
    # reading, so these meshes sit less deep in the first-order range: within 0.2 deg
    # (measured 0.07 and 0.12 deg), a tenth of the last refinement's change (1.6-2.1 deg).
    assert 2 * onsets[2] - onsets[1] == pytest.approx(bound, abs=0.2)
    # The fraction rule loads a face once a vertex is reached; with n_around divisible by 4
    # the lip and shoulder rings have vertices at -z on the true circles, so its onset is
    # the boundary itself on a coarse mesh already.
    onset = onset_alpha_deg(configuration_mesh(model, "nozzle_antenna", 48, 24), "antenna",
                            tol_deg=1e-4)
    assert onset == pytest.approx(bound, abs=1e-3)


def test_onset_without_shadowing_is_the_lower_bound():
    # The flare faces the flow at alpha = 0: without shadowing it is loaded at once.
    m = configuration_mesh("model1", "nozzle_antenna", 24, 12)
    assert onset_alpha_deg(m, "antenna", shadowing=False) == 0.0


# --- bad input ---

@pytest.mark.parametrize("alpha", [-1.0, 180.5, float("nan"), [10.0, 200.0]])
def test_bad_alpha_raises_naming_it(alpha):
    with pytest.raises(ValueError, match="alpha_deg"):
        coefficients(cube(), alpha, 2.0, 0.5, 1.0, 1.0)
    with pytest.raises(ValueError, match="alpha_deg"):
        wetted_mask(cube(), alpha)


def test_other_bad_input():
    with pytest.raises(ValueError, match="cp_max"):
        pressure_coefficients(cube(), 0.0, 2.5)
    with pytest.raises(ValueError, match="ref_area"):
        coefficients(cube(), 0.0, 2.0, 0.5, 0.0, 1.0)
    with pytest.raises(ValueError, match="ref_length"):
        coefficients(cube(), 0.0, 2.0, 0.5, 1.0, -1.0)
    with pytest.raises(ValueError, match="component"):
        onset_alpha_deg(cube(), "antenna")
    bad = cube()
    with pytest.raises(ValueError, match="mesh.law"):
        face_geometry(TriMesh(bad.vertices, bad.faces, np.full(12, "exact"), bad.component))
    with pytest.raises(ValueError, match="alpha_max_deg"):
        onset_alpha_deg(cube(), "cube", alpha_min_deg=30.0, alpha_max_deg=10.0)


def test_richardson_and_relative_error_helpers():
    # exact for a quantity linear (p = 1) or quadratic (p = 2) in the facet size
    assert richardson_extrapolate(12.0, 11.0) == pytest.approx(10.0)
    assert richardson_extrapolate(1.0 + 4 * 0.01, 1.0 + 0.01, order=2.0) == pytest.approx(1.0)
    err = max_relative_error({"CN": np.array([0.0, 1.1, 2.0])}, {"CN": np.array([0.0, 1.0, 2.0])},
                             keys=("CN",))
    assert err["CN"] == pytest.approx(0.05)
    with pytest.raises(ValueError, match="refinement"):
        richardson_extrapolate(1.0, 1.0, refinement=1.0)


def test_exposed_faces_match_support_function():
    # Independent brute force: a face is exposed when n . c >= max over vertices of n . v.
    for config in ("body", "nozzle_antenna"):
        g = face_geometry(configuration_mesh("model1", config, 24, 12))
        support = (g.normal @ g.vertices.T).max(axis=1)
        own = np.einsum("ij,ij->i", g.normal, g.centroid)
        brute = own >= support - 1e-9 * np.ptp(g.vertices, axis=0).max()
        np.testing.assert_array_equal(g.exposed, brute)
    # the convex body alone is all exposed; no forward-facing face of the antenna is (the
    # aft-facing lip can be: it may be the aft-most plane of the whole mesh)
    assert face_geometry(configuration_mesh("model1", "body", 24, 12)).exposed.all()
    assert not g.exposed[(g.component == "antenna") & (g.normal[:, 0] < 0)].any()


# --- selectable pressure laws (laws=) --------------------------------------------------

# Angles with partly shadowed afterbody faces (antenna onset, wake of the base), the CN
# maximum and the base-first range.
LAW_ALPHA = np.array([0.0, 10.8, 15.0, 45.0, 85.0, 120.0, 150.0, 174.0, 180.0])


@pytest.mark.parametrize("shadow", ["fraction", "centroid"])
def test_default_law_equals_the_note_law_set(shadow):
    # laws=None (K from the mesh labels) and the note's LawSet (K per surface kind, same
    # Cp,max) must give the same totals, components and wetted fractions.
    from trailblazer.aero.pressure_laws import LawSet

    b = body("model1")
    xm = moment_center_x("model1")
    laws = LawSet.note(6.8, 1.4)
    geometry = face_geometry(configuration_mesh("model1", "nozzle_antenna", 24, 12))
    args = (xm, b.base_area, b.base_diameter)
    old = coefficients(geometry, LAW_ALPHA, laws.cp_max, *args, shadow=shadow)
    for cp_max in (laws.cp_max, None):
        new = coefficients(geometry, LAW_ALPHA, cp_max, *args, shadow=shadow, laws=laws)
        for key in ("CN", "CA", "Cm", "wetted_fraction"):
            np.testing.assert_allclose(new[key], old[key], rtol=1e-12, atol=0.0,
                                       err_msg=key)
            for name, part in old["components"].items():
                np.testing.assert_allclose(new["components"][name][key], part[key],
                                           rtol=1e-12, atol=0.0, err_msg=name + key)
    np.testing.assert_allclose(
        pressure_coefficients(geometry, LAW_ALPHA, None, shadow=shadow, laws=laws),
        pressure_coefficients(geometry, LAW_ALPHA, laws.cp_max, shadow=shadow),
        rtol=1e-12, atol=0.0)


def test_law_set_cp_max_must_agree_with_the_argument():
    from trailblazer.aero.pressure_laws import LawSet

    laws = LawSet.note(6.8, 1.4)
    mesh = two_disks()
    with pytest.raises(ValueError, match="disagrees with the LawSet's Cp,max"):
        coefficients(mesh, 0.0, 1.8, 0.0, np.pi, 1.0, laws=laws)
    with pytest.raises(ValueError, match="disagrees with the LawSet's Cp,max"):
        pressure_coefficients(mesh, 0.0, 2.0, laws=laws)
    with pytest.raises(ValueError, match="cp_max is required when laws is None"):
        coefficients(mesh, 0.0, None, 0.0, np.pi, 1.0)
    with pytest.raises(ValueError, match="laws must be a pressure_laws.LawSet"):
        coefficients(mesh, 0.0, None, 0.0, np.pi, 1.0, laws="note")


@pytest.mark.parametrize("shadow", ["fraction", "centroid"])
def test_wake_law_on_the_hidden_disk_closed_forms(shadow):
    # The small disk behind the big one (both "afterbody_flat": not body components) under
    # the base-pressure rule: wholly hidden at 0 deg it carries Cp_b = -1/M^2 (CA = Cp_b A/S,
    # n = -x); partly hidden at 42 deg its Cp is f W + (1 - f) Cp_b with W = Cp,max cos^2;
    # its centroid is on the axis, so its lit and hidden parts have opposite first moments
    # and Cm scales by (W - Cp_b) / W from the zero wake law's.
    from trailblazer.aero.pressure_laws import LawSet

    note = LawSet.note(6.8, 1.4)
    base = LawSet.preset("base_pressure", 6.8, 1.4)
    cp_b = -1.0 / 6.8**2
    mesh = two_disks()
    area = polygon_area(0.3, 96) / np.pi
    r = coefficients(mesh, [0.0, 42.0], None, 0.0, np.pi, 1.0, laws=base, shadow=shadow)
    r0 = coefficients(mesh, [0.0, 42.0], None, 0.0, np.pi, 1.0, laws=note, shadow=shadow)
    small, small0 = r["components"]["small"], r0["components"]["small"]
    assert small["CA"][0] == pytest.approx(cp_b * area, rel=1e-12)
    assert np.array_equal(small["wetted_fraction"], small0["wetted_fraction"])
    f = small["wetted_fraction"][1]
    assert 0.1 < f < 0.9
    w = note.cp_max * math.cos(math.radians(42.0)) ** 2
    assert small["CA"][1] == pytest.approx((f * w + (1 - f) * cp_b) * area, rel=1e-12)
    if shadow == "fraction":  # load points of the lit and the hidden parts
        assert small["Cm"][1] == pytest.approx(small0["Cm"][1] * (w - cp_b) / w, rel=1e-9)
    # the big disk faces the flow unhidden: the same under both laws
    assert r["components"]["big"]["CA"] == pytest.approx(r0["components"]["big"]["CA"],
                                                         rel=1e-15)


def test_coefficients_by_law_equals_separate_calls():
    from trailblazer.aero.panel import coefficients_by_law
    from trailblazer.aero.pressure_laws import PRESETS, LawSet

    b = body("model2")
    args = (moment_center_x("model2"), b.base_area, b.base_diameter)
    geometry = face_geometry(configuration_mesh("model2", "nozzle_antenna", 24, 12))
    laws = [LawSet.preset(n, 6.8, 1.4) for n in PRESETS]
    together = coefficients_by_law(geometry, LAW_ALPHA, laws, *args)
    assert list(together) == list(PRESETS)
    for law in laws:
        alone = coefficients(geometry, LAW_ALPHA, None, *args, laws=law)
        for key in ("CN", "CA", "Cm"):
            assert np.array_equal(together[law.name][key], alone[key]), (law.name, key)


def test_ray_cache_reuses_grids_without_changing_a_result():
    # Both shadow rules and both onsets through one RayCache: the grid of each direction is
    # built once (the second rule finds all of its directions), and every number is bitwise
    # the one of the uncached calls.
    from trailblazer.aero.shadow import RayCache

    g = face_geometry(configuration_mesh("model1", "nozzle_antenna", 24, 12))
    cache = RayCache(size=len(ALPHA))
    for rule in ("fraction", "centroid"):
        cached = coefficients(g, ALPHA, CP_MAX, 0.3, 2.0, 1.6, shadow=rule, rays=cache)
        plain = coefficients(g, ALPHA, CP_MAX, 0.3, 2.0, 1.6, shadow=rule)
        for key in ("CN", "CA", "Cm", "wetted_fraction"):
            np.testing.assert_array_equal(cached[key], plain[key])
    assert 0 < len(cache._grids) <= len(ALPHA)
    d = np.array([-1.0, 0.0, 0.0])
    assert cache(d, g.vertices, g.faces) is cache(d.copy(), g.vertices, g.faces)
    assert cache(d, g.vertices, g.faces) is not cache(d, g.vertices.copy(), g.faces)
    onset = RayCache()
    for rule in ("fraction", "centroid"):
        assert onset_alpha_deg(g, "antenna", shadow=rule, rays=onset) == onset_alpha_deg(
            g, "antenna", shadow=rule)
    with pytest.raises(ValueError, match="size"):
        RayCache(size=0)
