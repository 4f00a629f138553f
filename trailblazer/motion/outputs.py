"""Time histories with the NESC / ANSI/AIAA S-119 variable names (NASA/TM-2015-218675).

:func:`time_history` turns a :class:`~trailblazer.motion.integrate.SimulationResult` into a
``pandas.DataFrame`` whose columns are named and scaled as in the NESC check-case files
(feet, slugs, pound-force, degrees, degrees Rankine), plus our own columns for the total
angle of attack. :data:`COLUMNS` documents each column with its unit.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from trailblazer.atmosphere.tabulated import ambient
from trailblazer.motion import rigidbody
from trailblazer.motion.aero import total_angle_of_attack
from trailblazer.motion.integrate import _FLOAT_LOADS, _air_relative
from trailblazer.motion.planet import (
    dcm_eci_to_ecef,
    dcm_ned_to_ecef,
    geodetic_from_ecef,
    gravity_acceleration,
    gravity_components,
)
from trailblazer.units import FT, KNOT, LBF, LBF_FT2, RANKINE, SLUG_FT3

__all__ = ["COLUMNS", "time_history"]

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


def time_history(result) -> pd.DataFrame:
    """NESC-named time history of a simulation result (see :data:`COLUMNS`)."""
    sim = result.simulation
    planet = sim.planet
    t = np.asarray(result.time_s)
    y = np.asarray(result.state)
    r_eci, v_eci, w = y[:, 0:3], y[:, 3:6], y[:, 10:13]
    c_ie = dcm_eci_to_ecef(planet, t)                                  # (n, 3, 3)
    r_ecef = np.einsum("nij,nj->ni", c_ie, r_eci)
    lat, lon, alt = geodetic_from_ecef(planet, r_ecef)
    c_ne = dcm_ned_to_ecef(lat, lon)                                   # NED -> ECEF
    we = np.array([0.0, 0.0, planet.rotation_rate_rad_s])
    v_rel_eci = v_eci - np.cross(we, r_eci)
    v_ned = np.einsum("nji,nj->ni", c_ne, np.einsum("nij,nj->ni", c_ie, v_rel_eci))
    n = t.size
    # Row by row in Python floats, the operations of air_relative, ambient, the model's
    # forces_and_moments and np.linalg.norm (sqrt of the BLAS dot): the same doubles.
    rows = {key: [] for key in ("c_bi", "gravity", "v_air_body", "air", "loads")}
    fast_loads = type(sim.aero) in _FLOAT_LOADS
    for i, (time_s, state) in enumerate(zip(t.tolist(), y.tolist(), strict=True)):
        try:
            g = np.array(gravity_components(planet, *state[0:3]))
        except ZeroDivisionError:   # at the centre: NumPy's inf and NaN, as before
            g = gravity_acceleration(planet, y[i, 0:3])
        rows["gravity"].append(math.sqrt(g.dot(g)))
        v_b, w_b, c_row, altitude = _air_relative(planet, time_s, y[i], state, sim.wind)
        rows["c_bi"].append(c_row)
        rows["v_air_body"].append(v_b)
        air = ambient(sim.atmosphere, altitude)
        rows["air"].append((air.temperature_K, air.pressure_Pa, air.density_kg_m3,
                            air.speed_of_sound_m_s))
        if fast_loads:
            rows["loads"].append(sim.aero.loads(*v_b, *w_b, air.density_kg_m3,
                                                air.speed_of_sound_m_s))
        else:
            f, m = sim.aero.forces_and_moments(np.array(v_b), np.array(w_b), air)
            rows["loads"].append(tuple(np.asarray(f, dtype=float).tolist())
                                 + tuple(np.asarray(m, dtype=float).tolist()))
    c_bi = np.array(rows["c_bi"]).reshape(n, 3, 3)                     # body -> ECI
    c_bn = np.einsum("nji,njk,nkl->nil", c_ne, c_ie, c_bi)             # body -> NED
    yaw, pitch, roll = rigidbody.euler_321_from_dcm(c_bn)
    gravity = np.array(rows["gravity"], dtype=float)
    temperature, pressure, density, sound = np.array(rows["air"], dtype=float).reshape(n, 4).T
    loads = np.array(rows["loads"], dtype=float).reshape(n, 6)
    force, moment = loads[:, :3], loads[:, 3:]
    v_air_body = np.array(rows["v_air_body"], dtype=float).reshape(n, 3)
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
    return pd.DataFrame(columns)
