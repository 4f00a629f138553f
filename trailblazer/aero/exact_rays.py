"""Closed-form hits of upstream rays on an outline of revolution: the ray test of the exact
shadow (:mod:`trailblazer.aero.exact_shadow`).

Each segment of the outline, revolved about the x axis, is a cone frustum (a cylinder), a
flat annulus or a spherical segment; whether the ray p + t d (d = (dx, 0, dz), t > eps) meets
it is decided in closed form: a quadratic for a cone or a sphere (both roots, free of
cancellation), a plane crossing for an annulus, each hit then checked against the segment's
extent. Only the surfaces whose bounding box the ray can reach are tested (x moves
monotonically along the ray and its distance from the axis never falls below ``|py|``).

The loops over rays and surfaces are compiled by Numba, without fast-math, with the
arithmetic of the vectorised NumPy form they replaced operation for operation
(``benchmarks/bench_exact_shadow.py`` keeps that form and finds no ray decided
differently). The sphere's extent needs arctan2 and hypot, which stay in NumPy (its SIMD
versions may differ from the C library's in the last bit): the kernels return the candidate
sphere hits and :func:`sphere_hits` checks them.

Lengths in the unit of the outline; ``eps`` is 1e-9 of the outline's size.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# Slack of the box test that skips rays which cannot reach a surface, in units of ``eps``
# (1e-9 of the outline's size): 1e-3 of the size, far above the error of a computed hit
# (at worst ~1e-8 of the size, for a ray tangent to a surface).
_REACH_MARGIN = 1e6


class RevolvedSurface:
    """One outline segment revolved about the x axis, with closed-form ray hits."""

    def __init__(self, seg):
        self.seg = seg
        self.law = seg.law
        self.component = seg.component
        self.length = seg.length
        (x0, r0), (x1, r1) = seg.start, seg.end
        if seg.kind == "arc":
            xc, rc = seg.center
            if abs(rc) > 1e-12 * max(1.0, abs(xc)):
                raise ValueError(f"arc centre must lie on the axis, got r_c = {rc}")
            self.kind = "sphere"
            self.xc = xc
            self.radius = math.dist(seg.start, seg.center)
            self.a0 = math.atan2(r0, x0 - xc)
            self.sweep = seg._sweep()
            a1 = self.a0 + self.sweep
            self.a_lo, self.a_hi = min(self.a0, a1), max(self.a0, a1)
            self.box_x = (xc + self.radius * math.cos(self.a_hi),
                          xc + self.radius * math.cos(self.a_lo))
            self.box_r = self.radius if self.a_lo <= 0.5 * math.pi <= self.a_hi else (
                self.radius * max(math.sin(self.a_lo), math.sin(self.a_hi)))
        elif seg.kind == "line":
            self.p0 = np.array([x0, r0], dtype=float)
            self.p1 = np.array([x1, r1], dtype=float)
            dx, dr = x1 - x0, r1 - r0
            self.normal = np.array([-dr, dx]) / math.hypot(dx, dr)  # left of travel: outward
            if abs(dx) <= 1e-12 * math.hypot(dx, dr):
                self.kind = "plane"
                self.x0 = x0
                self.r_lo, self.r_hi = min(r0, r1), max(r0, r1)
                self.box_x = (x0, x0)
            else:
                self.kind = "cone"
                self.slope = dr / dx
                self.c0 = r0 - self.slope * x0
                self.x_lo, self.x_hi = min(x0, x1), max(x0, x1)
                self.box_x = (self.x_lo, self.x_hi)
            self.box_r = max(abs(r0), abs(r1))
        else:
            raise ValueError(f"segment kind must be 'line' or 'arc', got {seg.kind!r}")

    def station(self, t):
        """x, r, n_x, n_r at the fractions ``t`` of the segment (arrays)."""
        if self.kind == "sphere":
            a = self.a0 + t * self.sweep
            c, s = np.cos(a), np.sin(a)
            sign = -math.copysign(1.0, self.sweep)  # left of travel
            return self.xc + self.radius * c, self.radius * s, sign * c, sign * s
        xr = self.p0 + t[:, None] * (self.p1 - self.p0)
        return (xr[:, 0], xr[:, 1], np.full(len(t), self.normal[0]),
                np.full(len(t), self.normal[1]))


# Surface kinds in the packed table of :class:`SurfaceSet`.
_PLANE, _CONE, _SPHERE = 0.0, 1.0, 2.0


class SurfaceSet(tuple):
    """The surfaces of an outline (a tuple of :class:`RevolvedSurface`) with their ray-hit
    parameters packed for the compiled test ``_hit_kernel``.

    Row j of ``table``: kind, the reach bounds x_lo - margin, x_hi + margin and
    (r_max + margin)^2 of the box test, then plane: x0, r_lo^2, r_hi^2; cone: slope, c0,
    x_lo, x_hi; sphere: x_c, R^2. Every entry is the Python float the NumPy form used.
    """

    def __new__(cls, surfaces, eps):
        self = super().__new__(cls, surfaces)
        margin = _REACH_MARGIN * eps
        table = np.zeros((len(self), 8))
        for j, surf in enumerate(self):
            x_lo, x_hi = surf.box_x
            row = [x_lo - margin, x_hi + margin, (surf.box_r + margin) ** 2]
            if surf.kind == "plane":
                row = [_PLANE, *row, surf.x0, surf.r_lo**2, surf.r_hi**2]
            elif surf.kind == "cone":
                row = [_CONE, *row, surf.slope, surf.c0, surf.x_lo, surf.x_hi]
            else:
                row = [_SPHERE, *row, surf.xc, surf.radius**2]
            table[j, :len(row)] = row
        self.table = table
        sphere = table[:, 0] == _SPHERE
        self.n_sphere = int(np.sum(sphere))
        # angular extent of each sphere, indexed by surface number
        self.a_lo = np.array([getattr(s, "a_lo", np.nan) for s in self])
        self.a_hi = np.array([getattr(s, "a_hi", np.nan) for s in self])
        return self


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _roots(a, b, c):
    """Both real roots of a t^2 + b t + c = 0 (NaN where none), cancellation-free."""
    disc = b * b - 4.0 * a * c
    if not disc >= 0.0:
        return np.nan, np.nan
    sq = math.sqrt(disc)
    q = -0.5 * (b + (sq if b >= 0.0 else -sq))
    if abs(a) < 1e-14:
        return (-c / b if b != 0.0 else np.nan), np.nan
    return q / a, c / q


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _reaches(x, y2, ex, table, j):
    """Whether the ray from x (squared distance ``y2`` >= py^2 from the axis) along x-direction
    ``ex`` can meet the box of surface j: x moves monotonically along the ray with the sign
    of ex, and the distance from the axis never falls below ``|py|``."""
    away = (ex <= 0.0 and x < table[j, 1]) or (ex >= 0.0 and x > table[j, 2])
    return not away and y2 <= table[j, 3]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _blocked(x, y, z, ex, ez, eps, table):
    """Whether the ray (x, y, z) + t (ex, 0, ez) meets a plane or cone of ``table`` at t > eps."""
    y2 = y * y
    for j in range(table.shape[0]):
        kind = table[j, 0]
        if kind == _SPHERE or not _reaches(x, y2, ex, table, j):
            continue
        if kind == _PLANE:
            t = (table[j, 4] - x) / ex
            w = z + t * ez
            rho2 = y * y + w * w
            if abs(ex) > 1e-14 and t > eps and rho2 >= table[j, 5] and rho2 <= table[j, 6]:
                return True
            continue
        m, c0 = table[j, 4], table[j, 5]
        w = c0 + m * x
        a = ez * ez - m * m * ex * ex
        b = 2.0 * (z * ez - m * ex * w)
        c = y * y + z * z - w * w
        for t in _roots(a, b, c):
            if math.isfinite(t) and t > eps:
                hx = x + t * ex
                if hx >= table[j, 6] and hx <= table[j, 7]:
                    return True
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _sphere_roots(x, y, z, ex, ez, eps, table, j):
    """The two ray parameters where the ray meets the whole sphere j (NaN: none at t > eps)."""
    qx = x - table[j, 4]
    b = 2.0 * (qx * ex + z * ez)
    c = qx * qx + y * y + z * z - table[j, 5]
    t1, t2 = _roots(1.0, b, c)
    ok1 = math.isfinite(t1) and t1 > eps
    ok2 = math.isfinite(t2) and t2 > eps
    return (t1 if ok1 else np.nan), (t2 if ok2 else np.nan)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _trace(x, y, z, ex, ez, eps, table, ray, cand_ray, cand_surf, cand_z, cand_x, n_cand):
    """One ray: True if a plane or cone blocks it; else its sphere hits are appended to the
    candidate arrays (ray number ``ray``, surface, z and x - x_c of the hit) from ``n_cand``
    on. Returns (blocked, new candidate count)."""
    if _blocked(x, y, z, ex, ez, eps, table):
        return True, n_cand
    y2 = y * y
    for j in range(table.shape[0]):
        if table[j, 0] != _SPHERE or not _reaches(x, y2, ex, table, j):
            continue
        for t in _sphere_roots(x, y, z, ex, ez, eps, table, j):
            if not math.isnan(t):
                cand_ray[n_cand] = ray
                cand_surf[n_cand] = j
                cand_z[n_cand] = z + t * ez
                cand_x[n_cand] = (x + t * ex) - table[j, 4]
                n_cand += 1
    return False, n_cand


@numba.njit(cache=True, nogil=True, inline="always")
def _candidates(size):
    """Empty buffers for up to ``size`` sphere hits: ray, surface, z and x - x_c."""
    return (np.empty(size, dtype=np.int64), np.empty(size, dtype=np.int64), np.empty(size),
            np.empty(size))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _hit_kernel(px, py, pz, dx, dz, eps, table, n_sphere):
    """Upstream rays p + t d, d = (dx, 0, dz) unit, against the outline's surfaces.

    Returns whether a plane or cone is met at t > eps, and for the spheres the candidate
    hits still to be checked against their angular extent: ray, surface, z and x - x_c of
    the hit point (:func:`_hidden` checks them). A ray is tested only against the surfaces
    whose box it can reach (:func:`_reaches`). The arithmetic is that of the NumPy form,
    operation for operation (no fast-math); the sphere's extent needs arctan2 and hypot,
    which stay in NumPy.
    """
    n = px.shape[0]
    hidden = np.zeros(n, dtype=np.bool_)
    cand_ray, cand_surf, cand_z, cand_x = _candidates(2 * n * n_sphere)
    n_cand = 0
    for i in range(n):
        hidden[i], n_cand = _trace(px[i], py[i], pz[i], dx[i], dz[i], eps, table, i,
                                   cand_ray, cand_surf, cand_z, cand_x, n_cand)
    return (hidden, cand_ray[:n_cand], cand_surf[:n_cand], cand_z[:n_cand],
            cand_x[:n_cand])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def sample_ring_kernel(x, r, nx, nr, ca, sa, sin_grid, cos_grid, eps, table, n_sphere):
    """Lit state of the azimuth samples of each ring (rows: rings, columns: samples).

    A sample (x, r cos phi_j, r sin phi_j) is lit where it faces the flow,
    -(n_x ca + n_r sin(phi_j) sa) > 0, and its upstream ray meets no plane or cone; the sphere
    hits of the lit samples are returned as in ``_hit_kernel`` (ray number i n_phi + j).
    The tests are those of ``_trace``; the terms that do not depend on the azimuth
    (ring position x and ray direction) are computed once per ring, the same operations on
    the same operands.
    """
    k, n_phi, n_surf = x.shape[0], sin_grid.shape[0], table.shape[0]
    lit = np.zeros((k, n_phi), dtype=np.bool_)
    cand_ray, cand_surf, cand_z, cand_x = _candidates(2 * k * n_phi * n_sphere)
    n_cand = 0
    reach = np.empty(n_surf, dtype=np.bool_)
    # plane: t of the crossing; cone: w, a, m ex w, w^2; sphere: qx, qx ex, qx^2
    inv = np.empty((n_surf, 4))
    for i in range(k):
        xi, ex, ez = x[i], -ca[i], -sa[i]
        for j in range(n_surf):
            kind = table[j, 0]
            reach[j] = not ((ex <= 0.0 and xi < table[j, 1]) or (ex >= 0.0 and xi > table[j, 2]))
            if kind == _PLANE:
                t = (table[j, 4] - xi) / ex
                inv[j, 0] = t
                reach[j] = reach[j] and abs(ex) > 1e-14 and t > eps
            elif kind == _CONE:
                m = table[j, 4]
                w = table[j, 5] + m * xi
                inv[j, 0] = w
                inv[j, 1] = ez * ez - m * m * ex * ex
                inv[j, 2] = m * ex * w
                inv[j, 3] = w * w
            else:
                qx = xi - table[j, 4]
                inv[j, 0] = qx
                inv[j, 1] = qx * ex
                inv[j, 2] = qx * qx
        for jj in range(n_phi):
            if not -(nx[i] * ca[i] + nr[i] * sin_grid[jj] * sa[i]) > 0.0:
                continue
            y, z = r[i] * cos_grid[jj], r[i] * sin_grid[jj]
            y2 = y * y
            blocked = False
            for j in range(n_surf):
                kind = table[j, 0]
                if kind == _SPHERE or not (reach[j] and y2 <= table[j, 3]):
                    continue
                if kind == _PLANE:
                    w = z + inv[j, 0] * ez
                    rho2 = y * y + w * w
                    if rho2 >= table[j, 5] and rho2 <= table[j, 6]:
                        blocked = True
                        break
                    continue
                b = 2.0 * (z * ez - inv[j, 2])
                c = y * y + z * z - inv[j, 3]
                for t in _roots(inv[j, 1], b, c):
                    if math.isfinite(t) and t > eps:
                        hx = xi + t * ex
                        if hx >= table[j, 6] and hx <= table[j, 7]:
                            blocked = True
                if blocked:
                    break
            if blocked:
                continue
            lit[i, jj] = True
            for j in range(n_surf):
                if table[j, 0] != _SPHERE or not (reach[j] and y2 <= table[j, 3]):
                    continue
                b = 2.0 * (inv[j, 1] + z * ez)
                c = inv[j, 2] + y * y + z * z - table[j, 5]
                for t in _roots(1.0, b, c):
                    if math.isfinite(t) and t > eps:
                        cand_ray[n_cand] = i * n_phi + jj
                        cand_surf[n_cand] = j
                        cand_z[n_cand] = z + t * ez
                        cand_x[n_cand] = (xi + t * ex) - table[j, 4]
                        n_cand += 1
    return (lit, cand_ray[:n_cand], cand_surf[:n_cand], cand_z[:n_cand],
            cand_x[:n_cand])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _point_kernel(x, r, nx, nr, ca, sa, sin_phi, cos_phi, eps, table, n_sphere):
    """Lit state of the points (x, r cos phi, r sin phi), one flow (ca, 0, sa) each: facing,
    -(n_x ca + n_r sin(phi) sa) > 0, and no plane or cone on the upstream ray; the sphere hits
    of the facing points as in ``_hit_kernel``."""
    n = x.shape[0]
    lit = np.zeros(n, dtype=np.bool_)
    cand_ray, cand_surf, cand_z, cand_x = _candidates(2 * n * n_sphere)
    n_cand = 0
    for i in range(n):
        s = sin_phi[i]
        if not -(nx[i] * ca[i] + nr[i] * s * sa[i]) > 0.0:
            continue
        blocked, n_cand = _trace(x[i], r[i] * cos_phi[i], r[i] * s, -ca[i], -sa[i], eps, table,
                                 i, cand_ray, cand_surf, cand_z, cand_x, n_cand)
        lit[i] = not blocked
    return (lit, cand_ray[:n_cand], cand_surf[:n_cand], cand_z[:n_cand],
            cand_x[:n_cand])


def lit_points(surfaces, x, r, nx, nr, phi, ca, sa, eps):
    """Facing the flow (cos alpha, 0, sin alpha) and not hidden, at (x, r cos phi, r sin phi)."""
    cos_phi = np.cos(phi)
    lit, ray, surf, hz, hx = _point_kernel(x, r, nx, nr, ca, sa, np.sin(phi), cos_phi, eps,
                                           surfaces.table, surfaces.n_sphere)
    if len(ray):
        lit[sphere_hits(surfaces, r[ray] * cos_phi[ray], ray, surf, hz, hx)] = False
    return lit


def _hidden(surfaces, px, py, pz, dx, dz, eps):
    """True where the upstream ray from (px, py, pz) along (dx, 0, dz) meets a surface.

    ``surfaces`` is an :class:`SurfaceSet`. Planes and cones are decided in
    ``_hit_kernel``; a sphere hit counts where its polar angle about the centre,
    arctan2(hypot(y, z), x - x_c), lies within the segment's extent.
    """
    hidden, ray, surf, hz, hx = _hit_kernel(px, py, pz, dx, dz, eps, surfaces.table,
                                            surfaces.n_sphere)
    if len(ray):
        hidden[sphere_hits(surfaces, py[ray], ray, surf, hz, hx)] = True
    return hidden


def sphere_hits(surfaces, py, ray, surf, hz, hx):
    """The candidate sphere hits (from the kernels) that lie on the segment: its polar angle
    about the centre, arctan2(hypot(y, z), x - x_c), within the segment's extent."""
    ang = np.arctan2(np.hypot(py, hz), hx)
    return ray[(ang >= surfaces.a_lo[surf]) & (ang <= surfaces.a_hi[surf])]
