"""Reading a time history: the envelope of the total angle of attack (total yaw).

The note's Fig. 11 plots the maximum and minimum total yaw angle (the total angle of
attack) against altitude (p. 9). Here the envelope points are the local maxima and minima
of the sampled total angle, each refined by a parabola through the sample and its two
neighbours; the envelope at a given altitude is the linear interpolation of those points.

An oscillation of amplitude A and angular frequency w riding on a slow change of rate s
reverses the sampled angle only while ``A w > |s|``. Once it has decayed below that, the angle
is monotonic between samples, the envelope has no more points and its maximum and minimum
coincide with the angle itself: :func:`non_oscillating_tail` returns that stretch.

:func:`dense_envelope` finds the same turning points without output samples: on the
integrator's continuous solution (:func:`~trailblazer.motion.integrate.simulate` with
``dense=True``), each is the root of the rate of the total angle, located in time between
two integrator steps, so it does not depend on the output step.
"""

from __future__ import annotations

import numpy as np

from trailblazer.units import FT
from trailblazer.validate import check_range

__all__ = ["yaw_envelope", "dense_envelope", "envelope_at", "crossing", "side_differences",
           "summary", "non_oscillating_tail"]

#: Half-width of the central difference of the total angle on the dense solution, s.
RATE_STEP_S = 1e-6


def _refine(t, y, i):
    """Parabolic vertex through samples i-1, i, i+1: (position, value)."""
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    denom = y0 - 2.0 * y1 + y2
    shift = 0.0 if denom == 0.0 else 0.5 * (y0 - y2) / denom
    shift = max(-1.0, min(1.0, shift))
    value = y1 - 0.25 * (y0 - y2) * shift
    return t[i] + shift * (t[i + 1] - t[i - 1]) / 2.0, value


def _turning_points(altitude_ft, total_alpha_deg):
    """Checked samples and the indices of their local maxima (peaks) and minima (troughs)."""
    h = np.asarray(altitude_ft, dtype=float)
    a = np.asarray(total_alpha_deg, dtype=float)
    if h.shape != a.shape or h.ndim != 1 or h.size < 3:
        raise ValueError("altitude_ft and total_alpha_deg must be 1-D of equal length >= 3")
    d = np.diff(a)
    peaks = np.flatnonzero((d[:-1] > 0) & (d[1:] <= 0)) + 1
    troughs = np.flatnonzero((d[:-1] < 0) & (d[1:] >= 0)) + 1
    return h, a, peaks, troughs


def yaw_envelope(altitude_ft, total_alpha_deg):
    """Local maxima and minima of the total angle of attack against altitude.

    Parameters
    ----------
    altitude_ft, total_alpha_deg : array_like
        Time-ordered samples, ft and deg.

    Returns
    -------
    dict
        ``max_altitude_ft``, ``max_deg``, ``min_altitude_ft``, ``min_deg``: arrays of the
        envelope points in time order (altitude decreasing).
    """
    h, a, peaks, troughs = _turning_points(altitude_ft, total_alpha_deg)
    out = {}
    for name, idx in (("max", peaks), ("min", troughs)):
        pts = np.array([_refine(h, a, i) for i in idx]).reshape(-1, 2)
        out[f"{name}_altitude_ft"], out[f"{name}_deg"] = pts[:, 0], pts[:, 1]
    return out


def _angle_and_altitude(sim, data, dense, time_s):
    """Total angle of attack (deg) and altitude (ft) of the dense solution at ``time_s``."""
    from trailblazer.motion import kernel_data
    from trailblazer.motion.engine_core import load

    t = np.atleast_1d(np.asarray(time_s, dtype=float))
    states = np.ascontiguousarray(dense(t).T.reshape(t.size, 13))
    work = np.zeros((t.size, kernel_data.WORK_SIZE))
    bad = load().table(t, states, data, work)
    if bad >= 0:
        raise ValueError(f"the state at t = {t[bad]:.6g} s is outside the models of "
                         f"{sim.name!r} (kernel status)")
    u, v, w = (work[:, kernel_data.W.UVW + k] for k in range(3))
    return np.degrees(np.arctan2(np.hypot(v, w), u)), work[:, kernel_data.W.H] / FT


