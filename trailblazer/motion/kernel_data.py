"""What the compiled kernel reads: one float array packed from a simulation, and its slots.

:func:`pack` turns a :class:`~trailblazer.motion.integrate.Simulation` into the array
``data`` that :mod:`~trailblazer.motion.kernels` and :mod:`~trailblazer.motion.dop853`
evaluate: a header (planet, mass, the kinds of the aerodynamic, atmosphere and wind models
and their scalars; slot names below) followed by the tables the header points to. This
module needs NumPy only, so the engine can pack a run without loading the compiler.
"""

from __future__ import annotations

import math

import numpy as np

NON_FINITE, OUTSIDE_ATMOSPHERE, ABOVE_TABLE, NEGATIVE_DENSITY = 1, 2, 3, 4

# Model kinds in the header of ``data``.
AERO_NONE, AERO_DAMPING, AERO_DRAG, AERO_AXISYMMETRIC, AERO_EXTERNAL = 0, 1, 2, 3, 4
ATM_VACUUM, ATM_TABLE, ATM_EXPONENTIAL, ATM_EXTERNAL = 0, 1, 2, 3
WIND_NONE, WIND_CONSTANT, WIND_SHEAR, WIND_EXTERNAL = 0, 1, 2, 3

# Header slots of ``data``: planet, mass, model kinds, then each model's scalars; tables
# follow the header, their offsets in the header.
(GM, J2, RADIUS, FLAT, WE, MASS, IXX, IYY, IZZ, AERO, ATM, WIND,
 ATM_LO, ATM_HI, H0, DH, N_ATM, LNR, SOUND, RHO0, SCALE_H, A_EXP,
 WIND_H0, WIND_H1,
 AREA, SPAN, CHORD, CLP, CMQ, CNR, DAMPED, DRAG_AREA, CD, N_CD, CD_MACH, CD_TABLE,
 XCG, DIAMETER, LENGTH, ALPHA_LIMIT, N_ALPHA, ALPHA, N_MACH, MACH,
 CA, CN, XCP, WIND_LO) = range(48)
WIND_HI = WIND_LO + 3            # the two wind vectors take three slots each
N_HEADER = WIND_HI + 3


W_G, W_C, W_H, W_LAT, W_LON, W_UVW, W_PQR, W_RHO, W_A, W_F, W_M, W_ALPHA, \
    W_MACH = 0, 3, 12, 13, 14, 15, 18, 21, 22, 23, 26, 29, 30


class W:
    """Slots of ``work``, written by the stages: gravity (3, m/s^2), body-to-ECI DCM (9, row
    by row), altitude (m), geodetic latitude and longitude (rad), air-relative velocity (3,
    m/s) and rates (3, rad/s) in body axes, density (kg/m^3), speed of sound (m/s),
    aerodynamic force (3, N) and moment (3, N m), total angle of attack (deg), Mach number."""

    G, C, H, LAT, LON, UVW, PQR, RHO, A = W_G, W_C, W_H, W_LAT, W_LON, W_UVW, W_PQR, \
        W_RHO, W_A
    F, M, ALPHA, MACH = W_F, W_M, W_ALPHA, W_MACH


WORK_SIZE = 31
#: Layout of ``ext`` for external models: density, speed of sound, wind (north, east,
#: down), force (3), moment (3).
EXT_SIZE = 11


def _table_kind(sim):
    """Kinds and scalars of the atmosphere, wind and aerodynamic models of ``sim``."""
    from trailblazer.atmosphere.tabulated import Exponential, TabulatedAtmosphere, Vacuum
    from trailblazer.motion.aero import AxisymmetricTableAero, Drag, NoAero, RateDamping
    from trailblazer.motion.wind import ConstantWind, LinearShear

    atm, wind, aero = sim.atmosphere, sim.wind, sim.aero
    if type(atm) is Vacuum:
        atm_kind = ATM_VACUUM
    elif isinstance(atm, TabulatedAtmosphere) \
            and type(atm).__call__ is TabulatedAtmosphere.__call__:
        atm_kind = ATM_TABLE
    elif type(atm) is Exponential:
        atm_kind = ATM_EXPONENTIAL
    else:
        atm_kind = ATM_EXTERNAL
    wind_kind = {type(None): WIND_NONE, ConstantWind: WIND_CONSTANT,
                 LinearShear: WIND_SHEAR}.get(type(wind), WIND_EXTERNAL)
    aero_kind = {NoAero: AERO_NONE, RateDamping: AERO_DAMPING, Drag: AERO_DRAG,
                 AxisymmetricTableAero: AERO_AXISYMMETRIC}.get(type(aero), AERO_EXTERNAL)
    if not getattr(aero, "needs_atmosphere", True):     # a model without loads
        aero_kind = AERO_NONE
    return atm_kind, wind_kind, aero_kind


