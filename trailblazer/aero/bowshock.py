"""Estimated flow field of a configuration at any angle of attack: the computed counterpart
of the note's schlieren photographs (Fig. 4, pp. 6, 21-22).

This is an *estimate* built from correlations, not a flow solution:

1. **Outline.** A body of revolution seen side-on shows its meridian section, so the
   pitch-plane picture is the outline of :meth:`trailblazer.geometry.shapes.Configuration.segments`
   mirrored about the axis, in body diameters, rotated into wind axes (free stream along
   +X). Body axes and the sign of alpha are those of :mod:`trailblazer.aero.panel`: the flow
   direction in body axes is (cos alpha, sin alpha), so at a small positive alpha the flow
   meets the lower (z < 0) side, and alpha = 180 deg is flow onto the base.
2. **Impact and shadow.** An edge of the outline is in the Newtonian impact region when it
   faces the flow and the ray from its midpoint upstream meets no other edge (the
   pitch-plane cut of the panel method's ray casting; exact for the meridian of a body of
   revolution, since the rays stay in the plane); otherwise it is in the shadow.
3. **Effective blunt body.** Along the *envelope* of the outline (the skirt cavity
   filled: the flow stagnates in a cavity that faces it), the subsonic region is the
   contiguous run of open (facing, unshielded) edges inclined to the flow by more than
   the Newtonian sonic inclination delta* (:func:`trailblazer.flow.shock.sonic_inclination_deg`,
   46.2 deg in the air tunnel); of several such runs, the one spanning the largest distance
   across the flow. Its two ends are the sonic points. The effective nose is the
   sphere whose own sonic points span the same lateral distance 2h:
   R_eff = h / cos(delta*). While both sonic points lie on the spherical nose this gives
   the nose radius itself (Billig's correlation then applies as published); a flat face
   gives R_eff = R_face / cos(delta*), an effective body fixed by its sonic points in the
   spirit of Kaattari's method for blunt bodies (G. E. Kaattari, NASA TN D-4539, 1968),
   here with the Newtonian sonic point.
4. **Bow shock.** Billig's hyperbola (:mod:`trailblazer.flow.shock`) with standoff
   0.143 exp(3.24/M^2) R_eff ahead of the upstream-most point of the envelope, vertex
   curvature 1.143 exp(0.54/(M-1)^1.2) R_eff, axis along the free stream through the
   centre of the effective sphere. Each side (upper, lower) has its own asymptote: the
   Taylor-Maccoll shock angle of the tangent cone whose half angle is the inclination of
   the supersonic surface leading to that side's lateral extreme (the cone generator at
   alpha = 0, as in Billig's sphere-cone fit; the tangent-cone rule at incidence; clipped
   below the cone detachment angle), or the Mach angle where that surface is turned away
   from the flow. If the envelope would pierce
   that hyperbola (a body much wider on one side than its effective nose, a nozzle ahead
   of a blunt base), that side's vertex radius of curvature is enlarged to the smallest
   value that leaves a shock layer of a quarter of the standoff everywhere (the shock is
   made blunter, keeping its vertex and asymptote); such sides are flagged ``raised``.

Where it is credible: regime ``"nose"`` (both sonic points on the spherical nose, about
alpha < 37 deg here) is Billig's correlation plus the tangent-cone asymptotes, good to the
correlation's scatter near the nose and qualitative downstream. Regime ``"face"`` (the
subsonic region is one flat face, the base-first attitudes) rests on the effective-sphere
construction and is indicative. Regime ``"extended"`` (the subsonic region runs along the
windward cone flank, roughly 37 to 150 deg) is a picture only: near 90 deg the body is
broadside, the flow is a three-dimensional crossflow and no axisymmetric correlation
holds. None of this models the wake, the base expansion or viscous separation.

Lengths are in body (base) diameters throughout; angles in degrees at the interface.
"""


from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from trailblazer.flow.gasdynamics import cone_flow
from trailblazer.flow.shock import (
    billig_shock_offset,
    billig_standoff_ratio,
    billig_vertex_radius_ratio,
    mach_angle_deg,
    sonic_inclination_deg,
)
from trailblazer.geometry.outline import (
    cyclic_runs,
    envelope_outline,
    polygon_edges,
    shielded_edges,
    to_wind_frame,
)
from trailblazer.geometry.shapes import Configuration
from trailblazer.validate import check_greater, check_range

__all__ = [
    "BowShock",
    "tangent_cone_shock_angle_deg",
    "bow_shock",
    "shock_line",
    "shock_clearance",
]

