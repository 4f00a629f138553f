"""Compiled loops of the batched right-hand side (:mod:`trailblazer.motion.batch`).

The batch integrator evaluates the engine's equations in non-rolling axes for K
trajectories at once; these Numba loops do the arithmetic of one evaluation element by
element (no fast-math). The transcendental functions (``hypot``, ``arctan2``, ``exp``) are
evaluated by NumPy between the loops, on whole arrays.

The right-hand-side functions take the state ``y`` of shape (13, K) (SI, see
:mod:`trailblazer.motion.integrate`) and the tables of
:class:`~trailblazer.motion.batch._Atmosphere` and ``_Tables``, packed as tuples.
A non-finite input gives NaN outputs (the batch then ends that run as "non-finite").

The integrator's own per-step work is here too (:func:`stage_terms`, :func:`advance`,
:func:`bookkeep`): the Runge-Kutta stage states, the step's combination and finiteness
check, and the endings, envelope points, exposure altitudes and coarse samples, run by run
(``tests/test_study_batch.py`` checks them against the adaptive engine and on a mixed
batch). NaN propagates through the loops, as through ``np.maximum`` and ``np.clip``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["flight_terms", "rhs_terms", "rhs", "stage_terms", "advance", "bookkeep",
           "TIME_LIMIT", "NON_FINITE", "LEFT_TABLE", "GROUND"]


@numba.njit(cache=True, inline="always")
def _clamp(x, lo, hi):
    """np.minimum(np.maximum(x, lo), hi) for a number x that is not NaN."""
    m = x if x >= lo else lo
    return m if m <= hi else hi


@numba.njit(cache=True, inline="always")
def _dcm(q0, q1, q2, q3):
    """Body -> inertial DCM of a quaternion, normalised, row by row (as batch._dcm did)."""
    s = 2.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    xx, yy, zz = s * q1 * q1, s * q2 * q2, s * q3 * q3
    xy, xz, yz = s * q1 * q2, s * q1 * q3, s * q2 * q3
    wx, wy, wz = s * q0 * q1, s * q0 * q2, s * q0 * q3
    return (1 - (yy + zz), xy - wz, xz + wy,
            xy + wz, 1 - (xx + zz), yz - wx,
            xz - wy, yz + wx, 1 - (xx + yy))


@numba.njit(cache=True, inline="always")
def _air(altitude, atmosphere, j):
    """Temperature, ln(density) and speed of sound of trajectory ``j`` (the tables' lerp)."""
    h0, dh, n, offsets, temperature, ln_density, sound = atmosphere
    xa = (altitude - h0) / dh
    if not (xa == xa):
        return math.nan, math.nan, math.nan
    x = _clamp(xa, 0.0, n - 1.0)
    i0 = min(np.int64(x), n - 2)
    w = x - i0
    i = offsets[j] + i0
    return (temperature[i] + w * (temperature[i + 1] - temperature[i]),
            ln_density[i] + w * (ln_density[i + 1] - ln_density[i]),
            sound[i] + w * (sound[i + 1] - sound[i]))


@numba.njit(cache=True, inline="always")
def _terms(y, j, radius, atmosphere):
    """Altitude, the velocity in non-rolling axes (u, v, w), T, ln(rho) and a of run ``j``."""
    rx, ry, rz, vx, vy, vz = y[0, j], y[1, j], y[2, j], y[3, j], y[4, j], y[5, j]
    c = _dcm(y[6, j], y[7, j], y[8, j], y[9, j])
    altitude = math.sqrt(rx * rx + ry * ry + rz * rz) - radius
    t, ln_rho, a = _air(altitude, atmosphere, j)
    return (altitude, c[0] * vx + c[3] * vy + c[6] * vz, c[1] * vx + c[4] * vy + c[7] * vz,
            c[2] * vx + c[5] * vy + c[8] * vz, t, ln_rho, a)


@numba.njit(cache=True)
def flight_terms(y, radius, atmosphere):
    """Altitude, speed, the velocity in non-rolling axes (u, v, w), T, ln(rho) and a."""
    k = y.shape[1]
    out = np.empty((8, k))
    for j in range(k):
        altitude, u, v, w, t, ln_rho, a = _terms(y, j, radius, atmosphere)
        vx, vy, vz = y[3, j], y[4, j], y[5, j]
        out[0, j], out[1, j] = altitude, math.sqrt(vx * vx + vy * vy + vz * vz)
        out[2, j], out[3, j], out[4, j] = u, v, w
        out[5, j], out[6, j], out[7, j] = t, ln_rho, a
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7]


