"""Pitch-plane outline of a configuration and the Newtonian impact and shadow regions on it.

The outline is the section of a body of revolution (and its afterbodies) by the pitch plane,
in body diameters, body axes (x aft from the nose tip, z up). In wind axes the free stream
runs along +X; an outline edge is *impacted* when it faces the stream and no other edge lies
upstream of it on the same streamline, otherwise it is in the Newtonian shadow. This is the
2-D counterpart of the 3-D ray cast of :mod:`trailblazer.geometry.raycast`, used for the
impact and shadow lines drawn on the schlieren comparison (Fig. 4) and for the afterbody
impact onset angles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trailblazer.bisection import bisect_switch
from trailblazer.geometry.shapes import Configuration
from trailblazer.validate import check_greater, check_range

__all__ = [
    "Outline",
    "pitch_plane_outline",
    "envelope_outline",
    "to_wind_frame",
    "surface_regions",
    "cyclic_runs",
    "impact_onset_alpha_deg",
]

# Longest straight outline edge, body diameters: impact and shadow are decided per edge
# midpoint, so long edges are split to resolve where a shadow boundary crosses them.
_MAX_EDGE = 0.01


@dataclass(frozen=True)
class Outline:
    """Closed pitch-plane outline of a configuration, body axes, in body diameters.

    Attributes
    ----------
    x, z : numpy.ndarray
        Vertices (n,), clockwise with z up (nose tip, upper side aft, lower side forward);
        the last vertex connects back to the first. x aft from the nose tip.
    component : numpy.ndarray of str
        (n,) part of edge i (vertex i to vertex i + 1): ``nose``, ``cone``, ``base``,
        ``nozzle``, ``antenna``.
    """

    x: np.ndarray
    z: np.ndarray
    component: np.ndarray



def _as_configuration(config) -> Configuration:
    if not isinstance(config, Configuration):
        raise TypeError(f"config must be a trailblazer.geometry.shapes.Configuration, got "
                        f"{type(config).__name__} (the note's configurations come from "
                        f"trailblazer.note.bodies.configuration(model, name))")
    return config


def _half_outline(config: Configuration, n_nose: int):
    """Upper-half outline points (x, r) / D and the component of each edge."""
    d = config.body.base_diameter
    xs, rs, comps = [], [], []
    for seg in config.segments():
        pieces = n_nose if seg.kind == "arc" else max(1, math.ceil(seg.length / d / _MAX_EDGE))
        p = seg.points(pieces) / d
        if xs:
            p = p[1:]
        xs.extend(p[:, 0])
        rs.extend(p[:, 1])
        comps.extend([seg.component] * len(p))
    # comps[i] belongs to the edge ending at point i; shift to "edge starting at i".
    return np.array(xs), np.array(rs), np.array(comps[1:], dtype=object)


def _mirror(x, r, comps):
    """Close the upper half (nose tip to aft axis) with its mirror image: clockwise polygon."""
    lower_x = x[-2:0:-1]
    lower_z = -r[-2:0:-1]
    x_all = np.concatenate([x, lower_x])
    z_all = np.concatenate([r, lower_z])
    # Edges of the lower half run backwards over the mirrored upper edges.
    comp_all = np.concatenate([comps, comps[::-1]])
    return Outline(x_all, z_all, comp_all.astype(str))


def pitch_plane_outline(config: Configuration, *, n_nose: int = 240) -> Outline:
    """Closed pitch-plane outline of a configuration (its meridian section), body diameters.

    Parameters
    ----------
    config : trailblazer.geometry.shapes.Configuration
        The configuration (the note's are built by :func:`trailblazer.note.bodies.configuration`).
    n_nose : int
        Edges on each half of the nose arc (>= 4).

    Returns
    -------
    Outline
    """
    n_nose = int(check_range("n_nose", n_nose, 4, 100_000))
    cfg = _as_configuration(config)
    return _mirror(*_half_outline(cfg, n_nose))


def _envelope_half(x, r, comps, length):
    """Outer envelope r_max(x) of an upper-half outline; vertical jumps kept exactly."""
    x0, x1 = x[:-1], x[1:]
    r0, r1 = r[:-1], r[1:]
    keep = np.abs(x1 - x0) > 1e-12
    lo = np.minimum(x0, x1)[keep]
    hi = np.maximum(x0, x1)[keep]
    # Radius of each sloping edge as a linear function of x.
    ra = np.where(x0 < x1, r0, r1)[keep]
    rb = np.where(x0 < x1, r1, r0)[keep]
    cp = comps[keep]
    grid = np.unique(x)

    def side(value, left):
        cover = (lo < value) & (value <= hi) if left else (lo <= value) & (value < hi)
        if not np.any(cover):
            return 0.0, None
        t = (value - lo[cover]) / (hi[cover] - lo[cover])
        rr = ra[cover] + t * (rb[cover] - ra[cover])
        k = int(np.argmax(rr))
        return float(rr[k]), str(cp[cover][k])

    px, pr, pc = [0.0], [0.0], []
    for value in grid[1:]:
        r_left, c_left = side(value, True)
        r_right, c_right = side(value, False)
        px.append(value)
        pr.append(r_left)
        pc.append(c_left)
        if abs(r_right - r_left) > 1e-12:
            # A vertical face: the base at the body's base plane, else the aft face of the
            # part that ends here (or the forward face of the part that starts here).
            if abs(value - length) < 1e-9:
                face = "base"
            else:
                face = c_left if r_left > r_right else c_right
            px.append(value)
            pr.append(r_right)
            pc.append(face)
    return np.array(px), np.array(pr), np.array(pc, dtype=object)


def envelope_outline(config: Configuration, *, n_nose: int = 240) -> Outline:
    """Pitch-plane outline with cavities filled: the outer envelope r_max(x), mirrored.

    The flared skirt and the nozzle leave an annular cavity open aft; facing the flow
    (alpha near 180 deg) the flow stagnates in it, so for the bow shock the mouth of the
    cavity acts as a face across the skirt lip. Same conventions as
    :func:`pitch_plane_outline`.
    """
    n_nose = int(check_range("n_nose", n_nose, 4, 100_000))
    cfg = _as_configuration(config)
    x, r, comps = _half_outline(cfg, n_nose)
    length = cfg.body.length / cfg.body.base_diameter
    return _mirror(*_envelope_half(x, r, comps, length))


def to_wind_frame(x, z, alpha_deg):
    """Rotate body-axis points (x aft, z up) into wind axes (X along the free stream).

    X = x cos(alpha) + z sin(alpha), Z = -x sin(alpha) + z cos(alpha): the body-axis flow
    direction (cos alpha, sin alpha) of :func:`trailblazer.aero.faces.flow_direction` maps to
    (1, 0); the nose tip stays at the origin.

    Parameters
    ----------
    x, z : array_like
        Body-axis coordinates.
    alpha_deg : float
        Angle of attack, deg, in [0, 180].
    """
    a = math.radians(check_range("alpha_deg", alpha_deg, 0.0, 180.0, unit="deg"))
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    c, s = math.cos(a), math.sin(a)
    return x * c + z * s, -x * s + z * c


def polygon_edges(xw, zw):
    """Edge start, end, outward unit normal (clockwise polygon), midpoints."""
    xa, za = xw, zw
    xb, zb = np.roll(xw, -1), np.roll(zw, -1)
    tx, tz = xb - xa, zb - za
    length = np.hypot(tx, tz)
    length = np.where(length > 0.0, length, 1.0)
    nx, nz = -tz / length, tx / length
    return xa, za, xb, zb, nx, nz, 0.5 * (xa + xb), 0.5 * (za + zb)


def shielded_edges(xa, za, xb, zb, xm, zm, candidates):
    """For candidate edges: does the ray from the midpoint upstream (-X) meet another edge?"""
    idx = np.nonzero(candidates)[0]
    out = np.zeros(len(xa), dtype=bool)
    if idx.size == 0:
        return out
    dz = zb - za
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (zm[idx, None] - za[None, :]) / dz[None, :]
    cross_x = xa[None, :] + t * (xb - xa)[None, :]
    tol = 1e-9
    hit = (dz[None, :] != 0.0) & (t >= 0.0) & (t <= 1.0) & (cross_x < xm[idx, None] - tol)
    hit[np.arange(idx.size), idx] = False
    out[idx] = hit.any(axis=1)
    return out


def surface_regions(outline: Outline, alpha_deg):
    """Newtonian impact and shadow regions of a pitch-plane outline at one angle of attack.

    Parameters
    ----------
    outline : Outline
        Body-axis outline (:func:`pitch_plane_outline`).
    alpha_deg : float
        Angle of attack, deg, in [0, 180].

    Returns
    -------
    dict
        ``X``, ``Z``: wind-axis vertices; per edge: ``inclination_deg`` (asin(-n . V),
        negative on edges turned away), ``facing``, ``shielded`` (facing but hidden by
        another part, ray cast upstream in the pitch plane), ``impact`` (facing and not
        shielded), ``component``.
    """
    xw, zw = to_wind_frame(outline.x, outline.z, alpha_deg)
    xa, za, xb, zb, nx, nz, xm, zm = polygon_edges(xw, zw)
    sin_delta = np.clip(-nx, -1.0, 1.0)
    facing = sin_delta > 1e-12
    shielded = shielded_edges(xa, za, xb, zb, xm, zm, facing)
    return {
        "X": xw,
        "Z": zw,
        "inclination_deg": np.degrees(np.arcsin(sin_delta)),
        "facing": facing,
        "shielded": shielded,
        "impact": facing & ~shielded,
        "component": outline.component,
    }



def cyclic_runs(mask):
    """Start/stop edge indices of the contiguous True runs of a cyclic edge mask."""
    n = len(mask)
    if mask.all():
        return [(0, n)]
    if not mask.any():
        return []
    shift = int(np.argmin(mask))  # start the walk on a False edge so no run wraps
    rolled = np.roll(mask, -shift)
    edges = np.diff(np.concatenate([[0], rolled.astype(int), [0]]))
    starts = np.nonzero(edges == 1)[0]
    stops = np.nonzero(edges == -1)[0]
    return [((a + shift) % n, b - a) for a, b in zip(starts, stops, strict=True)]



def impact_onset_alpha_deg(outline: Outline, component="antenna", *, alpha_min_deg=0.0,
                           alpha_max_deg=90.0, tol_deg=1e-3):
    """Smallest angle of attack at which the pitch-plane impact region reaches a component.

    Bisection on :func:`surface_regions` between an angle where no edge of the component
    is in the impact region and one where some edge is (straight free-stream rays, the
    Newtonian picture). Compare with
    :meth:`trailblazer.geometry.shapes.Configuration.physical_boundary_angle_deg`
    (``reference="axis"``).

    Parameters
    ----------
    outline : Outline
        Body-axis outline (:func:`pitch_plane_outline`).
    component : str
        Component name in ``outline.component``.
    alpha_min_deg, alpha_max_deg : float
        Bracket, deg, within [0, 180]; the component must be hidden at the lower end and
        reached at the upper end.
    tol_deg : float
        Bracket width at which to stop, deg (> 0).

    Returns
    -------
    float
        Upper end of the final bracket, deg (the component is reached there).
    """
    names = sorted(set(outline.component.tolist()))
    if component not in names:
        raise ValueError(f"component must be one of {names}, got {component!r}")
    lo = check_range("alpha_min_deg", alpha_min_deg, 0.0, 180.0, unit="deg")
    hi = check_range("alpha_max_deg", alpha_max_deg, lo, 180.0, unit="deg")
    tol = check_greater("tol_deg", tol_deg, 0.0)

    def reached(alpha):
        regions = surface_regions(outline, alpha)
        return bool(np.any(regions["impact"] & (outline.component == component)))

    if reached(lo) or not reached(hi):
        raise ValueError(
            f"{component} must be hidden at alpha_min_deg = {lo} and reached at "
            f"alpha_max_deg = {hi}")
    return bisect_switch(reached, lo, hi, tol)