# Shock-layer thickness kept between a raised shock and the envelope, fraction of the
# standoff (a construction rule, see the module docstring, item 4).
_MIN_LAYER_FRACTION = 0.25


@dataclass(frozen=True)
class BowShock:
    """Estimated bow shock of one configuration at one angle of attack (wind axes).

    Wind axes: X along the free stream, Z up, origin at the nose tip, lengths in body
    diameters. The shock on side ``k`` (``upper``: Z > vertex_z, ``lower``: Z < vertex_z)
    is ``X = vertex_x + billig_shock_offset(|Z - vertex_z|, vertex_radius_k, beta_k)``.

    Attributes
    ----------
    alpha_deg, mach, gamma : float
        Condition.
    effective_nose_radius : float
        R_eff, body diameters.
    standoff : float
        Distance along the flow from the vertex to the upstream-most point of the body.
    vertex_x, vertex_z : float
        Shock vertex.
    vertex_radius : float
        Billig's vertex radius of curvature Rc = 1.143 exp(0.54/(M-1)^1.2) R_eff.
    vertex_radius_upper, vertex_radius_lower : float
        Vertex radius used on each side (Rc, or enlarged to clear the body).
    beta_upper_deg, beta_lower_deg : float
        Asymptotic shock angles (tangent cone or Mach angle).
    raised_upper, raised_lower : bool
        True where the vertex radius was enlarged to clear the body.
    sonic_upper, sonic_lower : tuple of float
        Sonic points (X, Z).
    regime : str
        ``"nose"``, ``"face"`` or ``"extended"`` (module docstring).
    """

    alpha_deg: float
    mach: float
    gamma: float
    effective_nose_radius: float
    standoff: float
    vertex_x: float
    vertex_z: float
    vertex_radius: float
    vertex_radius_upper: float
    vertex_radius_lower: float
    beta_upper_deg: float
    beta_lower_deg: float
    raised_upper: bool
    raised_lower: bool
    sonic_upper: tuple
    sonic_lower: tuple
    regime: str



@functools.lru_cache(maxsize=4096)
def _cone_shock_cached(mach, delta_centi_deg, gamma):
    return math.degrees(cone_flow(mach, math.radians(delta_centi_deg / 100.0), gamma)
                        .shock_angle_rad)


def tangent_cone_shock_angle_deg(mach, inclination_deg, gamma=1.4):
    """Shock angle of the tangent cone: the sharp cone whose half angle is the inclination.

    Taylor-Maccoll weak-shock angle (:func:`trailblazer.flow.gasdynamics.cone_flow`) for a cone
    of half angle ``inclination_deg`` (rounded to 0.01 deg, results cached); the Mach
    angle for inclinations below 0.5 deg; inclinations beyond the largest cone angle with
    an attached shock are clipped to just below it (the caller then steepens the shock if
    the body needs it).

    Parameters
    ----------
    mach : float
        Free-stream Mach number, > 1.
    inclination_deg : float
        Surface inclination to the free stream, deg (<= 0: the Mach angle).
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    float
        Shock angle to the free stream, deg.
    """
    mach = float(check_greater("mach", mach, 1.0))
    gamma = float(check_greater("gamma", gamma, 1.0))
    delta = float(check_range("inclination_deg", inclination_deg, -90.0, 90.0, unit="deg"))
    if delta < 0.5:
        return float(mach_angle_deg(mach))
    centi = min(int(round(delta * 100.0)), _max_cone_centi_deg(mach, gamma))
    return _cone_shock_cached(mach, centi, gamma)


@functools.lru_cache(maxsize=64)
def _max_cone_centi_deg(mach, gamma):
    """Largest cone half angle with an attached shock, in 0.01 deg (bisection on cone_flow)."""
    lo, hi = 100, 8900
    for _ in range(14):
        if hi - lo <= 1:
            break
        mid = (lo + hi) // 2
        try:
            _cone_shock_cached(mach, mid, gamma)
            lo = mid
        except ValueError:
            hi = mid
    return lo


def _subsonic_run(inclination, open_edges, zw, sonic_deg):
    """Edges of the subsonic region: the widest contiguous run of steep open edges.

    Open edges (facing the flow, not shielded) inclined to the flow by at least
    ``sonic_deg`` form runs along the outline; the subsonic region is the run that spans
    the largest distance across the flow (the stagnation region the flow sees as the body's
    nose, rather than a small steep facet elsewhere).
    """
    steep = open_edges & (inclination >= sonic_deg)
    if not np.any(steep):
        # No edge is steep enough (cannot happen on a closed outline); use the steepest.
        score = np.where(open_edges, inclination, -np.inf)
        return np.array([int(np.argmax(score))])
    n = len(inclination)
    best, best_span = None, -1.0
    for start, count in cyclic_runs(steep):
        idx = (start + np.arange(count)) % n
        verts = np.concatenate([idx, [(idx[-1] + 1) % n]])
        span = float(np.ptp(zw[verts]))
        if span > best_span:
            best, best_span = idx, span
    return np.sort(best)


