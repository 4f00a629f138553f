"""Test-section conditions of the two Langley tunnels from stagnation conditions (p. 4).

The note gives, for each tunnel, the Mach number, stagnation pressure and temperature and a
Reynolds number per foot (p. 4). This module recomputes the free stream from the first three
with perfect-gas isentropic relations (:mod:`trailblazer.flow.gasdynamics`) and a viscosity law
(:mod:`trailblazer.flow.transport`), so the note's Reynolds numbers can be checked and their
sensitivity to the Mach accuracy (+/- 0.05 air, +/- 0.2 helium, p. 4) and to the viscosity
law shown.

SI inside; helpers convert the note's units (atm, deg F, per ft) at the edges.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from trailblazer.flow.gasdynamics import stagnation_pressure_ratio, stagnation_temperature_ratio
from trailblazer.flow.transport import viscosity
from trailblazer.units import ATM, FT, MOLAR_GAS_CONSTANT
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "Gas",
    "AIR",
    "HELIUM",
    "TunnelCondition",
    "FreeStream",
    "fahrenheit_to_kelvin",
    "kelvin_to_fahrenheit",
    "atm_to_pa",
    "free_stream",
    "reynolds_per_ft",
    "stagnation_temperature_for_reynolds",
    "nitrogen_saturation_temperature_K",
]


@dataclass(frozen=True)
class Gas:
    """A calorically perfect test gas.

    Attributes
    ----------
    name : str
        ``"air"`` or ``"helium"`` (selects the viscosity laws of :mod:`trailblazer.flow.transport`).
    gamma : float
        Ratio of specific heats.
    gas_constant_J_kg_K : float
        Specific gas constant, J/(kg K).
    """

    name: str
    gamma: float
    gas_constant_J_kg_K: float


AIR = Gas("air", 1.4, 287.05)
"""Air: gamma = 1.4, R = 287.05 J/(kg K) (M = 28.965 kg/kmol)."""
HELIUM = Gas("helium", 5.0 / 3.0, 1000.0 * MOLAR_GAS_CONSTANT / 4.002602)
"""Helium: gamma = 5/3, R = R*/4.002602 = 2077.3 J/(kg K) (R* exact, SI 2019)."""


@dataclass(frozen=True)
class TunnelCondition:
    """Stagnation conditions of a tunnel run.

    Attributes
    ----------
    gas : Gas
    mach : float
        Test-section Mach number, > 1.
    stagnation_pressure_Pa : float
    stagnation_temperature_K : float
    """

    gas: Gas
    mach: float
    stagnation_pressure_Pa: float
    stagnation_temperature_K: float

    def __post_init__(self):
        if not isinstance(self.gas, Gas):
            raise ValueError(f"gas must be a trailblazer.flow.tunnel.Gas instance (e.g. AIR or "
                             f"HELIUM), got {self.gas!r}")
        check_greater("mach", self.mach, 1.0)
        check_greater("stagnation_pressure_Pa", self.stagnation_pressure_Pa, 0.0)
        check_greater("stagnation_temperature_K", self.stagnation_temperature_K, 0.0)

    @classmethod
    def from_note_units(cls, gas, mach, stagnation_pressure_atm, stagnation_temperature_F):
        """Build from the note's units: atmospheres and degrees Fahrenheit (p. 4).

        ``gas`` must be a :class:`Gas` instance (e.g. :data:`AIR` or :data:`HELIUM`).
        """
        return cls(gas, float(mach), atm_to_pa(stagnation_pressure_atm),
                   fahrenheit_to_kelvin(stagnation_temperature_F))

    def with_mach(self, mach):
        """Same stagnation conditions at another Mach number."""
        return replace(self, mach=float(mach))


@dataclass(frozen=True)
class FreeStream:
    """Test-section free stream.

    Attributes
    ----------
    static_temperature_K, static_pressure_Pa, density_kg_m3, velocity_m_s : float
    speed_of_sound_m_s, dynamic_pressure_Pa, viscosity_Pa_s : float
    reynolds_per_m : float
        rho V / mu, 1/m.
    """

    static_temperature_K: float
    static_pressure_Pa: float
    density_kg_m3: float
    velocity_m_s: float
    speed_of_sound_m_s: float
    dynamic_pressure_Pa: float
    viscosity_Pa_s: float
    reynolds_per_m: float

    @property
    def reynolds_per_ft(self) -> float:
        """Reynolds number per foot, 1/ft."""
        return self.reynolds_per_m * FT


def fahrenheit_to_kelvin(temperature_F):
    """(T_F + 459.67) / 1.8, K; T_F must be above absolute zero."""
    t = check_range("temperature_F", temperature_F, -459.67 + 1e-9, 1e5, unit="F")
    return (np.asarray(t) + 459.67) / 1.8 if np.ndim(t) else (t + 459.67) / 1.8


def kelvin_to_fahrenheit(temperature_K):
    """1.8 T_K - 459.67, deg F."""
    t = check_greater("temperature_K", temperature_K, 0.0)
    return 1.8 * np.asarray(t) - 459.67 if np.ndim(t) else 1.8 * t - 459.67


def atm_to_pa(pressure_atm):
    """Standard atmospheres to pascals (1 atm = 101 325 Pa)."""
    return check_greater("pressure_atm", pressure_atm, 0.0) * ATM


def free_stream(condition: TunnelCondition, viscosity_law=None) -> FreeStream:
    """Free stream of an isentropic expansion from stagnation conditions.

    T = T0 / (1 + (g-1) M^2 / 2), p = p0 / (p0/p)(M) (NACA Report 1135, eqs. 43-44),
    rho = p / (R T), V = M (g R T)^0.5, q = rho V^2 / 2, Re/m = rho V / mu(T).

    Parameters
    ----------
    condition : TunnelCondition
    viscosity_law : str, optional
        A law of :data:`trailblazer.flow.transport.AIR_LAWS` or ``HELIUM_LAWS``; default the
        gas's default (Sutherland for air, Bird's VHS for helium).

    Returns
    -------
    FreeStream
    """
    gas = condition.gas
    m = condition.mach
    t = condition.stagnation_temperature_K / float(stagnation_temperature_ratio(m, gas.gamma))
    p = condition.stagnation_pressure_Pa / float(stagnation_pressure_ratio(m, gas.gamma))
    rho = p / (gas.gas_constant_J_kg_K * t)
    a = float(np.sqrt(gas.gamma * gas.gas_constant_J_kg_K * t))
    v = m * a
    mu = float(viscosity(gas.name, t, viscosity_law))
    return FreeStream(t, p, rho, v, a, 0.5 * rho * v * v, mu, rho * v / mu)


def reynolds_per_ft(condition: TunnelCondition, viscosity_law=None, *, mach=None,
                    stagnation_temperature_K=None):
    """Reynolds number per foot, optionally overriding Mach or T0 (arrays allowed).

    Parameters
    ----------
    condition : TunnelCondition
    viscosity_law : str, optional
        See :func:`free_stream`.
    mach, stagnation_temperature_K : float or array_like, optional
        Values replacing those of ``condition``; broadcast against each other.

    Returns
    -------
    float or numpy.ndarray
        Re per ft.
    """
    machs = np.asarray(condition.mach if mach is None else check_finite("mach", mach), dtype=float)
    temps = np.asarray(condition.stagnation_temperature_K if stagnation_temperature_K is None
                       else check_finite("stagnation_temperature_K", stagnation_temperature_K),
                       dtype=float)
    machs, temps = np.broadcast_arrays(machs, temps)
    out = np.empty(machs.shape)
    for idx in np.ndindex(machs.shape):
        case = replace(condition, mach=float(machs[idx]),
                       stagnation_temperature_K=float(temps[idx]))
        out[idx] = free_stream(case, viscosity_law).reynolds_per_ft
    return float(out) if out.ndim == 0 else out


def stagnation_temperature_for_reynolds(condition: TunnelCondition, target_reynolds_per_ft,
                                        viscosity_law=None, bounds_K=(150.0, 1500.0)):
    """Stagnation temperature (K) at which Re/ft equals ``target_reynolds_per_ft``.

    Re/ft falls monotonically with T0 at fixed p0 and M, so Brent's method on ``bounds_K``
    finds the unique root.

    Raises
    ------
    ValueError
        If the target is not reached within ``bounds_K``.
    """
    from scipy.optimize import brentq

    target = check_greater("target_reynolds_per_ft", target_reynolds_per_ft, 0.0)

    def f(t0):
        return reynolds_per_ft(condition, viscosity_law, stagnation_temperature_K=t0) - target

    lo, hi = bounds_K
    if f(lo) * f(hi) > 0:
        raise ValueError(f"target_reynolds_per_ft = {target} is not reached for stagnation "
                         f"temperatures in [{lo}, {hi}] K")
    return brentq(f, lo, hi, xtol=1e-10, rtol=1e-12)


#: Nitrogen triple point (NIST Chemistry WebBook, nitrogen phase-change data): K and Pa.
NITROGEN_TRIPLE_POINT_K = 63.15
NITROGEN_TRIPLE_POINT_PA = 12520.0
#: Enthalpies of vaporisation (5.57 kJ/mol near 77 K) and of sublimation (vaporisation plus
#: fusion, 0.72 kJ/mol), NIST Chemistry WebBook, J/mol.
NITROGEN_VAPORISATION_J_MOL = 5570.0
NITROGEN_SUBLIMATION_J_MOL = 5570.0 + 720.0
#: Largest pressure accepted by :func:`nitrogen_saturation_temperature_K`, Pa: just below the
#: critical pressure of nitrogen, 3.3958 MPa (NIST Chemistry WebBook).
NITROGEN_MAX_PRESSURE_PA = 3.39e6


def nitrogen_saturation_temperature_K(pressure_Pa):
    """Temperature below which nitrogen condenses at ``pressure_Pa`` (frost or dew point), K.

    Clausius-Clapeyron from the triple point with constant latent heats: sublimation below the
    triple-point pressure, vaporisation above it. Nitrogen is the first constituent of air to
    condense, so a tunnel free stream warmer than this is free of liquefaction (the note's
    reason for the 550 F stagnation temperature, p. 4). Exact at the triple point by
    construction; 1.3 K (1.7 %) high at 1 atm (the normal boiling point is 77.355 K, NIST),
    which is the accuracy to expect.

    Parameters
    ----------
    pressure_Pa : float or array_like
        Static pressure, Pa, in (0, 3.39e6]. The upper bound sits just below the critical
        pressure of nitrogen, 3.3958 MPa (NIST Chemistry WebBook): above it there is no
        liquid-vapour boundary, and the formula, which keeps falling in 1/T, would reach
        negative temperatures near 1e9 Pa.
    """
    p = np.asarray(check_greater("pressure_Pa", pressure_Pa, 0.0), dtype=float)
    p = np.asarray(check_range("pressure_Pa", p, 0.0, NITROGEN_MAX_PRESSURE_PA, unit="Pa"),
                   dtype=float)
    latent = np.where(p < NITROGEN_TRIPLE_POINT_PA, NITROGEN_SUBLIMATION_J_MOL,
                      NITROGEN_VAPORISATION_J_MOL)
    inverse = (1.0 / NITROGEN_TRIPLE_POINT_K
               - MOLAR_GAS_CONSTANT / latent * np.log(p / NITROGEN_TRIPLE_POINT_PA))
    out = 1.0 / inverse
    return float(out) if out.ndim == 0 else out
