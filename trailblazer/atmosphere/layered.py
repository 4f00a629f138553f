"""ARDC 1959 model atmosphere (Minzner, Champion and Pond 1959; the note's ref. 14, p. 9).

The note's motion program used "the ARDC Standard Atmosphere (ref. 14)" (p. 9): R. A.
Minzner, K. S. W. Champion and H. L. Pond, *The ARDC Model Atmosphere, 1959*, Air Force
Surveys in Geophysics No. 115, AFCRC-TR-59-267, August 1959.

Definition used here
--------------------
The model is hydrostatic and perfect-gas, with the molecular-scale temperature T_M linear
in geopotential altitude H within layers:

================  ==========================  ===================================
H base, km'       dT_M/dH, K/km'              status in this project
================  ==========================  ===================================
0                 -6.5 (T_M = 288.16 K)       confirmed (table values, see below)
11                0                           confirmed
25                +3.0                        confirmed
47                0 (282.66 K)                confirmed by T at 47 km'
53                -4.5                        gives 165.66 K at 79 km' (secondary)
79                0 (165.66 K)                secondary sources
90                +4.0                        NOT confirmed (one secondary source)
105               top of this implementation
================  ==========================  ===================================

"Confirmed" means that published ARDC 1959 table values at 5, 16, 25 and 40 km
(``data/atmosphere_reference.csv``) are reproduced to their printed five digits. The
layers above 47 km' follow secondary sources that agree with each other (165.66 K at
79 km' appears independently), not the original report, which the project could not read.
The 90-105 km' gradient (+4.0 K/km') comes from one secondary source only; it affects
nothing below 90 km' (about 296 000 ft geometric), i.e. nothing the note uses.

Constants: T0 = 288.16 K, p0 = 101 325 Pa, g0 = 9.80665 m/s^2, molecular weight
M0 = 28.966 kg/kmol, R* = 8314.39 J/(kmol K) (value of the 1956/1959 ARDC models as we
understand them; the 1962 value 8314.32 changes pressures by under 1e-5), Earth radius for
geopotential r0 = 6 356 766 m (assumed the same as the U.S. Standard Atmosphere 1962).

Outputs are molecular-scale temperature, pressure, density rho = p M0 / (R* T_M), speed
of sound a = (gamma R* T_M / M0)^0.5 with gamma = 1.4, and Sutherland viscosity. Below
90 km the molecular-scale and kinetic temperatures are equal; above it the model's
kinetic temperature is lower (the molecular weight falls) and the viscosity given here,
computed from T_M, is only indicative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trailblazer.flow.transport import sutherland_viscosity
from trailblazer.units import FT
from trailblazer.validate import check_finite, check_greater

__all__ = [
    "AtmosphereDefinition",
    "AtmosphereState",
    "ARDC_1959",
    "US_1976",
    "geopotential_altitude",
    "geometric_altitude",
    "layer_base_values",
    "altitude_range_m",
    "model_atmosphere",
    "ardc1959",
    "ardc1959_ft",
]


@dataclass(frozen=True)
class AtmosphereDefinition:
    """Defining constants and layers of a model atmosphere with linear T_M(H) segments.

    Attributes
    ----------
    name : str
        Label.
    sea_level_temperature_K, sea_level_pressure_Pa : float
        Base values at H = 0.
    g0_m_s2 : float
        Standard gravity defining the geopotential metre.
    molar_gas_constant_J_kmol_K, molecular_weight_kg_kmol : float
        R* and the sea-level molecular weight M0.
    earth_radius_m : float
        Radius r0 in H = r0 z / (r0 + z).
    layer_base_m : tuple of float
        Geopotential altitudes of the layer bases, m', ascending; the last entry is the top.
    layer_gradient_K_per_m : tuple of float
        dT_M/dH in each layer, K/m' (one fewer than ``layer_base_m``).
    gamma : float
        Ratio of specific heats for the speed of sound.
    """

    name: str
    sea_level_temperature_K: float
    sea_level_pressure_Pa: float
    g0_m_s2: float
    molar_gas_constant_J_kmol_K: float
    molecular_weight_kg_kmol: float
    earth_radius_m: float
    layer_base_m: tuple
    layer_gradient_K_per_m: tuple
    gamma: float = 1.4

    def __post_init__(self):
        if len(self.layer_gradient_K_per_m) != len(self.layer_base_m) - 1:
            raise ValueError(
                "layer_gradient_K_per_m needs one entry per layer "
                f"({len(self.layer_base_m) - 1}), got {len(self.layer_gradient_K_per_m)}")
        if list(self.layer_base_m) != sorted(self.layer_base_m):
            raise ValueError(f"layer_base_m must ascend, got {self.layer_base_m}")

    @property
    def gas_constant_J_kg_K(self) -> float:
        """Specific gas constant R = R* / M0, J/(kg K)."""
        return self.molar_gas_constant_J_kmol_K / self.molecular_weight_kg_kmol


ARDC_1959 = AtmosphereDefinition(
    name="ARDC 1959",
    sea_level_temperature_K=288.16,
    sea_level_pressure_Pa=101325.0,
    g0_m_s2=9.80665,
    molar_gas_constant_J_kmol_K=8314.39,
    molecular_weight_kg_kmol=28.966,
    earth_radius_m=6356766.0,
    layer_base_m=(0.0, 11000.0, 25000.0, 47000.0, 53000.0, 79000.0, 90000.0, 105000.0),
    layer_gradient_K_per_m=(-6.5e-3, 0.0, 3.0e-3, 0.0, -4.5e-3, 0.0, 4.0e-3),
)
"""The ARDC 1959 definition as used here (see the module notes for what is confirmed)."""

US_1976 = AtmosphereDefinition(
    name="U.S. Standard Atmosphere 1976 (below 86 km)",
    sea_level_temperature_K=288.15,
    sea_level_pressure_Pa=101325.0,
    g0_m_s2=9.80665,
    molar_gas_constant_J_kmol_K=8314.32,
    molecular_weight_kg_kmol=28.9644,
    earth_radius_m=6356766.0,
    layer_base_m=(0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0),
    layer_gradient_K_per_m=(-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3),
)
"""U.S. Standard Atmosphere 1976 below 84.852 km' (86 km geometric), its tables 3-4, for
comparisons; the package ``ambiance`` (to 81 km) checks it in the tests."""


@dataclass(frozen=True)
class AtmosphereState:
    """Atmospheric properties at given altitudes (arrays of one shape, or floats).

    Attributes
    ----------
    altitude_m : geometric altitude, m.
    geopotential_altitude_m : geopotential altitude, m'.
    temperature_K : molecular-scale temperature, K.
    pressure_Pa : pressure, Pa.
    density_kg_m3 : density, kg/m^3.
    speed_of_sound_m_s : speed of sound, m/s.
    dynamic_viscosity_Pa_s : Sutherland viscosity, Pa s.
    """

    altitude_m: object
    geopotential_altitude_m: object
    temperature_K: object
    pressure_Pa: object
    density_kg_m3: object
    speed_of_sound_m_s: object
    dynamic_viscosity_Pa_s: object


def geopotential_altitude(altitude_m, earth_radius_m=ARDC_1959.earth_radius_m):
    """Geopotential altitude H = r0 z / (r0 + z), m', of geometric altitude z, m.

    Parameters
    ----------
    altitude_m : float or array_like
        Geometric altitude z, m, > -earth_radius_m (above the centre of the Earth; at
        z = -r0 the formula divides by zero and below it changes sign).
    earth_radius_m : float
        Earth radius r0, m, > 0 (default: ARDC 1959).
    """
    r0 = check_greater("earth_radius_m", earth_radius_m, 0.0)
    z = check_greater("altitude_m", altitude_m, -r0)
    return r0 * z / (r0 + z)


def geometric_altitude(geopotential_m, earth_radius_m=ARDC_1959.earth_radius_m):
    """Geometric altitude z = r0 H / (r0 - H), m, of geopotential altitude H, m'.

    Parameters
    ----------
    geopotential_m : float or array_like
        Geopotential altitude H, m', < r0: the image of z > -r0 under
        :func:`geopotential_altitude` (H -> r0 as z -> infinity).
    earth_radius_m : float
        Earth radius r0, m, > 0 (default: ARDC 1959).
    """
    r0 = check_greater("earth_radius_m", earth_radius_m, 0.0)
    h = check_finite("geopotential_m", geopotential_m)
    if np.any(np.asarray(h) >= r0):
        bad = float(np.asarray(h)[np.asarray(h) >= r0].ravel()[0]) if np.ndim(h) else h
        raise ValueError(f"geopotential_m must be < earth_radius_m = {r0} m', got {bad} m'")
    return r0 * h / (r0 - h)


def layer_base_values(definition=ARDC_1959):
    """Temperature and pressure at every layer base (and the top).

    Returns
    -------
    tuple of numpy.ndarray
        (H_base m', T_M K, p Pa), each of length ``len(definition.layer_base_m)``; p from
        the hydrostatic equation integrated layer by layer:
        p = p_b (T_b / T)^(g0 / (R L)) for L != 0, p = p_b exp(-g0 (H - H_b) / (R T_b)) for L = 0.
    """
    bases = np.asarray(definition.layer_base_m, dtype=float)
    gradients = np.asarray(definition.layer_gradient_K_per_m, dtype=float)
    r = definition.gas_constant_J_kg_K
    g0 = definition.g0_m_s2
    temps = [definition.sea_level_temperature_K]
    press = [definition.sea_level_pressure_Pa]
    for i, lapse in enumerate(gradients):
        dh = bases[i + 1] - bases[i]
        t_top = temps[-1] + lapse * dh
        press.append(_layer_pressure(press[-1], temps[-1], t_top, lapse, dh, g0, r))
        temps.append(t_top)
    return bases, np.array(temps), np.array(press)


def _layer_pressure(p_base, t_base, t, lapse, dh, g0, r):
    if lapse == 0.0:
        return p_base * np.exp(-g0 * dh / (r * t_base))
    return p_base * np.power(t_base / t, g0 / (r * lapse))


def altitude_range_m(definition=ARDC_1959):
    """Allowed geometric altitudes (lowest, highest), m: sea level to the top layer boundary."""
    top = float(geometric_altitude(definition.layer_base_m[-1], definition.earth_radius_m))
    return 0.0, top


def model_atmosphere(altitude_m, definition=ARDC_1959) -> AtmosphereState:
    """Properties of a layered model atmosphere at geometric altitudes ``altitude_m``.

    Parameters
    ----------
    altitude_m : float or array_like
        Geometric altitude, m, within :func:`altitude_range_m` (0 to about 106.8 km for
        ARDC 1959 here).
    definition : AtmosphereDefinition
        Constants and layers; default :data:`ARDC_1959`.

    Returns
    -------
    AtmosphereState

    Raises
    ------
    ValueError
        If any altitude is NaN or outside the range; the message names the range in m and ft.
    """
    z = np.asarray(check_finite("altitude_m", altitude_m), dtype=float)
    low, high = altitude_range_m(definition)
    bad = (z < low) | (z > high * (1 + 1e-12))
    if np.any(bad):
        value = z[bad].ravel()[0] if z.ndim else float(z)
        raise ValueError(
            f"altitude_m must be in [{low:.0f}, {high:.1f}] m ([0, {high / FT:.0f}] ft) "
            f"for the {definition.name} model atmosphere, got {value} m")
    h = geopotential_altitude(z, definition.earth_radius_m)
    bases, t_base, p_base = layer_base_values(definition)
    gradients = np.asarray(definition.layer_gradient_K_per_m, dtype=float)
    index = np.clip(np.searchsorted(bases, h, side="right") - 1, 0, gradients.size - 1)
    lapse = gradients[index]
    dh = h - bases[index]
    t = t_base[index] + lapse * dh
    r = definition.gas_constant_J_kg_K
    g0 = definition.g0_m_s2
    with np.errstate(divide="ignore", invalid="ignore"):
        safe_lapse = np.where(lapse == 0, 1.0, lapse)
        p_grad = p_base[index] * np.power(t_base[index] / t, g0 / (r * safe_lapse))
    p_iso = p_base[index] * np.exp(-g0 * dh / (r * t_base[index]))
    p = np.where(lapse == 0.0, p_iso, p_grad)
    rho = p / (r * t)
    a = np.sqrt(definition.gamma * r * t)
    mu = sutherland_viscosity(t)

    def out(x):
        x = np.asarray(x, dtype=float)
        return float(x) if x.ndim == 0 else x

    return AtmosphereState(out(z), out(h), out(t), out(p), out(rho), out(a), out(mu))


def ardc1959(altitude_m) -> AtmosphereState:
    """ARDC 1959 model atmosphere at geometric altitude ``altitude_m`` (m); SI outputs.

    See the module notes for the definition and for which layers are confirmed.

    Examples
    --------
    Sea level of the ARDC 1959 table (288.16 K, 101 325 Pa, 1.2250 kg/m^3):

    >>> s = ardc1959(0.0)
    >>> s.temperature_K, s.pressure_Pa, round(s.density_kg_m3, 4)
    (288.16, 101325.0, 1.225)
    """
    return model_atmosphere(altitude_m, ARDC_1959)


def ardc1959_ft(altitude_ft) -> AtmosphereState:
    """ARDC 1959 model atmosphere at geometric altitude ``altitude_ft`` (ft); SI outputs.

    Raises
    ------
    ValueError
        Outside 0 to about 350 000 ft (the top of the implemented layers).
    """
    z_ft = np.asarray(check_finite("altitude_ft", altitude_ft), dtype=float)
    low, high = altitude_range_m(ARDC_1959)
    bad = (z_ft < 0.0) | (z_ft * FT > high * (1 + 1e-12))
    if np.any(bad):
        value = z_ft[bad].ravel()[0] if z_ft.ndim else float(z_ft)
        raise ValueError(f"altitude_ft must be in [0, {high / FT:.0f}] ft for the ARDC 1959 "
                         f"model atmosphere, got {value} ft")
    return model_atmosphere(z_ft * FT, ARDC_1959)
