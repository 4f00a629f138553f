"""The engine's right-hand side, compiled: one function for every model of a scenario.

:func:`rhs` evaluates dy/dt of the state ``y = [r_eci, v_eci, q_body_to_eci, omega_body]``
(see :mod:`~trailblazer.motion.integrate`) from one float array ``data`` that
:func:`~trailblazer.motion.kernel_data.pack` builds from a
:class:`~trailblazer.motion.integrate.Simulation`:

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
sound, wind, loads; see :data:`~trailblazer.motion.kernel_data.EXT_SIZE`). :func:`rhs` is
those three stages at once. The adaptive integrator that calls them, compiled with them, is
:mod:`~trailblazer.motion.dop853`.

Every stage returns a status: 0, or ``NON_FINITE`` (a NaN or infinite state),
``OUTSIDE_ATMOSPHERE`` (an altitude the atmosphere refuses), ``ABOVE_TABLE`` (a
total angle above the aerodynamic table) or ``NEGATIVE_DENSITY`` (an external
atmosphere's density); the caller turns it into the engine's error. No fast-math: the
arithmetic is plain IEEE double, written as one would write it in NumPy.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from trailblazer.motion.kernel_data import (  # noqa: F401  (re-exported below)
    A_EXP,
    ABOVE_TABLE,
    AERO,
    AERO_AXISYMMETRIC,
    AERO_DAMPING,
    AERO_DRAG,
    AERO_EXTERNAL,
    AERO_NONE,
    ALPHA,
    ALPHA_LIMIT,
    AREA,
    ATM,
    ATM_EXPONENTIAL,
    ATM_EXTERNAL,
    ATM_HI,
    ATM_LO,
    ATM_VACUUM,
    CA,
    CD,
    CD_MACH,
    CD_TABLE,
    CHORD,
    CLP,
    CMQ,
    CN,
    CNR,
    DAMPED,
    DH,
    DIAMETER,
    DRAG_AREA,
    EXT_SIZE,
    FLAT,
    GM,
    H0,
    IXX,
    IYY,
    IZZ,
    J2,
    LENGTH,
    LNR,
    MACH,
    MASS,
    N_ALPHA,
    N_ATM,
    N_CD,
    N_MACH,
    NEGATIVE_DENSITY,
    NON_FINITE,
    OUTSIDE_ATMOSPHERE,
    RADIUS,
    RHO0,
    SCALE_H,
    SOUND,
    SPAN,
    W_A,
    W_ALPHA,
    W_C,
    W_F,
    W_G,
    W_H,
    W_LAT,
    W_LON,
    W_M,
    W_MACH,
    W_PQR,
    W_RHO,
    W_UVW,
    WE,
    WIND,
    WIND_EXTERNAL,
    WIND_H0,
    WIND_H1,
    WIND_HI,
    WIND_LO,
    WIND_NONE,
    WORK_SIZE,
    XCG,
    XCP,
    W,
    is_external,
    kinds,
    needs_air,
    pack,
)

__all__ = ["pack", "rhs", "stage_position", "stage_air", "stage_derivatives", "table",
           "altitude", "WORK_SIZE", "EXT_SIZE", "NON_FINITE", "OUTSIDE_ATMOSPHERE",
           "ABOVE_TABLE", "NEGATIVE_DENSITY", "W"]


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
    angle = data[WE] * time_s
    cs, sn = math.cos(angle), math.sin(angle)
    xe, ye = cs * y[0] + sn * y[1], -sn * y[0] + cs * y[1]
    return _geodetic(data[RADIUS], data[FLAT], xe, ye, y[2])[2]


@numba.njit(cache=True, error_model="numpy")
def stage_position(time_s, y, data, work):
    """Gravity, body DCM, geodetic position of ``y``: into ``work``; returns a status."""
    for i in range(13):
        if not math.isfinite(y[i]):
            return NON_FINITE
    rx, ry, rz = y[0], y[1], y[2]
    r2 = rx * rx + ry * ry + rz * rz
    k = -data[GM] / (r2 * math.sqrt(r2))
    c = 1.5 * data[J2] * data[RADIUS] ** 2 / r2
    zz = 5.0 * rz * rz / r2
    work[W_G] = k * rx * (1.0 + c * (1.0 - zz))
    work[W_G + 1] = k * ry * (1.0 + c * (1.0 - zz))
    work[W_G + 2] = k * rz * (1.0 + c * (3.0 - zz))
    q0, q1, q2, q3 = y[6], y[7], y[8], y[9]
    norm = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    q0, q1, q2, q3 = q0 / norm, q1 / norm, q2 / norm, q3 / norm
    cm = W_C
    work[cm] = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    work[cm + 1] = 2.0 * (q1 * q2 - q0 * q3)
    work[cm + 2] = 2.0 * (q1 * q3 + q0 * q2)
    work[cm + 3] = 2.0 * (q1 * q2 + q0 * q3)
    work[cm + 4] = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
    work[cm + 5] = 2.0 * (q2 * q3 - q0 * q1)
    work[cm + 6] = 2.0 * (q1 * q3 - q0 * q2)
    work[cm + 7] = 2.0 * (q2 * q3 + q0 * q1)
    work[cm + 8] = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
    angle = data[WE] * time_s
    cs, sn = math.cos(angle), math.sin(angle)
    lat, lon, h = _geodetic(data[RADIUS], data[FLAT], cs * rx + sn * ry, -sn * rx + cs * ry,
                            rz)
    work[W_LAT], work[W_LON], work[W_H] = lat, lon, h
    return 0


@numba.njit(cache=True, error_model="numpy")
def stage_air(time_s, y, data, ext, work):
    """Air-relative velocity and rates (body axes), density and speed of sound: into ``work``.

    Needs :func:`stage_position` first (and ``ext`` filled for an external wind or
    atmosphere). Returns a status.
    """
    we = data[WE]
    cm = W_C
    # angular velocity relative to the air (the rotating planet): omega - C^T (0, 0, we)
    work[W_PQR] = y[10] - we * work[cm + 6]
    work[W_PQR + 1] = y[11] - we * work[cm + 7]
    work[W_PQR + 2] = y[12] - we * work[cm + 8]
    vx, vy, vz = y[3] + we * y[1], y[4] - we * y[0], y[5]        # v - omega_e x r
    h = work[W_H]
    wind = data[WIND]
    if wind != WIND_NONE:
        if wind == WIND_EXTERNAL:
            wn, wea, wd = ext[2], ext[3], ext[4]
        else:
            h0, h1 = data[WIND_H0], data[WIND_H1]
            s = min(max((h - h0) / (h1 - h0), 0.0), 1.0)
            lo, hi = WIND_LO, WIND_HI
            wn = data[lo] + s * (data[hi] - data[lo])
            wea = data[lo + 1] + s * (data[hi + 1] - data[lo + 1])
            wd = data[lo + 2] + s * (data[hi + 2] - data[lo + 2])
        sl, cl = math.sin(work[W_LAT]), math.cos(work[W_LAT])
        so, co = math.sin(work[W_LON]), math.cos(work[W_LON])
        wx = -sl * co * wn - so * wea - cl * co * wd                  # NED -> ECEF
        wy = -sl * so * wn + co * wea - cl * so * wd
        wz = cl * wn - sl * wd
        angle = we * time_s
        cs, sn = math.cos(angle), math.sin(angle)
        vx -= cs * wx - sn * wy                                       # ECEF -> ECI
        vy -= sn * wx + cs * wy
        vz -= wz
    work[W_UVW] = work[cm] * vx + work[cm + 3] * vy + work[cm + 6] * vz       # C^T v
    work[W_UVW + 1] = work[cm + 1] * vx + work[cm + 4] * vy + work[cm + 7] * vz
    work[W_UVW + 2] = work[cm + 2] * vx + work[cm + 5] * vy + work[cm + 8] * vz
    atm = data[ATM]
    if atm == ATM_EXTERNAL:
        work[W_RHO], work[W_A] = ext[0], ext[1]
        return 0 if ext[0] >= 0.0 else NEGATIVE_DENSITY
    lo, hi = data[ATM_LO], data[ATM_HI]
    if h < lo and h < 0.0 and lo <= 0.0:         # held at the range's ends (ambient)
        h = lo
    elif h > hi:
        h = hi
    if not (lo <= h <= hi):
        return OUTSIDE_ATMOSPHERE
    if atm == ATM_VACUUM:
        work[W_RHO], work[W_A] = 0.0, 1.0
    elif atm == ATM_EXPONENTIAL:
        work[W_RHO] = data[RHO0] * math.exp(-h / data[SCALE_H])
        work[W_A] = data[A_EXP]
    else:
        x = (h - data[H0]) / data[DH]
        i = min(int(x), int(data[N_ATM]) - 2)
        s = x - i
        j, k = int(data[LNR]) + i, int(data[SOUND]) + i
        work[W_RHO] = math.exp(data[j] + s * (data[j + 1] - data[j]))
        work[W_A] = data[k] + s * (data[k + 1] - data[k])
    return 0


@numba.njit(cache=True, error_model="numpy")
def _aero_loads(data, work):
    """Aerodynamic force and moment (body axes, about the c.g.) into ``work``; a status."""
    u, v, w = work[W_UVW], work[W_UVW + 1], work[W_UVW + 2]
    p, q, r = work[W_PQR], work[W_PQR + 1], work[W_PQR + 2]
    rho, sound = work[W_RHO], work[W_A]
    cross = math.hypot(v, w)
    speed = math.sqrt(u * u + v * v + w * w)
    work[W_ALPHA] = math.degrees(math.atan2(cross, u))
    work[W_MACH] = speed / sound
    fx = fy = fz = mx = my = mz = 0.0
    kind = data[AERO]
    if kind == AERO_DAMPING or (kind == AERO_DRAG and data[DAMPED] == 1.0):
        k = 0.25 * rho * speed * data[AREA]
        b2, c2 = data[SPAN] ** 2, data[CHORD] ** 2
        mx, my, mz = k * b2 * data[CLP] * p, k * c2 * data[CMQ] * q, k * b2 * data[CNR] * r
    if kind == AERO_DRAG and speed > 0.0:
        n = int(data[N_CD])
        cd = data[CD] if n == 0 else _interp(speed / sound, data, int(data[CD_MACH]),
                                              int(data[CD_TABLE]), n)
        k = -0.5 * rho * speed * data[DRAG_AREA] * cd
        fx, fy, fz = k * u, k * v, k * w
    elif kind == AERO_AXISYMMETRIC and speed > 0.0:
        alpha = work[W_ALPHA]
        if not alpha <= data[ALPHA_LIMIT]:
            return ABOVE_TABLE
        n = int(data[N_ALPHA])
        xp, n_mach = int(data[ALPHA]), int(data[N_MACH])
        if n_mach == 0:
            ca = _interp(alpha, data, xp, int(data[CA]), n)
            cn = _interp(alpha, data, xp, int(data[CN]), n)
            xcp = _interp(alpha, data, xp, int(data[XCP]), n)
        else:
            mp = int(data[MACH])
            mach = min(max(speed / sound, data[mp]), data[mp + n_mach - 1])
            j = 0
            while j < n_mach - 2 and data[mp + j + 1] <= mach:
                j += 1
            s = (mach - data[mp + j]) / (data[mp + j + 1] - data[mp + j])
            lo_ca = _interp(alpha, data, xp, int(data[CA]) + j * n, n)
            lo_cn = _interp(alpha, data, xp, int(data[CN]) + j * n, n)
            lo_xcp = _interp(alpha, data, xp, int(data[XCP]) + j * n, n)
            ca = lo_ca + s * (_interp(alpha, data, xp, int(data[CA]) + (j + 1) * n, n) - lo_ca)
            cn = lo_cn + s * (_interp(alpha, data, xp, int(data[CN]) + (j + 1) * n, n) - lo_cn)
            xcp = lo_xcp + s * (_interp(alpha, data, xp, int(data[XCP]) + (j + 1) * n, n)
                                - lo_xcp)
        qs = 0.5 * rho * speed * speed * data[AREA]
        if cross > 0.0:
            fy, fz = -qs * cn * v / cross, -qs * cn * w / cross
        arm = (data[XCG] - xcp) * data[DIAMETER]      # c.p. along +x from the c.g.
        length = data[LENGTH]
        damping = qs * length * data[CMQ] * length / (2.0 * speed)
        fx = -qs * ca
        my, mz = -arm * fz + damping * q, arm * fy + damping * r
    work[W_F], work[W_F + 1], work[W_F + 2] = fx, fy, fz
    work[W_M], work[W_M + 1], work[W_M + 2] = mx, my, mz
    return 0


@numba.njit(cache=True, error_model="numpy")
def stage_derivatives(y, data, ext, work, dy):
    """dy/dt into ``dy`` from the two earlier stages (and ``ext`` for external loads)."""
    kind = data[AERO]
    if kind == AERO_NONE:
        for i in range(6):
            work[W_F + i] = 0.0
    elif kind == AERO_EXTERNAL:
        for i in range(6):
            work[W_F + i] = ext[5 + i]
    else:
        status = _aero_loads(data, work)
        if status != 0:
            return status
    cm, m = W_C, data[MASS]
    fx, fy, fz = work[W_F], work[W_F + 1], work[W_F + 2]
    mx, my, mz = work[W_M], work[W_M + 1], work[W_M + 2]
    dy[0], dy[1], dy[2] = y[3], y[4], y[5]
    dy[3] = work[W_G] + (work[cm] * fx + work[cm + 1] * fy + work[cm + 2] * fz) / m
    dy[4] = work[W_G + 1] + (work[cm + 3] * fx + work[cm + 4] * fy + work[cm + 5] * fz) / m
    dy[5] = work[W_G + 2] + (work[cm + 6] * fx + work[cm + 7] * fy + work[cm + 8] * fz) / m
    q0, q1, q2, q3, p, q, r = y[6], y[7], y[8], y[9], y[10], y[11], y[12]
    dy[6] = 0.5 * (-q1 * p - q2 * q - q3 * r)
    dy[7] = 0.5 * (q0 * p + q2 * r - q3 * q)
    dy[8] = 0.5 * (q0 * q - q1 * r + q3 * p)
    dy[9] = 0.5 * (q0 * r + q1 * q - q2 * p)
    ixx, iyy, izz = data[IXX], data[IYY], data[IZZ]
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
    if data[AERO] != AERO_NONE:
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
