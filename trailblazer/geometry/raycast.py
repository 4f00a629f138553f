"""Shadowing by ray casting: which surface points are hidden from a uniform free stream.

All rays of one flow direction are parallel, so the test "does the ray from point p
upstream (along -V) hit a triangle" reduces to a 2-D point-in-triangle test in the plane
normal to V, plus a depth check that the hit lies upstream of p. This is the
Moller-Trumbore test (Moller and Trumbore, "Fast, minimum storage ray-triangle
intersection", J. Graphics Tools 2(1), 1997) specialised to parallel rays: the barycentric
coordinates are computed in the projection plane, the ray parameter from the depths of the
three vertices. Candidate triangles for each point come from a uniform grid over the
projected triangles' bounding boxes, built once per flow direction by a counting sort, so
the cost per direction is about proportional to the number of faces.

The loops (the projected triangles' table and boxes, the grid, testing each point against
its cell's triangles) are compiled by Numba; the arithmetic is the same double-precision
sequence as NumPy's (no fast-math, no fused multiply-add), so every decision matches the
vectorised form that ``benchmarks/bench_raycast.py`` keeps as its reference. The
projections of the vertices (matrix products) stay NumPy's.

Units: any consistent length unit; directions are unit vectors.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["projection_basis", "ParallelRays", "occluded"]

# Relative tolerances (times the mesh size): a hit must lie this far upstream of the
# ray origin, and a point this close outside a triangle's edge still counts as inside, so
# rays through shared edges and vertices of a closed mesh cannot slip between triangles.
_DEPTH_TOL = 1e-9
_EDGE_TOL = 1e-9
# Target mean number of grid cells per projected triangle bounding box.
_MAX_PAIRS_PER_FACE = 64


def projection_basis(direction):
    """Return two unit vectors ``(e1, e2)`` that with ``direction`` form an orthonormal basis.

    Parameters
    ----------
    direction : array_like, shape (3,)
        Unit ray direction.

    Returns
    -------
    tuple of numpy.ndarray
        ``e1``, ``e2``, each of shape (3,), perpendicular to ``direction`` and to each other.
    """
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    helper = np.array([0.0, 1.0, 0.0]) if abs(d[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = helper - d * (helper @ d)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(d, e1)
    return e1, e2


@numba.njit(cache=True, nogil=True)
def _size(verts):
    """Largest extent of the vertices along x, y or z (``np.ptp(verts, axis=0).max()``)."""
    size = 0.0
    for c in range(verts.shape[1]):
        size = max(size, verts[:, c].max() - verts[:, c].min())
    return size


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _triangles(uv, depth, tris, det_tol):
    """Projected triangles: the kept ones, their row of the query table, their boxes.

    A triangle is kept where its projected area is not zero (|det| > ``det_tol``). Row of
    ``table``: vertex a (u, v), the two edge vectors pre-divided by det (so beta and gamma
    need no division), the depth of a and the depth increments along the two edges.
    ``lo``, ``hi``: the kept triangles' bounding boxes in (u, v).
    """
    m = tris.shape[0]
    det = np.empty(m)
    n_keep = 0
    for t in range(m):
        i, j, k = tris[t, 0], tris[t, 1], tris[t, 2]
        v0u, v0v = uv[j, 0] - uv[i, 0], uv[j, 1] - uv[i, 1]
        v1u, v1v = uv[k, 0] - uv[i, 0], uv[k, 1] - uv[i, 1]
        det[t] = v0u * v1v - v0v * v1u
        if abs(det[t]) > det_tol:
            n_keep += 1
    tri_index = np.empty(n_keep, dtype=np.int64)
    table = np.empty((n_keep, 9))
    lo = np.empty((n_keep, 2))
    hi = np.empty((n_keep, 2))
    row = 0
    for t in range(m):
        if not abs(det[t]) > det_tol:
            continue
        i, j, k = tris[t, 0], tris[t, 1], tris[t, 2]
        v0u, v0v = uv[j, 0] - uv[i, 0], uv[j, 1] - uv[i, 1]
        v1u, v1v = uv[k, 0] - uv[i, 0], uv[k, 1] - uv[i, 1]
        inv_det = 1.0 / det[t]
        da = depth[i]
        table[row, 0] = uv[i, 0]
        table[row, 1] = uv[i, 1]
        table[row, 2] = v1v * inv_det
        table[row, 3] = -v1u * inv_det
        table[row, 4] = -v0v * inv_det
        table[row, 5] = v0u * inv_det
        table[row, 6] = da
        table[row, 7] = depth[j] - da
        table[row, 8] = depth[k] - da
        for c in range(2):
            lo[row, c] = min(min(uv[i, c], uv[j, c]), uv[k, c])
            hi[row, c] = max(max(uv[i, c], uv[j, c]), uv[k, c])
        tri_index[row] = t
        row += 1
    return tri_index, table, lo, hi


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _cells(lo, hi, origin, size, span):
    """Grid shape and each box's first and last cell (i0, i1) for cells of side ``size``."""
    shape = np.empty(2, dtype=np.int64)
    for c in range(2):
        shape[c] = max(np.int64(np.ceil(span[c] / size)), 1)
    m = lo.shape[0]
    i0 = np.empty((m, 2), dtype=np.int64)
    i1 = np.empty((m, 2), dtype=np.int64)
    total = 0
    for t in range(m):
        for c in range(2):
            i0[t, c] = min(max(np.int64((lo[t, c] - origin[c]) / size), 0), shape[c] - 1)
            i1[t, c] = min(max(np.int64((hi[t, c] - origin[c]) / size), 0), shape[c] - 1)
        total += (i1[t, 0] - i0[t, 0] + 1) * (i1[t, 1] - i0[t, 1] + 1)
    return shape, i0, i1, total


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _grid(lo, hi):
    """Uniform grid over the projected triangles' boxes: cell size, origin, shape, CSR."""
    m = lo.shape[0]
    origin = np.empty(2)
    span = np.empty(2)
    side = np.empty((m, 2))
    for c in range(2):
        origin[c] = lo[:, c].min()
        span[c] = max(hi[:, c].max() - origin[c], 1e-300)
        for t in range(m):
            side[t, c] = max(hi[t, c] - lo[t, c], 0.0)
    # Cell size near the typical triangle size: about one cell per face over the area,
    # never smaller than the median bounding-box side (long slivers would flood the grid).
    size = np.sqrt(span[0] * span[1] / max(m, 1))
    median_side = max(np.median(side[:, 0]), np.median(side[:, 1]))
    size = max(size, median_side, span.max() / 4096.0)
    shape, i0, i1, total = _cells(lo, hi, origin, size, span)
    while total > _MAX_PAIRS_PER_FACE * m and size < span.max():
        # A few huge boxes (triangles seen edge-on, long fans): coarsen the grid.
        size *= 2.0
        shape, i0, i1, total = _cells(lo, hi, origin, size, span)
    cell_tris, cell_start, cell_count = _fill_cells(i0, i1, shape[0], shape[1])
    return size, origin, shape, cell_tris, cell_start, cell_count


