"""The engine's right-hand side, compiled: one function for every model of a scenario.

:func:`rhs` evaluates dy/dt of the state ``y = [r_eci, v_eci, q_body_to_eci, omega_body]``
(see :mod:`~trailblazer.motion.integrate`) from one float array ``data`` that
:func:`pack` builds from a :class:`~trailblazer.motion.integrate.Simulation`:

- gravity: point mass plus J2 (Vallado, *Fundamentals of Astrodynamics and Applications*,
  4th ed., eq. 8-26), on a sphere or an ellipsoid (geodetic height by Heikkinen's closed
  form, as :func:`~trailblazer.motion.planet.geodetic_from_ecef`), rotating or not;
- air: moving with the planet plus a constant wind or a linear shear
  (:mod:`~trailblazer.motion.wind`);
- atmosphere: a :class:`~trailblazer.atmosphere.tabulated.TabulatedAtmosphere` (linear in
  speed of sound, log-linear in density), the isothermal exponential one, or vacuum, held at
  the ends of its range as :func:`~trailblazer.atmosphere.tabulated.ambient`;
- aerodynamics (:mod:`~trailblazer.motion.aero`): none, the NESC rate damping, drag with a
  constant or Mach-tabulated CD with or without rate damping, and the axisymmetric CA, CN,
  x_cp tables in total angle of attack (1-D, or 2-D in Mach) with pitch damping Cmq;
- Euler's equations about principal axes and quaternion kinematics.

A model the kernel does not know (a user's atmosphere, wind or aerodynamic class) is
*external*: :func:`stage_position`, :func:`stage_air` and :func:`stage_derivatives` are then
called one after the other, and Python fills ``ext`` between them (density and speed of
sound, wind, loads; see :data:`EXT_SIZE`). :func:`rhs` is those three stages at once.

Every stage returns a status: 0, or :data:`NON_FINITE` (a NaN or infinite state),
:data:`OUTSIDE_ATMOSPHERE` (an altitude the atmosphere refuses), :data:`ABOVE_TABLE` (a
total angle above the aerodynamic table) or :data:`NEGATIVE_DENSITY` (an external
atmosphere's density); the caller turns it into the engine's error. No fast-math: the
arithmetic is plain IEEE double, written as one would write it in NumPy.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["pack", "rhs", "stage_position", "stage_air", "stage_derivatives", "table",
           "altitude", "WORK_SIZE", "EXT_SIZE", "NON_FINITE", "OUTSIDE_ATMOSPHERE",
           "ABOVE_TABLE", "NEGATIVE_DENSITY", "W"]

NON_FINITE, OUTSIDE_ATMOSPHERE, ABOVE_TABLE, NEGATIVE_DENSITY = 1, 2, 3, 4

# Model kinds in the header of ``data``.
AERO_NONE, AERO_DAMPING, AERO_DRAG, AERO_AXISYMMETRIC, AERO_EXTERNAL = 0, 1, 2, 3, 4
ATM_VACUUM, ATM_TABLE, ATM_EXPONENTIAL, ATM_EXTERNAL = 0, 1, 2, 3
WIND_NONE, WIND_CONSTANT, WIND_SHEAR, WIND_EXTERNAL = 0, 1, 2, 3

# Header slots of ``data``: planet, mass, model kinds, then each model's scalars; tables
# follow the header, their offsets in the header.
(_GM, _J2, _RADIUS, _FLAT, _WE, _MASS, _IXX, _IYY, _IZZ, _AERO, _ATM, _WIND,
 _ATM_LO, _ATM_HI, _H0, _DH, _N_ATM, _LNR, _SOUND, _RHO0, _SCALE_H, _A_EXP,
 _WIND_H0, _WIND_H1,
 _AREA, _SPAN, _CHORD, _CLP, _CMQ, _CNR, _DAMPED, _DRAG_AREA, _CD, _N_CD, _CD_MACH, _CD_TABLE,
 _XCG, _DIAMETER, _LENGTH, _ALPHA_LIMIT, _N_ALPHA, _ALPHA, _N_MACH, _MACH,
 _CA, _CN, _XCP, _WIND_LO) = range(48)
_WIND_HI = _WIND_LO + 3            # the two wind vectors take three slots each
_N_HEADER = _WIND_HI + 3


_W_G, _W_C, _W_H, _W_LAT, _W_LON, _W_UVW, _W_PQR, _W_RHO, _W_A, _W_F, _W_M, _W_ALPHA, \
    _W_MACH = 0, 3, 12, 13, 14, 15, 18, 21, 22, 23, 26, 29, 30


class W:
    """Slots of ``work``, written by the stages: gravity (3, m/s^2), body-to-ECI DCM (9, row
    by row), altitude (m), geodetic latitude and longitude (rad), air-relative velocity (3,
    m/s) and rates (3, rad/s) in body axes, density (kg/m^3), speed of sound (m/s),
    aerodynamic force (3, N) and moment (3, N m), total angle of attack (deg), Mach number."""

    G, C, H, LAT, LON, UVW, PQR, RHO, A = _W_G, _W_C, _W_H, _W_LAT, _W_LON, _W_UVW, _W_PQR, \
        _W_RHO, _W_A
    F, M, ALPHA, MACH = _W_F, _W_M, _W_ALPHA, _W_MACH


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
    header = [0.0] * _N_HEADER
    tables = []

    def add(slot, values):
        header[slot] = _N_HEADER + sum(len(t) for t in tables)
        tables.append([float(v) for v in np.ravel(values)])

    header[_GM], header[_J2] = planet.gm_m3_s2, planet.j2
    header[_RADIUS], header[_FLAT] = planet.equatorial_radius_m, planet.flattening
    header[_WE] = planet.rotation_rate_rad_s
    header[_MASS] = mass.mass_kg
    header[_IXX], header[_IYY], header[_IZZ] = mass.inertia_kg_m2
    header[_AERO], header[_ATM], header[_WIND] = aero_kind, atm_kind, wind_kind
    header[_ATM_LO], header[_ATM_HI] = getattr(atm, "altitude_range_m", (-math.inf, math.inf))
    if atm_kind == ATM_TABLE:
        header[_H0], header[_DH], header[_N_ATM] = atm._h0, atm._dh, atm._n
        add(_LNR, atm._lnr)
        add(_SOUND, atm._a)
    elif atm_kind == ATM_EXPONENTIAL:
        header[_RHO0], header[_SCALE_H] = atm.surface_density_kg_m3, atm.scale_height_m
        header[_A_EXP] = atm._a
    if wind_kind == WIND_CONSTANT:
        header[_WIND_LO:_WIND_LO + 3] = wind.velocity_ned_m_s
        header[_WIND_H0], header[_WIND_H1] = 0.0, 1.0
        header[_WIND_HI:_WIND_HI + 3] = wind.velocity_ned_m_s
    elif wind_kind == WIND_SHEAR:
        header[_WIND_H0], header[_WIND_H1] = wind.lower_altitude_m, wind.upper_altitude_m
        header[_WIND_LO:_WIND_LO + 3] = wind.lower_velocity_ned_m_s
        header[_WIND_HI:_WIND_HI + 3] = wind.upper_velocity_ned_m_s
    damping = aero if aero_kind == AERO_DAMPING else getattr(aero, "damping", None)
    if aero_kind in (AERO_DAMPING, AERO_DRAG) and damping is not None:
        header[_DAMPED] = 1.0
        header[_AREA] = damping.reference_area_m2
        header[_SPAN], header[_CHORD] = damping.span_m, damping.chord_m
        header[_CLP], header[_CMQ] = damping.clp_per_rad, damping.cmq_per_rad
        header[_CNR] = damping.cnr_per_rad
    if aero_kind == AERO_DRAG:
        header[_DRAG_AREA] = aero.reference_area_m2
        if aero.cd is not None:
            header[_CD] = aero.cd
        else:
            header[_N_CD] = len(aero.mach)
            add(_CD_MACH, aero.mach)
            add(_CD_TABLE, aero.cd_mach)
    if aero_kind == AERO_AXISYMMETRIC:
        header[_AREA], header[_XCG] = aero.reference_area_m2, aero.xcg_over_diameter
        header[_DIAMETER], header[_LENGTH] = aero.diameter_m, aero.reference_length_m
        header[_CMQ] = aero.cmq_per_rad
        header[_ALPHA_LIMIT] = aero.alpha_deg[-1] + 1e-9
        header[_N_ALPHA] = len(aero.alpha_deg)
        header[_N_MACH] = 0 if aero.mach is None else len(aero.mach)
        add(_ALPHA, aero.alpha_deg)
        if aero.mach is not None:
            add(_MACH, aero.mach)
        add(_CA, aero.ca)
        add(_CN, aero.cn)
        add(_XCP, aero.xcp_over_diameter)
    return np.array(header + [v for t in tables for v in t], dtype=float)


@numba.njit(cache=True)
def _interp(x, data, xp, fp, n):
    """``np.interp(x, grid, values)`` on the grid at offset ``xp`` and values at ``fp``."""
    if x <= data[xp]:
        return data[fp]
    if x >= data[xp + n - 1]:
        return data[fp + n - 1]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if x < data[xp + mid]:
            hi = mid
        else:
            lo = mid
    x0, x1 = data[xp + lo], data[xp + lo + 1]
    f0, f1 = data[fp + lo], data[fp + lo + 1]
    return f0 + (x - x0) * (f1 - f0) / (x1 - x0)


@numba.njit(cache=True)
def _geodetic(a, f, x, y, z):
    """Geodetic latitude, longitude (rad) and height (m) of an ECEF point (Heikkinen 1982)."""
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    if f == 0.0:
        return math.atan2(z, p), lon, math.sqrt(p * p + z * z) - a
    b = a * (1.0 - f)
    e2 = f * (2.0 - f)
    ep2 = (a * a - b * b) / (b * b)
    f54 = 54.0 * b * b * z * z
    g = p * p + (1.0 - e2) * z * z - e2 * (a * a - b * b)
    c = e2 * e2 * f54 * p * p / (g * g * g)
    s = np.cbrt(1.0 + c + math.sqrt(c * c + 2.0 * c))
    k = s + 1.0 / s + 1.0
    pp = f54 / (3.0 * k * k * g * g)
    qq = math.sqrt(1.0 + 2.0 * e2 * e2 * pp)
    radicand = (0.5 * a * a * (1.0 + 1.0 / qq) - pp * (1.0 - e2) * z * z / (qq * (1.0 + qq))
                - 0.5 * pp * p * p)
    r0 = -pp * e2 * p / (1.0 + qq) + math.sqrt(max(radicand, 0.0))
    u = math.hypot(p - e2 * r0, z)
    v = math.sqrt((p - e2 * r0) ** 2 + (1.0 - e2) * z * z)
    z0 = b * b * z / (a * v)
    return math.atan2(z + ep2 * z0, p), lon, u * (1.0 - b * b / (a * v))


@numba.njit(cache=True)
def altitude(time_s, y, data):
    """Height above the planet's ellipsoid (sphere) of the state ``y`` at ``time_s``, m."""
    angle = data[_WE] * time_s
    cs, sn = math.cos(angle), math.sin(angle)
    xe, ye = cs * y[0] + sn * y[1], -sn * y[0] + cs * y[1]
    return _geodetic(data[_RADIUS], data[_FLAT], xe, ye, y[2])[2]