@numba.njit(cache=True)
def rhs_terms(y, radius, atmosphere):
    """The velocity in non-rolling axes (u, v, w), ln(density) and speed of sound."""
    k = y.shape[1]
    out = np.empty((5, k))
    for j in range(k):
        _, out[0, j], out[1, j], out[2, j], _, out[3, j], out[4, j] = _terms(
            y, j, radius, atmosphere)
    return out[0], out[1], out[2], out[3], out[4]


@numba.njit(cache=True)
def rhs(y, u, v, w, cross, alpha_deg, density, sound, gm, parameters, tables):
    """dy/dt of the batch (13, K), from the terms above and NumPy's hypot, arctan2 and exp.

    ``parameters`` rows: 1/mass, roll inertia, 1/transverse inertia, x_cg/d, d, reference
    area, reference length, Cmq. ``tables``: alpha step, alpha nodes, Mach grid, per-run
    offsets and the stacked (CA, CN, x_cp/d) tables, as ``batch._Tables``.
    """
    dalpha, na, mach_grid, base, flat = tables
    nm = mach_grid.shape[0]
    k = y.shape[1]
    dy = np.empty_like(y)
    for j in range(k):
        rx, ry, rz = y[0, j], y[1, j], y[2, j]
        q0, q1, q2, q3 = y[6, j], y[7, j], y[8, j], y[9, j]
        p, q, r = y[10, j], y[11, j], y[12, j]
        r2 = rx * rx + ry * ry + rz * rz
        rn = math.sqrt(r2)
        kg = -gm / (r2 * rn)
        c = _dcm(q0, q1, q2, q3)
        speed = math.sqrt(u[j] * u[j] + cross[j] * cross[j])
        # tables: linear in alpha on the uniform grid, then in Mach (clamped at both ends)
        mach = speed / sound[j]
        xa = alpha_deg[j] / dalpha
        if not (xa == xa and mach == mach):
            for row in range(13):
                dy[row, j] = math.nan
            continue
        x = _clamp(xa, 0.0, na - 1.0)
        i = min(np.int64(x), na - 2)
        wa = x - i
        m = _clamp(mach, mach_grid[0], mach_grid[nm - 1])
        count = 0
        while count < nm and mach_grid[count] <= m:
            count += 1
        jm = min(count - 1, nm - 2)
        wm = (m - mach_grid[jm]) / (mach_grid[jm + 1] - mach_grid[jm])
        idx = base[j] + jm * na + i
        coeff = np.empty(3)
        for row in range(3):
            a_, b_ = flat[row, idx], flat[row, idx + 1]
            c_, d_ = flat[row, idx + na], flat[row, idx + na + 1]
            lo = a_ + wa * (b_ - a_)
            hi = c_ + wa * (d_ - c_)
            coeff[row] = lo + wm * (hi - lo)
        ca, cn, xcp = coeff[0], coeff[1], coeff[2]
        inv_m, ix, inv_it = parameters[0, j], parameters[1, j], parameters[2, j]
        xcg, diameter, area = parameters[3, j], parameters[4, j], parameters[5, j]
        length, cmq = parameters[6, j], parameters[7, j]
        qs = 0.5 * density[j] * speed * speed * area
        fn = -qs * cn / (cross[j] if cross[j] > 0.0 else math.inf)
        fx, fy, fz = -qs * ca, fn * v[j], fn * w[j]
        arm = (xcg - xcp) * diameter
        damping = qs * length * cmq * length / (2.0 * speed)
        dy[0, j], dy[1, j], dy[2, j] = y[3, j], y[4, j], y[5, j]
        dy[3, j] = kg * rx + (c[0] * fx + c[1] * fy + c[2] * fz) * inv_m
        dy[4, j] = kg * ry + (c[3] * fx + c[4] * fy + c[5] * fz) * inv_m
        dy[5, j] = kg * rz + (c[6] * fx + c[7] * fy + c[8] * fz) * inv_m
        # frame kinematics with angular velocity (0, q, r): dq/dt = q * (0, 0, q, r) / 2
        dy[6, j] = 0.5 * (-q2 * q - q3 * r)
        dy[7, j] = 0.5 * (q2 * r - q3 * q)
        dy[8, j] = 0.5 * (q0 * q - q1 * r)
        dy[9, j] = 0.5 * (q0 * r + q1 * q)
        # spin about the axis: no rolling moment, I_y = I_z, so p is constant
        dy[10, j] = 0.0
        # Euler's equations in non-rolling axes: I_t dq/dt = M_y - I_x p r, I_t dr/dt = ...
        h_spin = ix * p
        dy[11, j] = (-arm * fz + damping * q - h_spin * r) * inv_it
        dy[12, j] = (arm * fy + damping * r + h_spin * q) * inv_it
    return dy