@numba.njit(cache=True, nogil=True)
def _fill_cells(i0, i1, nx, ny):
    """CSR of the grid: the triangles of each cell in increasing order (a counting sort)."""
    cell_count = np.zeros(nx * ny, dtype=np.int64)
    for t in range(i0.shape[0]):
        for iy in range(i0[t, 1], i1[t, 1] + 1):
            for ix in range(i0[t, 0], i1[t, 0] + 1):
                cell_count[iy * nx + ix] += 1
    cell_start = np.zeros(nx * ny, dtype=np.int64)
    total = 0
    for c in range(nx * ny):
        cell_start[c] = total
        total += cell_count[c]
    cell_tris = np.empty(total, dtype=np.int64)
    fill = cell_start.copy()
    for t in range(i0.shape[0]):
        for iy in range(i0[t, 1], i1[t, 1] + 1):
            for ix in range(i0[t, 0], i1[t, 0] + 1):
                c = iy * nx + ix
                cell_tris[fill[c]] = t
                fill[c] += 1
    return cell_tris, cell_start, cell_count


@numba.njit(cache=True, nogil=True)
def _occluded_cells(p_uv, p_depth, cxy, table, cell_tris, cell_start, cell_count, nx, ny,
                    tri_index, self_map, edge_tol, depth_tol):
    """For each point, whether a triangle of its grid cell blocks its ray (see ParallelRays).

    ``self_map`` has one entry per point (the face it lies on) or none (no face skipped).
    """
    n = p_uv.shape[0]
    hidden = np.zeros(n, dtype=np.bool_)
    skip_self = self_map.shape[0] == n
    for i in range(n):
        ix, iy = cxy[i, 0], cxy[i, 1]
        if ix < 0 or iy < 0 or ix >= nx or iy >= ny:
            continue
        c = iy * nx + ix
        pu, pv, pd = p_uv[i, 0], p_uv[i, 1], p_depth[i] + depth_tol
        for j in range(cell_start[c], cell_start[c] + cell_count[c]):
            t = cell_tris[j]
            wu = pu - table[t, 0]
            wv = pv - table[t, 1]
            beta = wu * table[t, 2] + wv * table[t, 3]
            gamma = wu * table[t, 4] + wv * table[t, 5]
            if beta >= -edge_tol and gamma >= -edge_tol and beta + gamma <= 1.0 + edge_tol:
                if table[t, 6] + beta * table[t, 7] + gamma * table[t, 8] > pd:
                    if not skip_self or tri_index[t] != self_map[i]:
                        hidden[i] = True
                        break
    return hidden


