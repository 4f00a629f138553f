"""Dynamic viscosity laws of air and helium, mu(T) in Pa s with T in kelvin.

The tunnel conditions of the note (p. 4) need viscosity far outside room temperature: the
air tunnel's static temperature is about 55 K and the helium tunnel's about 2 K. No single
law is reliable there, so the package offers several, each with its source, and the
notebook shows how much the Reynolds number depends on the choice.

Air
    ``"sutherland"``: Sutherland's law with the constants of the U.S. Standard Atmosphere
    1962 and 1976 (beta = 1.458e-6 kg/(m s K^0.5), S = 110.4 K). Sutherland's law is
    known to be poor below about 100 K.
    ``"linear"``: mu = 0.702e-7 T, the low-temperature (T <= 200 K) branch of the power
    law given by Hirschel, *Basics of Aerothermodynamics* (Springer, 2005), ch. 4;
    the same law is coded in pygasflow (``viscosity_air_power_law``).
    ``"hirschel"``: that linear branch below 200 K joined to mu = 0.04644e-5 T^0.65 above.

Helium
    ``"bird_vhs"``: mu = 1.865e-5 (T / 273 K)^0.66, the variable-hard-sphere helium of
    Bird, *Molecular Gas Dynamics and the Direct Simulation of Gas Flows* (Oxford, 1994),
    table A1 (omega = 0.66, reference viscosity at 273 K).
    ``"power_0647"``: the same reference point with the exponent 0.647 often quoted for
    helium at low temperature; the original source of that exponent was not confirmed for
    this project, so treat it as a sensitivity case.

Both helium laws are extrapolations below about 10 K; the note's helium static
temperature (about 2 K) lies there.
"""

from __future__ import annotations

import numpy as np

from trailblazer.validate import check_greater

__all__ = [
    "SUTHERLAND_BETA",
    "SUTHERLAND_TEMPERATURE_K",
    "AIR_LAWS",
    "HELIUM_LAWS",
    "HELIUM_EXPONENTS",
    "sutherland_viscosity",
    "air_viscosity",
    "helium_viscosity",
    "viscosity",
]

SUTHERLAND_BETA = 1.458e-6
"""Sutherland coefficient beta of air, kg/(m s K^0.5) (U.S. Standard Atmosphere 1962/1976)."""
SUTHERLAND_TEMPERATURE_K = 110.4
"""Sutherland constant S of air, K (U.S. Standard Atmosphere 1962/1976)."""

#: The viscosity laws of air :func:`air_viscosity` accepts.
AIR_LAWS = ("sutherland", "linear", "hirschel")
HELIUM_LAWS = ("bird_vhs", "power_0647")
#: Temperature exponent omega of each helium law of :func:`helium_viscosity`, 1.
HELIUM_EXPONENTS = {"bird_vhs": 0.66, "power_0647": 0.647}

_HELIUM_REFERENCE_PA_S = 1.865e-5
_HELIUM_REFERENCE_K = 273.0


def _temperature(temperature_K):
    return check_greater("temperature_K", temperature_K, 0.0)


def sutherland_viscosity(temperature_K, beta=SUTHERLAND_BETA,
                         sutherland_K=SUTHERLAND_TEMPERATURE_K):
    """Sutherland's law, mu = beta T^(3/2) / (T + S), Pa s.

    Parameters
    ----------
    temperature_K : float or array_like
        Temperature, K, > 0.
    beta : float
        Coefficient, kg/(m s K^0.5); default for air from the U.S. Standard Atmosphere 1962
        and 1976 (1.458e-6).
    sutherland_K : float
        Sutherland constant, K; default for air 110.4 K.

    Returns
    -------
    float or numpy.ndarray
        Dynamic viscosity, Pa s.
    """
    t = _temperature(temperature_K)
    return beta * np.power(t, 1.5) / (t + sutherland_K)


def air_viscosity(temperature_K, law="sutherland"):
    """Dynamic viscosity of air, Pa s, by one of :data:`AIR_LAWS` (see the module notes).

    Parameters
    ----------
    temperature_K : float or array_like
        Static temperature, K, > 0.
    law : {"sutherland", "linear", "hirschel"}
        ``"linear"`` is mu = 0.702e-7 T (Hirschel 2005, valid for T <= 200 K; applied as is
        at any T when chosen); ``"hirschel"`` switches to 0.04644e-5 T^0.65 above 200 K.

    Returns
    -------
    float or numpy.ndarray
        Dynamic viscosity, Pa s.
    """
    t = _temperature(temperature_K)
    if law == "sutherland":
        return sutherland_viscosity(t)
    if law == "linear":
        return 0.702e-7 * t
    if law == "hirschel":
        t_arr = np.asarray(t, dtype=float)
        out = np.where(t_arr <= 200.0, 0.702e-7 * t_arr, 0.04644e-5 * np.power(t_arr, 0.65))
        return float(out) if out.ndim == 0 else out
    raise ValueError(f"law must be one of {AIR_LAWS}, got {law!r}")


def helium_viscosity(temperature_K, law="bird_vhs"):
    """Dynamic viscosity of helium, Pa s, mu = mu_ref (T / 273 K)^omega.

    Parameters
    ----------
    temperature_K : float or array_like
        Static temperature, K, > 0.
    law : {"bird_vhs", "power_0647"}
        omega = 0.66 (Bird 1994, table A1) or 0.647 (sensitivity case); mu_ref = 1.865e-5
        Pa s at 273 K in both (Bird 1994).

    Returns
    -------
    float or numpy.ndarray
        Dynamic viscosity, Pa s.
    """
    t = _temperature(temperature_K)
    if law not in HELIUM_EXPONENTS:
        raise ValueError(f"law must be one of {HELIUM_LAWS}, got {law!r}")
    return _HELIUM_REFERENCE_PA_S * np.power(t / _HELIUM_REFERENCE_K, HELIUM_EXPONENTS[law])


def viscosity(gas, temperature_K, law=None):
    """Dynamic viscosity of ``gas`` ("air" or "helium"), Pa s, with that gas's default law."""
    if gas == "air":
        return air_viscosity(temperature_K, law or "sutherland")
    if gas == "helium":
        return helium_viscosity(temperature_K, law or "bird_vhs")
    raise ValueError(f"gas must be 'air' or 'helium', got {gas!r}")