# -- the integrator's per-step work (run_batch's loop) ----------------------------------------
#
# Status codes of the runs inside the loop (mapped back to batch.STATUS at the end).
TIME_LIMIT, NON_FINITE, LEFT_TABLE, GROUND = 0, 1, 2, 3


@numba.njit(cache=True, inline="always")
def _clip(x, lo, hi):
    """np.clip(x, lo, hi) for numbers, NaN propagating."""
    if not (x == x):
        return x
    return _clamp(x, lo, hi)


@numba.njit(cache=True)
def stage_terms(y, k, h, factor, radius, atmosphere):
    """A Runge-Kutta stage state ``y + (factor * h) * k`` and its :func:`rhs_terms`.

    ``h`` (K,) is each run's step; ``factor`` 0.5 or 1.0 (``y + 0.5 * h * k1`` in NumPy is
    ``y + (0.5 * h) * k1``; ``1.0 * h`` is ``h`` exactly). Returns the stage state (13, K)
    and u, v, w, ln(density), speed of sound.
    """
    n, m = y.shape
    ys = np.empty_like(y)
    for j in range(m):
        c = factor * h[j]
        for row in range(n):
            ys[row, j] = y[row, j] + c * k[row, j]
    out = np.empty((5, m))
    for j in range(m):
        _, out[0, j], out[1, j], out[2, j], _, out[3, j], out[4, j] = _terms(
            ys, j, radius, atmosphere)
    return ys, out[0], out[1], out[2], out[3], out[4]


@numba.njit(cache=True)
def advance(y, k1, k2, k3, k4, h, t, t_prev, active, status, final_t, final_h, h1, ft,
            radius, atmosphere):
    """The RK4 step's combination, the finiteness check and the flight terms of the new state.

    For each run, in NumPy's order: ``y_new = y + (h / 6) * (((k1 + 2 k2) + 2 k3) + k4)``; an
    active run with a non-finite ``y_new`` ends ("non-finite", time ``t``, altitude ``h1``,
    the previous sample's, in ft); an active run takes ``y_new`` and ``t + h`` (``t_prev``
    keeps ``t``). Updates ``y``, ``t``, ``t_prev``, ``active``, ``status``, ``final_t``,
    ``final_h`` in place; returns :func:`flight_terms` of the new ``y``.
    """
    n, m = y.shape
    y_new = np.empty(n)
    for j in range(m):
        c = h[j] / 6.0
        finite = True
        for row in range(n):
            s = ((k1[row, j] + 2.0 * k2[row, j]) + 2.0 * k3[row, j]) + k4[row, j]
            y_new[row] = y[row, j] + c * s
            if not np.isfinite(y_new[row]):
                finite = False
        t_prev[j] = t[j]
        if active[j] and not finite:
            status[j] = NON_FINITE
            final_t[j] = t[j]
            final_h[j] = h1[j] / ft
            active[j] = False
        if active[j]:
            for row in range(n):
                y[row, j] = y_new[row]
            t[j] = t[j] + h[j]
    return flight_terms(y, radius, atmosphere)