class ParallelRays:
    """Shadow queries for one flow direction: the grid is built once, then queried many times.

    Parameters
    ----------
    direction : array_like, shape (3,)
        Ray direction, common to all rays (for shadowing the upstream direction -V_hat);
        need not be normalised.
    vertices : array_like, shape (n, 3)
        Mesh vertices.
    faces : array_like of int, shape (m, 3)
        Triangles as vertex indices. Orientation does not matter: a ray is blocked by any
        face it crosses, from either side.

    Notes
    -----
    Parallel-ray form of the Moller-Trumbore test (1997): barycentric coordinates of the
    projected point in each projected candidate triangle, then the depth of the hit along
    the ray from the vertex depths. Triangles seen exactly edge-on (zero projected area)
    cannot block a ray by themselves and are skipped; their neighbours do the blocking.
    """

    def __init__(self, direction, vertices, faces):
        verts = np.asarray(vertices, dtype=float)
        tris = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        e1, e2 = projection_basis(d)
        self.basis = np.stack([e1, e2], axis=1)  # (3, 2)
        self.direction = d
        self.scale = _size(verts) if len(verts) else 1.0
        self.scale = self.scale or 1.0
        self.empty = True
        if len(tris) == 0:
            return
        uv = verts @ self.basis
        depth = verts @ d
        self.tri_index, self.table, lo, hi = _triangles(uv, depth, tris,
                                                         1e-14 * self.scale * self.scale)
        if len(self.tri_index) == 0:
            return
        self.empty = False
        (self.size, self.origin, self.shape, self.cell_tris, self.cell_start,
         self.cell_count) = _grid(lo, hi)

    def occluded(self, points, *, self_faces=None):
        """Return which points are hidden: the ray from each point along the direction hits a face.

        Parameters
        ----------
        points : array_like, shape (k, 3)
            Ray origins, same length unit as the vertices.
        self_faces : array_like of int, shape (k,), optional
            Index of the face each point lies on; that face is not tested against its own
            ray.

        Returns
        -------
        numpy.ndarray of bool, shape (k,)
            True where the ray meets a face at a positive distance (more than 1e-9 of the
            mesh size) from its origin.
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        hidden = np.zeros(len(pts), dtype=bool)
        if len(pts) == 0 or self.empty:
            return hidden
        p_uv = pts @ self.basis
        p_depth = pts @ self.direction
        cxy = np.floor((p_uv - self.origin) / self.size).astype(np.int64)
        self_map = (np.zeros(0, dtype=np.int64) if self_faces is None
                    else np.asarray(self_faces, dtype=np.int64).reshape(-1))
        if self_faces is not None and len(self_map) != len(pts):
            raise ValueError(f"self_faces has {len(self_map)} entries for {len(pts)} points")
        return _occluded_cells(p_uv, p_depth, cxy, self.table, self.cell_tris,
                               self.cell_start, self.cell_count, int(self.shape[0]),
                               int(self.shape[1]), self.tri_index, self_map, _EDGE_TOL,
                               _DEPTH_TOL * self.scale)


def occluded(points, direction, vertices, faces, *, self_faces=None):
    """Return which points are hidden: the ray from each point along ``direction`` hits a face.

    One-shot form of :class:`ParallelRays` (build the grid for ``direction``, query once).

    Parameters
    ----------
    points : array_like, shape (k, 3)
        Ray origins (for shadowing: face centroids), same length unit as ``vertices``.
    direction : array_like, shape (3,)
        Ray direction, common to all rays; for shadowing the upstream direction -V_hat.
        Need not be normalised.
    vertices : array_like, shape (n, 3)
        Mesh vertices.
    faces : array_like of int, shape (m, 3)
        Triangles as vertex indices; orientation does not matter.
    self_faces : array_like of int, shape (k,), optional
        Index of the face each point lies on; that face is not tested against its own ray.

    Returns
    -------
    numpy.ndarray of bool, shape (k,)
        True where the ray meets a face at a positive distance (more than 1e-9 of the mesh
        size) from its origin.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(pts) == 0:
        return np.zeros(0, dtype=bool)
    return ParallelRays(direction, vertices, faces).occluded(pts, self_faces=self_faces)
