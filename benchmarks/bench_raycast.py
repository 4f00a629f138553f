"""Timing of the ray caster: the compiled loops against the vectorised NumPy form they
replaced.

Plain script (no asserts on time)::

    python benchmarks/bench_raycast.py [n_around n_along]

``trailblazer.geometry.raycast.ParallelRays`` builds its triangle table, fills its grid and
tests each point against its cell's triangles in Numba loops. Until December 2026 all three
were vectorised NumPy: masked column stacks for the table, a stable argsort of (triangle,
cell) pairs for the grid, and chunked arrays of (point, triangle) pairs for the queries.
That form is kept below, as ``NumpyRays``, to show what the compiled loops buy and that they
decide every ray the same way: the script casts the rays the panel method casts (every
vertex of every facing, non-exposed face, at 0-180 deg every 5 deg) on the afterbody meshes
of Figs. 5-8 and counts the grids whose arrays (triangle table, cells) are not bit-identical
and the rays the two forms decide differently (the goal is none for both), then reports the
time of each for building the grids and for querying.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from trailblazer.aero.faces import sin_delta
from trailblazer.aero.panel import face_geometry, flow_direction
from trailblazer.geometry import raycast
from trailblazer.geometry.mesh import PANEL_MESH
from trailblazer.note.bodies import configuration_mesh

ALPHA = np.arange(0.0, 181.0, 5.0)
CASES = [(m, c) for m in ("model1", "model2") for c in ("nozzle", "nozzle_antenna")]
_CHUNK_PAIRS = 2_000_000


def _numpy_grid(uv_tri, n_faces_hint):
    """The grid as built before the Numba loops: the same cells, by a stable argsort."""
    lo, hi = uv_tri.min(axis=1), uv_tri.max(axis=1)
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
    """ParallelRays with the triangle table, the grid and the queries of the NumPy form."""

    def __init__(self, direction, vertices, faces):
        verts = np.asarray(vertices, dtype=float)
        tris = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        self.basis = np.stack(raycast.projection_basis(d), axis=1)
        self.direction = d
        self.scale = float(np.ptp(verts, axis=0).max()) or 1.0
        uv, depth = verts @ self.basis, verts @ d
        a = uv[tris[:, 0]]
        v0, v1 = uv[tris[:, 1]] - a, uv[tris[:, 2]] - a
        det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
        keep = np.abs(det) > (1e-14 * self.scale * self.scale)
        self.empty = not np.any(keep)
        if self.empty:
            return
        self.tri_index = np.nonzero(keep)[0]
        da, inv_det = depth[tris[keep, 0]], 1.0 / det[keep]
        self.table = np.column_stack([
            a[keep], v1[keep, 1] * inv_det, -v1[keep, 0] * inv_det,
            -v0[keep, 1] * inv_det, v0[keep, 0] * inv_det,
            da, depth[tris[keep, 1]] - da, depth[tris[keep, 2]] - da])
        (self.size, self.origin, self.shape, self.cell_tris, self.cell_start,
         self.cell_count) = _numpy_grid(uv[tris[keep]], len(self.tri_index))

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
    facing = sin_delta(geometry, v_hat) > 0.0
    for k in range(len(ALPHA)):
        idx = np.nonzero(facing[k] & ~geometry.exposed)[0]
        used = np.unique(geometry.faces[idx])
        yield -v_hat[k], geometry.vertices[used], geometry.centroid[idx], idx


def main(argv):
    mesh = tuple(int(a) for a in argv[:2]) if len(argv) >= 2 else PANEL_MESH
    raycast.ParallelRays([1.0, 0.0, 0.0], np.eye(3), [[0, 1, 2]]).occluded(np.zeros((1, 3)))
    print(f"mesh {mesh[0]} x {mesh[1]}, {len(ALPHA)} angles, vertex and centroid rays")
    total = {"numpy": [0.0, 0.0], "numba": [0.0, 0.0]}
    n_rays = n_differ = n_grids = n_grids_differ = 0
    for model, config in CASES:
        g = face_geometry(configuration_mesh(model, config, *mesh))
        for direction, verts, cents, idx in _rays(g):
            answers, built = {}, {}
            for name, kind in (("numpy", NumpyRays), ("numba", raycast.ParallelRays)):
                t0 = time.perf_counter()
                rays = built[name] = kind(direction, g.vertices, g.faces)
                t1 = time.perf_counter()
                answers[name] = (rays.occluded(verts), rays.occluded(cents, self_faces=idx))
                t2 = time.perf_counter()
                total[name][0] += t1 - t0
                total[name][1] += t2 - t1
            n_grids += 1
            n_grids_differ += any(
                np.asarray(getattr(built["numpy"], key)).tobytes()
                != np.asarray(getattr(built["numba"], key)).tobytes()
                for key in ("tri_index", "table", "size", "origin", "shape", "cell_tris",
                            "cell_start", "cell_count"))
            n_rays += len(verts) + len(cents)
            n_differ += int(np.sum(answers["numpy"][0] != answers["numba"][0])
                            + np.sum(answers["numpy"][1] != answers["numba"][1]))
    print(f"grids built: {n_grids}; with any array not bit-identical: {n_grids_differ} (goal 0)")
    print(f"rays cast: {n_rays}; decided differently by the two forms: {n_differ} (goal 0)")
    for name, (build, query) in total.items():
        print(f"  {name:5s}: grids {build:6.2f} s, queries {query:6.2f} s")
    (nb, nq), (cb, cq) = total["numpy"], total["numba"]
    print(f"  compiled / NumPy: grids {nb / cb:.1f} times faster, queries {nq / cq:.1f} "
          f"times faster, together {(nb + nq) / (cb + cq):.1f}")
    return 1 if n_differ or n_grids_differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