@numba.njit(cache=True)
def bookkeep(have_prev2, altitude, alpha, speed, density, temperature, sound, t, t_prev, h,
             active, status, final_t, final_h, max_alpha, exposure, thresholds, h1, a1, h0,
             a0, maxima, maxima_n, minima, minima_n, series, series_n, next_sample,
             limits):
    """Endings, envelope, exposure and coarse samples of one step, run by run (in place).

    Element by element: a run leaves the table above the table's
    last angle, lands at or below the floor (time and altitude interpolated to the floor),
    or reaches the time limit; peaks and troughs of the total angle between the samples
    n-2 (``h0``, ``a0``), n-1 (``h1``, ``a1``) and n (from ``have_prev2``) are refined by a
    parabola and appended to ``maxima``/``minima`` (2, K, capacity: altitude ft, deg);
    coarse samples go to ``series`` (7, K, capacity). ``limits``: table's angle limit (deg),
    floor (m), time limit (s), coarse step (s), slow-step altitude (m), slow step (s), ft (m).
    The caller keeps every count below the capacity (at most one append per step each).

    Returns
    -------
    tuple of int
        Active runs left, largest envelope count, largest coarse count.
    """
    alpha_limit, floor_m, duration_s, coarse_step_s, slow_m, h_slow, ft = limits
    m = altitude.shape[0]
    n_active = 0
    for j in range(m):
        alt, alp, was_active = altitude[j], alpha[j], active[j]
        left = was_active and alp > alpha_limit
        ground = was_active and alt <= floor_m
        ended = left or ground or (was_active and t[j] > duration_s)
        if left:
            status[j] = LEFT_TABLE
        if ground:
            status[j] = GROUND
        if ended:
            h_prev = h1[j]
            diff = h_prev - alt
            drop = diff if diff != 0 else 1.0
            frac = _clip((h_prev - floor_m) / drop if alt <= floor_m else 1.0, 0.0, 1.0)
            final_t[j] = t_prev[j] + frac * h[j]
            final_h[j] = (floor_m if alt <= floor_m else alt) / ft
        live = was_active and not left
        if live:
            ma = max_alpha[j]
            if not (ma == ma and alp == alp):
                max_alpha[j] = math.nan
            else:
                max_alpha[j] = ma if ma >= alp else alp
            for i in range(thresholds.shape[0]):
                if alp > thresholds[i]:
                    exposure[i, j] = alt / ft
        if live and have_prev2:
            pa1, pa0 = a1[j], a0[j]
            rising, falling = pa1 - pa0 > 0.0, alp - pa1 > 0.0
            peak = rising and not falling
            trough = (not rising) and (pa1 - pa0 < 0.0) and (alp - pa1 >= 0.0)
            if peak or trough:
                denom = (pa0 - 2.0 * pa1) + alp
                shift = (0.5 * (pa0 - alp)) / denom if denom != 0.0 else 0.0
                shift = _clip(shift, -1.0, 1.0)
                value = pa1 - (0.25 * (pa0 - alp)) * shift
                position = h1[j] + (shift * (alt - h0[j])) / 2.0
                if peak:
                    c = maxima_n[j]
                    maxima[0, j, c], maxima[1, j, c] = position / ft, value
                    maxima_n[j] = c + 1
                if trough:
                    c = minima_n[j]
                    minima[0, j, c], minima[1, j, c] = position / ft, value
                    minima_n[j] = c + 1
        h0[j], a0[j] = h1[j], a1[j]
        h1[j], a1[j] = alt, alp
        if live and (t[j] >= next_sample[j] - 1e-9 or ended):
            c = series_n[j]
            series[0, j, c], series[1, j, c], series[2, j, c] = t[j], alt, alp
            series[3, j, c], series[4, j, c] = speed[j], density[j]
            series[5, j, c], series[6, j, c] = temperature[j], sound[j]
            series_n[j] = c + 1
            next_sample[j] = next_sample[j] + coarse_step_s
        if ended:
            active[j] = False
        if alt < slow_m:
            h[j] = h_slow
        if active[j]:
            n_active += 1
    return n_active, max(maxima_n.max(), minima_n.max()), series_n.max()
