"""The engine's adaptive integrator, compiled with the kernel: Dormand-Prince 8(5,3).

The explicit Runge-Kutta pair DOP853 of Hairer, Norsett and Wanner (*Solving Ordinary
Differential Equations I*, 2nd ed., Springer 1993, sec. II.5 and II.10: twelve stages, an
8th-order solution, the 5th- and 3rd-order error estimates combined, the 7th-order dense
output of three extra stages; Hairer's initial step of sec. II.4), with the step controller of
``scipy.integrate.solve_ivp(method="DOP853")`` (safety 0.9, step factors 0.2 to 10, error
exponent -1/8, no growth right after a rejection), its terminal events located by Brent's
method to 4 machine epsilons on the dense output, and its output instants taken from the
dense output of the step that holds them. The coefficients are Hairer's, as
:func:`~trailblazer.motion.engine_core.coefficients` reads them.

Everything a step needs is here and in :mod:`~trailblazer.motion.kernels`, so a whole flight
is one compiled call (:func:`advance`) instead of a Python call per stage: that, and not
loading SciPy, is what makes the engine's start and run short. The Python around it (the
engine's errors, progress lines, the result) is
:func:`trailblazer.motion.integrate.simulate`.

The state of a run lives in two arrays, ``reals`` (slots ``R_*``) and ``ints`` (``I_*``),
so :func:`advance` can return to Python (for a progress line, or more room for the dense
output) and go on exactly where it stopped. The four events are the ground (altitude 0,
falling), a runaway rate (``|omega|`` up to the limit), the altitude floor (falling) and the
top of the atmosphere (rising); a disabled one is the constant 1.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from trailblazer.motion import kernels
from trailblazer.motion.dop853_slots import (
    DENSE_FULL,
    ERROR_EXPONENT,
    EVENT,
    FINISHED,
    FLOOR,
    GROUND,
    I_DENSE,
    I_EVAL,
    I_EVENT,
    I_HAS_FLOOR,
    I_HAS_TOP,
    I_MAX_STEPS,
    I_N_DENSE,
    I_N_OUT,
    I_NFEV,
    I_PROGRESS_DUE,
    I_RHS_STATUS,
    I_STEPS,
    MAX_FACTOR,
    MIN_FACTOR,
    N_EVENTS,
    N_EXTENDED,
    N_POWER,
    N_STAGES,
    PROGRESS,
    R_FLOOR,
    R_H,
    R_H_ABS,
    R_INTERVAL,
    R_MAX_RATE,
    R_MAX_STEP,
    R_NEXT_REPORT,
    R_RTOL,
    R_T,
    R_T_BOUND,
    R_T_EVENT,
    R_T_FAIL,
    R_T_OLD,
    R_TOP,
    RHS_FAILED,
    RUNAWAY,
    SAFETY,
    STEP_BUDGET,
    STEP_TOO_SMALL,
    TOP,
)

EPS = np.finfo(float).eps
N = 13


@numba.njit(cache=True, error_model="numpy")
def _rms(x, scale):
    """RMS norm of ``x / scale`` (13 components)."""
    total = 0.0
    for i in range(N):
        v = x[i] / scale[i]
        total += v * v
    return math.sqrt(total / N)


@numba.njit(cache=True, error_model="numpy")
def _eval(t, y, out, data, ext, work, ints, reals, ytmp):
    """The kernel's dy/dt into ``out``; on a nonzero status keep where it happened."""
    ints[I_NFEV] += 1
    status = kernels.rhs(t, y, data, ext, work, out)
    if status != 0:
        ints[I_RHS_STATUS] = status
        reals[R_T_FAIL] = t
        for i in range(N):
            ytmp[i] = y[i]
    return status


@numba.njit(cache=True, error_model="numpy")
def _events(t, y, data, reals, ints, g):
    """The four event functions at ``(t, y)`` into ``g``."""
    h = kernels.altitude(t, y, data)
    g[GROUND] = h
    g[RUNAWAY] = reals[R_MAX_RATE] - math.sqrt(y[10] * y[10] + y[11] * y[11] + y[12] * y[12])
    g[FLOOR] = h - reals[R_FLOOR] if ints[I_HAS_FLOOR] else 1.0
    g[TOP] = h - reals[R_TOP] if ints[I_HAS_TOP] else 1.0