def _side_inclination(side_sign, zw, z_c, incl, open_edges, in_run):
    """Inclination of the surface that leads to the side's lateral extreme (tangent cone).

    The edges meeting at the envelope vertex farthest from the shock axis on that side are
    the downstream surface that sets the far shock (the cone generator of a sphere-cone at
    alpha = 0, as in Billig's sphere-cone fit). Returns the steeper of those edges that is
    open and supersonic (outside the subsonic run), or 0 (the Mach angle) if none is.
    """
    n = len(zw)
    lateral = side_sign * (zw - z_c)
    k = int(np.argmax(lateral))
    best = 0.0
    for edge in ((k - 1) % n, k):
        if open_edges[edge] and not in_run[edge]:
            best = max(best, float(incl[edge]))
    return best


def _run_ends(run, xw, zw, incl, open_edges, sonic_deg):
    """The two sonic points at the ends of the subsonic run (edge i runs from i to i + 1).

    On a smooth surface (the inclination changes by less than 5 deg from the last edge of
    the run to the next one) the sonic point is interpolated linearly in inclination
    between the two edge midpoints; at a corner it is the corner vertex.
    """
    n = len(xw)
    members = set(run.tolist())
    first = next(k for k in members if (k - 1) % n not in members)
    last = next(k for k in members if (k + 1) % n not in members)

    def point(inner, outer, vertex):
        smooth = open_edges[outer] and abs(incl[inner] - incl[outer]) < 5.0
        if not smooth or incl[inner] <= incl[outer]:
            return float(xw[vertex]), float(zw[vertex])
        f = (incl[inner] - sonic_deg) / (incl[inner] - incl[outer])
        mid_x = [0.5 * (xw[k] + xw[(k + 1) % n]) for k in (inner, outer)]
        mid_z = [0.5 * (zw[k] + zw[(k + 1) % n]) for k in (inner, outer)]
        return (float(mid_x[0] + f * (mid_x[1] - mid_x[0])),
                float(mid_z[0] + f * (mid_z[1] - mid_z[0])))

    return (point(first, (first - 1) % n, first),
            point(last, (last + 1) % n, (last + 1) % n))


def shock_line(shock: BowShock, side: str, lateral_extent: float, n: int = 200):
    """Points of one side of the estimated shock, wind axes, body diameters.

    Parameters
    ----------
    shock : BowShock
    side : {"upper", "lower"}
    lateral_extent : float
        Largest ``|Z - vertex_z|`` drawn, > 0.
    n : int
        Number of points (>= 2).

    Returns
    -------
    X, Z : numpy.ndarray
    """
    if side not in ("upper", "lower"):
        raise ValueError(f"side must be 'upper' or 'lower', got {side!r}")
    extent = check_greater("lateral_extent", lateral_extent, 0.0)
    n = int(check_range("n", n, 2, 1_000_000))
    y = extent * np.linspace(0.0, 1.0, n) ** 1.5  # denser near the vertex
    upper = side == "upper"
    beta = shock.beta_upper_deg if upper else shock.beta_lower_deg
    rc = shock.vertex_radius_upper if upper else shock.vertex_radius_lower
    sign = 1.0 if upper else -1.0
    x = shock.vertex_x + billig_shock_offset(y, rc, beta)
    return x, shock.vertex_z + sign * y


def shock_clearance(shock: BowShock, X, Z):
    """Distance along the flow from the shock to points (wind axes); > 0 means downstream.

    Each point is compared with the shock side it lies on (Z above or below the vertex).
    """
    X = np.asarray(X, dtype=float)
    Z = np.asarray(Z, dtype=float)
    y = Z - shock.vertex_z
    s_up = billig_shock_offset(y, shock.vertex_radius_upper, shock.beta_upper_deg)
    s_lo = billig_shock_offset(y, shock.vertex_radius_lower, shock.beta_lower_deg)
    return X - shock.vertex_x - np.where(y >= 0.0, s_up, s_lo)


