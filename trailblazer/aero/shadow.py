"""Which part of each face the free stream reaches: the two shadow rules of the panel method.

``"fraction"`` (default, :func:`visible_fraction`) loads the visible part of each face, found
from its vertex rays, bisection of the shadow edge along its edges and a straight cut:
second order in the facet size, checked against the exact shadowed integral of
:mod:`trailblazer.aero.exact_shadow`. ``"centroid"`` (:func:`wetted_mask`) loads a face wholly
or not at all by the ray from its centroid: first order where a shadow edge crosses the
surface, kept for comparison. Rays are cast by :mod:`trailblazer.geometry.raycast`;
:class:`RayCache` lets several sweeps over the same angles of one mesh share its grids.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from trailblazer.aero.faces import alpha_array, as_face_geometry, flow_direction, sin_delta
from trailblazer.geometry.raycast import ParallelRays

__all__ = ["SHADOW_RULES", "wetted_mask", "visible_fraction", "RayCache"]

#: Shadow rules: ``"fraction"`` loads the visible part of each face (second order),
#: ``"centroid"`` loads a face wholly or not at all by its centroid's ray (first order).
SHADOW_RULES = ("fraction", "centroid")

# Halvings of an edge to locate a shadow edge on it (2^-16 of the edge).
_EDGE_BISECTIONS = 16

# Times a face whose shadow edge is not one straight cut may be split into four.
_MAX_SPLITS = 3


def check_shadow_rule(shadow):
    """``shadow`` if it is one of :data:`SHADOW_RULES`, else ValueError naming it."""
    if shadow not in SHADOW_RULES:
        raise ValueError(f"shadow must be one of {SHADOW_RULES}, got {shadow!r}")
    return shadow

def wetted_mask(mesh, alpha_deg, *, shadowing=True, rays=None):
    """Faces that face the flow and whose centroid the free stream reaches (centroid rule).

    This is the all-or-nothing test of the ``"centroid"`` shadow rule; the default
    ``"fraction"`` rule of :func:`~trailblazer.aero.panel.coefficients` uses
    :func:`visible_fraction` instead.

    Parameters
    ----------
    mesh : object or FaceGeometry
        Triangle mesh (see :func:`~trailblazer.aero.faces.face_geometry`).
    alpha_deg : float or array_like
        Angle(s) of attack, deg, in [0, 180].
    shadowing : bool
        If True, faces whose centroid is hidden from the free stream carry no pressure.
    rays : callable, optional
        Ray caster factory ``rays(direction, vertices, faces)`` returning an object with
        ``occluded(points, *, self_faces=None)``; default
        :class:`trailblazer.geometry.raycast.ParallelRays` (:class:`RayCache` reuses its grids).

    Returns
    -------
    numpy.ndarray of bool, shape (m,) or (k, m)
        True where the face is loaded.
    """
    geometry = as_face_geometry(mesh)
    alpha, scalar = alpha_array(alpha_deg)
    v_hat = flow_direction(alpha)
    facing = wetted_faces(geometry, v_hat, sin_delta(geometry, v_hat) > 0.0, shadowing, rays)
    return facing[0] if scalar else facing


def wetted_faces(geometry, v_hat, facing, shadowing, rays=None):
    """:func:`wetted_mask` (k, m) from the flow directions and the facing faces (changed)."""
    if shadowing:
        for k in range(len(v_hat)):
            idx = np.nonzero(facing[k] & ~geometry.exposed)[0]
            if len(idx) == 0:
                continue
            caster = (rays or ParallelRays)(-v_hat[k], geometry.vertices, geometry.faces)
            hidden = caster.occluded(geometry.centroid[idx], self_faces=idx)
            facing[k, idx[hidden]] = False
    return facing


class RayCache:
    """Ray caster factory that keeps the grids it built, for the ``rays`` argument.

    ``RayCache()(direction, vertices, faces)`` returns the
    :class:`trailblazer.geometry.raycast.ParallelRays` of that flow direction and mesh,
    built on the first request and reused for the same direction (bitwise) and the same
    vertex and face arrays (the same objects). Two sweeps over the same angles of one mesh,
    such as the two shadow rules or the onset scans of both rules, then build each grid
    once. A reused grid is the one a new ParallelRays would build, so no result changes.

    Parameters
    ----------
    size : int
        Most grids kept (the least recently used goes first), >= 1. A grid of a mesh of m
        faces holds about 100 m bytes.
    """

    def __init__(self, size=64):
        if int(size) != size or size < 1:
            raise ValueError(f"size must be an integer >= 1, got {size!r}")
        self.size = int(size)
        self._grids: OrderedDict = OrderedDict()

    def __call__(self, direction, vertices, faces):
        """The ParallelRays of ``direction`` over the mesh (vertices, faces)."""
        d = np.asarray(direction, dtype=float)
        key = (d.tobytes(), d.shape, id(vertices), id(faces))
        entry = self._grids.get(key)
        if entry is not None and entry[1] is vertices and entry[2] is faces:
            self._grids.move_to_end(key)
            return entry[0]
        rays = ParallelRays(direction, vertices, faces)
        self._grids[key] = (rays, vertices, faces)
        while len(self._grids) > self.size:
            self._grids.popitem(last=False)
        return rays

def _edge_cuts(rays, o, p, q, o_seen):
    """Fractions t1, t2 along o->p and o->q where the visibility first differs from o's."""
    start = np.concatenate([o, o])
    ends = np.concatenate([p, q])
    first = np.concatenate([o_seen, o_seen])
    lo = np.zeros(len(start))
    hi = np.ones(len(start))
    for _ in range(_EDGE_BISECTIONS):
        mid = 0.5 * (lo + hi)
        same = ~rays.occluded(start + mid[:, None] * (ends - start)) == first
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    t = 0.5 * (lo + hi)
    return t[:len(o)], t[len(o):]