@numba.njit(cache=True, error_model="numpy")
def stage_position(time_s, y, data, work):
    """Gravity, body DCM, geodetic position of ``y``: into ``work``; returns a status."""
    for i in range(13):
        if not math.isfinite(y[i]):
            return NON_FINITE
    rx, ry, rz = y[0], y[1], y[2]
    r2 = rx * rx + ry * ry + rz * rz
    k = -data[_GM] / (r2 * math.sqrt(r2))
    c = 1.5 * data[_J2] * data[_RADIUS] ** 2 / r2
    zz = 5.0 * rz * rz / r2
    work[_W_G] = k * rx * (1.0 + c * (1.0 - zz))
    work[_W_G + 1] = k * ry * (1.0 + c * (1.0 - zz))
    work[_W_G + 2] = k * rz * (1.0 + c * (3.0 - zz))
    q0, q1, q2, q3 = y[6], y[7], y[8], y[9]
    norm = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    q0, q1, q2, q3 = q0 / norm, q1 / norm, q2 / norm, q3 / norm
    cm = _W_C
    work[cm] = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    work[cm + 1] = 2.0 * (q1 * q2 - q0 * q3)
    work[cm + 2] = 2.0 * (q1 * q3 + q0 * q2)
    work[cm + 3] = 2.0 * (q1 * q2 + q0 * q3)
    work[cm + 4] = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
    work[cm + 5] = 2.0 * (q2 * q3 - q0 * q1)
    work[cm + 6] = 2.0 * (q1 * q3 - q0 * q2)
    work[cm + 7] = 2.0 * (q2 * q3 + q0 * q1)
    work[cm + 8] = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
    angle = data[_WE] * time_s
    cs, sn = math.cos(angle), math.sin(angle)
    lat, lon, h = _geodetic(data[_RADIUS], data[_FLAT], cs * rx + sn * ry, -sn * rx + cs * ry,
                            rz)
    work[_W_LAT], work[_W_LON], work[_W_H] = lat, lon, h
    return 0


