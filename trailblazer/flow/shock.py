"""Blunt-body bow-shock correlations: standoff, vertex curvature and shape (Billig 1967).

Billig's correlations fit measured shock shapes ahead of spheres and sphere-cones in air
(gamma = 1.4) over Mach numbers from about 2 to 20:

- standoff of the shock vertex ahead of the nose, Delta / R = 0.143 exp(3.24 / M^2),
- radius of curvature of the shock at its vertex, Rc / R = 1.143 exp(0.54 / (M - 1)^1.2),
- shock shape: a hyperbola with that vertex curvature, asymptotic to a straight shock at
  the angle beta (the Mach angle for a sphere, the conical shock angle for a sphere-cone).

Source: F. S. Billig, "Shock-wave shapes around spherical- and cylindrical-nosed bodies",
J. Spacecraft Rockets 4(6), 822-823 (1967); reproduced as eqs. (5.36)-(5.38) of
J. D. Anderson, *Hypersonic and High-Temperature Gas Dynamics* (2nd ed., AIAA 2006,
section 5.4). Lengths here are ratios to the nose radius R (or in the unit of R).

The Newtonian sonic point (:func:`sonic_inclination_deg`) marks where the subsonic
region behind the bow shock ends along the surface; :mod:`trailblazer.aero.bowshock` uses it
to find the effective blunt body of a body at angle of attack.
"""

from __future__ import annotations

import numpy as np

from trailblazer.flow.gasdynamics import pitot_pressure_ratio
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "billig_standoff_ratio",
    "billig_vertex_radius_ratio",
    "billig_shock_offset",
    "mach_angle_deg",
    "sonic_inclination_deg",
]


def billig_standoff_ratio(mach):
    """Shock standoff ahead of a sphere over the sphere radius, Delta / R (Billig 1967).

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1 (the fit covers about 2 to 20 in air).

    Returns
    -------
    float or numpy.ndarray
        Delta / R = 0.143 exp(3.24 / M^2); tends to 0.143 as M -> infinity.

    Notes
    -----
    Billig, J. Spacecraft Rockets 4(6), 1967; Anderson (2006) eq. 5.36.
    """
    m = check_greater("mach", mach, 1.0)
    return 0.143 * np.exp(3.24 / (np.asarray(m) ** 2))


def billig_vertex_radius_ratio(mach):
    """Radius of curvature of the bow shock at its vertex over the sphere radius, Rc / R.

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1.

    Returns
    -------
    float or numpy.ndarray
        Rc / R = 1.143 exp(0.54 / (M - 1)^1.2) (Billig 1967; Anderson 2006 eq. 5.37).
    """
    m = check_greater("mach", mach, 1.0)
    return 1.143 * np.exp(0.54 / (np.asarray(m) - 1.0) ** 1.2)


def billig_shock_offset(lateral, vertex_radius, beta_deg):
    """Downstream distance of the bow shock behind its vertex at a lateral distance.

    The hyperbola of Billig (1967), Anderson (2006) eq. 5.38, written from the vertex:

        s = Rc cot^2(beta) [ sqrt(1 + y^2 tan^2(beta) / Rc^2) - 1 ],

    which has curvature radius Rc at y = 0 and the asymptotic slope dy/ds = tan(beta).
    The algebraically equal form s = (y^2 / Rc) / (1 + sqrt(1 + y^2 tan^2(beta) / Rc^2))
    is used (no cancellation for small y or beta near 90 deg).

    Parameters
    ----------
    lateral : float or array_like
        Distance y from the shock axis (the free-stream line through the vertex), any
        length unit, >= 0 in magnitude (the sign is ignored).
    vertex_radius : float
        Vertex radius of curvature Rc, same unit, > 0.
    beta_deg : float
        Asymptotic shock angle to the free stream, deg, in (0, 90).

    Returns
    -------
    float or numpy.ndarray
        s, same unit as ``lateral``; s >= 0 and s decreases as beta grows.
    """
    y = np.abs(np.asarray(check_finite("lateral", lateral), dtype=float))
    rc = check_greater("vertex_radius", vertex_radius, 0.0)
    beta = check_range("beta_deg", beta_deg, 1e-6, 90.0 - 1e-9, unit="deg")
    k = np.tan(np.radians(beta))
    s = (y * y / rc) / (1.0 + np.sqrt(1.0 + (y * k / rc) ** 2))
    return float(s) if s.ndim == 0 else s


def mach_angle_deg(mach):
    """Mach angle mu = asin(1 / M), deg (the limit of a weak shock far from the body)."""
    m = check_greater("mach", mach, 1.0)
    return np.degrees(np.arcsin(1.0 / np.asarray(m)))


def sonic_inclination_deg(mach, gamma=1.4):
    """Surface inclination to the free stream at the Newtonian sonic point, deg.

    Behind the bow shock the surface pressure of modified Newtonian flow is
    p = p_inf + (p02 - p_inf) sin^2(delta) (Lees 1955, the law of note p. 5). The flow
    along the surface, expanding isentropically from the stagnation pressure p02, is sonic
    where p / p02 = (2 / (gamma + 1))^(gamma / (gamma - 1)), so

        sin^2(delta*) = (p*/p02 - p_inf/p02) / (1 - p_inf/p02).

    Surfaces inclined more steeply than delta* carry subsonic flow; on a sphere the sonic
    point then lies 90 deg - delta* from the stagnation point (in air at hypersonic Mach
    numbers this is close to the 40-45 deg of exact blunt-body solutions).

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    float or numpy.ndarray
        delta*, deg; tends to asin(sqrt(p*/p0)) (46.6 deg for gamma = 1.4) as M -> inf.
    """
    m = check_greater("mach", mach, 1.0)
    g = check_greater("gamma", gamma, 1.0)
    sonic = (2.0 / (g + 1.0)) ** (g / (g - 1.0))
    ambient = 1.0 / pitot_pressure_ratio(m, g)
    s2 = (sonic - ambient) / (1.0 - ambient)
    return np.degrees(np.arcsin(np.sqrt(s2)))
