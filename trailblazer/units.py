"""Exact conversion factors between the note's US customary units and SI, in one place.

The physics works in SI; the note's data, scenario files and NESC outputs use ft, slug, lbf
and degrees with the unit in the name. Factors are the exact international definitions
(NIST SP 811); every conversion in the package takes its factor from here.
"""

from __future__ import annotations

import math

__all__ = ["FT", "IN", "SLUG", "LBF", "SLUG_FT2", "SLUG_FT3", "LBF_FT2", "RANKINE", "KNOT",
           "ATM", "STANDARD_GRAVITY", "STANDARD_GRAVITY_FT_S2", "MOLAR_GAS_CONSTANT", "UNITS",
           "convert"]

FT = 0.3048                      #: metres per foot (exact)
IN = FT / 12.0                   #: metres per inch (exact, 0.0254)
LBF = 4.4482216152605            #: newtons per pound-force (exact)
SLUG = LBF / FT                  #: kilograms per slug, 14.5939029... kg
SLUG_FT2 = SLUG * FT * FT        #: kg m^2 per slug ft^2
SLUG_FT3 = SLUG / FT**3          #: kg/m^3 per slug/ft^3
LBF_FT2 = LBF / (FT * FT)        #: pascals per lbf/ft^2
RANKINE = 5.0 / 9.0              #: kelvins per degree Rankine
KNOT = 1852.0 / 3600.0           #: metres per second per knot (nmi/h)
ATM = 101325.0                   #: pascals per standard atmosphere (exact)
STANDARD_GRAVITY = 9.80665       #: standard gravity g0, m/s^2 (exact, CGPM 1901)
STANDARD_GRAVITY_FT_S2 = STANDARD_GRAVITY / FT   #: g0 in ft/s^2, 32.1740... (weight lb -> slug)

# Exact constant of the 2019 SI (CODATA 2018): the molar gas constant N_A k.
MOLAR_GAS_CONSTANT = 8.314462618  #: J/(mol K)

#: Units a data file may name in its ``unit`` column: unit -> (dimension, factor, offset), so
#: that ``SI value = value * factor + offset``. Dimensions are plain names; a conversion is
#: allowed only between units of one dimension. ``"1"`` is a pure number (ratios, Mach
#: numbers); angles have their own dimension so that a ratio never converts to radians.
UNITS: dict[str, tuple[str, float, float]] = {
    "1": ("1", 1.0, 0.0),
    "percent": ("1", 0.01, 0.0),
    "percentage points": ("1", 0.01, 0.0),   # a difference of two percentages
    "r_lip / R": ("1", 1.0, 0.0),            # a radius ratio
    "body diameters": ("body diameters", 1.0, 0.0),   # a length in body diameters
    "year": ("year", 1.0, 0.0),              # the year of a standard (ARDC 1959, US 1976)
    "m": ("length", 1.0, 0.0),
    "ft": ("length", FT, 0.0),
    "in": ("length", IN, 0.0),
    "m^2": ("area", 1.0, 0.0),
    "ft^2": ("area", FT * FT, 0.0),
    "in^2": ("area", IN * IN, 0.0),
    "rad": ("angle", 1.0, 0.0),
    "deg": ("angle", math.pi / 180.0, 0.0),
    "1/rad": ("1/angle", 1.0, 0.0),
    "1/deg": ("1/angle", 180.0 / math.pi, 0.0),
    "rad/s": ("angle/time", 1.0, 0.0),
    "deg/s": ("angle/time", math.pi / 180.0, 0.0),
    "1/m": ("1/length", 1.0, 0.0),
    "1/ft": ("1/length", 1.0 / FT, 0.0),
    "m/s": ("velocity", 1.0, 0.0),
    "ft/s": ("velocity", FT, 0.0),
    "kt": ("velocity", KNOT, 0.0),
    "m/s^2": ("acceleration", 1.0, 0.0),
    "ft/s^2": ("acceleration", FT, 0.0),
    "kg": ("mass", 1.0, 0.0),
    "slug": ("mass", SLUG, 0.0),
    "N": ("force", 1.0, 0.0),
    "lb": ("force", LBF, 0.0),      # the note's weights: pounds force
    "lbf": ("force", LBF, 0.0),
    "kg*m^2": ("inertia", 1.0, 0.0),
    "slug*ft^2": ("inertia", SLUG_FT2, 0.0),
    "Pa": ("pressure", 1.0, 0.0),
    "atm": ("pressure", ATM, 0.0),
    "lb/ft^2": ("pressure", LBF_FT2, 0.0),
    "lbf/ft^2": ("pressure", LBF_FT2, 0.0),
    "kg/m^3": ("density", 1.0, 0.0),
    "slug/ft^3": ("density", SLUG_FT3, 0.0),
    "K": ("temperature", 1.0, 0.0),
    "R": ("temperature", RANKINE, 0.0),
    "F": ("temperature", RANKINE, 459.67 * RANKINE),
    "C": ("temperature", 1.0, 273.15),
    "s": ("time", 1.0, 0.0),
}


def convert(value: float, from_unit: str, to_unit: str) -> float:
    """Convert ``value`` from ``from_unit`` to ``to_unit`` (both keys of :data:`UNITS`).

    The same unit returns ``value`` unchanged (no rounding).

    Raises
    ------
    ValueError
        For a unit not in :data:`UNITS` (naming it and the known units) or units of
        different dimensions (naming both).
    """
    for unit in (from_unit, to_unit):
        if unit not in UNITS:
            raise ValueError(f"unit {unit!r} is not one of the known units {sorted(UNITS)}")
    if from_unit == to_unit:
        return value
    dim_from, factor_from, offset_from = UNITS[from_unit]
    dim_to, factor_to, offset_to = UNITS[to_unit]
    if dim_from != dim_to:
        raise ValueError(f"cannot convert {from_unit!r} ({dim_from}) to {to_unit!r} ({dim_to})")
    return ((value * factor_from + offset_from) - offset_to) / factor_to