def _fraction_one(geometry, v_hat, facing, fraction, centroid, rays_type=None):
    """Visible fraction and visible-part centroid of each face at one flow direction.

    Written into ``fraction`` (m,) and ``centroid`` (m, 3), which hold ``facing`` and the
    face centroids on entry: only the faces that need ray casting are changed.

    Faces that face the flow and are not exposed are tested at their three vertices and
    their centroid. All four agreeing: wholly visible or hidden. One vertex odd: the shadow
    edge is located on the two edges from the odd vertex by bisection and the straight cut
    between the crossings splits the face into a triangle and a quadrilateral, kept if the
    centroid lies on the side the cut predicts. Anything else (a shadow edge crossing an
    edge twice, a thin lit or shadowed band) splits the triangle into four and repeats, at
    most ``_MAX_SPLITS`` times; then the centroid decides.
    """
    idx = np.nonzero(facing & ~geometry.exposed)[0]
    if len(idx) == 0:
        return
    rays = (rays_type or ParallelRays)(-v_hat, geometry.vertices, geometry.faces)
    faces = geometry.faces[idx]
    used, inverse = np.unique(faces, return_inverse=True)
    seen_used = ~rays.occluded(geometry.vertices[used])
    state = seen_used[inverse.reshape(faces.shape)]
    tri = geometry.vertices[faces]                      # (n, 3 vertices, 3)
    owner = np.arange(len(idx))
    weight = np.ones(len(idx))
    area_sum = np.zeros(len(idx))
    moment_sum = np.zeros((len(idx), 3))

    def accept(sel, fraction, where):
        np.add.at(area_sum, owner[sel], weight[sel] * fraction)
        np.add.at(moment_sum, owner[sel], (weight[sel] * fraction)[:, None] * where)

    for depth in range(_MAX_SPLITS + 1):
        if depth:
            state = ~rays.occluded(tri.reshape(-1, 3)).reshape(-1, 3)
        c = tri.mean(axis=1)
        c_seen = ~rays.occluded(c)
        n_seen = state.sum(axis=1)
        last = depth == _MAX_SPLITS
        uniform = (n_seen == 0) | (n_seen == 3)
        agree = uniform & (c_seen == (n_seen == 3))
        accept(agree & (n_seen == 3), np.ones(int(np.sum(agree & (n_seen == 3)))),
               c[agree & (n_seen == 3)])
        split = uniform & ~agree
        if last:
            accept(split & c_seen, np.ones(int(np.sum(split & c_seen))), c[split & c_seen])
            split[:] = False
        cut = np.nonzero(~uniform)[0]
        if len(cut):
            odd = np.argmax(state[cut] == (n_seen[cut] == 1)[:, None], axis=1)
            o, p, q = (tri[cut, (odd + j) % 3] for j in range(3))
            o_seen = state[cut, odd]
            t1, t2 = _edge_cuts(rays, o, p, q, o_seen)
            f_odd = t1 * t2
            c_odd = o + (t1[:, None] * (p - o) + t2[:, None] * (q - o)) / 3.0
            # the centroid o + (p - o)/3 + (q - o)/3 is in the odd corner iff 1/t1 + 1/t2 <= 3
            in_corner = t1 * t2 * 3.0 >= t1 + t2
            expect = np.where(in_corner, o_seen, ~o_seen)
            good = (expect == c_seen[cut]) | last
            rest = np.maximum(1.0 - f_odd, 1e-300)
            c_rest = (c[cut] - f_odd[:, None] * c_odd) / rest[:, None]
            f_vis = np.where(o_seen, f_odd, 1.0 - f_odd)
            c_vis = np.where(o_seen[:, None], c_odd, c_rest)
            keep = good & (f_vis > 0.0)
            accept(cut[keep], f_vis[keep], c_vis[keep])
            split[cut[~good]] = True
        if not np.any(split):
            break
        # Four children per split triangle: the corners and the middle of the edge midpoints.
        t = tri[split]
        m01, m12, m20 = (0.5 * (t[:, i] + t[:, (i + 1) % 3]) for i in range(3))
        children = np.stack([
            np.stack([t[:, 0], m01, m20], axis=1), np.stack([m01, t[:, 1], m12], axis=1),
            np.stack([m20, m12, t[:, 2]], axis=1), np.stack([m01, m12, m20], axis=1)], axis=1)
        tri = children.reshape(-1, 3, 3)
        owner = np.repeat(owner[split], 4)
        weight = np.repeat(weight[split] / 4.0, 4)
    fraction[idx] = area_sum
    lit = area_sum > 0.0
    centroid[idx[lit]] = moment_sum[lit] / area_sum[lit][:, None]

