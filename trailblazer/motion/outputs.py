"""Time histories with the NESC / ANSI/AIAA S-119 variable names (NASA/TM-2015-218675).

:func:`time_history` turns a :class:`~trailblazer.motion.integrate.SimulationResult` into a
``pandas.DataFrame`` (:func:`time_history_columns`: the same columns as a dict of arrays,
without pandas) whose columns are named and scaled as in the NESC check-case files
(feet, slugs, pound-force, degrees, degrees Rankine), plus our own columns for the total
angle of attack. :data:`COLUMNS` documents each column with its unit.
"""

from __future__ import annotations

import numpy as np

from trailblazer.atmosphere.tabulated import (
    Exponential,
    TabulatedAtmosphere,
    Vacuum,
    ambient,
)
from trailblazer.motion import kernel_data, rigidbody
from trailblazer.motion.aero import total_angle_of_attack
from trailblazer.motion.engine_core import load
from trailblazer.motion.integrate import right_hand_side
from trailblazer.motion.planet import dcm_eci_to_ecef, dcm_ned_to_ecef, geodetic_from_ecef
from trailblazer.units import FT, KNOT, LBF, LBF_FT2, RANKINE, SLUG_FT3

__all__ = ["COLUMNS", "time_history", "time_history_columns"]

#: Column name -> description with unit of the :func:`time_history` table.
COLUMNS = {
    "time": "simulation time, s",
    "eiPosition_ft_X": "position in the inertial (ECI) frame, x, ft",
    "eiPosition_ft_Y": "position in the inertial (ECI) frame, y, ft",
    "eiPosition_ft_Z": "position in the inertial (ECI) frame, z, ft",
    "gePosition_ft_X": "position in the Earth-fixed (ECEF) frame, x, ft",
    "gePosition_ft_Y": "position in the Earth-fixed (ECEF) frame, y, ft",
    "gePosition_ft_Z": "position in the Earth-fixed (ECEF) frame, z, ft",
    "eiVelocity_ft_s_X": "inertial velocity, ECI x, ft/s",
    "eiVelocity_ft_s_Y": "inertial velocity, ECI y, ft/s",
    "eiVelocity_ft_s_Z": "inertial velocity, ECI z, ft/s",
    "feVelocity_ft_s_X": "velocity relative to the Earth, local north, ft/s",
    "feVelocity_ft_s_Y": "velocity relative to the Earth, local east, ft/s",
    "feVelocity_ft_s_Z": "velocity relative to the Earth, local down, ft/s",
    "altitudeMsl_ft": "height above the ellipsoid (sphere), ft",
    "longitude_deg": "longitude, deg",
    "latitude_deg": "geodetic latitude, deg",
    "localGravity_ft_s2": "|gravitational acceleration| (no centrifugal part), ft/s^2",
    "eulerAngle_deg_Yaw": "yaw angle of the body relative to local NED (3-2-1), deg",
    "eulerAngle_deg_Pitch": "pitch angle of the body relative to local NED (3-2-1), deg",
    "eulerAngle_deg_Roll": "roll angle of the body relative to local NED (3-2-1), deg",
    "bodyAngularRateWrtEi_deg_s_Roll": "body roll rate p relative to inertial space, deg/s",
    "bodyAngularRateWrtEi_deg_s_Pitch": "body pitch rate q relative to inertial space, deg/s",
    "bodyAngularRateWrtEi_deg_s_Yaw": "body yaw rate r relative to inertial space, deg/s",
    "altitudeRateWrtMsl_ft_min": "rate of climb, ft/min",
    "speedOfSound_ft_s": "ambient speed of sound, ft/s",
    "airDensity_slug_ft3": "ambient density, slug/ft^3",
    "ambientPressure_lbf_ft2": "ambient pressure, lbf/ft^2",
    "ambientTemperature_dgR": "ambient temperature, deg R",
    "aero_bodyForce_lbf_X": "aerodynamic force, body x, lbf",
    "aero_bodyForce_lbf_Y": "aerodynamic force, body y, lbf",
    "aero_bodyForce_lbf_Z": "aerodynamic force, body z, lbf",
    "aero_bodyMoment_ftlbf_L": "aerodynamic rolling moment about the c.g., ft lbf",
    "aero_bodyMoment_ftlbf_M": "aerodynamic pitching moment about the c.g., ft lbf",
    "aero_bodyMoment_ftlbf_N": "aerodynamic yawing moment about the c.g., ft lbf",
    "mach": "Mach number of the air-relative velocity, 1",
    "dynamicPressure_lbf_ft2": "dynamic pressure of the air-relative velocity, lbf/ft^2",
    "trueAirspeed_nmi_h": "true airspeed (speed relative to the air, wind included), knots",
    "totalAngleOfAttack_deg": "total angle of attack (the note's total yaw angle) of the "
                              "air-relative velocity, deg",
}


