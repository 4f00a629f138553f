"""Compiled right-hand side of the equations of motion for a body of revolution on a sphere.

:func:`trailblazer.motion.integrate.derivatives` evaluates the equations of motion in
Python floats; for the note's reentries (an :class:`~trailblazer.motion.aero.AxisymmetricTableAero`
with a 1-D table, a :class:`~trailblazer.atmosphere.tabulated.TabulatedAtmosphere`, a
spherical planet, no wind) these two Numba kernels do the same operations in the same
order, so every result is the same double (``benchmarks/bench_engine.py`` counts the
differences against the NumPy form they replaced on every state of the checked runs, and
``tests/test_motion_kernels.py`` checks each piece):

- the three NumPy products of the Python form (the squared norm ``q @ q`` of the
  quaternion, ``c_bi.T @ v`` and ``c_bi @ f`` on 3x3 matrices) are BLAS calls that fuse
  each multiply-add and start from +0; here they are written out as the same chains of
  fused multiply-adds (``_fma``, LLVM's ``llvm.fma``, one rounding), in the order OpenBLAS
  uses on this machine (checked bit for bit against ``np.matmul`` on random matrices with
  zeros of both signs);
- the C library's functions that the Python form calls through ``math`` or ``np.hypot``
  on one number (``exp``, ``cos``, ``sin``, ``atan2``, ``hypot``) are the same C
  functions here (Numba calls the C library; checked against them on random arguments);
- Python's ``math.hypot`` is *not* the C library's (CPython has its own algorithm), so the
  transverse air speed ``math.hypot(v, w)`` is taken in Python between the two kernels.

OpenBLAS chooses its kernels by CPU at run time (this build: DYNAMIC_ARCH, checked on an
AVX-512 Xeon), so on another processor NumPy's own products might round otherwise; then
the compiled and the Python form could differ in the last bit there, and
``python benchmarks/bench_engine.py --primitives`` shows it.

No fast-math, so nothing is reassociated or contracted except the explicit ``_fma``. Any
state off the plain path (non-finite, zero quaternion, at the planet's centre, outside the
atmosphere table, zero airspeed, an angle above the aerodynamic table) returns a nonzero
status, and the caller then evaluates the Python form, which gives its usual result or
error.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import types
from numba.core.extending import intrinsic

__all__ = ["pack", "air_terms", "loads_and_rates", "matvec", "matvec_transposed",
           "squared_norm4"]

# Layout of the packed constants (``pack``): scalars first, then the tables.
_GM, _J2, _J2C, _RADIUS, _WE = 0, 1, 2, 3, 4
_ATM_LO, _ATM_HI, _H0, _DH, _N_ATM = 5, 6, 7, 8, 9
_MASS, _IXX, _IYY, _IZZ = 10, 11, 12, 13
_AREA, _XCG, _DIAMETER, _LENGTH, _CMQ, _ALPHA_LIMIT, _N_ALPHA = 14, 15, 16, 17, 18, 19, 20
_LNR, _SOUND, _ALPHA, _CA, _CN, _XCP = 21, 22, 23, 24, 25, 26   # offsets of the tables
_N_HEADER = 27
# Layout of ``work``, written by air_terms and read by loads_and_rates.
_W_G, _W_C, _W_UVW, _W_PQR, _W_RHO, _W_A = 0, 3, 12, 15, 18, 19
WORK_SIZE = 20
#: Index in ``work`` of the body-axis air velocity (u, v, w).
UVW = _W_UVW


@intrinsic
def _fma(typingctx, a, b, c):
    """a * b + c with one rounding (LLVM ``llvm.fma``)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return sig, codegen


@numba.njit(cache=True, inline="always")
def _dot3(a0, x0, a1, x1, a2, x2):
    """OpenBLAS's 3-term dot of a 3x3 matrix-vector product: +0, then fused in order."""
    return _fma(a2, x2, _fma(a1, x1, _fma(a0, x0, 0.0)))


@numba.njit(cache=True)
def squared_norm4(q0, q1, q2, q3):
    """NumPy's ``q @ q`` of a 4-vector (BLAS ddot: +0, then fused multiply-adds in order)."""
    return _fma(q3, q3, _fma(q2, q2, _fma(q1, q1, _fma(q0, q0, 0.0))))


@numba.njit(cache=True)
def matvec_transposed(c, x):
    """NumPy's ``c.T @ x`` of a C-ordered 3x3 ``c`` (element i: rows 0, 1, 2 of column i)."""
    out = np.empty(3)
    for i in range(3):
        out[i] = _dot3(c[0, i], x[0], c[1, i], x[1], c[2, i], x[2])
    return out


@numba.njit(cache=True)
def matvec(c, x):
    """NumPy's ``c @ x`` of a C-ordered 3x3 ``c`` (element i: columns 1, 0, 2 of row i)."""
    out = np.empty(3)
    for i in range(3):
        out[i] = _dot3(c[i, 1], x[1], c[i, 0], x[0], c[i, 2], x[2])
    return out


