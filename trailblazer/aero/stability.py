"""Derived static-stability results from any coefficient table CN, CA, Cm(alpha).

Works for the exact theory (:mod:`trailblazer.aero.newtonian`), the panel method and digitised
measurements alike: the inputs are plain arrays on an increasing angle-of-attack grid in
degrees; slopes are returned per radian. Sign conventions are those of
:mod:`trailblazer.aero.newtonian` (Cm positive nose up): a trim ``Cm = 0`` is statically stable
when ``dCm/dalpha < 0`` there.

The ``search_*`` functions work on a callable instead of a table: ``function(alpha_deg)``
takes a 1-D array of angles in degrees and returns the coefficient there (for instance a
closure around :func:`trailblazer.aero.panel.coefficients` on one fixed mesh). They scan a fixed
grid of their own and refine by a bounded scalar search or root finding, so their result does
not depend on the angle grid a caller tabulates for plotting.

Definitions follow the note's symbols (p. 3): ``x_cp`` is the distance of the centre of
pressure from the nose in base diameters, here ``x_cp / d = x_m / d - Cm / CN`` (the point on
the axis about which the normal and axial forces give no moment).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "Trim",
    "slope_per_rad",
    "center_of_pressure_over_diameter",
    "cn_max",
    "trim_points",
    "effect_onset_alpha_deg",
    "order_by_magnitude",
    "local_maxima_deg",
    "search_maximum",
    "search_first_exceedance_deg",
    "search_trims",
]


def _table(alpha_deg, values, name):
    alpha = np.atleast_1d(np.asarray(check_finite("alpha_deg", alpha_deg), dtype=float))
    vals = np.atleast_1d(np.asarray(check_finite(name, values), dtype=float))
    if alpha.shape != vals.shape or alpha.ndim != 1:
        raise ValueError(f"alpha_deg and {name} must be 1-D arrays of the same length, got "
                         f"shapes {alpha.shape} and {vals.shape}")
    if alpha.size < 3:
        raise ValueError(f"need at least 3 points, got {alpha.size}")
    if np.any(np.diff(alpha) <= 0):
        raise ValueError("alpha_deg must be strictly increasing")
    return alpha, vals


def slope_per_rad(alpha_deg, values, at_deg=None):
    """Slope ``d(value)/d(alpha)`` per radian at ``at_deg`` (default: the first angle).

    Uses the derivative of the quadratic through the three table points nearest to
    ``at_deg`` (second-order accurate; exact for a parabola). For the slope at alpha = 0 of
    a theory, pass a fine table near 0 (e.g. 0, 0.01, 0.02 deg).
    """
    alpha, vals = _table(alpha_deg, values, "values")
    at = alpha[0] if at_deg is None else float(check_finite("at_deg", at_deg))
    if not alpha[0] <= at <= alpha[-1]:
        raise ValueError(f"at_deg must be in [{alpha[0]}, {alpha[-1]}] deg, got {at} deg")
    i = int(np.clip(np.searchsorted(alpha, at) - 1, 0, alpha.size - 3))
    x = np.radians(alpha[i:i + 3])
    coef = np.polyfit(x - np.radians(at), vals[i:i + 3], 2)
    return float(coef[1])


def center_of_pressure_over_diameter(alpha_deg, CN, Cm, moment_center_over_diameter):
    """Centre of pressure from the nose in base diameters, ``x_m/d - Cm/CN``, per angle.

    Where ``CN = 0`` the ratio is undefined and NaN is returned; at alpha = 0 use
    :func:`slope_per_rad` of both and ``x_m/d - Cm_alpha/CN_alpha``.
    """
    alpha, cn = _table(alpha_deg, CN, "CN")
    _, cm = _table(alpha, Cm, "Cm")
    xm = float(check_finite("moment_center_over_diameter", moment_center_over_diameter))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(cn != 0.0, xm - cm / np.where(cn != 0.0, cn, 1.0), np.nan)


def cn_max(alpha_deg, CN):
    """Angle (deg) and value of the largest CN, refined by a parabola through the peak.

    Returns ``(alpha_cn_max_deg, cn_max)``; at an end of the table the end point itself.
    """
    alpha, cn = _table(alpha_deg, CN, "CN")
    i = int(np.argmax(cn))
    if i == 0 or i == alpha.size - 1:
        return float(alpha[i]), float(cn[i])
    x = alpha[i - 1:i + 2]
    c2, c1, c0 = np.polyfit(x - alpha[i], cn[i - 1:i + 2], 2)
    if c2 >= 0.0:
        return float(alpha[i]), float(cn[i])
    dx = float(np.clip(-c1 / (2.0 * c2), x[0] - alpha[i], x[2] - alpha[i]))
    return float(alpha[i] + dx), float(c0 + c1 * dx + c2 * dx * dx)


@dataclass(frozen=True)
class Trim:
    """One trim point (``Cm = 0``) or neutral range (``Cm = 0`` over an interval).

    Attributes
    ----------
    alpha_deg : float
        Trim angle, deg (for a neutral range: its start).
    alpha_end_deg : float
        Equal to ``alpha_deg`` for a point; the end of a neutral range.
    cm_slope_per_rad : float
        ``dCm/dalpha`` at the trim, per radian (0 for a neutral range).
    stable : bool
        True when ``dCm/dalpha < 0`` (statically stable); False for unstable. A neutral
        range is False from :func:`trim_points`; :func:`search_trims` marks it True when the
        moments on both sides of it restore towards it.
    neutral : bool
        True when ``Cm`` vanishes over a range (no restoring moment).
    """

    alpha_deg: float
    alpha_end_deg: float
    cm_slope_per_rad: float
    stable: bool
    neutral: bool


def _zero_runs_and_crossings(values, atol):
    """Walk a sampled curve: ``("zero", i, j)`` for each run of samples with ``|v| <= atol``
    (indices i..j), ``("cross", i, i + 1)`` for a sign change between non-zero neighbours.

    The one walk shared by :func:`trim_points` and :func:`search_trims`.
    """
    zero = np.abs(values) <= atol
    n = len(values)
    i = 0
    while i < n:
        if zero[i]:
            j = i
            while j + 1 < n and zero[j + 1]:
                j += 1
            yield "zero", i, j
            i = j + 1
            continue
        if i + 1 < n and not zero[i + 1] and np.sign(values[i]) != np.sign(values[i + 1]):
            yield "cross", i, i + 1
        i += 1


def trim_points(alpha_deg, Cm, atol=1e-9):
    """Trim points of a Cm table: sign changes (linear interpolation) and exact zeros.

    A run of two or more consecutive points with ``|Cm| <= atol`` is reported as one neutral
    :class:`Trim` range (e.g. the body-alone theory between 180 - theta_c and 180 deg, where
    only the base is wetted and its force passes through the axis). A single zero point or a
    sign change between neighbours is a trim point; its slope is the local quadratic slope
    (:func:`slope_per_rad`) and it is stable when the slope is negative.
    """
    alpha, cm = _table(alpha_deg, Cm, "Cm")
    atol = float(check_finite("atol", atol))
    trims: list[Trim] = []
    for kind, i, j in _zero_runs_and_crossings(cm, atol):
        if kind == "zero" and j > i:
            trims.append(Trim(float(alpha[i]), float(alpha[j]), 0.0, False, True))
        elif kind == "zero":
            slope = slope_per_rad(alpha, cm, at_deg=alpha[i])
            trims.append(Trim(float(alpha[i]), float(alpha[i]), slope, slope < 0.0, False))
        else:
            t = cm[i] / (cm[i] - cm[j])
            at = float(alpha[i] + t * (alpha[j] - alpha[i]))
            slope = slope_per_rad(alpha, cm, at_deg=at)
            trims.append(Trim(at, at, slope, slope < 0.0, False))
    return trims


def effect_onset_alpha_deg(alpha_deg, reference, other, threshold):
    """Smallest angle (deg) at which ``|other - reference|`` first exceeds ``threshold``.

    Linear interpolation between the two table points that bracket the first exceedance;
    NaN if it never exceeds. Used for "afterbody effects become measurable" (pp. 7-8),
    with the threshold stated by the caller (e.g. a balance resolution in coefficient).
    """
    alpha, ref = _table(alpha_deg, reference, "reference")
    _, oth = _table(alpha, other, "other")
    threshold = float(check_finite("threshold", threshold))
    if threshold <= 0.0:
        raise ValueError(f"threshold must be > 0, got {threshold}")
    excess = np.abs(oth - ref) - threshold
    above = np.nonzero(excess > 0.0)[0]
    if above.size == 0:
        return float("nan")
    i = int(above[0])
    if i == 0:
        return float(alpha[0])
    t = -excess[i - 1] / (excess[i] - excess[i - 1])
    return float(alpha[i - 1] + t * (alpha[i] - alpha[i - 1]))


def order_by_magnitude(values, rtol=0.0) -> str:
    """Names ordered by decreasing absolute value, joined by ``>`` (e.g. ``"body>nozzle"``).

    With ``rtol > 0`` values that cannot be told apart are tied and joined by ``=``: walking
    down from the largest, a name joins the current group while its magnitude is at least
    ``(1 - rtol)`` times the group's largest; inside a group names keep their input order,
    so the string does not depend on noise below ``rtol``. Example: ``{"body": -1.82,
    "nozzle": -1.78, "nozzle_antenna": -1.39}`` with ``rtol=0.05`` gives
    ``"body=nozzle>nozzle_antenna"``.

    Parameters
    ----------
    values : mapping
        Name -> number, at least one entry.
    rtol : float
        Relative tie tolerance, in [0, 1).
    """
    rtol = float(check_range("rtol", rtol, 0.0, 1.0))
    if rtol >= 1.0:
        raise ValueError(f"rtol must be in [0, 1), got {rtol}")
    if len(values) == 0:
        raise ValueError("values must hold at least one name -> number entry, got an empty "
                         "mapping")
    for name, value in values.items():
        check_finite(f"values[{name!r}]", value)
    position = {name: k for k, name in enumerate(values)}
    items = sorted(values.items(), key=lambda kv: -abs(float(kv[1])))
    groups: list[list[str]] = []
    head = None
    for name, value in items:
        magnitude = abs(float(value))
        if rtol > 0.0 and head is not None and magnitude >= (1.0 - rtol) * head:
            groups[-1].append(name)
        else:
            groups.append([name])
            head = magnitude
    return ">".join("=".join(sorted(g, key=position.get)) for g in groups)


def local_maxima_deg(alpha_deg, values, lo_deg=0.0, hi_deg=180.0):
    """Angles (deg) of interior local maxima of a table within ``(lo_deg, hi_deg)``.

    A point counts when it is larger than both neighbours (plateaus are skipped). Used to
    test for a pitch-up, a hump in Cm where the curve rises and falls again (p. 8); the
    smooth minimum of the Newtonian Cm curve, after which Cm rises steadily towards zero,
    is not one.

    ``lo_deg < hi_deg`` is required (an empty or reversed window is a caller error, not
    "no maximum").
    """
    alpha, vals = _table(alpha_deg, values, "values")
    lo = float(check_finite("lo_deg", lo_deg))
    hi = float(check_finite("hi_deg", hi_deg))
    if hi <= lo:
        raise ValueError(f"hi_deg must be > lo_deg = {lo} deg, got {hi} deg")
    inner = (vals[1:-1] > vals[:-2]) & (vals[1:-1] > vals[2:])
    found = alpha[1:-1][inner]
    return [float(a) for a in found if lo < a < hi]


#: Scan points evaluated at a time by :func:`search_first_exceedance_deg`.
_EXCEEDANCE_CHUNK = 4


def _scan_grid(lo_deg, hi_deg, step_deg):
    """Check a search interval; its scan grid, steps of at most ``step_deg``, >= 3 points."""
    lo = float(check_range("lo_deg", lo_deg, 0.0, 180.0, unit="deg"))
    hi = float(check_range("hi_deg", hi_deg, lo, 180.0, unit="deg"))
    if hi <= lo:
        raise ValueError(f"hi_deg must be > lo_deg = {lo} deg, got {hi} deg")
    step = float(check_greater("step_deg", step_deg, 0.0))
    n = int(np.ceil((hi - lo) / step - 1e-9)) + 1
    return np.linspace(lo, hi, max(n, 3))


def _values(function, grid):
    """``function(grid)``, checked: one finite value per angle."""
    values = np.asarray(function(grid), dtype=float)
    if values.shape != grid.shape:
        raise ValueError(f"function must return one value per angle, got shape {values.shape} "
                         f"for {grid.size} angles")
    return np.asarray(check_finite("function(alpha_deg)", values), dtype=float)


def _scan(function, lo_deg, hi_deg, step_deg):
    """Check a search interval and evaluate ``function`` on its scan grid."""
    grid = _scan_grid(lo_deg, hi_deg, step_deg)
    return grid, _values(function, grid)


def _at(function, alpha_deg):
    return float(np.asarray(function(np.array([float(alpha_deg)])), dtype=float)[0])


def search_maximum(function, lo_deg, hi_deg, step_deg=1.0, xatol_deg=1e-3):
    """Angle (deg) and value of the largest ``function(alpha)`` on ``[lo_deg, hi_deg]``.

    The function is scanned in steps of at most ``step_deg``; around the largest scanned
    value a bounded Brent search (``scipy.optimize.minimize_scalar``, method
    ``"bounded"``, on minus the function) refines the angle to ``xatol_deg``. A panel-method
    curve has small kinks where facets change from shadowed to wetted, so the refined point is
    kept only if it is not below the best scanned point.

    Parameters
    ----------
    function : callable
        ``function(alpha_deg)`` for a 1-D array of angles, deg; returns an array of the same
        shape (e.g. CN, dimensionless).
    lo_deg, hi_deg : float
        Search interval, deg, within [0, 180].
    step_deg : float
        Largest scan step, deg (> 0). A maximum narrower than a step can be missed.
    xatol_deg : float
        Absolute tolerance of the refined angle, deg (> 0).

    Returns
    -------
    tuple of float
        ``(alpha_max_deg, value_max)``.
    """
    grid, values = _scan(function, lo_deg, hi_deg, step_deg)
    xatol = float(check_greater("xatol_deg", xatol_deg, 0.0))
    i = int(np.argmax(values))
    best = (float(grid[i]), float(values[i]))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    found = minimize_scalar(lambda x: -_at(function, x), bounds=(a, b), method="bounded",
                            options={"xatol": xatol})
    if -float(found.fun) >= best[1]:
        best = (float(found.x), -float(found.fun))
    return best


def search_first_exceedance_deg(function, threshold, lo_deg, hi_deg, step_deg=1.0,
                                xtol_deg=1e-3):
    """Smallest angle (deg) in ``[lo_deg, hi_deg]`` at which ``function(alpha) > threshold``.

    The first scan point above the threshold brackets the crossing with its predecessor;
    Brent's root finder (``scipy.optimize.brentq``) then locates ``function = threshold``
    to ``xtol_deg``. It also converges on a jump (a facet of a panel mesh becoming wetted),
    to the angle of the jump. The table analogue is :func:`effect_onset_alpha_deg`.

    Parameters
    ----------
    function : callable
        ``function(alpha_deg)`` for a 1-D array of angles, deg, e.g. ``|CN_a - CN_b|``.
    threshold : float
        Level to exceed, in the function's unit (> 0 is not required).
    lo_deg, hi_deg : float
        Search interval, deg, within [0, 180].
    step_deg : float
        Largest scan step, deg (> 0). An exceedance narrower than a step can be missed.
    xtol_deg : float
        Tolerance of the root, deg (> 0).

    Returns
    -------
    float
        The crossing angle, deg; ``lo_deg`` if already exceeded there; NaN if never.

    Notes
    -----
    The scan stops at the first exceedance (the function is called on a few scan points at
    a time), so points beyond it are neither evaluated nor checked for finiteness.
    """
    threshold = float(check_finite("threshold", threshold))
    xtol = float(check_greater("xtol_deg", xtol_deg, 0.0))
    grid = _scan_grid(lo_deg, hi_deg, step_deg)
    # scan in short chunks and stop at the first exceedance: the same grid points, bracket
    # and root as a scan of the whole interval, without evaluating what lies beyond
    i = None
    for start in range(0, grid.size, _EXCEEDANCE_CHUNK):
        chunk = grid[start:start + _EXCEEDANCE_CHUNK]
        values = _values(function, chunk)
        above = np.nonzero(values > threshold)[0]
        if above.size:
            i = start + int(above[0])
            break
    if i is None:
        return float("nan")
    if i == 0:
        return float(grid[0])
    return float(brentq(lambda x: _at(function, x) - threshold, grid[i - 1], grid[i],
                        xtol=xtol))


def search_trims(function, lo_deg=0.0, hi_deg=180.0, step_deg=1.0, atol=1e-6,
                 xtol_deg=1e-4, h_deg=0.05):
    """Trim points (``Cm = 0``) and neutral ranges of a pitching-moment function.

    The function is scanned in steps of at most ``step_deg``. Two or more consecutive scan
    points with ``|Cm| <= atol`` form a neutral range (as in :func:`trim_points`); a sign
    change between neighbours is refined by ``scipy.optimize.brentq`` to ``xtol_deg``; a
    single scan point with ``|Cm| <= atol`` is a trim at that angle. Static stability is
    decided by the direction of the moment on either side, which kinks of a panel curve
    cannot upset: stable when Cm is positive (nose up) below the trim and negative above
    it. A trim or neutral range at 0 or 180 deg has one side only; by the symmetry of an
    axisymmetric body (Cm(-alpha) = -Cm(alpha), Cm(180 + e) = -Cm(180 - e)) it is stable
    when Cm is negative just above 0 deg or positive just below 180 deg. A neutral range
    with restoring moments on both sides is reported as ``neutral`` and ``stable``: a body
    displaced out of it is pushed back into it (on a panel mesh the moment of a small
    shadow shift can fall below the facet size over the last degree before 180 deg, which
    turns a stable point trim into such a range). The reported slope is a central
    difference over ``+/- h_deg`` (one-sided at the interval ends), per radian.

    Parameters
    ----------
    function : callable
        ``function(alpha_deg)`` for a 1-D array of angles, deg; returns Cm (positive nose up).
    lo_deg, hi_deg : float
        Search interval, deg, within [0, 180].
    step_deg : float
        Largest scan step, deg (> 0). Two trims closer than a step can be missed.
    atol : float
        ``|Cm|`` at or below this counts as zero (>= 0).
    xtol_deg : float
        Tolerance of a refined trim angle, deg (> 0).
    h_deg : float
        Step of the slope's finite difference, deg (> 0).

    Returns
    -------
    list of Trim
    """
    grid, cm = _scan(function, lo_deg, hi_deg, step_deg)
    atol = float(check_range("atol", atol, 0.0, np.inf))
    xtol = float(check_greater("xtol_deg", xtol_deg, 0.0))
    h = float(check_greater("h_deg", h_deg, 0.0))
    lo, hi = float(grid[0]), float(grid[-1])

    def slope(at):
        a, b = max(at - h, lo), min(at + h, hi)
        return (_at(function, b) - _at(function, a)) / np.radians(b - a)

    trims: list[Trim] = []
    n = grid.size
    for kind, i, j in _zero_runs_and_crossings(cm, atol):
        if kind == "cross":
            at = float(brentq(lambda x: _at(function, x), grid[i], grid[j], xtol=xtol))
            trims.append(Trim(at, at, slope(at), bool(cm[i] > 0.0), False))
            continue
        start, end = float(grid[i]), float(grid[j])
        before = cm[i - 1] if i > 0 else None
        after = cm[j + 1] if j + 1 < n else None
        if before is None:
            before = -after if start == 0.0 and after is not None else np.nan
        if after is None:
            after = -before if end == 180.0 else np.nan
        stable = bool(before > 0.0 and after < 0.0)
        if j > i:
            trims.append(Trim(start, end, 0.0, stable, True))
        else:
            trims.append(Trim(start, start, slope(start), stable, False))
    return trims