def pack(sim) -> np.ndarray:
    """The constants and tables of ``sim`` for the kernel, one float array.

    Parameters
    ----------
    sim : trailblazer.motion.integrate.Simulation

    Returns
    -------
    numpy.ndarray
        The header (planet, mass, model kinds and scalars) followed by the tables.
    """
    planet, mass, aero, atm, wind = sim.planet, sim.mass, sim.aero, sim.atmosphere, sim.wind
    atm_kind, wind_kind, aero_kind = _table_kind(sim)
    header = [0.0] * N_HEADER
    tables = []

    def add(slot, values):
        header[slot] = N_HEADER + sum(len(t) for t in tables)
        tables.append([float(v) for v in np.ravel(values)])

    header[GM], header[J2] = planet.gm_m3_s2, planet.j2
    header[RADIUS], header[FLAT] = planet.equatorial_radius_m, planet.flattening
    header[WE] = planet.rotation_rate_rad_s
    header[MASS] = mass.mass_kg
    header[IXX], header[IYY], header[IZZ] = mass.inertia_kg_m2
    header[AERO], header[ATM], header[WIND] = aero_kind, atm_kind, wind_kind
    header[ATM_LO], header[ATM_HI] = getattr(atm, "altitude_range_m", (-math.inf, math.inf))
    if atm_kind == ATM_TABLE:
        header[H0], header[DH], header[N_ATM] = atm._h0, atm._dh, atm._n
        add(LNR, atm._lnr)
        add(SOUND, atm._a)
    elif atm_kind == ATM_EXPONENTIAL:
        header[RHO0], header[SCALE_H] = atm.surface_density_kg_m3, atm.scale_height_m
        header[A_EXP] = atm._a
    if wind_kind == WIND_CONSTANT:
        header[WIND_LO:WIND_LO + 3] = wind.velocity_ned_m_s
        header[WIND_H0], header[WIND_H1] = 0.0, 1.0
        header[WIND_HI:WIND_HI + 3] = wind.velocity_ned_m_s
    elif wind_kind == WIND_SHEAR:
        header[WIND_H0], header[WIND_H1] = wind.lower_altitude_m, wind.upper_altitude_m
        header[WIND_LO:WIND_LO + 3] = wind.lower_velocity_ned_m_s
        header[WIND_HI:WIND_HI + 3] = wind.upper_velocity_ned_m_s
    damping = aero if aero_kind == AERO_DAMPING else getattr(aero, "damping", None)
    if aero_kind in (AERO_DAMPING, AERO_DRAG) and damping is not None:
        header[DAMPED] = 1.0
        header[AREA] = damping.reference_area_m2
        header[SPAN], header[CHORD] = damping.span_m, damping.chord_m
        header[CLP], header[CMQ] = damping.clp_per_rad, damping.cmq_per_rad
        header[CNR] = damping.cnr_per_rad
    if aero_kind == AERO_DRAG:
        header[DRAG_AREA] = aero.reference_area_m2
        if aero.cd is not None:
            header[CD] = aero.cd
        else:
            header[N_CD] = len(aero.mach)
            add(CD_MACH, aero.mach)
            add(CD_TABLE, aero.cd_mach)
    if aero_kind == AERO_AXISYMMETRIC:
        header[AREA], header[XCG] = aero.reference_area_m2, aero.xcg_over_diameter
        header[DIAMETER], header[LENGTH] = aero.diameter_m, aero.reference_length_m
        header[CMQ] = aero.cmq_per_rad
        header[ALPHA_LIMIT] = aero.alpha_deg[-1] + 1e-9
        header[N_ALPHA] = len(aero.alpha_deg)
        header[N_MACH] = 0 if aero.mach is None else len(aero.mach)
        add(ALPHA, aero.alpha_deg)
        if aero.mach is not None:
            add(MACH, aero.mach)
        add(CA, aero.ca)
        add(CN, aero.cn)
        add(XCP, aero.xcp_over_diameter)
    return np.array(header + [v for t in tables for v in t], dtype=float)


def is_external(data) -> bool:
    """Whether the packed ``data`` has a model the kernel does not evaluate itself."""
    return (data[AERO] == AERO_EXTERNAL or data[ATM] == ATM_EXTERNAL
            or data[WIND] == WIND_EXTERNAL)


def needs_air(data) -> bool:
    """Whether the aerodynamic model of ``data`` needs the air (every model but none)."""
    return data[AERO] != AERO_NONE


def kinds(data) -> tuple:
    """(aerodynamic, atmosphere, wind) kinds of ``data``, as ints."""
    return int(data[AERO]), int(data[ATM]), int(data[WIND])