def dense_envelope(result) -> dict:
    """Turning points of the total angle of attack on the integrator's continuous solution.

    Each local maximum (minimum) is the root, between two integrator steps, of the rate of
    the total angle (a central difference of +-:data:`RATE_STEP_S` on the dense solution),
    found by Brent's method to 1e-12 s; its angle and altitude are the solution's there.

    Parameters
    ----------
    result : trailblazer.motion.integrate.SimulationResult
        From ``simulate(sim, dense=True)``.

    Returns
    -------
    dict
        As :func:`yaw_envelope`, plus ``max_time_s`` and ``min_time_s``.

    Raises
    ------
    ValueError
        If ``result`` holds no dense solution, or its model is external to the kernel.
    """
    from scipy.optimize import brentq

    from trailblazer.motion import kernel_data

    dense, sim = result.dense, result.simulation
    if dense is None:
        raise ValueError("result has no dense solution: run simulate(sim, dense=True)")
    data = kernel_data.pack(sim)
    if kernel_data.is_external(data):
        raise ValueError("dense_envelope needs models the kernel evaluates itself")
    t0, t1 = float(dense.t_min), float(dense.t_max)
    grid = np.asarray(dense.ts, dtype=float)
    grid = grid[(grid > t0 + RATE_STEP_S) & (grid < t1 - RATE_STEP_S)]

    def rates(t):
        t = np.atleast_1d(t)
        a = _angle_and_altitude(sim, data, dense, np.concatenate([t - RATE_STEP_S,
                                                                  t + RATE_STEP_S]))[0]
        return (a[t.size:] - a[:t.size]) / (2.0 * RATE_STEP_S)

    rate = rates(grid)
    out = {}
    for name, turning in (("max", (rate[:-1] > 0) & (rate[1:] <= 0)),
                          ("min", (rate[:-1] < 0) & (rate[1:] >= 0))):
        times = [brentq(lambda t: float(rates(t)[0]), grid[k], grid[k + 1], xtol=1e-12)
                 for k in np.flatnonzero(turning)]
        angle, altitude = _angle_and_altitude(sim, data, dense, np.array(times)) if times \
            else (np.zeros(0), np.zeros(0))
        out[f"{name}_altitude_ft"], out[f"{name}_deg"] = altitude, angle
        out[f"{name}_time_s"] = np.array(times, dtype=float)
    return out


def non_oscillating_tail(altitude_ft, total_alpha_deg) -> dict:
    """The samples after the last full oscillation of the total angle.

    The tail starts at the earlier of the last local maximum and the last local minimum:
    from there on the sampled angle turns at most once more, so it no longer oscillates. An
    oscillation may still be present, but with A w below the rate of the slow change
    (module docstring), or with max and min merged; the envelope of :func:`yaw_envelope`
    ends there and the maximum and minimum total yaw are the angle itself.

    Parameters
    ----------
    altitude_ft, total_alpha_deg : array_like
        Time-ordered samples, ft and deg.

    Returns
    -------
    dict
        ``altitude_ft``, ``total_alpha_deg``: the tail from that extremum (included) to
        the end of the run; ``start_index``: index of its first sample (0 when the angle
        has no maximum or no minimum at all).
    """
    h, a, peaks, troughs = _turning_points(altitude_ft, total_alpha_deg)
    start = int(min(peaks[-1], troughs[-1])) if peaks.size and troughs.size else 0
    return {"altitude_ft": h[start:], "total_alpha_deg": a[start:], "start_index": start}