def pack(sim) -> np.ndarray:
    """The constants and tables of ``sim`` for the kernels, one float array.

    Each derived constant is computed by the Python expression the Python form evaluates
    (``1.5 * j2 * a**2``, ``alpha_max + 1e-9``), so it is the same double.
    """
    planet, mass, aero, atm = sim.planet, sim.mass, sim.aero, sim.atmosphere
    lnr, sound = atm._lnr, atm._a
    alpha, (ca, cn, xcp) = aero._alpha_list, aero._table_lists
    header = [0.0] * _N_HEADER
    header[_GM], header[_J2] = planet.gm_m3_s2, planet.j2
    header[_J2C] = 1.5 * planet.j2 * planet.equatorial_radius_m**2
    header[_RADIUS], header[_WE] = planet.equatorial_radius_m, planet.rotation_rate_rad_s
    header[_ATM_LO], header[_ATM_HI] = atm.altitude_range_m
    header[_H0], header[_DH], header[_N_ATM] = atm._h0, atm._dh, atm._n
    header[_MASS] = mass.mass_kg
    header[_IXX], header[_IYY], header[_IZZ] = mass.inertia_kg_m2
    header[_AREA], header[_XCG] = aero.reference_area_m2, aero.xcg_over_diameter
    header[_DIAMETER], header[_LENGTH] = aero.diameter_m, aero.reference_length_m
    header[_CMQ], header[_ALPHA_LIMIT] = aero.cmq_per_rad, alpha[-1] + 1e-9
    header[_N_ALPHA] = len(alpha)
    offset = _N_HEADER
    for slot, table in ((_LNR, lnr), (_SOUND, sound), (_ALPHA, alpha), (_CA, ca), (_CN, cn),
                        (_XCP, xcp)):
        header[slot] = offset
        offset += len(table)
    return np.array(header + lnr + sound + alpha + ca + cn + xcp, dtype=float)


@numba.njit(cache=True, error_model="numpy")
def air_terms(time_s, y, data, work):
    """Gravity, body DCM, air-relative velocity and rates, density and speed of sound.

    Writes ``work`` (see the layout above) and returns 0, or a nonzero status for a state
    off the plain path (then nothing is to be read from ``work``).
    """
    for i in range(13):
        if not math.isfinite(y[i]):
            return 1
    rx, ry, rz, vx, vy, vz = y[0], y[1], y[2], y[3], y[4], y[5]
    q0, q1, q2, q3 = y[6], y[7], y[8], y[9]
    # gravity (planet.gravity_components)
    r2 = rx * rx + ry * ry + rz * rz
    rn = math.sqrt(r2)
    if r2 * rn == 0.0:
        return 2
    k = -data[_GM] / (r2 * rn)
    if data[_J2] == 0.0:
        work[_W_G], work[_W_G + 1], work[_W_G + 2] = k * rx, k * ry, k * rz
    else:
        c = data[_J2C] / r2
        zz = 5.0 * rz * rz / r2
        fxy = k * (1.0 + c * (1.0 - zz))
        work[_W_G], work[_W_G + 1] = fxy * rx, fxy * ry
        work[_W_G + 2] = k * rz * (1.0 + c * (3.0 - zz))
    # body DCM (rigidbody.dcm_elements)
    qq = squared_norm4(q0, q1, q2, q3)
    if qq == 0.0:
        return 3
    norm = math.sqrt(qq)
    q0, q1, q2, q3 = q0 / norm, q1 / norm, q2 / norm, q3 / norm
    c0 = 1 - 2 * (q2 * q2 + q3 * q3)
    c1 = 2 * (q1 * q2 - q0 * q3)
    c2 = 2 * (q1 * q3 + q0 * q2)
    c3 = 2 * (q1 * q2 + q0 * q3)
    c4 = 1 - 2 * (q1 * q1 + q3 * q3)
    c5 = 2 * (q2 * q3 - q0 * q1)
    c6 = 2 * (q1 * q3 - q0 * q2)
    c7 = 2 * (q2 * q3 + q0 * q1)
    c8 = 1 - 2 * (q1 * q1 + q2 * q2)
    work[_W_C], work[_W_C + 1], work[_W_C + 2] = c0, c1, c2
    work[_W_C + 3], work[_W_C + 4], work[_W_C + 5] = c3, c4, c5
    work[_W_C + 6], work[_W_C + 7], work[_W_C + 8] = c6, c7, c8
    # air-relative rates and velocity (integrate._air_relative, no wind)
    we = data[_WE]
    work[_W_PQR] = y[10] - we * c6
    work[_W_PQR + 1] = y[11] - we * c7
    work[_W_PQR + 2] = y[12] - we * c8
    va0, va1, va2 = vx + we * ry, vy - we * rx, vz
    work[_W_UVW] = _dot3(c0, va0, c3, va1, c6, va2)
    work[_W_UVW + 1] = _dot3(c1, va0, c4, va1, c7, va2)
    work[_W_UVW + 2] = _dot3(c2, va0, c5, va1, c8, va2)
    # altitude (integrate._altitude, planet.height_from_ecef on a sphere)
    angle = we * time_s
    cs, sn = math.cos(angle), math.sin(angle)
    xe, ye = cs * rx + sn * ry, -sn * rx + cs * ry
    p = math.hypot(xe, ye)
    h = math.sqrt(p * p + rz * rz) - data[_RADIUS]
    # the table's density and speed of sound (tabulated.ambient_density_and_sound)
    lo, hi = data[_ATM_LO], data[_ATM_HI]
    if h < lo and h < 0.0 and lo <= 0.0:
        h = lo
    elif h > hi:
        h = hi
    if not (lo <= h <= hi):
        return 4
    x = (h - data[_H0]) / data[_DH]
    i = min(int(x), int(data[_N_ATM]) - 2)
    w = x - i
    j, s = int(data[_LNR]) + i, int(data[_SOUND]) + i
    work[_W_RHO] = math.exp(data[j] + w * (data[j + 1] - data[j]))
    work[_W_A] = data[s] + w * (data[s + 1] - data[s])
    if not work[_W_RHO] >= 0.0:     # the density guard of derivatives
        return 5
    return 0