@numba.njit(cache=True, error_model="numpy")
def start(y, f, ytmp, atol, data, ext, work, reals, ints, g):
    """f(t0, y0), the initial step (Hairer's sec. II.4) and the events at t0; a status.

    ``y`` holds y0, ``reals`` and ``ints`` the run's settings; fills ``f``, ``g``,
    ``reals[R_H_ABS]``. Returns 0 or the kernel's status.
    """
    t0 = reals[R_T]
    status = _eval(t0, y, f, data, ext, work, ints, reals, ytmp)
    if status != 0:
        return status
    rtol, length = reals[R_RTOL], abs(reals[R_T_BOUND] - t0)
    scale = np.empty(N)
    for i in range(N):
        scale[i] = atol[i] + abs(y[i]) * rtol
    d0, d1 = _rms(y, scale), _rms(f, scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, length)
    y1, f1 = np.empty(N), np.empty(N)
    for i in range(N):
        y1[i] = y[i] + h0 * f[i]
    status = _eval(t0 + h0, y1, f1, data, ext, work, ints, reals, ytmp)
    if status != 0:
        return status
    for i in range(N):
        y1[i] = f1[i] - f[i]
    d2 = _rms(y1, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    reals[R_H_ABS] = min(100.0 * h0, h1, length, reals[R_MAX_STEP])
    _events(t0, y, data, reals, ints, g)
    ints[I_STEPS] = 1
    return 0


@numba.njit(cache=True, error_model="numpy")
def _stage_sum(K, a, s, h, y, out):
    """``y + h * sum_j a[j] K[j]`` over the first ``s`` stages into ``out``."""
    for i in range(N):
        total = 0.0
        for j in range(s):
            total += a[j] * K[j, i]
        out[i] = y[i] + total * h


@numba.njit(cache=True, error_model="numpy")
def _step(y, yold, f, K, ynew, ytmp, atol, A, B, C, E3, E5, data, ext, work, reals, ints):
    """One accepted step from ``reals[R_T]``: ``y``, ``f``, ``K`` advanced; a status.

    Returns 0, ``STEP_TOO_SMALL`` or ``RHS_FAILED``. ``yold`` keeps the step's start.
    """
    t = reals[R_T]
    rtol, max_step, t_bound = reals[R_RTOL], reals[R_MAX_STEP], reals[R_T_BOUND]
    min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
    h_abs = reals[R_H_ABS]
    if h_abs > max_step:
        h_abs = max_step
    elif h_abs < min_step:
        h_abs = min_step
    rejected = False
    while True:
        if h_abs < min_step:
            return STEP_TOO_SMALL
        t_new = t + h_abs
        if t_new - t_bound > 0.0:
            t_new = t_bound
        h = t_new - t
        h_abs = abs(h)
        for i in range(N):
            K[0, i] = f[i]
        for s in range(1, N_STAGES):
            _stage_sum(K, A[s], s, h, y, ytmp)
            if _eval(t + C[s] * h, ytmp, K[s], data, ext, work, ints, reals, ytmp) != 0:
                return RHS_FAILED
        _stage_sum(K, B, N_STAGES, h, y, ynew)
        if _eval(t + h, ynew, K[N_STAGES], data, ext, work, ints, reals, ytmp) != 0:
            return RHS_FAILED
        err5 = err3 = 0.0
        for i in range(N):
            scale = atol[i] + max(abs(y[i]), abs(ynew[i])) * rtol
            e5 = e3 = 0.0
            for j in range(N_STAGES + 1):
                e5 += E5[j] * K[j, i]
                e3 += E3[j] * K[j, i]
            err5 += (e5 / scale) ** 2
            err3 += (e3 / scale) ** 2
        if err5 == 0.0 and err3 == 0.0:
            error_norm = 0.0
        else:
            error_norm = h_abs * err5 / math.sqrt((err5 + 0.01 * err3) * N)
        if error_norm < 1.0:
            if error_norm == 0.0:
                factor = MAX_FACTOR
            else:
                factor = min(MAX_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
            if rejected:
                factor = min(1.0, factor)
            h_abs *= factor
            break
        h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
        rejected = True
    reals[R_H], reals[R_T_OLD], reals[R_T], reals[R_H_ABS] = h, t, t_new, h_abs
    for i in range(N):
        yold[i] = y[i]
        y[i] = ynew[i]
        f[i] = K[N_STAGES, i]
    return 0


@numba.njit(cache=True, error_model="numpy")
def _dense(y, yold, f, K, ytmp, A, C, D, F, data, ext, work, reals, ints):
    """The step's interpolant (Hairer's contd8) into ``F`` (7, 13): three more stages."""
    h, t_old = reals[R_H], reals[R_T_OLD]
    for s in range(N_STAGES + 1, N_EXTENDED):
        _stage_sum(K, A[s], s, h, yold, ytmp)
        if _eval(t_old + C[s] * h, ytmp, K[s], data, ext, work, ints, reals, ytmp) != 0:
            return RHS_FAILED
    for i in range(N):
        delta = y[i] - yold[i]
        F[0, i] = delta
        F[1, i] = h * K[0, i] - delta
        F[2, i] = 2.0 * delta - h * (f[i] + K[0, i])
        for r in range(4):
            total = 0.0
            for j in range(N_EXTENDED):
                total += D[r, j] * K[j, i]
            F[3 + r, i] = h * total
    return 0


@numba.njit(cache=True, error_model="numpy")
def interpolate(F, t_old, t_new, yold, t, out):
    """The dense output of one step at ``t`` into ``out``."""
    x = (t - t_old) / (t_new - t_old)
    for i in range(N):
        v = 0.0
        for k in range(N_POWER):
            v += F[N_POWER - 1 - k, i]
            v *= x if k % 2 == 0 else 1.0 - x
        out[i] = v + yold[i]


@numba.njit(cache=True, error_model="numpy")
def _event_at(k, t, F, t_old, t_new, yold, data, reals, ints, ytmp, g):
    """Event ``k`` on the step's dense output at ``t``."""
    interpolate(F, t_old, t_new, yold, t, ytmp)
    _events(t, ytmp, data, reals, ints, g)
    return g[k]


@numba.njit(cache=True, error_model="numpy")
def _root(k, a, b, F, t_old, t_new, yold, data, reals, ints, ytmp, g):
    """Brent's root of event ``k`` in ``[a, b]`` (a sign change), to 4 epsilon."""
    fa = _event_at(k, a, F, t_old, t_new, yold, data, reals, ints, ytmp, g)
    fb = _event_at(k, b, F, t_old, t_new, yold, data, reals, ints, ytmp, g)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    c, fc = a, fa
    d = e = b - a
    for _ in range(100):
        if (fb > 0.0) == (fc > 0.0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 0.5 * (4.0 * EPS + 4.0 * EPS * abs(b))
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                p, q = 2.0 * m * s, 1.0 - s
            else:
                qa, r = fa / fc, fb / fc
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0))
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e, d = d, p / q
            else:
                d = e = m
        else:
            d = e = m
        a, fa = b, fb
        b += d if abs(d) > tol else (tol if m > 0.0 else -tol)
        fb = _event_at(k, b, F, t_old, t_new, yold, data, reals, ints, ytmp, g)
    return b


@numba.njit(cache=True, error_model="numpy")
def advance(y, yold, f, K, ynew, ytmp, atol, A, B, C, E3, E5, D, data, ext, work, g, gnew,
            t_eval, out_t, out_y, y_event, dense_t, dense_y, dense_F, reals, ints):
    """Step on until the run ends or Python is needed; returns why (``FINISHED`` ...).

    Each accepted step: its interpolant when wanted (every step with ``ints[I_DENSE]``, into
    ``dense_*``), the events, the step budget, the output instants it holds (``out_t``,
    ``out_y``), then ``EVENT`` (``reals[R_T_EVENT]``, ``ints[I_EVENT]``, ``y_event``),
    ``FINISHED``, or ``PROGRESS`` when the next progress time is passed (the codes of
    :mod:`~trailblazer.motion.dop853_slots`).
    """
    F, scratch = np.empty((N_POWER, N)), np.empty(N_EVENTS)
    while True:
        if ints[I_DENSE] and ints[I_N_DENSE] >= dense_F.shape[0]:
            return DENSE_FULL
        status = _step(y, yold, f, K, ynew, ytmp, atol, A, B, C, E3, E5, data, ext, work,
                       reals, ints)
        if status != 0:
            return status
        t_old, t = reals[R_T_OLD], reals[R_T]
        have_f = False
        if ints[I_DENSE]:
            if _dense(y, yold, f, K, ytmp, A, C, D, F, data, ext, work, reals, ints) != 0:
                return RHS_FAILED
            have_f = True
            n = ints[I_N_DENSE]
            dense_F[n] = F
            dense_y[n] = yold
            dense_t[n], dense_t[n + 1] = t_old, t
            ints[I_N_DENSE] = n + 1
        _events(t, y, data, reals, ints, gnew)
        ints[I_STEPS] += 1
        if ints[I_STEPS] > ints[I_MAX_STEPS] + 1:
            return STEP_BUDGET
        due = t >= reals[R_NEXT_REPORT]
        if due:
            reals[R_NEXT_REPORT] = t + reals[R_INTERVAL]
        t_end, fired = t, -1
        for k in range(N_EVENTS):
            up = g[k] <= 0.0 and gnew[k] >= 0.0
            down = g[k] >= 0.0 and gnew[k] <= 0.0
            if (up and k == TOP) or (down and k != TOP):
                if not have_f:
                    if _dense(y, yold, f, K, ytmp, A, C, D, F, data, ext, work, reals,
                              ints) != 0:
                        return RHS_FAILED
                    have_f = True
                root = _root(k, t_old, t, F, t_old, t, yold, data, reals, ints, ytmp, scratch)
                if fired < 0 or root < t_end:
                    t_end, fired = root, k
        for k in range(N_EVENTS):
            g[k] = gnew[k]
        if fired >= 0:
            interpolate(F, t_old, t, yold, t_end, y_event)
            reals[R_T_EVENT], ints[I_EVENT] = t_end, fired
        i, n_out = ints[I_EVAL], ints[I_N_OUT]
        while i < t_eval.size and t_eval[i] <= t_end:
            if not have_f:
                if _dense(y, yold, f, K, ytmp, A, C, D, F, data, ext, work, reals, ints) != 0:
                    return RHS_FAILED
                have_f = True
            out_t[n_out] = t_eval[i]
            interpolate(F, t_old, t, yold, t_eval[i], out_y[n_out])
            i += 1
            n_out += 1
        ints[I_EVAL], ints[I_N_OUT] = i, n_out
        ints[I_PROGRESS_DUE] = 1 if due else 0
        if fired >= 0:
            return EVENT
        if t - reals[R_T_BOUND] >= 0.0:
            return FINISHED
        if due:
            return PROGRESS


@numba.njit(cache=True, error_model="numpy")
def interpolate_many(breaks, ends, dense_y, dense_F, n_segments, times, out):
    """The continuous solution at ``times`` into ``out`` (n, 13); returns 0.

    Segment ``k`` lies between ``breaks[k]`` and ``breaks[k + 1]``; its interpolant is the
    step from ``breaks[k]`` to ``ends[k]`` (the last break is the stop, which may fall
    inside the last step). A time on a break takes the lower segment, as
    ``scipy.integrate.OdeSolution`` does.
    """
    for j in range(times.size):
        t = times[j]
        lo, hi = 0, n_segments + 1          # first break >= t, by bisection
        while lo < hi:
            mid = (lo + hi) // 2
            if breaks[mid] < t:
                lo = mid + 1
            else:
                hi = mid
        k = min(max(lo - 1, 0), n_segments - 1)
        interpolate(dense_F[k], breaks[k], ends[k], dense_y[k], t, out[j])
    return 0
