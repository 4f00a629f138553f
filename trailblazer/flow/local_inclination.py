"""Surface pressure from the local inclination alone: tangent wedge, tangent cone, expansion.

"Local-inclination" methods give the pressure on a surface element from the angle
``delta`` between the element and the free stream, as if the element were part of a simple
body with the same inclination (Anderson, *Hypersonic and High-Temperature Gas Dynamics*,
2nd ed., AIAA 2006, ch. 3 and 14; the impact methods of the Hypersonic Arbitrary-Body
Program, Gentry, Smyth and Oliver, AFFDL-TR-73-159, 1973):

- tangent wedge: the pressure behind the attached oblique shock of a wedge of half angle
  ``delta`` (NACA Report 1135, eqs. 128 and 139; weak branch);
- tangent cone: the surface pressure of a sharp cone of half angle ``delta`` at zero
  incidence (Taylor and Maccoll 1933), tabulated from
  :func:`trailblazer.flow.gasdynamics` Taylor-Maccoll integration;
- Prandtl-Meyer expansion from the free stream on surfaces turned away from the flow
  (``delta < 0``): the isentropic pressure after turning by ``|delta|`` (NACA Report 1135,
  eqs. 44 and 171), with the vacuum limit ``Cp = -2 / (gamma M^2)`` once the turn exceeds
  the largest possible, ``nu_max - nu(M)``.

Each function returns the pressure coefficient ``Cp = (p - p_inf) / q_inf`` with
``q_inf = gamma p_inf M^2 / 2``. Angles are in radians; the functions take arrays and are
vectorised (the tangent-cone table is built once per ``(mach, gamma)`` and cached).
Frozen perfect gas of one ``gamma`` throughout.
"""

from __future__ import annotations

import functools

import numpy as np

from trailblazer.flow import gasdynamics as gd
from trailblazer.validate import check_greater, check_range

__all__ = [
    "vacuum_cp",
    "oblique_shock_angle_weak",
    "tangent_wedge_cp",
    "max_wedge_angle",
    "max_cone_angle",
    "tangent_cone_cp",
    "prandtl_meyer_mach",
    "max_expansion_turn",
    "prandtl_meyer_cp",
]


def _flow(mach, gamma):
    """The free stream as two floats; one ``(mach, gamma)`` per call (tables are per flow)."""
    for name, value in (("mach", mach), ("gamma", gamma)):
        if np.ndim(value) != 0:
            raise ValueError(f"{name} must be a single number (one free stream per call), "
                             f"got an array of shape {np.shape(value)}")
    return float(check_greater("mach", mach, 1.0)), float(check_greater("gamma", gamma, 1.0))


def _checked_cone_table(mach, gamma):
    """:func:`_cone_table`, or a ValueError naming the flow it cannot be built for."""
    try:
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            table = _cone_table(mach, gamma)
    except (ValueError, ArithmeticError) as exc:
        raise ValueError(f"no tangent-cone (Taylor-Maccoll) table for mach = {mach}, gamma = "
                         f"{gamma}: {exc}") from None
    theta, cp, top = table
    if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(cp)) and np.isfinite(top)):
        raise ValueError(f"no tangent-cone (Taylor-Maccoll) table for mach = {mach}, gamma = "
                         f"{gamma}: the conical-flow integration overflows")
    return table


def _dynamic_over_static(mach, gamma):
    """q_inf / p_inf = gamma M^2 / 2."""
    return 0.5 * gamma * mach * mach


def vacuum_cp(mach, gamma=1.4):
    """Pressure coefficient of a vacuum, ``Cp = -p_inf / q_inf = -2 / (gamma M^2)``.

    The lower bound of every pressure coefficient (p >= 0); notebook 07c saves its value
    for the note's air test (``flow.vacuum_cp``).
    """
    mach, gamma = _flow(mach, gamma)
    return -1.0 / _dynamic_over_static(mach, gamma)


# ---------------------------------------------------------------------------------------
# Tangent wedge: attached oblique shock
# ---------------------------------------------------------------------------------------