@numba.njit(cache=True, error_model="numpy")
def stage_air(time_s, y, data, ext, work):
    """Air-relative velocity and rates (body axes), density and speed of sound: into ``work``.

    Needs :func:`stage_position` first (and ``ext`` filled for an external wind or
    atmosphere). Returns a status.
    """
    we = data[_WE]
    cm = _W_C
    # angular velocity relative to the air (the rotating planet): omega - C^T (0, 0, we)
    work[_W_PQR] = y[10] - we * work[cm + 6]
    work[_W_PQR + 1] = y[11] - we * work[cm + 7]
    work[_W_PQR + 2] = y[12] - we * work[cm + 8]
    vx, vy, vz = y[3] + we * y[1], y[4] - we * y[0], y[5]        # v - omega_e x r
    h = work[_W_H]
    wind = data[_WIND]
    if wind != WIND_NONE:
        if wind == WIND_EXTERNAL:
            wn, wea, wd = ext[2], ext[3], ext[4]
        else:
            h0, h1 = data[_WIND_H0], data[_WIND_H1]
            s = min(max((h - h0) / (h1 - h0), 0.0), 1.0)
            lo, hi = _WIND_LO, _WIND_HI
            wn = data[lo] + s * (data[hi] - data[lo])
            wea = data[lo + 1] + s * (data[hi + 1] - data[lo + 1])
            wd = data[lo + 2] + s * (data[hi + 2] - data[lo + 2])
        sl, cl = math.sin(work[_W_LAT]), math.cos(work[_W_LAT])
        so, co = math.sin(work[_W_LON]), math.cos(work[_W_LON])
        wx = -sl * co * wn - so * wea - cl * co * wd                  # NED -> ECEF
        wy = -sl * so * wn + co * wea - cl * so * wd
        wz = cl * wn - sl * wd
        angle = we * time_s
        cs, sn = math.cos(angle), math.sin(angle)
        vx -= cs * wx - sn * wy                                       # ECEF -> ECI
        vy -= sn * wx + cs * wy
        vz -= wz
    work[_W_UVW] = work[cm] * vx + work[cm + 3] * vy + work[cm + 6] * vz       # C^T v
    work[_W_UVW + 1] = work[cm + 1] * vx + work[cm + 4] * vy + work[cm + 7] * vz
    work[_W_UVW + 2] = work[cm + 2] * vx + work[cm + 5] * vy + work[cm + 8] * vz
    atm = data[_ATM]
    if atm == ATM_EXTERNAL:
        work[_W_RHO], work[_W_A] = ext[0], ext[1]
        return 0 if ext[0] >= 0.0 else NEGATIVE_DENSITY
    lo, hi = data[_ATM_LO], data[_ATM_HI]
    if h < lo and h < 0.0 and lo <= 0.0:         # held at the range's ends (ambient)
        h = lo
    elif h > hi:
        h = hi
    if not (lo <= h <= hi):
        return OUTSIDE_ATMOSPHERE
    if atm == ATM_VACUUM:
        work[_W_RHO], work[_W_A] = 0.0, 1.0
    elif atm == ATM_EXPONENTIAL:
        work[_W_RHO] = data[_RHO0] * math.exp(-h / data[_SCALE_H])
        work[_W_A] = data[_A_EXP]
    else:
        x = (h - data[_H0]) / data[_DH]
        i = min(int(x), int(data[_N_ATM]) - 2)
        s = x - i
        j, k = int(data[_LNR]) + i, int(data[_SOUND]) + i
        work[_W_RHO] = math.exp(data[j] + s * (data[j + 1] - data[j]))
        work[_W_A] = data[k] + s * (data[k + 1] - data[k])
    return 0