def _enlarge_radius(rc0, beta, y, x_rel, layer):
    """Smallest vertex radius >= rc0 with x_rel - s(y) >= layer at all points (bisection).

    The offset s of :func:`trailblazer.flow.shock.billig_shock_offset` falls monotonically to 0
    as the vertex radius grows, so a solution exists whenever every x_rel exceeds ``layer``.
    """

    def ok(rc):
        return bool(np.all(x_rel - billig_shock_offset(y, rc, beta) >= layer))

    if y.size == 0 or ok(rc0):
        return rc0, False
    lo, hi = rc0, 2.0 * rc0
    while not ok(hi) and hi < 1e6 * rc0:
        lo, hi = hi, 2.0 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi, True


def bow_shock(config: Configuration, alpha_deg, mach, gamma=1.4, *,
              n_nose: int = 240) -> BowShock:
    """Estimate the bow shock of a configuration at one angle of attack.

    Parameters
    ----------
    config : trailblazer.geometry.shapes.Configuration
        The configuration.
    alpha_deg : float
        Angle of attack, deg, in [0, 180].
    mach : float
        Free-stream Mach number, > 1 (Billig's fit: about 2-20, air).
    gamma : float
        Ratio of specific heats, > 1.
    n_nose : int
        Edges on each half of the nose arc.

    Returns
    -------
    BowShock
        See the module docstring for the construction and its limits.
    """
    alpha = float(check_range("alpha_deg", alpha_deg, 0.0, 180.0, unit="deg"))
    mach = float(check_greater("mach", mach, 1.0))
    gamma = float(check_greater("gamma", gamma, 1.0))
    env = envelope_outline(config, n_nose=n_nose)
    xw, zw = to_wind_frame(env.x, env.z, alpha)
    xa, za, xb, zb, nx, nz, xm, zm = polygon_edges(xw, zw)
    incl = np.degrees(np.arcsin(np.clip(-nx, -1.0, 1.0)))
    facing = -nx > 1e-12
    open_edges = facing & ~shielded_edges(xa, za, xb, zb, xm, zm, facing)
    sonic = float(sonic_inclination_deg(mach, gamma))
    run = _subsonic_run(incl, open_edges, zw, sonic)
    p_a, p_b = _run_ends(run, xw, zw, incl, open_edges, sonic)
    upper_pt, lower_pt = (p_a, p_b) if p_a[1] >= p_b[1] else (p_b, p_a)
    half_height = 0.5 * abs(upper_pt[1] - lower_pt[1])
    r_eff = half_height / math.cos(math.radians(sonic))
    if r_eff <= 0.0:
        raise ValueError(f"alpha_deg = {alpha}: the subsonic region has no lateral extent")
    z_c = 0.5 * (upper_pt[1] + lower_pt[1])
    x_c = 0.5 * (upper_pt[0] + lower_pt[0]) + r_eff * math.sin(math.radians(sonic))
    delta = float(billig_standoff_ratio(mach)) * r_eff
    x_front = min(x_c - r_eff, float(xw.min()))
    x_v = x_front - delta
    rc = float(billig_vertex_radius_ratio(mach)) * r_eff

    comps = set(env.component[run].tolist())
    if comps <= {"nose"}:
        regime = "nose"
    elif np.ptp(incl[run]) < 1e-6:
        regime = "face"
    else:
        regime = "extended"

    in_run = np.zeros(len(xw), dtype=bool)
    in_run[run] = True
    betas, radii, raised = {}, {}, {}
    for side, sign in (("upper", 1.0), ("lower", -1.0)):
        steepest = _side_inclination(sign, zw, z_c, incl, open_edges, in_run)
        betas[side] = tangent_cone_shock_angle_deg(mach, steepest, gamma)
        pts = sign * (zw - z_c) >= 0.0
        radii[side], raised[side] = _enlarge_radius(
            rc, betas[side], np.abs(zw[pts] - z_c), xw[pts] - x_v, _MIN_LAYER_FRACTION * delta)
    return BowShock(
        alpha_deg=alpha, mach=mach, gamma=gamma, effective_nose_radius=r_eff,
        standoff=float(xw.min()) - x_v, vertex_x=x_v, vertex_z=z_c, vertex_radius=rc,
        vertex_radius_upper=radii["upper"], vertex_radius_lower=radii["lower"],
        beta_upper_deg=betas["upper"], beta_lower_deg=betas["lower"],
        raised_upper=raised["upper"], raised_lower=raised["lower"],
        sonic_upper=(float(upper_pt[0]), float(upper_pt[1])),
        sonic_lower=(float(lower_pt[0]), float(lower_pt[1])),
        regime=regime,
    )