def _work_rows(sim, t, y):
    """The kernel's ``work`` (gravity, DCM, air, loads; :class:`~trailblazer.motion.kernel_data.W`)
    of every row, (n, WORK_SIZE): one compiled loop, or row by row for external models."""
    data = kernel_data.pack(sim)
    out = np.zeros((t.size, kernel_data.WORK_SIZE))
    if not kernel_data.is_external(data):
        bad = load().table(np.ascontiguousarray(t, dtype=float),
                           np.ascontiguousarray(y, dtype=float), data, out)
        if bad >= 0:        # the engine's error for that row (SimulationError, ValueError)
            right_hand_side(sim, air=True)(t[bad], y[bad])
        return out
    f = right_hand_side(sim, air=True)
    for i in range(t.size):
        f(t[i], y[i])
        out[i] = f.work
    return out


def _temperature_pressure(atmosphere, altitude_m):
    """Ambient temperature (K) and pressure (Pa) at each altitude, as :func:`ambient`."""
    h = np.asarray(altitude_m, dtype=float)
    if type(atmosphere) is Vacuum:
        return np.zeros_like(h), np.zeros_like(h)
    lo, hi = atmosphere.altitude_range_m
    held = np.where((h < lo) & (h < 0.0) & (lo <= 0.0), lo, np.minimum(h, hi))
    if type(atmosphere) is Exponential:
        if np.any(held < lo):
            ambient(atmosphere, float(h[np.argmax(held < lo)]))    # raises its error
        rho = atmosphere.density(held)
        return np.full_like(h, atmosphere.temperature_K), rho * atmosphere._rt
    if isinstance(atmosphere, TabulatedAtmosphere) \
            and type(atmosphere).__call__ is TabulatedAtmosphere.__call__:
        if np.any(held < lo):
            ambient(atmosphere, float(h[np.argmax(held < lo)]))    # raises its error
        x = (held - atmosphere._h0) / atmosphere._dh
        i = np.minimum(x.astype(int), atmosphere._n - 2)
        w = x - i
        temp, lnp = np.asarray(atmosphere._t), np.asarray(atmosphere._lnp)
        return (temp[i] + w * (temp[i + 1] - temp[i]),
                np.exp(lnp[i] + w * (lnp[i + 1] - lnp[i])))
    states = [ambient(atmosphere, float(x)) for x in h]
    return (np.array([s.temperature_K for s in states], dtype=float),
            np.array([s.pressure_Pa for s in states], dtype=float))


def time_history(result):
    """NESC-named time history of a simulation result (see :data:`COLUMNS`).

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`time_history_columns`, in that order.
    """
    import pandas as pd

    return pd.DataFrame(time_history_columns(result))


