"""Timings of the exact-shadow reference (notebook 07b's settings; prints only).

Run: python benchmarks/bench_exact_shadow.py

Model 1 with nozzle and antenna: the 44 study angles at n_phi = 256 (one call per
configuration in 07b) and a single angle at n_phi = 128 (one step of the maximum and trim
searches, about 40 of them per build).

The ray hits (planes, cones, the nose sphere) are Numba loops since December 2026. Until then
they were vectorised NumPy, one surface at a time; that form is kept below (``numpy_hidden``)
to check that the compiled loops decide every ray the same way: the script casts the rays of
the azimuth samples of every ring the integrator visits first (the Gauss nodes of the initial
cells of each segment, the six configurations, 0-180 deg every 7.5 deg) through both forms and
counts the rays decided differently (the goal is none). Before the loops (main at a8771cc):
7.1 s for the 44 angles and 224 ms for one angle.
"""

import numpy as np
from timing import best_of

from trailblazer.aero import exact_rays, exact_shadow
from trailblazer.aero.newtonian import PressureLaw
from trailblazer.note import bodies, conditions


def _numpy_roots(a, b, c):
    """Both real roots of a t^2 + b t + c = 0 (NaN where none), the NumPy form."""
    a = np.broadcast_to(np.asarray(a, dtype=float), np.shape(b))
    disc = b * b - 4.0 * a * c
    real = disc >= 0.0
    sq = np.sqrt(np.where(real, disc, 0.0))
    q = -0.5 * (b + np.where(b >= 0.0, sq, -sq))
    with np.errstate(divide="ignore", invalid="ignore"):
        linear = np.abs(a) < 1e-14
        t1 = np.where(linear, np.where(b != 0.0, -c / b, np.nan), q / a)
        t2 = np.where(linear, np.nan, c / q)
    return np.where(real, t1, np.nan), np.where(real, t2, np.nan)


def _numpy_hit(surf, px, py, pz, dx, dz, eps):
    """True where the ray p + t d meets the surface at t > eps, the NumPy form."""
    if surf.kind == "plane":
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (surf.x0 - px) / dx
            rho2 = py * py + (pz + t * dz) ** 2
        return (np.abs(dx) > 1e-14) & (t > eps) & (rho2 >= surf.r_lo**2) & (
            rho2 <= surf.r_hi**2)
    if surf.kind == "cone":
        m, c0 = surf.slope, surf.c0
        w = c0 + m * px
        a = dz * dz - m * m * dx * dx
        b = 2.0 * (pz * dz - m * dx * w)
        c = py * py + pz * pz - w * w
    else:
        qx = px - surf.xc
        a = np.ones_like(px)
        b = 2.0 * (qx * dx + pz * dz)
        c = qx * qx + py * py + pz * pz - surf.radius**2
    out = np.zeros(len(px), dtype=bool)
    for t in _numpy_roots(a, b, c):
        ok = np.isfinite(t) & (t > eps)
        hx = px + t * dx
        if surf.kind == "cone":
            ok &= (hx >= surf.x_lo) & (hx <= surf.x_hi)
        else:
            ang = np.arctan2(np.hypot(py, pz + t * dz), hx - surf.xc)
            ok &= (ang >= surf.a_lo) & (ang <= surf.a_hi)
        out |= ok
    return out


def numpy_hidden(surfaces, px, py, pz, dx, dz, eps):
    """The upstream rays that meet a surface, as decided before the Numba loops."""
    hidden = np.zeros(len(px), dtype=bool)
    py2 = py * py
    margin = exact_rays._REACH_MARGIN * eps
    for surf in surfaces:
        x_lo, x_hi = surf.box_x
        away = ((dx <= 0.0) & (px < x_lo - margin)) | ((dx >= 0.0) & (px > x_hi + margin))
        reach = ~away & (py2 <= (surf.box_r + margin) ** 2)
        todo = np.nonzero(~hidden & reach)[0]
        if len(todo):
            hidden[todo] = _numpy_hit(surf, px[todo], py[todo], pz[todo], dx[todo], dz[todo],
                                      eps)
    return hidden