@numba.njit(cache=True, inline="always")
def _interp(x, data, xp, fp, n):
    """aero._interp_rows for one row of the 1-D table at offset ``fp`` (grid at ``xp``)."""
    lo, hi = 0, n
    while lo < hi:                      # bisect.bisect_right
        mid = (lo + hi) // 2
        if x < data[xp + mid]:
            hi = mid
        else:
            lo = mid + 1
    j = lo - 1
    if j < 0:
        return data[fp]
    if j >= n - 1:
        return data[fp + n - 1]
    x0, x1 = data[xp + j], data[xp + j + 1]
    if x0 == x:
        return data[fp + j]
    f0, f1 = data[fp + j], data[fp + j + 1]
    slope = (f1 - f0) / (x1 - x0)
    value = slope * (x - x0) + f0
    if value != value:
        value = slope * (x - x1) + f1
        if value != value and f0 == f1:
            value = f0
    return value


@numba.njit(cache=True, error_model="numpy")
def loads_and_rates(y, work, cross, data, dy):
    """dy/dt into ``dy`` from :func:`air_terms`' ``work`` and ``cross = math.hypot(v, w)``.

    Returns 0, or a nonzero status (zero airspeed, an angle outside the table) for which
    the Python form is to be used.
    """
    u, v, w = work[_W_UVW], work[_W_UVW + 1], work[_W_UVW + 2]
    qa, ra = work[_W_PQR + 1], work[_W_PQR + 2]
    density, sound = work[_W_RHO], work[_W_A]
    # AxisymmetricTableAero.loads
    speed = math.sqrt(u * u + cross * cross)
    if speed == 0.0:
        return 1
    alpha_deg = math.degrees(math.atan2(cross, u))
    # the Python form divides speed by sound for the Mach number (unused by a 1-D table)
    if sound == 0.0:
        return 2
    if not alpha_deg <= data[_ALPHA_LIMIT]:     # above the table (raises) or NaN
        return 3
    n = int(data[_N_ALPHA])
    xp = int(data[_ALPHA])
    ca = _interp(alpha_deg, data, xp, int(data[_CA]), n)
    cn = _interp(alpha_deg, data, xp, int(data[_CN]), n)
    xcp = _interp(alpha_deg, data, xp, int(data[_XCP]), n)
    qs = 0.5 * density * speed * speed * data[_AREA]
    if cross > 0.0:
        fy, fz = -qs * cn * v / cross, -qs * cn * w / cross
    else:
        fy = fz = 0.0
    arm = (data[_XCG] - xcp) * data[_DIAMETER]
    length = data[_LENGTH]
    damping = qs * length * data[_CMQ] * length / (2.0 * speed)
    fx = -qs * ca
    mx, my, mz = 0.0, -arm * fz + damping * qa, arm * fy + damping * ra
    # acceleration: gravity + (c_bi @ force) / m
    c = _W_C
    m = data[_MASS]
    dy[0], dy[1], dy[2] = y[3], y[4], y[5]
    dy[3] = work[_W_G] + _dot3(work[c + 1], fy, work[c], fx, work[c + 2], fz) / m
    dy[4] = work[_W_G + 1] + _dot3(work[c + 4], fy, work[c + 3], fx, work[c + 5], fz) / m
    dy[5] = work[_W_G + 2] + _dot3(work[c + 7], fy, work[c + 6], fx, work[c + 8], fz) / m
    # rigidbody.quaternion_derivative_components and angular_acceleration_components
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
