"""Closed triangulated surfaces of the three configurations, for the Newtonian panel method.

A configuration's outline (:meth:`trailblazer.geometry.Configuration.segments`, from the
nose tip to the aft axis with the solid on its right) is revolved about the x axis. Every
outline point off the axis becomes a ring of ``n_around`` vertices, points on the axis become
single pole vertices, so the surface is watertight by construction; the body, the nozzle and
the flared skirt share one outline and hence one closed surface (no union of shells).

Body axes: x aft along the axis from the nose tip, y and z across (y = r cos(phi),
z = r sin(phi)). Faces are counter-clockwise seen from outside (outward normals).

Each face carries the Newtonian law of its part (p. 5): ``"impact"`` (Cp = 2 sin^2 delta) on
cone frustums (the body's cone, the nozzle and skirt walls), ``"modified"``
(Cp = Cp,max sin^2 delta) on the spherical nose and on flat faces (base, nozzle exit, skirt
lip).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from trailblazer.geometry.shapes import Configuration

__all__ = ["PANEL_MESH", "TriMesh", "revolve"]

#: Fewest vertices per ring: a triangle is the coarsest closed ring polygon.
MIN_N_AROUND = 3
#: Fewest pieces along the outline (every straight segment gets at least one anyway).
MIN_N_ALONG = 1
#: Resolution (n_around, n_along) of the panel results of Figs. 5-8: with the panel
#: method's visible-fraction shadow rule, every coefficient of all six configurations is
#: within 0.5 % (or 0.005, whichever is larger) of the exact-shadow integral
#: (:mod:`trailblazer.aero.exact_shadow`) from 0 to 180 deg (tests/test_panel.py, notebook 07b).
PANEL_MESH = (72, 36)


def _check_count(name, value, minimum):
    """Return ``value`` as int; raise ValueError unless it is an integer >= ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value}")
    return int(value)


@dataclass(frozen=True)
class TriMesh:
    """Triangle mesh with a Newtonian law and a component name per face.

    Attributes
    ----------
    vertices : numpy.ndarray
        (n, 3) float, body axes, unit of the configuration (ft full scale, in for models).
    faces : numpy.ndarray
        (m, 3) int, counter-clockwise seen from outside.
    law : numpy.ndarray
        (m,) str, ``"impact"`` or ``"modified"``.
    component : numpy.ndarray
        (m,) str, ``"nose"``, ``"cone"``, ``"base"``, ``"nozzle"``, ``"antenna"``.
    """

    vertices: np.ndarray
    faces: np.ndarray
    law: np.ndarray
    component: np.ndarray

    def __post_init__(self):
        v = np.asarray(self.vertices)
        f = np.asarray(self.faces)
        if v.ndim != 2 or v.shape[1] != 3:
            raise ValueError(f"vertices must have shape (n, 3), got {v.shape}")
        if f.ndim != 2 or f.shape[1] != 3:
            raise ValueError(f"faces must have shape (m, 3), got {f.shape}")
        if f.size and (f.min() < 0 or f.max() >= len(v)):
            raise ValueError(f"faces index vertices 0..{len(v) - 1}, got {f.min()}..{f.max()}")
        if len(self.law) != len(f) or len(self.component) != len(f):
            raise ValueError("law and component need one entry per face")

    def _cross(self):
        v = self.vertices
        a, b, c = v[self.faces[:, 0]], v[self.faces[:, 1]], v[self.faces[:, 2]]
        return np.cross(b - a, c - a)

    @property
    def areas(self) -> np.ndarray:
        """Face areas, (m,)."""
        return 0.5 * np.linalg.norm(self._cross(), axis=1)

    @property
    def normals(self) -> np.ndarray:
        """Unit outward face normals, (m, 3)."""
        cross = self._cross()
        return cross / np.linalg.norm(cross, axis=1)[:, None]

    @property
    def centroids(self) -> np.ndarray:
        """Face centroids, (m, 3)."""
        return self.vertices[self.faces].mean(axis=1)

    def area(self) -> float:
        """Total surface area."""
        return float(self.areas.sum())

    def volume(self) -> float:
        """Enclosed volume by the divergence theorem, sum of a . (b x c) / 6 (> 0 if outward)."""
        v = self.vertices
        a, b, c = v[self.faces[:, 0]], v[self.faces[:, 1]], v[self.faces[:, 2]]
        return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)

    def is_closed(self) -> bool:
        """True if every directed edge occurs once and its reverse once (closed, oriented)."""
        f = self.faces
        edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        n = len(self.vertices)
        code = edges[:, 0].astype(np.int64) * n + edges[:, 1]
        reverse = edges[:, 1].astype(np.int64) * n + edges[:, 0]
        unique, counts = np.unique(code, return_counts=True)
        if np.any(counts != 1):
            return False
        return bool(np.all(np.isin(reverse, unique)))

    def select(self, component: str) -> TriMesh:
        """Sub-mesh of one component (not closed; for plotting and bookkeeping).

        Raises ValueError naming ``component`` and the components present if it has no faces.
        """
        present = sorted({str(c) for c in self.component})
        if component not in present:
            raise ValueError(f"component must be one of {present}, got {component!r}")
        keep = self.component == component
        return TriMesh(self.vertices, self.faces[keep], self.law[keep], self.component[keep])


