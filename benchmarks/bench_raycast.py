"""Timing of the ray caster: the compiled loops against the vectorised NumPy form they replaced.

Plain script (no asserts on time)::

    python benchmarks/bench_raycast.py [n_around n_along]

``trailblazer.geometry.raycast.ParallelRays`` fills its grid and tests each point against
its cell's triangles in two Numba loops. Until December 2026 both were vectorised NumPy: a
stable argsort of (triangle, cell) pairs for the grid, and chunked arrays of (point,
triangle) pairs for the queries. That form is kept below, as ``NumpyRays``, to show what the
compiled loops buy and that they decide every ray the same way: the script casts the rays the
panel method casts (every vertex of every facing, non-exposed face, at 0-180 deg every 5 deg)
on the afterbody meshes of Figs. 5-8 and counts the rays the two forms decide differently
(the goal is none), then reports the time of each for building the grids and for querying.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from trailblazer.aero.faces import _sin_delta
from trailblazer.aero.panel import face_geometry, flow_direction
from trailblazer.geometry import raycast
from trailblazer.geometry.mesh import PANEL_MESH
from trailblazer.note.bodies import configuration_mesh

ALPHA = np.arange(0.0, 181.0, 5.0)
CASES = [(m, c) for m in ("model1", "model2") for c in ("nozzle", "nozzle_antenna")]
_CHUNK_PAIRS = 2_000_000


def _numpy_grid(lo, hi):
    """The grid as built before the Numba loops: the same cells, by a stable argsort.

    ``lo``, ``hi``: the projected triangles' bounding boxes (:func:`raycast._triangles`).
    """
    n_faces_hint = len(lo)
    origin = lo.min(axis=0)
    span = np.maximum(hi.max(axis=0) - origin, 1e-300)
    size = np.sqrt(span[0] * span[1] / max(n_faces_hint, 1))
    size = max(size, np.median(np.maximum(hi - lo, 0.0), axis=0).max(), float(span.max()) / 4096.0)

    def cells(size):
        shape = np.maximum(np.ceil(span / size).astype(np.int64), 1)
        i0 = np.clip(((lo - origin) / size).astype(np.int64), 0, shape - 1)
        i1 = np.clip(((hi - origin) / size).astype(np.int64), 0, shape - 1)
        return shape, i0, i1 - i0 + 1

    shape, i0, width = cells(size)
    counts = width[:, 0] * width[:, 1]
    while counts.sum() > raycast._MAX_PAIRS_PER_FACE * len(counts) and size < span.max():
        size *= 2.0
        shape, i0, width = cells(size)
        counts = width[:, 0] * width[:, 1]
    tri = np.repeat(np.arange(len(counts)), counts)
    local = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    wx = width[tri, 0]
    cell = (i0[tri, 1] + local // wx) * shape[0] + i0[tri, 0] + local % wx
    cell_tris = tri[np.argsort(cell, kind="stable")]
    cell_count = np.bincount(cell, minlength=int(shape[0] * shape[1]))
    return size, origin, shape, cell_tris, np.cumsum(cell_count) - cell_count, cell_count


class NumpyRays(raycast.ParallelRays):
    """ParallelRays with the grid and the queries of the vectorised NumPy form (the triangle
    table and boxes come from the compiled ``raycast._triangles`` in both forms)."""

    def __init__(self, direction, vertices, faces):
        grid = raycast._grid
        raycast._grid = _numpy_grid
        try:
            super().__init__(direction, vertices, faces)
        finally:
            raycast._grid = grid

    def occluded(self, points, *, self_faces=None):
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        hidden = np.zeros(len(pts), dtype=bool)
        if len(pts) == 0 or self.empty:
            return hidden
        p_uv, p_depth = pts @ self.basis, pts @ self.direction
        cxy = np.floor((p_uv - self.origin) / self.size).astype(np.int64)
        candidates = np.nonzero(np.all((cxy >= 0) & (cxy < self.shape), axis=1))[0]
        cell = cxy[candidates, 1] * self.shape[0] + cxy[candidates, 0]
        n_cand = self.cell_count[cell]
        self_map = None if self_faces is None else np.asarray(self_faces, dtype=np.int64)
        tol, depth_tol = raycast._EDGE_TOL, raycast._DEPTH_TOL * self.scale
        bounds = np.cumsum(n_cand)
        begin = 0
        while begin < len(candidates):
            limit = (bounds[begin - 1] if begin else 0) + _CHUNK_PAIRS
            end = max(int(np.searchsorted(bounds, limit, side="right")), begin + 1)
            counts = n_cand[begin:end]
            total = int(counts.sum())
            if total:
                which = np.repeat(np.arange(begin, end), counts)
                offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
                tri = self.cell_tris[np.repeat(self.cell_start[cell[begin:end]], counts)
                                     + offsets]
                origin_id = candidates[which]
                row = self.table[tri]
                chosen = candidates[begin:end]
                wu = np.repeat(p_uv[chosen, 0], counts) - row[:, 0]
                wv = np.repeat(p_uv[chosen, 1], counts) - row[:, 1]
                beta = wu * row[:, 2] + wv * row[:, 3]
                gamma = wu * row[:, 4] + wv * row[:, 5]
                inside = (beta >= -tol) & (gamma >= -tol) & (beta + gamma <= 1.0 + tol)
                row, beta, gamma = row[inside], beta[inside], gamma[inside]
                origin_id, tri = origin_id[inside], tri[inside]
                hit = row[:, 6] + beta * row[:, 7] + gamma * row[:, 8] > (p_depth[origin_id]
                                                                           + depth_tol)
                if self_map is not None:
                    hit &= self.tri_index[tri] != self_map[origin_id]
                hidden[origin_id[hit]] = True
            begin = end
        return hidden


def _rays(geometry):
    """The (direction, points, self faces) of the vertex and centroid rays at every angle."""
    v_hat = flow_direction(ALPHA)
    facing = _sin_delta(geometry, v_hat) > 0.0
    for k in range(len(ALPHA)):
        idx = np.nonzero(facing[k] & ~geometry.exposed)[0]
        used = np.unique(geometry.faces[idx])
        yield -v_hat[k], geometry.vertices[used], geometry.centroid[idx], idx


def main(argv):
    mesh = tuple(int(a) for a in argv[:2]) if len(argv) >= 2 else PANEL_MESH
    raycast.ParallelRays([1.0, 0.0, 0.0], np.eye(3), [[0, 1, 2]]).occluded(np.zeros((1, 3)))
    print(f"mesh {mesh[0]} x {mesh[1]}, {len(ALPHA)} angles, vertex and centroid rays")
    total = {"numpy": [0.0, 0.0], "numba": [0.0, 0.0]}
    n_rays = n_differ = 0
    for model, config in CASES:
        g = face_geometry(configuration_mesh(model, config, *mesh))
        for direction, verts, cents, idx in _rays(g):
            answers = {}
            for name, kind in (("numpy", NumpyRays), ("numba", raycast.ParallelRays)):
                t0 = time.perf_counter()
                rays = kind(direction, g.vertices, g.faces)
                t1 = time.perf_counter()
                answers[name] = (rays.occluded(verts), rays.occluded(cents, self_faces=idx))
                t2 = time.perf_counter()
                total[name][0] += t1 - t0
                total[name][1] += t2 - t1
            n_rays += len(verts) + len(cents)
            n_differ += int(np.sum(answers["numpy"][0] != answers["numba"][0])
                            + np.sum(answers["numpy"][1] != answers["numba"][1]))
    print(f"rays cast: {n_rays}; decided differently by the two forms: {n_differ} (goal 0)")
    for name, (build, query) in total.items():
        print(f"  {name:5s}: grids {build:6.2f} s, queries {query:6.2f} s")
    (nb, nq), (cb, cq) = total["numpy"], total["numba"]
    print(f"  compiled / NumPy: grids {nb / cb:.1f} times faster, queries {nq / cq:.1f} "
          f"times faster, together {(nb + nq) / (cb + cq):.1f}")
    return 1 if n_differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