@numba.njit(cache=True, error_model="numpy")
def _aero_loads(data, work):
    """Aerodynamic force and moment (body axes, about the c.g.) into ``work``; a status."""
    u, v, w = work[_W_UVW], work[_W_UVW + 1], work[_W_UVW + 2]
    p, q, r = work[_W_PQR], work[_W_PQR + 1], work[_W_PQR + 2]
    rho, sound = work[_W_RHO], work[_W_A]
    cross = math.hypot(v, w)
    speed = math.sqrt(u * u + v * v + w * w)
    work[_W_ALPHA] = math.degrees(math.atan2(cross, u))
    work[_W_MACH] = speed / sound
    fx = fy = fz = mx = my = mz = 0.0
    kind = data[_AERO]
    if kind == AERO_DAMPING or (kind == AERO_DRAG and data[_DAMPED] == 1.0):
        k = 0.25 * rho * speed * data[_AREA]
        b2, c2 = data[_SPAN] ** 2, data[_CHORD] ** 2
        mx, my, mz = k * b2 * data[_CLP] * p, k * c2 * data[_CMQ] * q, k * b2 * data[_CNR] * r
    if kind == AERO_DRAG and speed > 0.0:
        n = int(data[_N_CD])
        cd = data[_CD] if n == 0 else _interp(speed / sound, data, int(data[_CD_MACH]),
                                              int(data[_CD_TABLE]), n)
        k = -0.5 * rho * speed * data[_DRAG_AREA] * cd
        fx, fy, fz = k * u, k * v, k * w
    elif kind == AERO_AXISYMMETRIC and speed > 0.0:
        alpha = work[_W_ALPHA]
        if not alpha <= data[_ALPHA_LIMIT]:
            return ABOVE_TABLE
        n = int(data[_N_ALPHA])
        xp, n_mach = int(data[_ALPHA]), int(data[_N_MACH])
        if n_mach == 0:
            ca = _interp(alpha, data, xp, int(data[_CA]), n)
            cn = _interp(alpha, data, xp, int(data[_CN]), n)
            xcp = _interp(alpha, data, xp, int(data[_XCP]), n)
        else:
            mp = int(data[_MACH])
            mach = min(max(speed / sound, data[mp]), data[mp + n_mach - 1])
            j = 0
            while j < n_mach - 2 and data[mp + j + 1] <= mach:
                j += 1
            s = (mach - data[mp + j]) / (data[mp + j + 1] - data[mp + j])
            lo_ca = _interp(alpha, data, xp, int(data[_CA]) + j * n, n)
            lo_cn = _interp(alpha, data, xp, int(data[_CN]) + j * n, n)
            lo_xcp = _interp(alpha, data, xp, int(data[_XCP]) + j * n, n)
            ca = lo_ca + s * (_interp(alpha, data, xp, int(data[_CA]) + (j + 1) * n, n) - lo_ca)
            cn = lo_cn + s * (_interp(alpha, data, xp, int(data[_CN]) + (j + 1) * n, n) - lo_cn)
            xcp = lo_xcp + s * (_interp(alpha, data, xp, int(data[_XCP]) + (j + 1) * n, n)
                                - lo_xcp)
        qs = 0.5 * rho * speed * speed * data[_AREA]
        if cross > 0.0:
            fy, fz = -qs * cn * v / cross, -qs * cn * w / cross
        arm = (data[_XCG] - xcp) * data[_DIAMETER]      # c.p. along +x from the c.g.
        length = data[_LENGTH]
        damping = qs * length * data[_CMQ] * length / (2.0 * speed)
        fx = -qs * ca
        my, mz = -arm * fz + damping * q, arm * fy + damping * r
    work[_W_F], work[_W_F + 1], work[_W_F + 2] = fx, fy, fz
    work[_W_M], work[_W_M + 1], work[_W_M + 2] = mx, my, mz
    return 0