def compare_decisions(n_phi=128, n_cells=8):
    """(rays cast, rays hidden, rays decided differently) over the six configurations, by
    :func:`exact_rays._hidden`, by the ring-sample kernel and by the bisection's point
    kernel (these two with the facing test)."""
    n_rays = n_hidden = n_differ = 0
    grid = 2.0 * np.pi * np.arange(n_phi) / n_phi - 0.5 * np.pi
    alpha = np.radians(np.arange(0.0, 180.1, 7.5))
    for m in ("model1", "model2"):
        for c in ("body", "nozzle", "nozzle_antenna"):
            segments = list(bodies.configuration(m, c).segments())
            corners = np.array([s.start for s in segments] + [s.end for s in segments])
            eps = 1e-9 * float(np.ptp(corners, axis=0).max())
            outline = exact_rays.SurfaceSet([exact_rays.RevolvedSurface(s) for s in segments], eps)
            t = ((np.arange(n_cells)[:, None] + 0.5 * (1.0 + exact_shadow._GAUSS_X))
                 / n_cells).ravel()
            for surf in outline:
                x, r, _, _ = surf.station(t)
                ring, a, j = (v.ravel() for v in np.meshgrid(np.arange(len(t)), alpha,
                                                              np.arange(n_phi), indexing="ij"))
                px, py, pz = x[ring], r[ring] * np.cos(grid[j]), r[ring] * np.sin(grid[j])
                dx, dz = -np.cos(a), -np.sin(a)
                new = exact_rays._hidden(outline, px, py, pz, dx, dz, eps)
                old = numpy_hidden(outline, px, py, pz, dx, dz, eps)
                n_rays += len(px)
                n_hidden += int(np.sum(old))
                n_differ += int(np.sum(new != old))
                # the ring-sample kernel: facing test and rays of every (ring, azimuth)
                x, r, nx, nr = (v[ring[::n_phi]] for v in surf.station(t))
                ca, sa = -dx[::n_phi], -dz[::n_phi]
                lit, ray, on, hz, hx = exact_rays.sample_ring_kernel(
                    x, r, nx, nr, ca, sa, np.sin(grid), np.cos(grid), eps, outline.table,
                    outline.n_sphere)
                ri, rj = np.divmod(ray, n_phi)
                hit = exact_rays.sphere_hits(outline, r[ri] * np.cos(grid)[rj], ray, on, hz,
                                                hx)
                lit.reshape(-1)[hit] = False
                facing = -(nx[:, None] * ca[:, None]
                           + nr[:, None] * np.sin(grid)[None, :] * sa[:, None]) > 0.0
                n_differ += int(np.sum(lit.ravel() != (facing.ravel() & ~old)))
                # the bisection's point kernel: the same points one by one
                point = exact_rays.lit_points(outline, *(v.repeat(n_phi) for v in (x, r, nx, nr)),
                                          grid[j], -dx, -dz, eps)
                n_differ += int(np.sum(point != (facing.ravel() & ~old)))
    return n_rays, n_hidden, n_differ


def main():
    n_rays, n_hidden, n_differ = compare_decisions()
    print(f"rays cast: {n_rays} ({n_hidden} hidden), each through the three compiled kernels; "
          f"decided differently from the NumPy form: {n_differ} (goal 0)")
    air = conditions.medium("air")
    law = PressureLaw.note(air.mach, air.gamma)
    body = bodies.body("model1")
    config = bodies.configuration("model1", "nozzle_antenna")
    args = (law.nose, bodies.moment_center_x("model1"), body.base_area, body.base_diameter)
    alpha = np.unique(np.r_[np.linspace(0.0, 180.0, 37),
                            [10.8, 78.0, 147.0, 172.0, 174.0, 176.0, 178.0]])
    t = best_of(lambda: exact_shadow.coefficients(config, alpha, *args, n_phi=256), repeat=1)
    print(f"exact_shadow, 44 angles, n_phi 256: {t:.1f} s")
    t = best_of(lambda: exact_shadow.coefficients(config, 172.0, *args, n_phi=128), repeat=3)
    print(f"exact_shadow, one angle, n_phi 128: {t * 1e3:.0f} ms")
    return 1 if n_differ else 0


if __name__ == "__main__":
    raise SystemExit(main())
