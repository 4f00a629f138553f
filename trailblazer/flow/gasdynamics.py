"""Perfect-gas relations: isentropic flow, normal and oblique shocks, Prandtl-Meyer, cones.

Units: dimensionless ratios; angles in radians (names end in ``_rad``); Mach number
``mach`` and ratio of specific heats ``gamma`` (any gamma > 1: 1.4 air, 5/3 helium).
Equation numbers refer to NACA Report 1135 (Ames Research Staff, 1953) unless stated.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from trailblazer.validate import check_broadcast, check_finite, check_greater, check_range

__all__ = [
    "pitot_pressure_ratio", "cp_max",
    "stagnation_temperature_ratio", "stagnation_pressure_ratio", "stagnation_density_ratio",
    "area_ratio",
    "normal_shock_mach", "normal_shock_pressure_ratio", "normal_shock_density_ratio",
    "normal_shock_temperature_ratio", "normal_shock_total_pressure_ratio",
    "prandtl_meyer_angle", "max_prandtl_meyer_angle", "inverse_prandtl_meyer",
    "oblique_shock_deflection", "oblique_shock_angle", "max_oblique_deflection",
    "ConeFlow", "cone_flow",
]


def pitot_pressure_ratio(mach, gamma=1.4):
    """Pitot pressure over free-stream static pressure, p02 / p1 (Rayleigh pitot formula).

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    numpy.ndarray or float
        p02 / p1 = [(g+1)^2 M^2 / (4 g M^2 - 2 (g-1))]^(g/(g-1)) (1 - g + 2 g M^2) / (g+1).

    Notes
    -----
    NACA Report 1135 (Ames Research Staff, 1953), eq. 100.
    """
    mach = check_greater("mach", mach, 1.0)
    gamma = check_greater("gamma", gamma, 1.0)
    check_broadcast(mach=mach, gamma=gamma)
    m2 = mach * mach
    g = gamma
    first = ((g + 1.0) ** 2 * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0))) ** (g / (g - 1.0))
    return first * (1.0 - g + 2.0 * g * m2) / (g + 1.0)


def cp_max(mach, gamma=1.4):
    """Stagnation-point pressure coefficient behind a normal shock, Cp,max.

    Cp,max = (p02 / p1 - 1) / (gamma M^2 / 2), the coefficient of the modified Newtonian
    law Cp = Cp,max sin^2(delta) (Lees 1955). It tends to 2 as M -> inf and gamma -> 1.

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1.
    gamma : float
        Ratio of specific heats, > 1 (1.4 air, 5/3 helium).

    Returns
    -------
    numpy.ndarray or float
        Cp,max.

    Examples
    --------
    The note's air tunnel, M = 6.8, and the limit of infinite Mach number (Rayleigh's pitot
    formula, 1.8394 for gamma = 1.4):

    >>> round(float(cp_max(6.8)), 4)
    1.8228
    >>> round(float(cp_max(1e300)), 4)
    1.8394
    """
    mach = check_finite("mach", mach)
    check_broadcast(mach=mach, gamma=gamma)
    with np.errstate(over="ignore", invalid="ignore"):
        ratio = pitot_pressure_ratio(mach, gamma)
        g = np.asarray(gamma, dtype=float)
        direct = (ratio - 1.0) / (0.5 * g * mach * mach)
        if np.all(np.isfinite(direct)):
            return direct
        # M^2 overflows above M ~ 1e154: the same formula divided through by M^2
        inv = 1.0 / (np.asarray(mach, dtype=float) ** 2)
        first = ((g + 1.0) ** 2 / (4.0 * g - 2.0 * (g - 1.0) * inv)) ** (g / (g - 1.0))
        scaled = 2.0 / g * (first * (2.0 * g - (g - 1.0) * inv) / (g + 1.0) - inv)
    result = np.where(np.isfinite(direct), direct, scaled)
    return float(result) if result.ndim == 0 else result


# ---------------------------------------------------------------------------------------
# Isentropic flow (NACA Report 1135, eqs. 43-45 and 80)
# ---------------------------------------------------------------------------------------

def _mach_gamma(mach, gamma, *, lower=0.0, strict=False):
    """Validate a Mach number (>= lower, or > lower when strict) and gamma > 1."""
    gamma = check_greater("gamma", gamma, 1.0)
    mach = check_finite("mach", mach)
    check_broadcast(mach=mach, gamma=gamma)
    arr = np.asarray(mach, dtype=float)
    bad = (arr <= lower) if strict else (arr < lower)
    if np.any(bad):
        value = arr[bad].ravel()[0] if arr.ndim else float(arr)
        sign = ">" if strict else ">="
        raise ValueError(f"mach must be {sign} {lower}, got {value}")
    return mach, gamma


def stagnation_temperature_ratio(mach, gamma=1.4):
    """Stagnation over static temperature, T0 / T = 1 + (gamma - 1) M^2 / 2.

    Parameters
    ----------
    mach : float or array_like
        Mach number, >= 0.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    float or numpy.ndarray
        T0 / T. NACA Report 1135 (1953), eq. 43.

    Examples
    --------
    >>> round(float(stagnation_temperature_ratio(2.0)), 12)  # 1 + 0.2 * 4
    1.8
    """
    mach, gamma = _mach_gamma(mach, gamma)
    return 1.0 + 0.5 * (gamma - 1.0) * np.square(mach)


def stagnation_pressure_ratio(mach, gamma=1.4):
    """Stagnation over static pressure, p0 / p = (T0 / T)^(gamma / (gamma - 1)).

    NACA Report 1135 (1953), eq. 44. Same arguments as :func:`stagnation_temperature_ratio`.
    """
    mach, gamma = _mach_gamma(mach, gamma)
    return stagnation_temperature_ratio(mach, gamma) ** (gamma / (gamma - 1.0))


def stagnation_density_ratio(mach, gamma=1.4):
    """Stagnation over static density, rho0 / rho = (T0 / T)^(1 / (gamma - 1)).

    NACA Report 1135 (1953), eq. 45. Same arguments as :func:`stagnation_temperature_ratio`.
    """
    mach, gamma = _mach_gamma(mach, gamma)
    return stagnation_temperature_ratio(mach, gamma) ** (1.0 / (gamma - 1.0))


def area_ratio(mach, gamma=1.4):
    """Isentropic area over sonic-throat area, A / A*.

    A / A* = (1 / M) [2 (1 + (gamma - 1) M^2 / 2) / (gamma + 1)]^((gamma + 1) / (2 (gamma - 1))),
    NACA Report 1135 (1953), eq. 80.

    Parameters
    ----------
    mach : float or array_like
        Mach number, > 0.
    gamma : float
        Ratio of specific heats, > 1.
    """
    mach, gamma = _mach_gamma(mach, gamma, strict=True)
    exponent = (gamma + 1.0) / (2.0 * (gamma - 1.0))
    return (2.0 * stagnation_temperature_ratio(mach, gamma) / (gamma + 1.0)) ** exponent / mach


# ---------------------------------------------------------------------------------------
# Normal shock (NACA Report 1135, eqs. 93-99)
# ---------------------------------------------------------------------------------------

def _supersonic(mach, gamma):
    gamma = check_greater("gamma", gamma, 1.0)
    mach = check_greater("mach", mach, 1.0)
    return mach, gamma


def normal_shock_mach(mach, gamma=1.4):
    """Mach number behind a normal shock, M2.

    M2^2 = ((gamma - 1) M1^2 + 2) / (2 gamma M1^2 - (gamma - 1)), NACA Report 1135, eq. 96.

    Parameters
    ----------
    mach : float or array_like
        Upstream Mach number M1, > 1.
    gamma : float
        Ratio of specific heats, > 1.
    """
    mach, gamma = _supersonic(mach, gamma)
    m2 = np.square(mach)
    return np.sqrt(((gamma - 1.0) * m2 + 2.0) / (2.0 * gamma * m2 - (gamma - 1.0)))


def normal_shock_pressure_ratio(mach, gamma=1.4):
    """Static pressure ratio across a normal shock, p2 / p1.

    p2 / p1 = (2 gamma M1^2 - (gamma - 1)) / (gamma + 1), NACA Report 1135, eq. 93.
    Arguments as :func:`normal_shock_mach`.

    Examples
    --------
    >>> float(normal_shock_pressure_ratio(2.0))  # (2 1.4 4 - 0.4) / 2.4
    4.5
    """
    mach, gamma = _supersonic(mach, gamma)
    return (2.0 * gamma * np.square(mach) - (gamma - 1.0)) / (gamma + 1.0)


def normal_shock_density_ratio(mach, gamma=1.4):
    """Density ratio across a normal shock, rho2 / rho1 = (gamma + 1) M1^2 / ((gamma - 1) M1^2 + 2).

    NACA Report 1135, eq. 94. Arguments as :func:`normal_shock_mach`.
    """
    mach, gamma = _supersonic(mach, gamma)
    m2 = np.square(mach)
    return (gamma + 1.0) * m2 / ((gamma - 1.0) * m2 + 2.0)


def normal_shock_temperature_ratio(mach, gamma=1.4):
    """Static temperature ratio across a normal shock, T2 / T1 = (p2 / p1) / (rho2 / rho1).

    NACA Report 1135, eq. 95. Arguments as :func:`normal_shock_mach`.
    """
    return normal_shock_pressure_ratio(mach, gamma) / normal_shock_density_ratio(mach, gamma)


def normal_shock_total_pressure_ratio(mach, gamma=1.4):
    """Stagnation pressure ratio across a normal shock, p02 / p01.

    p02 / p01 = (rho2 / rho1)^(gamma / (gamma - 1)) (p2 / p1)^(-1 / (gamma - 1)),
    NACA Report 1135, eq. 99. Arguments as :func:`normal_shock_mach`.
    """
    mach, gamma = _supersonic(mach, gamma)
    dens = normal_shock_density_ratio(mach, gamma)
    pres = normal_shock_pressure_ratio(mach, gamma)
    return dens ** (gamma / (gamma - 1.0)) * pres ** (-1.0 / (gamma - 1.0))


# ---------------------------------------------------------------------------------------
# Prandtl-Meyer expansion (NACA Report 1135, eq. 171)
# ---------------------------------------------------------------------------------------

def prandtl_meyer_angle(mach, gamma=1.4):
    """Prandtl-Meyer function nu(M), radians.

    nu = sqrt((g + 1)/(g - 1)) atan(sqrt((g - 1)(M^2 - 1)/(g + 1))) - atan(sqrt(M^2 - 1)),
    NACA Report 1135 (1953), eq. 171.

    Parameters
    ----------
    mach : float or array_like
        Mach number, >= 1.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    float or numpy.ndarray
        nu in radians (0 at M = 1, tends to (sqrt((g+1)/(g-1)) - 1) pi / 2 as M -> inf).

    Examples
    --------
    The tabulated 26.38 deg at M = 2 (NACA Report 1135):

    >>> import math
    >>> round(math.degrees(float(prandtl_meyer_angle(2.0))), 2)
    26.38
    """
    mach, gamma = _mach_gamma(mach, gamma, lower=1.0)
    root = np.sqrt(np.square(mach) - 1.0)
    k = np.sqrt((gamma + 1.0) / (gamma - 1.0))
    return k * np.arctan(root / k) - np.arctan(root)


def max_prandtl_meyer_angle(gamma=1.4):
    """Upper limit of nu as M -> infinity, (sqrt((g+1)/(g-1)) - 1) pi / 2, radians."""
    gamma = check_greater("gamma", gamma, 1.0)
    return 0.5 * np.pi * (np.sqrt((gamma + 1.0) / (gamma - 1.0)) - 1.0)


def inverse_prandtl_meyer(nu_rad, gamma=1.4):
    """Mach number whose Prandtl-Meyer angle is ``nu_rad`` (inverse of :func:`prandtl_meyer_angle`).

    Solved by Brent's method on log(M - 1) for each element (scipy.optimize.brentq).

    Parameters
    ----------
    nu_rad : float or array_like
        Prandtl-Meyer angle, radians, 0 <= nu < nu_max(gamma).
    gamma : float
        Ratio of specific heats, > 1.
    """
    from scipy.optimize import brentq

    gamma = check_greater("gamma", gamma, 1.0)
    nu_max = max_prandtl_meyer_angle(gamma)
    nu = np.asarray(check_finite("nu_rad", nu_rad), dtype=float)
    if np.any((nu < 0.0) | (nu >= nu_max)):
        bad = nu[(nu < 0.0) | (nu >= nu_max)].ravel()[0] if nu.ndim else float(nu)
        raise ValueError(f"nu_rad must be in [0, {nu_max:.6f}) for gamma = {gamma}, got {bad}")

    def solve(target):
        if target == 0.0:
            return 1.0
        return 1.0 + np.exp(brentq(
            lambda s: prandtl_meyer_angle(1.0 + np.exp(s), gamma) - target,
            -40.0, 40.0, xtol=1e-14, rtol=1e-14, maxiter=400))

    out = np.vectorize(solve, otypes=[float])(nu)
    return float(out) if out.ndim == 0 else out


# ---------------------------------------------------------------------------------------
# Oblique shock (NACA Report 1135, eq. 139: theta-beta-M relation)
# ---------------------------------------------------------------------------------------

def oblique_shock_deflection(mach, shock_angle_rad, gamma=1.4):
    """Flow deflection theta (radians) behind an oblique shock of angle beta.

    tan(theta) = 2 cot(beta) (M^2 sin^2 beta - 1) / (M^2 (gamma + cos 2 beta) + 2),
    NACA Report 1135 (1953), eq. 139.

    Parameters
    ----------
    mach : float or array_like
        Upstream Mach number, > 1.
    shock_angle_rad : float or array_like
        Shock angle beta to the upstream flow, rad, in [asin(1/M), pi/2]: the Mach wave
        (zero deflection) to the normal shock (zero deflection). Outside this range the
        relation gives a negative, unphysical deflection.
    gamma : float
        Ratio of specific heats, > 1.
    """
    mach, gamma = _supersonic(mach, gamma)
    beta = np.asarray(check_finite("shock_angle_rad", shock_angle_rad), dtype=float)
    mach_angle = np.arcsin(1.0 / np.asarray(mach, dtype=float))
    # A few ulps of slack so that beta = asin(1/M) computed by the caller is accepted.
    bad = (beta < mach_angle * (1.0 - 1e-12)) | (beta > 0.5 * np.pi * (1.0 + 1e-12))
    if np.any(bad):
        b = float(np.broadcast_to(beta, bad.shape)[bad].ravel()[0])
        mu = float(np.broadcast_to(mach_angle, bad.shape)[bad].ravel()[0])
        raise ValueError(f"shock_angle_rad must be in [asin(1/mach), pi/2] = [{mu:.6g}, "
                         f"{0.5 * np.pi:.6g}] rad, got {b} rad")
    beta = float(beta) if beta.ndim == 0 else beta
    m2 = np.square(mach)
    num = 2.0 / np.tan(beta) * (m2 * np.sin(beta) ** 2 - 1.0)
    den = m2 * (gamma + np.cos(2.0 * beta)) + 2.0
    return np.arctan(num / den)


def _max_deflection_scalar(mach, gamma):
    from scipy.optimize import minimize_scalar

    mu = np.arcsin(1.0 / mach)
    res = minimize_scalar(lambda b: -oblique_shock_deflection(mach, b, gamma),
                          bounds=(mu, 0.5 * np.pi), method="bounded",
                          options={"xatol": 1e-13})
    return res.x, -res.fun


def max_oblique_deflection(mach, gamma=1.4):
    """Largest deflection (radians) an attached oblique shock can turn a flow at ``mach``.

    Found numerically from the theta-beta-M relation (:func:`oblique_shock_deflection`).
    """
    mach, gamma = _supersonic(mach, gamma)
    out = np.vectorize(lambda m: _max_deflection_scalar(m, gamma)[1], otypes=[float])(mach)
    return float(out) if np.ndim(out) == 0 else out


def oblique_shock_angle(mach, deflection_rad, gamma=1.4):
    """Weak-branch oblique shock angle beta (radians) for deflection theta at Mach ``mach``.

    Root of the theta-beta-M relation (NACA Report 1135, eq. 139) between the Mach angle and
    the angle of maximum deflection (scipy.optimize.brentq).

    Parameters
    ----------
    mach : float or array_like
        Upstream Mach number, > 1.
    deflection_rad : float or array_like
        Flow deflection, radians, 0 <= theta <= theta_max(M).
    gamma : float
        Ratio of specific heats, > 1.

    Raises
    ------
    ValueError
        If theta exceeds the maximum deflection (detached shock).
    """
    from scipy.optimize import brentq

    mach, gamma = _supersonic(mach, gamma)
    theta = check_finite("deflection_rad", deflection_rad)

    def solve(m, t):
        mu = np.arcsin(1.0 / m)
        if t < 0.0:
            raise ValueError(f"deflection_rad must be >= 0, got {t}")
        if t == 0.0:
            return mu
        beta_max, theta_max = _max_deflection_scalar(m, gamma)
        if t > theta_max:
            raise ValueError(
                f"deflection_rad must be <= {theta_max:.6f} (attached shock at M = {m}), got {t}")
        return brentq(lambda b: oblique_shock_deflection(m, b, gamma) - t, mu, beta_max,
                      xtol=1e-14, rtol=1e-14)

    out = np.vectorize(solve, otypes=[float])(mach, theta)
    return float(out) if out.ndim == 0 else out


# ---------------------------------------------------------------------------------------
# Conical flow: Taylor-Maccoll equation
# ---------------------------------------------------------------------------------------

def _taylor_maccoll_rhs(theta, y, gamma):
    """Taylor-Maccoll equation in the non-dimensional velocity V = q / q_max.

    y = (V_r, dV_r/dtheta). From Anderson, Modern Compressible Flow, eq. 10.13, written
    with the speed of sound from the energy equation, a^2 / q_max^2 = (g-1)/2 (1 - V^2).
    """
    vr, dvr = y
    a2 = 0.5 * (gamma - 1.0) * (1.0 - vr * vr - dvr * dvr)
    cot = 1.0 / np.tan(theta)
    num = dvr * dvr * vr - a2 * (2.0 * vr + dvr * cot)
    den = a2 - dvr * dvr
    return [dvr, num / den]


def _nondimensional_speed(mach, gamma):
    """q / q_max = [(g-1) M^2 / (2 + (g-1) M^2)]^(1/2)."""
    return np.sqrt((gamma - 1.0) * mach * mach / (2.0 + (gamma - 1.0) * mach * mach))


def _cone_angle_for_shock(mach, beta, gamma):
    """Integrate Taylor-Maccoll inward from a shock of angle beta; return (theta_c, V at cone)."""
    from scipy.integrate import solve_ivp

    theta_def = float(oblique_shock_deflection(mach, beta, gamma))
    mn1 = mach * np.sin(beta)
    m2 = float(normal_shock_mach(mn1, gamma)) / np.sin(beta - theta_def)
    v2 = _nondimensional_speed(m2, gamma)
    vr = v2 * np.cos(beta - theta_def)
    vt = -v2 * np.sin(beta - theta_def)

    def surface(theta, y, gamma):
        return y[1]

    surface.terminal = True
    surface.direction = 1
    sol = solve_ivp(_taylor_maccoll_rhs, (beta, 1e-6), [vr, vt], args=(gamma,),
                    events=surface, rtol=1e-11, atol=1e-13, method="DOP853")
    if not sol.t_events[0].size:
        raise ValueError(f"no cone solution for shock angle {beta} rad at M = {mach}")
    return float(sol.t_events[0][0]), float(sol.y_events[0][0][0])


class ConeFlow(NamedTuple):
    """Sharp-cone flow at zero incidence returned by :func:`cone_flow`."""

    shock_angle_rad: float
    surface_mach: float
    surface_pressure_ratio: float
    surface_pressure_coefficient: float
    surface_temperature_ratio: float


def cone_flow(mach, cone_half_angle_rad, gamma=1.4):
    """Supersonic flow past a sharp cone at zero incidence (Taylor-Maccoll), weak shock.

    The shock angle is found by Brent's method so that the Taylor-Maccoll solution started
    behind the oblique shock (:func:`oblique_shock_deflection`, normal-shock relations) has
    zero normal velocity at the cone surface. Taylor and Maccoll (1933); equations as in
    Anderson, *Modern Compressible Flow*, 3rd ed., sec. 10.4.

    Parameters
    ----------
    mach : float
        Free-stream Mach number, > 1.
    cone_half_angle_rad : float
        Cone half angle, radians, in (0, pi/2); must be below the detachment angle.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    ConeFlow
        ``shock_angle_rad``; ``surface_mach``; ``surface_pressure_ratio`` p_c / p_inf;
        ``surface_pressure_coefficient`` (p_c - p_inf) / q_inf;
        ``surface_temperature_ratio`` T_c / T_inf.
    """
    from scipy.optimize import brentq

    mach = float(check_greater("mach", mach, 1.0))
    gamma = float(check_greater("gamma", gamma, 1.0))
    cone = float(check_range("cone_half_angle_rad", cone_half_angle_rad, 1e-6, 0.5 * np.pi - 1e-6))
    mu = np.arcsin(1.0 / mach)
    beta_detach, _ = _max_deflection_scalar(mach, gamma)

    def residual(beta):
        return _cone_angle_for_shock(mach, beta, gamma)[0] - cone

    lo = mu + 1e-9
    # The cone angle grows with the shock angle along the weak branch; bracket it.
    grid = np.linspace(lo, beta_detach, 60)
    values = []
    for b in grid:
        try:
            values.append(residual(b))
        except ValueError:
            values.append(np.nan)
    values = np.array(values)
    idx = np.where(np.isfinite(values[:-1]) & np.isfinite(values[1:])
                   & (np.sign(values[:-1]) != np.sign(values[1:])))[0]
    if not idx.size:
        raise ValueError(
            f"cone_half_angle_rad = {cone} gives a detached shock at M = {mach} (gamma = {gamma})")
    i = idx[0]
    beta = brentq(residual, grid[i], grid[i + 1], xtol=1e-13, rtol=1e-13)
    _, v_c = _cone_angle_for_shock(mach, beta, gamma)
    m_c = np.sqrt(2.0 / (gamma - 1.0) * v_c * v_c / (1.0 - v_c * v_c))
    # Shock total-pressure loss, then isentropic compression to the surface.
    p01_p1 = float(stagnation_pressure_ratio(mach, gamma))
    p02_p01 = float(normal_shock_total_pressure_ratio(mach * np.sin(beta), gamma))
    p_c = p01_p1 * p02_p01 / float(stagnation_pressure_ratio(m_c, gamma))
    t_c = float(stagnation_temperature_ratio(mach, gamma)
                / stagnation_temperature_ratio(m_c, gamma))
    cp = (p_c - 1.0) / (0.5 * gamma * mach * mach)
    return ConeFlow(float(beta), float(m_c), float(p_c), float(cp), t_c)