@numba.njit(cache=True, error_model="numpy")
def stage_derivatives(y, data, ext, work, dy):
    """dy/dt into ``dy`` from the two earlier stages (and ``ext`` for external loads)."""
    kind = data[_AERO]
    if kind == AERO_NONE:
        for i in range(6):
            work[_W_F + i] = 0.0
    elif kind == AERO_EXTERNAL:
        for i in range(6):
            work[_W_F + i] = ext[5 + i]
    else:
        status = _aero_loads(data, work)
        if status != 0:
            return status
    cm, m = _W_C, data[_MASS]
    fx, fy, fz = work[_W_F], work[_W_F + 1], work[_W_F + 2]
    mx, my, mz = work[_W_M], work[_W_M + 1], work[_W_M + 2]
    dy[0], dy[1], dy[2] = y[3], y[4], y[5]
    dy[3] = work[_W_G] + (work[cm] * fx + work[cm + 1] * fy + work[cm + 2] * fz) / m
    dy[4] = work[_W_G + 1] + (work[cm + 3] * fx + work[cm + 4] * fy + work[cm + 5] * fz) / m
    dy[5] = work[_W_G + 2] + (work[cm + 6] * fx + work[cm + 7] * fy + work[cm + 8] * fz) / m
    q0, q1, q2, q3, p, q, r = y[6], y[7], y[8], y[9], y[10], y[11], y[12]
    dy[6] = 0.5 * (-q1 * p - q2 * q - q3 * r)
    dy[7] = 0.5 * (q0 * p + q2 * r - q3 * q)
    dy[8] = 0.5 * (q0 * q - q1 * r + q3 * p)
    dy[9] = 0.5 * (q0 * r + q1 * q - q2 * p)
    ixx, iyy, izz = data[_IXX], data[_IYY], data[_IZZ]
    dy[10] = (mx - (izz - iyy) * q * r) / ixx
    dy[11] = (my - (ixx - izz) * r * p) / iyy
    dy[12] = (mz - (iyy - ixx) * p * q) / izz
    return 0