def visible_fraction(mesh, alpha_deg, *, shadowing=True, rays=None):
    """Area fraction of each face that faces the flow and is reached by the free stream.

    The ``"fraction"`` shadow rule: a face turned away from the flow has fraction 0; a face
    on a supporting plane of the mesh (:func:`~trailblazer.aero.faces.exposed_faces`) that faces
    the flow has 1;
    every other facing face has its vertices ray-cast upstream, and a face whose vertices
    disagree is cut along the straight line between the shadow edge's crossings of its two
    edges (found by bisection along the edges). The cut misses the curved shadow edge by
    O(h^2) over a facet of size h, so the loaded area converges at second order.

    Parameters
    ----------
    mesh : object or FaceGeometry
        Triangle mesh (see :func:`~trailblazer.aero.faces.face_geometry`).
    alpha_deg : float or array_like
        Angle(s) of attack, deg, in [0, 180].
    shadowing : bool
        If False, the fraction is 1 on every face that faces the flow.
    rays : callable, optional
        Ray caster factory ``rays(direction, vertices, faces)`` returning an object with
        ``occluded(points)``; default :class:`trailblazer.geometry.raycast.ParallelRays` (another
        engine can be swapped in to compare, as ``benchmarks/bench_panel.py`` does).

    Returns
    -------
    fraction : numpy.ndarray, shape (m,) or (k, m)
        Visible area over face area, in [0, 1].
    centroid : numpy.ndarray, shape (m, 3) or (k, m, 3)
        Centroid of the visible part (the face centroid where it is wholly visible or
        hidden), mesh length unit.
    """
    geometry = as_face_geometry(mesh)
    alpha, scalar = alpha_array(alpha_deg)
    v_hat = flow_direction(alpha)
    fraction, centroid = loaded_fractions(geometry, v_hat, sin_delta(geometry, v_hat) > 0.0,
                                    shadowing, rays)
    return (fraction[0], centroid[0]) if scalar else (fraction, centroid)


def loaded_fractions(geometry, v_hat, facing, shadowing, rays=None):
    """:func:`visible_fraction` (k, m) and (k, m, 3) from the flow directions and the facing
    faces."""
    fraction = facing.astype(float)
    centroid = np.broadcast_to(geometry.centroid, (len(v_hat),) + geometry.centroid.shape).copy()
    if shadowing:
        for k in range(len(v_hat)):
            _fraction_one(geometry, v_hat[k], facing[k], fraction[k], centroid[k], rays)
    return fraction, centroid
