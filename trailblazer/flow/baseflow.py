"""Flow turn at the base shoulder of a blunted cone: two estimates of the shoulder gas.

The note quotes a frozen-flow turn angle of 9.0 deg (13.5 deg in equilibrium) at the base of
the full-scale model 1 body alone, alpha = 0, 100 000 ft, M = 16.0, read from the plots of its
ref. 7 (Kennedy, Fields and Seidman, GASL TR 256, 1961), which we do not have (p. 5). This
module estimates the same angle in two steps:

1. the state of the gas that arrives at the shoulder (:class:`ShoulderState`), either

   - **sharp-cone edge gas** (:func:`sharp_cone_shoulder_state`): the Taylor-Maccoll surface
     state of a sharp cone, i.e. gas that crossed the weak conical shock; nose bluntness
     ignored; or
   - **normal-shock gas** (:func:`normal_shock_shoulder_state`): gas that crossed the nearly
     normal part of the bow shock ahead of the blunt nose (the entropy layer), expanded
     isentropically from the stagnation state behind a normal shock to the local surface
     pressure;

2. a Prandtl-Meyer expansion around the shoulder from the local pressure to the base
   pressure (:func:`shoulder_turn_angle`); the turn is measured from the cone generator, as
   the physical boundary angle of
   :meth:`trailblazer.geometry.shapes.Configuration.physical_boundary_angle_deg`.

The base pressure is an input; :func:`base_pressure_ratio_local_rule` and
:func:`base_pressure_ratio_high_mach` give the two readings of the
rule Cp,base = -1/M^2 used by the notebook, and :func:`base_pressure_ratio_for_turn` inverts
the expansion (which base pressure gives a stated turn).

Frozen perfect gas throughout (one gamma). Units: pressures and temperatures as ratios to
the free stream, angles in radians (``_rad``).

References
----------
- Ames Research Staff, NACA Report 1135 (1953): isentropic relations (eq. 44), normal shock
  and Rayleigh pitot formula (eqs. 93-100), Prandtl-Meyer function (eq. 171).
- Lees, L., "Laminar heat transfer over blunt-nosed bodies at hypersonic flight speeds",
  Jet Propulsion 26 (1956) 259-269: surface flow of a blunt body taken as an isentropic
  expansion from the normal-shock stagnation point to a modified Newtonian pressure.
- Anderson, J. D., *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., AIAA (2006):
  the entropy layer of blunt bodies and the modified Newtonian law Cp = Cp,max sin^2.
- Hayes, W. D. and Probstein, R. F., *Hypersonic Flow Theory* (1959): entropy layer on
  blunted slender bodies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trailblazer.flow import gasdynamics as gd
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "SURFACE_PRESSURE_MODELS",
    "ShoulderState",
    "isentropic_mach_from_pressure_ratio",
    "newtonian_cone_pressure_ratio",
    "sharp_cone_shoulder_state",
    "normal_shock_shoulder_state",
    "shoulder_turn_angle",
    "max_shoulder_turn_angle",
    "base_pressure_ratio_for_turn",
    "base_pressure_ratio_local_rule",
    "base_pressure_ratio_high_mach",
]

SURFACE_PRESSURE_MODELS = ("newtonian", "taylor_maccoll")


@dataclass(frozen=True)
class ShoulderState:
    """Inviscid gas state just ahead of the base shoulder, as ratios to the free stream.

    Attributes
    ----------
    method : str
        How the state was found (free text, e.g. ``"sharp_cone_edge"``).
    mach : float
        Local Mach number M_e, >= 0.
    pressure_ratio : float
        Local static pressure p_e / p_inf, > 0.
    total_pressure_ratio : float
        Local stagnation pressure p0_e / p_inf, >= ``pressure_ratio``.
    temperature_ratio : float
        Local static temperature T_e / T_inf, > 0.
    gamma : float
        Ratio of specific heats (frozen), > 1.
    free_stream_mach : float or None
        Free-stream Mach number the state was computed for (None if given by hand).
    """

    method: str
    mach: float
    pressure_ratio: float
    total_pressure_ratio: float
    temperature_ratio: float
    gamma: float = 1.4
    free_stream_mach: float | None = None

    def __post_init__(self):
        check_greater("gamma", self.gamma, 1.0)
        check_range("mach", self.mach, 0.0, np.inf)
        check_greater("pressure_ratio", self.pressure_ratio, 0.0)
        check_greater("temperature_ratio", self.temperature_ratio, 0.0)
        check_range("total_pressure_ratio", self.total_pressure_ratio,
                    self.pressure_ratio * (1.0 - 1e-12), np.inf)

    @classmethod
    def from_mach(cls, mach, pressure_ratio=1.0, gamma=1.4, method="given"):
        """A state of Mach number ``mach`` at ``pressure_ratio`` (total pressure isentropic).

        ``temperature_ratio`` is set to 1 (it does not enter the turn angle).
        """
        mach = float(check_range("mach", mach, 0.0, np.inf))
        p = float(check_greater("pressure_ratio", pressure_ratio, 0.0))
        p0 = p * float(gd.stagnation_pressure_ratio(mach, gamma))
        return cls(method, mach, p, p0, 1.0, float(gamma), None)


def isentropic_mach_from_pressure_ratio(total_over_static, gamma=1.4):
    """Mach number of an isentropic flow with p0 / p = ``total_over_static``.

    M = sqrt(2 / (gamma - 1) [(p0 / p)^((gamma - 1) / gamma) - 1]), the inverse of NACA
    Report 1135 (1953), eq. 44.

    Parameters
    ----------
    total_over_static : float or array_like
        p0 / p, >= 1.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    float or numpy.ndarray
        Mach number, >= 0.
    """
    gamma = float(check_greater("gamma", gamma, 1.0))
    ratio = check_range("total_over_static", total_over_static, 1.0, np.inf)
    t_ratio = np.asarray(ratio, dtype=float) ** ((gamma - 1.0) / gamma)
    out = np.sqrt(np.maximum(2.0 / (gamma - 1.0) * (t_ratio - 1.0), 0.0))
    return float(out) if out.ndim == 0 else out


def newtonian_cone_pressure_ratio(mach, cone_half_angle_rad, gamma=1.4):
    """Cone-surface pressure p_c / p_inf from modified Newtonian theory at zero incidence.

    p_c / p_inf = 1 + Cp,max sin^2(theta_c) gamma M^2 / 2, with Cp,max from the Rayleigh
    pitot formula (:func:`trailblazer.flow.gasdynamics.cp_max`; Lees 1955). At theta_c = 90 deg it
    equals the pitot pressure p02 / p_inf.

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1.
    cone_half_angle_rad : float or array_like
        Cone half angle theta_c, radians, in (0, pi/2].
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    float or numpy.ndarray
        p_c / p_inf.
    """
    theta = check_range("cone_half_angle_rad", cone_half_angle_rad, 1e-12, 0.5 * np.pi)
    cp = gd.cp_max(mach, gamma) * np.sin(theta) ** 2
    return 1.0 + cp * 0.5 * gamma * np.square(mach)


def sharp_cone_shoulder_state(mach, cone_half_angle_rad, gamma=1.4):
    """Shoulder state of a *sharp* cone: Taylor-Maccoll surface conditions (conical shock gas).

    The nose bluntness and its entropy layer are ignored; the state is the asymptote far
    downstream on a blunted cone, once the entropy layer has been swallowed by the boundary
    layer. Uses :func:`trailblazer.flow.gasdynamics.cone_flow`.

    Parameters
    ----------
    mach : float
        Free-stream Mach number, > 1.
    cone_half_angle_rad : float
        Cone half angle, radians (below the detachment angle).
    gamma : float
        Ratio of specific heats (frozen), > 1.

    Returns
    -------
    ShoulderState
        ``method = "sharp_cone_edge"``; the total pressure is p0_inf times the total-pressure
        ratio of the conical shock (normal component M sin beta, NACA 1135 eq. 99).
    """
    cone = gd.cone_flow(mach, cone_half_angle_rad, gamma)
    p0 = (float(gd.stagnation_pressure_ratio(mach, gamma))
          * float(gd.normal_shock_total_pressure_ratio(mach * np.sin(cone.shock_angle_rad), gamma)))
    return ShoulderState("sharp_cone_edge", cone.surface_mach, cone.surface_pressure_ratio, p0,
                         cone.surface_temperature_ratio, float(gamma), float(mach))


def normal_shock_shoulder_state(mach, cone_half_angle_rad, gamma=1.4, surface_pressure="newtonian"):
    """Shoulder state of the gas that crossed the normal part of the bow shock (entropy layer).

    On a strongly blunted cone the gas next to the surface has crossed the nearly normal bow
    shock ahead of the nose; its entropy, hence its stagnation pressure p02, is that behind a
    normal shock (Rayleigh pitot formula, NACA 1135 eq. 100). It expands isentropically from
    p02 to the local surface pressure p_c, which fixes its Mach number; its stagnation
    temperature is the free-stream one (adiabatic flow). This is the surface-flow model of
    Lees (1956) for blunt bodies; Anderson (2006) and Hayes and Probstein (1959) describe the
    entropy layer it represents.

    Parameters
    ----------
    mach : float
        Free-stream Mach number, > 1.
    cone_half_angle_rad : float
        Cone half angle theta_c, radians, in (0, pi/2].
    gamma : float
        Ratio of specific heats (frozen), > 1.
    surface_pressure : {"newtonian", "taylor_maccoll"}
        Local surface pressure: modified Newtonian on the cone,
        Cp = Cp,max sin^2 theta_c (:func:`newtonian_cone_pressure_ratio`), or the sharp-cone
        Taylor-Maccoll value (the blunt-cone asymptote far downstream).

    Returns
    -------
    ShoulderState
        ``method = "normal_shock_gas_<surface_pressure>"``.
    """
    if surface_pressure not in SURFACE_PRESSURE_MODELS:
        raise ValueError(f"surface_pressure must be one of {SURFACE_PRESSURE_MODELS}, "
                         f"got {surface_pressure!r}")
    mach = float(check_greater("mach", mach, 1.0))
    gamma = float(check_greater("gamma", gamma, 1.0))
    if surface_pressure == "newtonian":
        p_c = float(newtonian_cone_pressure_ratio(mach, cone_half_angle_rad, gamma))
    else:
        p_c = gd.cone_flow(mach, cone_half_angle_rad, gamma).surface_pressure_ratio
    p02 = float(gd.pitot_pressure_ratio(mach, gamma))
    if p_c > p02 * (1.0 + 1e-12):
        raise ValueError(f"surface pressure ratio {p_c:.6g} must be <= the pitot pressure "
                         f"ratio {p02:.6g}")
    p_c = min(p_c, p02)
    m_e = isentropic_mach_from_pressure_ratio(p02 / p_c, gamma)
    t_e = float(gd.stagnation_temperature_ratio(mach, gamma)
                / gd.stagnation_temperature_ratio(m_e, gamma))
    return ShoulderState(f"normal_shock_gas_{surface_pressure}", m_e, p_c, p02, t_e, gamma, mach)


def _require_supersonic(state):
    if state.mach < 1.0:
        raise ValueError(f"shoulder Mach number must be >= 1 for a Prandtl-Meyer expansion, "
                         f"got {state.mach}")


def shoulder_turn_angle(state, base_pressure_ratio):
    """Prandtl-Meyer turn (radians) of the shoulder flow expanding to the base pressure.

    The flow at M_e, p_e expands isentropically (p0_e fixed) to p_b:
    M_b from p0_e / p_b (:func:`isentropic_mach_from_pressure_ratio`), turn = nu(M_b) - nu(M_e)
    (NACA 1135 eq. 171). Measured from the direction of the flow ahead of the shoulder
    (the cone generator).

    Parameters
    ----------
    state : ShoulderState
        Gas ahead of the shoulder, supersonic (M_e >= 1).
    base_pressure_ratio : float or array_like
        Base pressure p_b / p_inf, in (0, p_e / p_inf].

    Returns
    -------
    float or numpy.ndarray
        Turn angle, radians; 0 at p_b = p_e, tending to nu_max - nu(M_e) as p_b -> 0.
    """
    _require_supersonic(state)
    pb = np.asarray(check_greater("base_pressure_ratio", base_pressure_ratio, 0.0), dtype=float)
    check_range("base_pressure_ratio", pb, 0.0, state.pressure_ratio * (1.0 + 1e-12))
    ratio = np.maximum(state.total_pressure_ratio / pb,
                       float(gd.stagnation_pressure_ratio(state.mach, state.gamma)))
    m_b = isentropic_mach_from_pressure_ratio(ratio, state.gamma)
    out = (np.asarray(gd.prandtl_meyer_angle(np.maximum(m_b, state.mach), state.gamma))
           - float(gd.prandtl_meyer_angle(state.mach, state.gamma)))
    return float(out) if np.ndim(out) == 0 else out


def max_shoulder_turn_angle(state):
    """Largest turn (radians), expansion to vacuum: nu_max(gamma) - nu(M_e)."""
    _require_supersonic(state)
    return float(gd.max_prandtl_meyer_angle(state.gamma)
                 - gd.prandtl_meyer_angle(state.mach, state.gamma))


def base_pressure_ratio_for_turn(state, turn_angle_rad):
    """Base pressure p_b / p_inf at which the shoulder flow turns by ``turn_angle_rad``.

    Inverse of :func:`shoulder_turn_angle`: M_b = nu^-1(nu(M_e) + turn)
    (:func:`trailblazer.flow.gasdynamics.inverse_prandtl_meyer`), p_b = p0_e / (p0 / p)(M_b).

    Parameters
    ----------
    state : ShoulderState
        Gas ahead of the shoulder, supersonic.
    turn_angle_rad : float or array_like
        Turn, radians, in [0, nu_max - nu(M_e)).

    Returns
    -------
    float or numpy.ndarray
        p_b / p_inf.
    """
    _require_supersonic(state)
    limit = max_shoulder_turn_angle(state)
    turn = np.asarray(check_finite("turn_angle_rad", turn_angle_rad), dtype=float)
    bad = (turn < 0.0) | (turn >= limit)
    if np.any(bad):
        value = turn[bad].ravel()[0] if turn.ndim else float(turn)
        raise ValueError(f"turn_angle_rad must be in [0, {limit:.6f}) for M_e = "
                         f"{state.mach:.4g}, got {value}")
    nu_e = float(gd.prandtl_meyer_angle(state.mach, state.gamma))
    m_b = gd.inverse_prandtl_meyer(nu_e + turn, state.gamma)
    out = state.total_pressure_ratio / np.asarray(gd.stagnation_pressure_ratio(m_b, state.gamma))
    return float(out) if np.ndim(out) == 0 else out


def base_pressure_ratio_local_rule(state):
    """Base pressure from Cp,base = -1 / M^2 written with the *local* shoulder state.

    With q_e = gamma p_e M_e^2 / 2 the rule gives p_b = (1 - gamma / 2) p_e, i.e. about 70 %
    vacuum relative to the flow that separates at the shoulder. The free-stream reading,
    p_b = (1 - gamma / 2) p_inf, is :func:`base_pressure_ratio_high_mach`
    (Hoerner, *Fluid-Dynamic Drag*, 1965, ch. 16). Which reading applies to a blunt body whose
    shoulder pressure is many times p_inf is an assumption, not a result.

    Returns
    -------
    float
        p_b / p_inf.
    """
    gamma = float(check_range("gamma", state.gamma, 1.0 + 1e-12, 2.0 - 1e-12))
    return (1.0 - 0.5 * gamma) * state.pressure_ratio


def base_pressure_ratio_high_mach(mach, gamma=1.4):
    """Base over free-stream pressure from the rule Cp,base = -1 / M^2, p_b / p_inf = 1 - gamma / 2.

    The rule (base pressure about 70 % of vacuum in air at high supersonic speeds) is the
    empirical limit discussed by Hoerner, *Fluid-Dynamic Drag* (1965), ch. 16 (base drag).
    It is an order-of-magnitude estimate, not a base-flow solution.

    Parameters
    ----------
    mach : float or array_like
        Free-stream Mach number, > 1 (only checked; the ratio does not depend on it).
    gamma : float
        Ratio of specific heats, 1 < gamma < 2.
    """
    check_greater("mach", mach, 1.0)
    gamma = check_range("gamma", gamma, 1.0 + 1e-12, 2.0 - 1e-12)
    return 1.0 - 0.5 * gamma