@numba.njit(cache=True, error_model="numpy")
def rhs(time_s, y, data, ext, work, dy):
    """dy/dt of the state ``y`` at ``time_s`` into ``dy``: the three stages; a status."""
    status = stage_position(time_s, y, data, work)
    if status != 0:
        return status
    if data[_AERO] != AERO_NONE:
        status = stage_air(time_s, y, data, ext, work)
        if status != 0:
            return status
    return stage_derivatives(y, data, ext, work, dy)


@numba.njit(cache=True, error_model="numpy")
def table(time_s, states, data, out):
    """:func:`rhs`'s ``work`` of every row of ``states`` (n, 13) into ``out`` (n, WORK_SIZE).

    For models without external parts; returns the first row whose status is nonzero
    (then rows from it on are not filled), or -1.
    """
    ext = np.zeros(EXT_SIZE)
    dy = np.empty(13)
    for i in range(states.shape[0]):
        work = out[i]
        status = stage_position(time_s[i], states[i], data, work)
        if status == 0:
            status = stage_air(time_s[i], states[i], data, ext, work)
        if status == 0:
            status = stage_derivatives(states[i], data, ext, work, dy)
        if status != 0:
            return i
    return -1


def is_external(data) -> bool:
    """Whether the packed ``data`` has a model the kernel does not evaluate itself."""
    return (data[_AERO] == AERO_EXTERNAL or data[_ATM] == ATM_EXTERNAL
            or data[_WIND] == WIND_EXTERNAL)


def needs_air(data) -> bool:
    """Whether the aerodynamic model of ``data`` needs the air (every model but none)."""
    return data[_AERO] != AERO_NONE


def kinds(data) -> tuple:
    """(aerodynamic, atmosphere, wind) kinds of ``data``, as ints."""
    return int(data[_AERO]), int(data[_ATM]), int(data[_WIND])