def time_history_columns(result) -> dict:
    """The columns of :func:`time_history` as a dict of name to float array (no pandas).

    Vectorised: the frames in NumPy, the gravity, air and loads of every row by the
    engine's kernel in one compiled loop, so the table's cost is linear in its rows.
    """
    sim = result.simulation
    planet = sim.planet
    t = np.ascontiguousarray(result.time_s, dtype=float)
    y = np.ascontiguousarray(result.state, dtype=float)
    r_eci, v_eci, w = y[:, 0:3], y[:, 3:6], y[:, 10:13]
    c_ie = dcm_eci_to_ecef(planet, t)                                  # (n, 3, 3)
    r_ecef = np.einsum("nij,nj->ni", c_ie, r_eci)
    lat, lon, alt = geodetic_from_ecef(planet, r_ecef)
    c_ne = dcm_ned_to_ecef(lat, lon)                                   # NED -> ECEF
    we = np.array([0.0, 0.0, planet.rotation_rate_rad_s])
    v_rel_eci = v_eci - np.cross(we, r_eci)
    v_ned = np.einsum("nji,nj->ni", c_ne, np.einsum("nij,nj->ni", c_ie, v_rel_eci))
    n = t.size
    work = _work_rows(sim, t, y)
    W = kernel_data.W
    c_bi = work[:, W.C:W.C + 9].reshape(n, 3, 3)                      # body -> ECI
    c_bn = np.einsum("nji,njk,nkl->nil", c_ne, c_ie, c_bi)             # body -> NED
    yaw, pitch, roll = rigidbody.euler_321_from_dcm(c_bn)
    gravity = np.linalg.norm(work[:, W.G:W.G + 3], axis=1)
    density, sound = work[:, W.RHO], work[:, W.A]
    temperature, pressure = _temperature_pressure(sim.atmosphere, work[:, W.H])
    force, moment = work[:, W.F:W.F + 3], work[:, W.M:W.M + 3]
    v_air_body = work[:, W.UVW:W.UVW + 3]
    airspeed = np.linalg.norm(v_air_body, axis=1)
    columns = {
        "time": t,
        **{f"eiPosition_ft_{a}": r_eci[:, k] / FT for k, a in enumerate("XYZ")},
        **{f"gePosition_ft_{a}": r_ecef[:, k] / FT for k, a in enumerate("XYZ")},
        **{f"eiVelocity_ft_s_{a}": v_eci[:, k] / FT for k, a in enumerate("XYZ")},
        **{f"feVelocity_ft_s_{a}": v_ned[:, k] / FT for k, a in enumerate("XYZ")},
        "altitudeMsl_ft": alt / FT,
        "longitude_deg": np.degrees(lon),
        "latitude_deg": np.degrees(lat),
        "localGravity_ft_s2": gravity / FT,
        "eulerAngle_deg_Yaw": np.degrees(yaw),
        "eulerAngle_deg_Pitch": np.degrees(pitch),
        "eulerAngle_deg_Roll": np.degrees(roll),
        "bodyAngularRateWrtEi_deg_s_Roll": np.degrees(w[:, 0]),
        "bodyAngularRateWrtEi_deg_s_Pitch": np.degrees(w[:, 1]),
        "bodyAngularRateWrtEi_deg_s_Yaw": np.degrees(w[:, 2]),
        "altitudeRateWrtMsl_ft_min": -v_ned[:, 2] / FT * 60.0,
        "speedOfSound_ft_s": sound / FT,
        "airDensity_slug_ft3": density / SLUG_FT3,
        "ambientPressure_lbf_ft2": pressure / LBF_FT2,
        "ambientTemperature_dgR": temperature / RANKINE,
        **{f"aero_bodyForce_lbf_{a}": force[:, k] / LBF for k, a in enumerate("XYZ")},
        **{f"aero_bodyMoment_ftlbf_{a}": moment[:, k] / (LBF * FT)
           for k, a in enumerate("LMN")},
        "mach": airspeed / sound,
        "dynamicPressure_lbf_ft2": 0.5 * density * airspeed**2 / LBF_FT2,
        "trueAirspeed_nmi_h": airspeed / KNOT,
        "totalAngleOfAttack_deg": np.degrees(total_angle_of_attack(v_air_body)),
    }
    return columns