def _outline(config: Configuration, n_along: int, n_around: int):
    """Outline points and, per piece between consecutive points, its law and component."""
    segments = config.segments()
    total = sum(s.length for s in segments)
    dphi = 2.0 * math.pi / n_around
    points, laws, comps = [np.array([segments[0].start], dtype=float)], [], []
    for seg in segments:
        n = max(1, round(n_along * seg.length / total))
        if seg.kind == "line" and seg.start[0] == seg.end[0]:
            # Flat annuli (base, lip, nozzle exit): pieces no longer than the ring spacing at
            # the outer radius. These short faces are where shadow edges fall; one or two
            # long radial slivers would let a thin lit band between two shadows slip
            # between the test points.
            width = max(seg.start[1], seg.end[1]) * dphi
            n = max(n, math.ceil(seg.length / width - 1e-9))
        if seg.kind == "arc":
            # Nose pieces no coarser than the circumferential spacing keeps the chord error of
            # the arc at the level of the ring polygons.
            sweep = seg.length / math.dist(seg.start, seg.center)
            n = max(n, 4, math.ceil(sweep / dphi))
        pts = seg.points(n)
        points.append(pts[1:])
        laws += [seg.law] * n
        comps += [seg.component] * n
    return np.vstack(points), laws, comps


def _outline_scale(config, pts):
    """Size of the body for the on-axis test: overall length or base diameter of a
    Configuration, else the larger of the outline's axial extent and diameter."""
    if isinstance(config, Configuration):
        return max(config.overall_length, config.body.base_diameter)
    return max(float(np.ptp(pts[:, 0])), 2.0 * float(np.abs(pts[:, 1]).max()))


def revolve(config: Configuration, n_around: int = 96, n_along: int = 48) -> TriMesh:
    """Closed mesh of a configuration by revolving its outline about the x axis.

    Parameters
    ----------
    config : trailblazer.geometry.Configuration or object with ``segments()``
        The outline (:meth:`Configuration.segments`, or a
        :class:`trailblazer.geometry.pieces.PieceBody`).
    n_around : int
        Vertices per ring, an integer >= 3.
    n_along : int
        Approximate number of pieces along the outline, an integer >= 1 (each straight
        segment gets at least one, the nose arc at least 4 and no piece wider than
        360 / ``n_around`` deg, a flat annulus no piece longer than the ring spacing at its
        outer radius).
    """
    n_around = _check_count("n_around", n_around, MIN_N_AROUND)
    n_along = _check_count("n_along", n_along, MIN_N_ALONG)
    pts, laws, comps = _outline(config, n_along, n_around)
    phi = 2.0 * math.pi * np.arange(n_around) / n_around
    cos, sin = np.cos(phi), np.sin(phi)
    scale = _outline_scale(config, pts)
    on_axis = np.abs(pts[:, 1]) <= 1e-12 * scale

    vertices, rings = [], []
    count = 0
    for (x, r), pole in zip(pts, on_axis, strict=True):
        if pole:
            vertices.append(np.array([[x, 0.0, 0.0]]))
            rings.append(np.full(n_around, count))
            count += 1
        else:
            vertices.append(np.column_stack([np.full(n_around, x), r * cos, r * sin]))
            rings.append(count + np.arange(n_around))
            count += n_around
    vertices = np.vstack(vertices)

    faces, face_law, face_comp = [], [], []
    for k in range(len(pts) - 1):
        lo, hi = rings[k], rings[k + 1]
        lo1, hi1 = np.roll(lo, -1), np.roll(hi, -1)
        tris = []
        if not on_axis[k]:
            tris.append(np.column_stack([lo, lo1, hi1]))
        if not on_axis[k + 1]:
            tris.append(np.column_stack([lo, hi1, hi]))
        if on_axis[k] and on_axis[k + 1]:
            raise ValueError(f"outline runs along the axis between points {k} and {k + 1}")
        tris = np.vstack(tris)
        faces.append(tris)
        face_law += [laws[k]] * len(tris)
        face_comp += [comps[k]] * len(tris)
    return TriMesh(vertices, np.vstack(faces).astype(np.int64),
                   np.array(face_law), np.array(face_comp))