def oblique_shock_angle_weak(mach, deflection_rad, gamma=1.4):
    """Weak oblique-shock angle (radians) in closed form, vectorised.

    The theta-beta-M relation (NACA Report 1135, eq. 139) is a cubic in ``tan(beta)``; its
    weak root is (Thompson, *Compressible-Fluid Dynamics*, 1972, sec. 8.5; Wolf, AIAA J. 31,
    1993)

    ``tan(beta) = [M^2 - 1 + 2 lam cos((4 pi + acos(chi)) / 3)] / [3 (1 + (g-1) M^2 / 2)
    tan(theta)]``, with
    ``lam = sqrt((M^2-1)^2 - 3 (1 + (g-1) M^2/2) (1 + (g+1) M^2/2) tan^2 theta)`` and
    ``chi = [(M^2-1)^3 - 9 (1 + (g-1) M^2/2) (1 + (g-1) M^2/2 + (g+1) M^4/4) tan^2 theta]
    / lam^3``.

    Parameters
    ----------
    mach : float
        Upstream Mach number, > 1.
    deflection_rad : array_like
        Flow deflection ``theta``, radians, in [0, theta_max(M)] (:func:`max_wedge_angle`).
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    numpy.ndarray or float
        ``beta``; the Mach angle ``asin(1/M)`` at zero deflection.
    """
    mach, gamma = _flow(mach, gamma)
    theta = np.asarray(check_range("deflection_rad", deflection_rad, 0.0,
                                   max_wedge_angle(mach, gamma) * (1.0 + 1e-9)), dtype=float)
    m2 = mach * mach
    a = 1.0 + 0.5 * (gamma - 1.0) * m2
    t2 = np.tan(theta) ** 2
    lam = np.sqrt(np.maximum((m2 - 1.0) ** 2 - 3.0 * a * (1.0 + 0.5 * (gamma + 1.0) * m2) * t2,
                             0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        chi = ((m2 - 1.0) ** 3 - 9.0 * a * (a + 0.25 * (gamma + 1.0) * m2 * m2) * t2) / lam**3
        tan_beta = ((m2 - 1.0 + 2.0 * lam * np.cos((4.0 * np.pi + np.arccos(np.clip(chi, -1, 1)))
                                                    / 3.0))
                    / (3.0 * a * np.tan(theta)))
    mu = float(np.arcsin(1.0 / mach))
    beta = np.where(theta > 1e-12, np.arctan(tan_beta), mu)
    # For small deflections the closed form loses digits to cancellation (its numerator
    # tends to 0/0); two Newton steps on eq. 139 restore them (away from detachment, where
    # d theta / d beta vanishes).
    polish = (theta > 1e-12) & (theta < 0.5 * max_wedge_angle(mach, gamma))
    if np.any(polish):
        b = np.clip(np.where(polish, beta, mu + 1e-3), mu, 0.5 * np.pi)
        for _ in range(2):
            h = 1e-7
            f = gd.oblique_shock_deflection(mach, np.clip(b, mu, None), gamma) - theta
            df = (gd.oblique_shock_deflection(mach, b + h, gamma)
                  - gd.oblique_shock_deflection(mach, np.maximum(b - h, mu), gamma)) / (
                b + h - np.maximum(b - h, mu))
            b = np.clip(b - f / df, mu, 0.5 * np.pi)
        beta = np.where(polish, b, beta)
    return float(beta) if beta.ndim == 0 else beta


@functools.cache
def _max_wedge(mach, gamma):
    return float(gd.max_oblique_deflection(mach, gamma))


def max_wedge_angle(mach, gamma=1.4):
    """Largest wedge half angle (radians) with an attached shock at ``mach`` (detachment).

    :func:`trailblazer.flow.gasdynamics.max_oblique_deflection`, cached. Notebook 07c saves
    it for the note's air test (``flow.max_wedge_angle_deg``).
    """
    mach, gamma = _flow(mach, gamma)
    return _max_wedge(mach, gamma)


def tangent_wedge_cp(delta_rad, mach, gamma=1.4):
    """Tangent-wedge pressure coefficient: the oblique-shock pressure at deflection ``delta``.

    ``p / p_inf = 1 + 2 gamma / (gamma + 1) (M^2 sin^2 beta - 1)`` (NACA Report 1135,
    eq. 128) with the weak shock angle ``beta(M, delta)`` (:func:`oblique_shock_angle_weak`);
    ``Cp = (p / p_inf - 1) / (gamma M^2 / 2)``.

    Parameters
    ----------
    delta_rad : array_like
        Local inclination, radians, in [0, :func:`max_wedge_angle`].
    mach, gamma : float
        Free-stream Mach number (> 1) and ratio of specific heats (> 1).
    """
    mach, gamma = _flow(mach, gamma)
    beta = oblique_shock_angle_weak(mach, delta_rad, gamma)
    jump = 2.0 * gamma / (gamma + 1.0) * (mach * mach * np.sin(beta) ** 2 - 1.0)
    return jump / _dynamic_over_static(mach, gamma)


# ---------------------------------------------------------------------------------------
# Tangent cone: Taylor-Maccoll surface pressure
# ---------------------------------------------------------------------------------------

def _cone_state(mach, beta, gamma):
    """Cone half angle and surface Cp behind a conical shock of angle ``beta``."""
    theta_c, v_c = gd._cone_angle_for_shock(mach, beta, gamma)
    m_c = np.sqrt(2.0 / (gamma - 1.0) * v_c * v_c / (1.0 - v_c * v_c))
    # Total-pressure loss across the shock (normal component M sin beta), then isentropic
    # compression along the ray to the surface (as gasdynamics.cone_flow).
    p_c = (float(gd.stagnation_pressure_ratio(mach, gamma))
           * float(gd.normal_shock_total_pressure_ratio(mach * np.sin(beta), gamma))
           / float(gd.stagnation_pressure_ratio(m_c, gamma)))
    return theta_c, (p_c - 1.0) / _dynamic_over_static(mach, gamma)


@functools.cache
def _cone_table(mach, gamma):
    """Dense (theta_c, Cp) table of the weak conical-shock branch, from 0 to detachment.

    The Taylor-Maccoll equation is integrated inward from ``n`` shock angles between the
    Mach angle and the shock angle of the largest cone (found by a bounded maximisation of
    theta_c(beta)); theta_c and Cp are cubic splines in a parameter ``u`` (beta - mu ~ u^4,
    so that theta_c ~ u^2 and Cp ~ u^4 are smooth near the Mach cone) and resampled densely, so that
    the inverse theta_c -> Cp is a linear interpolation with an error far below 1e-7.
    """
    from scipy.interpolate import CubicSpline
    from scipy.optimize import minimize_scalar

    mu = float(np.arcsin(1.0 / mach))
    beta_wedge, _ = gd._max_deflection_scalar(mach, gamma)
    res = minimize_scalar(lambda b: -gd._cone_angle_for_shock(mach, b, gamma)[0],
                          bounds=(beta_wedge, 0.5 * np.pi - 1e-6), method="bounded",
                          options={"xatol": 1e-10})
    beta_top = float(res.x)
    u = np.linspace(0.0, 1.0, 321)[1:]
    beta = mu + (beta_top - mu) * u**4
    states = np.array([_cone_state(mach, b, gamma) for b in beta])
    u = np.concatenate([[0.0], u])
    theta = np.concatenate([[0.0], states[:, 0]])
    cp = np.concatenate([[0.0], states[:, 1]])
    fine = np.linspace(0.0, 1.0, 40001)
    theta_fine = CubicSpline(u, theta)(fine)
    cp_fine = CubicSpline(u, cp)(fine)
    # theta_c(u) peaks at u = 1 (detachment); keep the rising part only.
    keep = np.concatenate([[True], np.diff(theta_fine) > 0.0])
    keep &= np.maximum.accumulate(theta_fine) == theta_fine
    return theta_fine[keep], cp_fine[keep], float(-res.fun)


def max_cone_angle(mach, gamma=1.4):
    """Largest cone half angle (radians) with an attached conical shock at ``mach``.

    From the Taylor-Maccoll solutions (the maximum of theta_c over the shock angle). Notebook
    07c saves it for the note's air test (``flow.max_cone_angle_deg``).
    """
    mach, gamma = _flow(mach, gamma)
    return _checked_cone_table(mach, gamma)[2]


def tangent_cone_cp(delta_rad, mach, gamma=1.4):
    """Tangent-cone pressure coefficient: the sharp-cone surface Cp at half angle ``delta``.

    The Taylor-Maccoll surface pressure of a sharp cone at zero incidence (Taylor and Maccoll,
    Proc. R. Soc. A 139, 1933; NACA Report 1135, charts 5-7), interpolated in a dense table of
    the weak branch built once per ``(mach, gamma)`` (about 1 s). Agrees with
    :func:`trailblazer.flow.gasdynamics.cone_flow` to better than 1e-7 in Cp (tests).

    Parameters
    ----------
    delta_rad : array_like
        Local inclination, radians, in [0, :func:`max_cone_angle`].
    mach, gamma : float
        Free-stream Mach number (> 1) and ratio of specific heats (> 1).
    """
    mach, gamma = _flow(mach, gamma)
    theta, cp, top = _checked_cone_table(mach, gamma)
    delta = np.asarray(check_range("delta_rad", delta_rad, 0.0, top), dtype=float)
    out = np.interp(delta, theta, cp)
    return float(out) if out.ndim == 0 else out


# ---------------------------------------------------------------------------------------
# Prandtl-Meyer expansion from the free stream, with the vacuum limit
# ---------------------------------------------------------------------------------------

@functools.cache
def _pm_table(gamma):
    """log(M - 1) against nu(M) on a dense grid, the start of the Newton inversion."""
    s = np.linspace(-20.0, 14.0, 6001)
    return np.asarray(gd.prandtl_meyer_angle(1.0 + np.exp(s), gamma)), s


def prandtl_meyer_mach(nu_rad, gamma=1.4):
    """Vectorised inverse of the Prandtl-Meyer function: the Mach number with ``nu(M) = nu``.

    A table of ``nu(M)`` gives the start; three Newton steps with
    ``dnu/dM = sqrt(M^2 - 1) / (M (1 + (gamma - 1) M^2 / 2))`` (from NACA Report 1135,
    eq. 171) reach machine precision. Agrees with
    :func:`trailblazer.flow.gasdynamics.inverse_prandtl_meyer` (tests).

    Parameters
    ----------
    nu_rad : array_like
        Prandtl-Meyer angle, radians, in [0, nu(M = 1e6)] (below ``nu_max``).
    gamma : float
        Ratio of specific heats, > 1.
    """
    gamma = float(check_greater("gamma", gamma, 1.0))
    nu_tab, s_tab = _pm_table(gamma)
    nu = np.asarray(check_range("nu_rad", nu_rad, 0.0, float(nu_tab[-1])), dtype=float)
    mach = 1.0 + np.exp(np.interp(nu, nu_tab, s_tab))
    for _ in range(3):
        m2 = mach * mach
        slope = np.sqrt(np.maximum(m2 - 1.0, 1e-300)) / (mach * (1.0 + 0.5 * (gamma - 1.0) * m2))
        step = (np.asarray(gd.prandtl_meyer_angle(mach, gamma)) - nu) / slope
        mach = np.maximum(mach - step, 1.0)
    mach = np.where(nu > 0.0, mach, 1.0)
    return float(mach) if mach.ndim == 0 else mach


def max_expansion_turn(mach, gamma=1.4):
    """Largest turn (radians) of an expansion from ``mach``: ``nu_max(gamma) - nu(M)``.

    A larger turn would need a pressure below zero: the flow expands to vacuum. Notebook 07c
    saves it for the note's air test (``flow.max_expansion_turn_deg``).
    """
    mach, gamma = _flow(mach, gamma)
    return float(gd.max_prandtl_meyer_angle(gamma) - gd.prandtl_meyer_angle(mach, gamma))


def _prandtl_meyer_cp_exact(turn, mach, gamma):
    """Cp after the expansion by ``turn`` (array, rad), by inverting nu(M) (see below)."""
    limit = max_expansion_turn(mach, gamma)
    nu_tab, _ = _pm_table(gamma)
    nu = np.minimum(float(gd.prandtl_meyer_angle(mach, gamma)) + turn, float(nu_tab[-1]))
    m2 = prandtl_meyer_mach(nu, gamma)
    ratio = ((1.0 + 0.5 * (gamma - 1.0) * mach * mach)
             / (1.0 + 0.5 * (gamma - 1.0) * m2 * m2)) ** (gamma / (gamma - 1.0))
    ratio = np.where(turn < limit, ratio, 0.0)
    return (ratio - 1.0) / _dynamic_over_static(mach, gamma)


@functools.cache
def _pm_cp_table(mach, gamma):
    """Cp against the turn on 20 001 points from 0 to the vacuum turn (smooth: the pressure
    falls to zero like (turn_max - turn)^(2 gamma / (gamma - 1)))."""
    turn = np.linspace(0.0, max_expansion_turn(mach, gamma), 20001)
    return turn, _prandtl_meyer_cp_exact(turn, mach, gamma)


def prandtl_meyer_cp(turn_rad, mach, gamma=1.4):
    """Pressure coefficient after a Prandtl-Meyer expansion of the free stream by ``turn``.

    ``nu(M2) = nu(M) + turn`` (NACA Report 1135, eq. 171), isentropic:
    ``p2 / p_inf = [(1 + (g-1) M^2 / 2) / (1 + (g-1) M2^2 / 2)]^(g / (g-1))`` (eq. 44);
    ``Cp = (p2 / p_inf - 1) / (g M^2 / 2)``. Where ``turn >= nu_max - nu(M)``
    (:func:`max_expansion_turn`) the flow has expanded to vacuum and
    ``Cp = -2 / (gamma M^2)`` (:func:`vacuum_cp`). Continuous, zero at zero turn.

    Evaluated by linear interpolation in a dense table of the exact relation built once per
    ``(mach, gamma)`` (error below 1e-9 in Cp; tests), so that surface integrals with
    millions of points stay fast.

    Parameters
    ----------
    turn_rad : array_like
        Expansion turn, radians, in [0, pi]; on a surface turned away from the flow by
        ``delta < 0`` the turn is ``-delta``.
    mach, gamma : float
        Free-stream Mach number (> 1) and ratio of specific heats (> 1).
    """
    mach, gamma = _flow(mach, gamma)
    turn = np.asarray(check_range("turn_rad", turn_rad, 0.0, np.pi), dtype=float)
    table_turn, table_cp = _pm_cp_table(mach, gamma)
    out = np.where(turn < table_turn[-1], np.interp(turn, table_turn, table_cp),
                   vacuum_cp(mach, gamma))
    return float(out) if out.ndim == 0 else out