def envelope_at(envelope, altitude_ft):
    """(max, min) of the total-yaw envelope at ``altitude_ft`` by linear interpolation, deg.

    Raises ValueError if the altitude is outside the span of either envelope.
    """
    values = []
    for name in ("max", "min"):
        h, v = envelope[f"{name}_altitude_ft"], envelope[f"{name}_deg"]
        if h.size == 0:
            raise ValueError(f"the {name} envelope is empty")
        check_range("altitude_ft", altitude_ft, float(h.min()), float(h.max()), unit="ft")
        order = np.argsort(h)
        values.append(float(np.interp(altitude_ft, h[order], v[order])))
    return tuple(values)


def crossing(x, y, level):
    """First value of ``x`` where ``y`` crosses ``level`` (linear interpolation), or None."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    s = np.sign(y - level)
    idx = np.flatnonzero(s[:-1] * s[1:] <= 0)
    idx = idx[s[idx] != s[idx + 1]] if idx.size else idx
    if idx.size == 0:
        return None
    i = int(idx[0])
    w = (level - y[i]) / (y[i + 1] - y[i])
    return float(x[i] + w * (x[i + 1] - x[i]))


def side_differences(envelope_a, envelope_b, altitudes_ft) -> tuple[float, float]:
    """Largest differences of two envelopes' minimum and maximum sides over ``altitudes_ft``.

    Returns ``(min_side_deg, max_side_deg)``: max over the altitudes of
    ``|min_a - min_b|`` and of ``|max_a - max_b|`` (:func:`envelope_at` on each).
    """
    at = [(envelope_at(envelope_a, h), envelope_at(envelope_b, h)) for h in altitudes_ft]
    return (max(abs(a[1] - b[1]) for a, b in at), max(abs(a[0] - b[0]) for a, b in at))


def summary(history, at_altitude_ft: float = 80000.0, envelope: dict | None = None, *,
            nan_outside: bool = False) -> dict:
    """Key numbers of one reentry run (the note's statements of p. 9).

    ``envelope`` (e.g. :func:`dense_envelope`) replaces the envelope of the samples
    (:func:`yaw_envelope`); the largest total angle is then the larger of the samples' and
    the envelope's. When the envelope does not reach ``at_altitude_ft`` (the run ended above
    it), :func:`envelope_at` raises; with ``nan_outside`` the two envelope values are NaN
    instead.

    Returns
    -------
    dict
        ``envelope_max_deg_at``, ``envelope_min_deg_at``: the total-yaw envelope at
        ``at_altitude_ft``; ``max_total_alpha_deg``: the largest total angle of the run;
        ``max_q_lbf_ft2`` and ``max_q_altitude_ft``; ``neck_altitude_ft``: altitude of the
        smallest value of the maximum envelope (where the envelope is narrowest before it
        opens again, or the end of the run); ``neck_max_deg``; ``final_altitude_ft``.
    """
    h = history["altitudeMsl_ft"].to_numpy()
    alpha = history["totalAngleOfAttack_deg"].to_numpy()
    q = history["dynamicPressure_lbf_ft2"].to_numpy()
    env = yaw_envelope(h, alpha) if envelope is None else envelope
    try:
        top, bottom = envelope_at(env, at_altitude_ft)
    except ValueError:
        if not nan_outside:
            raise
        top = bottom = float("nan")
    i_q = int(np.argmax(q))
    i_neck = int(np.argmin(env["max_deg"]))
    return {
        "envelope_max_deg_at": top,
        "envelope_min_deg_at": bottom,
        "max_total_alpha_deg": float(max(alpha.max(), np.max(env["max_deg"], initial=-np.inf))),
        "max_q_lbf_ft2": float(q[i_q]),
        "max_q_altitude_ft": float(h[i_q]),
        "neck_altitude_ft": float(env["max_altitude_ft"][i_neck]),
        "neck_max_deg": float(env["max_deg"][i_neck]),
        "final_altitude_ft": float(h[-1]),
    }
