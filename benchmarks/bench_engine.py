"""Bit-identity check and timing of the 6-DOF engine's right-hand side.

Plain script (no asserts on time)::

    python benchmarks/bench_engine.py                      # compare with the reference
    python benchmarks/bench_engine.py --old-root ../old-checkout  # also time an old one
    python benchmarks/bench_engine.py --primitives         # also the kernels' pieces
    python benchmarks/bench_engine.py --write-reference    # only from unmodified code

The engine (:mod:`trailblazer.motion.integrate`) must give the same doubles after any
speed-up. This script runs

- the reentries of notebook 08 (models 1 and 2, Table I damping and none, to the ground at
  rtol 1e-8, on the primary reading's theory table, as ``reentry.run_case`` builds them),
  and the notebook's sensitivity variants of model 1 (to 75 000 ft; some stop on a guard or
  the 30-deg table limit, and then the error and its message are what is compared);
- every scenario file of ``scenarios/`` (the NESC check-cases 1-9 of the tests, the
  closed-form checks and the Trailblazer scenarios);
- the right-hand side :func:`~trailblazer.motion.integrate.derivatives` itself on every
  output row of those runs (and on the rows with the quaternion scaled off unit length),
  and its error messages (non-finite state, negative density, angle above the table);
- the same right-hand side, and the compiled one ``simulate`` uses where it applies
  (:mod:`trailblazer.motion.kernels`), against the NumPy form they replaced
  (``numpy_derivatives`` below, the code of e9e4d70) on those rows and on randomly
  perturbed copies of them, counting the states whose result (array bytes, or error and
  message) differs;
- with ``--primitives``, the kernels' pieces on 10^6 random inputs each: their 3x3
  products and ``q @ q`` against NumPy's calls, the C-library functions Numba compiles
  against ``math`` and ``np.hypot``;

and writes the SHA-256 of every output array (time, state, the NESC time history's
columns, the right-hand sides), the function-evaluation count and the status into
``bench_engine_reference.json`` (``--write-reference``, made from the unmodified engine of
main at e9e4d70), or compares them with it and counts the differences (the goal is none).
It also reports the time of each group of runs (``simulate``), of their time histories
(``outputs.time_history``) and of one call of ``derivatives`` and of the right-hand side
``simulate`` uses; with
``--old-root`` the same timings are taken first with the package of that checkout (in a
subprocess) and the old/new ratios printed. Times depend on the load of the machine:
compare ratios taken in the same session.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = Path(__file__).resolve().parent / "bench_engine_reference.json"
RTOL = 1e-8                         # notebook 08's full build
VARIANT_FLOOR_FT = 75000.0          # notebook 08's sensitivity variants
RHS_TIMING_ROWS = 4000              # rows of the model 1 damped run timed in derivatives
PERTURBED_COPIES = 2                # perturbed copies of each output row for the NumPy form


# ---------------------------------------------------------------------------------------
# The NumPy form of the right-hand side that the float form replaced (main at e9e4d70:
# integrate.derivatives, air_relative and _altitude, planet.gravity_acceleration and
# height_from_ecef, rigidbody's quaternion functions, tabulated.ambient and
# TabulatedAtmosphere.__call__, the forces_and_moments of RateDamping, Drag and
# AxisymmetricTableAero), kept to count differences on states no reference file holds.

def _np_gravity(planet, r):
    x, y, z = r
    r2 = x * x + y * y + z * z
    rn = math.sqrt(r2)
    k = -planet.gm_m3_s2 / (r2 * rn)
    if planet.j2 == 0.0:
        return np.array([k * x, k * y, k * z])
    c = 1.5 * planet.j2 * planet.equatorial_radius_m**2 / r2
    zz = 5.0 * z * z / r2
    fxy = k * (1.0 + c * (1.0 - zz))
    return np.array([fxy * x, fxy * y, k * z * (1.0 + c * (3.0 - zz))])


def _np_height(planet, r):
    from trailblazer.motion.planet import geodetic_from_ecef

    if planet.flattening == 0.0:
        p = np.hypot(r[0], r[1])
        return float(np.sqrt(p * p + r[2] * r[2]) - planet.equatorial_radius_m)
    return float(geodetic_from_ecef(planet, r)[2])


def _np_altitude(planet, time_s, r_eci):
    angle = planet.rotation_rate_rad_s * time_s
    c, s = math.cos(angle), math.sin(angle)
    r_ecef = (c * r_eci[0] + s * r_eci[1], -s * r_eci[0] + c * r_eci[1], r_eci[2])
    return _np_height(planet, r_ecef)


def _np_dcm(q):
    q = np.asarray(q, dtype=float)
    q0, q1, q2, q3 = q / np.sqrt(q @ q)
    return np.array([
        [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
        [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)],
    ])


def _np_air_relative(planet, time_s, y, wind=None):
    from trailblazer.motion.planet import dcm_ned_to_ecef, geodetic_from_ecef

    r, v, q, w = y[0:3], y[3:6], y[6:10], y[10:13]
    c_bi = _np_dcm(q)
    we = planet.rotation_rate_rad_s
    v_air = np.array([v[0] + we * r[1], v[1] - we * r[0], v[2]])
    omega_air_body = w - we * c_bi[2, :]
    if wind is None:
        return c_bi.T @ v_air, omega_air_body, c_bi, _np_altitude(planet, time_s, r)
    angle = we * time_s
    c, s = math.cos(angle), math.sin(angle)
    r_ecef = (c * r[0] + s * r[1], -s * r[0] + c * r[1], r[2])
    lat, lon, altitude = (float(x) for x in geodetic_from_ecef(planet, r_ecef))
    w_ecef = dcm_ned_to_ecef(lat, lon) @ np.asarray(wind(altitude), dtype=float)
    v_air = v_air - np.array([c * w_ecef[0] - s * w_ecef[1], s * w_ecef[0] + c * w_ecef[1],
                              w_ecef[2]])
    return c_bi.T @ v_air, omega_air_body, c_bi, altitude


def _np_ambient(atmosphere, altitude_m):
    from trailblazer.atmosphere.tabulated import AmbientState, TabulatedAtmosphere

    low, high = getattr(atmosphere, "altitude_range_m", (-math.inf, math.inf))
    if altitude_m < low and altitude_m < 0.0 and low <= 0.0:
        altitude_m = low
    elif altitude_m > high:
        altitude_m = high
    if type(atmosphere).__call__ is not TabulatedAtmosphere.__call__:
        return atmosphere(altitude_m)
    self = atmosphere
    h = float(altitude_m)
    lo, hi = self.altitude_range_m
    if not (lo <= h <= hi):
        raise ValueError(
            f"altitude_m must be in [{lo:.0f}, {hi:.0f}] m for atmosphere {self.name!r}, "
            f"got {h:.1f} m"
        )
    x = (h - self._h0) / self._dh
    i = min(int(x), self._n - 2)
    w = x - i
    t, a, lnp, lnr = self._t, self._a, self._lnp, self._lnr
    return AmbientState(
        t[i] + w * (t[i + 1] - t[i]),
        math.exp(lnp[i] + w * (lnp[i + 1] - lnp[i])),
        math.exp(lnr[i] + w * (lnr[i + 1] - lnr[i])),
        a[i] + w * (a[i + 1] - a[i]),
    )


def _np_rate_damping(self, velocity_air_body, omega_air_body, air):
    u, v, w = velocity_air_body
    speed = math.sqrt(u * u + v * v + w * w)
    k = 0.25 * air.density_kg_m3 * speed * self.reference_area_m2
    p, q, r = omega_air_body
    b2, c2 = self.span_m ** 2, self.chord_m ** 2
    moment = np.array([k * b2 * self.clp_per_rad * p, k * c2 * self.cmq_per_rad * q,
                       k * b2 * self.cnr_per_rad * r])
    return np.zeros(3), moment


def _np_drag(self, velocity_air_body, omega_air_body, air):
    u, v, w = velocity_air_body
    speed = math.sqrt(u * u + v * v + w * w)
    if self.damping is None:
        moment = np.zeros(3)
    else:
        moment = _np_rate_damping(self.damping, velocity_air_body, omega_air_body, air)[1]
    if speed == 0.0:
        return np.zeros(3), moment
    cd = self.drag_coefficient(speed / air.speed_of_sound_m_s)
    k = -0.5 * air.density_kg_m3 * speed * self.reference_area_m2 * cd
    return np.array([k * u, k * v, k * w]), moment


def _np_coefficients(self, alpha_deg, mach=None):
    from trailblazer.motion.aero import _interp_rows

    a = float(alpha_deg)
    if a > self._alpha[-1] + 1e-9:
        raise ValueError(
            f"total angle of attack {a:.3f} deg is above the aerodynamic table "
            f"(max {self._alpha[-1]:.1f} deg)"
        )
    if self.mach is None:
        return _interp_rows(a, self._alpha_list, self._table_lists)
    m = min(max(float(mach), self.mach[0]), self.mach[-1])
    j = int(np.searchsorted(self.mach, m, side="right")) - 1
    j = min(max(j, 0), len(self.mach) - 2)
    w = (m - self.mach[j]) / (self.mach[j + 1] - self.mach[j])
    out = []
    for t in self._tables:
        lo = np.interp(a, self._alpha, t[j])
        hi = np.interp(a, self._alpha, t[j + 1])
        out.append(float(lo + w * (hi - lo)))
    return tuple(out)


def _np_table(self, velocity_air_body, omega_air_body, air):
    u, v, w = velocity_air_body
    cross = math.hypot(v, w)
    speed = math.sqrt(u * u + cross * cross)
    if speed == 0.0:
        return np.zeros(3), np.zeros(3)
    alpha_deg = math.degrees(math.atan2(cross, u))
    mach = speed / air.speed_of_sound_m_s
    ca, cn, xcp = _np_coefficients(self, alpha_deg, mach)
    qs = 0.5 * air.density_kg_m3 * speed * speed * self.reference_area_m2
    if cross > 0.0:
        fy, fz = -qs * cn * v / cross, -qs * cn * w / cross
    else:
        fy = fz = 0.0
    arm = (self.xcg_over_diameter - xcp) * self.diameter_m
    length = self.reference_length_m
    damping = qs * length * self.cmq_per_rad * length / (2.0 * speed)
    _, q, r = omega_air_body
    moment = np.array([0.0, -arm * fz + damping * q, arm * fy + damping * r])
    return np.array([-qs * ca, fy, fz]), moment


def _np_forces_and_moments(aero, v_air_body, omega_air_body, air):
    from trailblazer.motion.aero import AxisymmetricTableAero, Drag, RateDamping

    form = {RateDamping: _np_rate_damping, Drag: _np_drag,
            AxisymmetricTableAero: _np_table}.get(type(aero))
    if form is None:
        return aero.forces_and_moments(v_air_body, omega_air_body, air)
    return form(aero, v_air_body, omega_air_body, air)


def numpy_derivatives(time_s, y, sim):
    """The right-hand side as main at e9e4d70 computed it (NumPy arrays and scalars)."""
    from trailblazer.motion.integrate import SimulationError

    if not np.all(np.isfinite(y)):
        raise SimulationError(f"non-finite state at t = {time_s:.6f} s: {y.tolist()}")
    r, q, w = y[0:3], y[6:10], y[10:13]
    mass = sim.mass
    acceleration = _np_gravity(sim.planet, r)
    if sim.aero.needs_atmosphere:
        v_air_body, omega_air_body, c_bi, altitude = _np_air_relative(sim.planet, time_s, y,
                                                                      sim.wind)
        air = _np_ambient(sim.atmosphere, altitude)
        if not air.density_kg_m3 >= 0.0:
            raise SimulationError(
                f"atmosphere {getattr(sim.atmosphere, 'name', '?')} returned density "
                f"{air.density_kg_m3} at altitude {altitude:.1f} m (t = {time_s:.6f} s)"
            )
        force, moment = _np_forces_and_moments(sim.aero, v_air_body, omega_air_body, air)
        acceleration = acceleration + c_bi @ force / mass.mass_kg
    else:
        moment = (0.0, 0.0, 0.0)
    q0, q1, q2, q3 = q
    p, r_q, r_ = w
    ixx, iyy, izz = mass.inertia_kg_m2
    mx, my, mz = moment
    dy = np.empty(13)
    dy[0:3] = y[3:6]
    dy[3:6] = acceleration
    dy[6:10] = 0.5 * np.array([-q1 * p - q2 * r_q - q3 * r_, q0 * p + q2 * r_ - q3 * r_q,
                               q0 * r_q - q1 * r_ + q3 * p, q0 * r_ + q1 * r_q - q2 * p])
    dy[10:13] = np.array([(mx - (izz - iyy) * r_q * r_) / ixx, (my - (ixx - izz) * r_ * p) / iyy,
                          (mz - (iyy - ixx) * p * r_q) / izz])
    return dy


def _outcome(function, time_s, y, sim):
    """``function(time_s, y, sim)`` as bytes: the array, or the error's type and message."""
    try:
        return np.asarray(function(time_s, y, sim)).tobytes()
    except Exception as exc:
        return f"{type(exc).__name__}: {exc}".encode()


def simulate_rhs(sim, derivatives):
    """The right-hand side ``simulate`` hands to solve_ivp for ``sim``: the compiled one
    (``integrate._compiled``) where it applies, else ``derivatives`` (also for old code)."""
    from trailblazer.motion import integrate

    compiled = getattr(integrate, "_compiled", None)
    return (compiled(sim) if compiled is not None else None) or derivatives


def compare_with_numpy_form(sim, result, functions, rng) -> dict:
    """States compared and differences of each of ``functions`` against numpy_derivatives.

    The states: every output row as is, with the quaternion off unit length, and
    ``PERTURBED_COPIES`` copies with each component moved by a random 1e-7 relative.
    ``functions`` maps a name to a right-hand side; returns {name: [compared, differ]}.
    """
    rows = np.asarray(result.state)
    states = [rows]
    skew = rows.copy()
    skew[:, 6:10] *= 1.0 + 2.0 ** -20
    states.append(skew)
    for _ in range(PERTURBED_COPIES):
        states.append(rows * (1.0 + 1e-7 * rng.standard_normal(rows.shape)))
    counts = {name: [0, 0] for name in functions}
    for block in states:
        for t, y in zip(result.time_s.tolist(), block, strict=True):
            expected = _outcome(numpy_derivatives, t, y, sim)
            for name, function in functions.items():
                counts[name][0] += 1
                counts[name][1] += _outcome(function, t, y, sim) != expected
    return counts


def _time_per_call(function, sim, result) -> float:
    """Best of 5 mean time of one call of ``function`` over the first rows, us."""
    t = result.time_s[:RHS_TIMING_ROWS].tolist()
    y = list(result.state[:RHS_TIMING_ROWS])
    best = np.inf
    for _ in range(5):
        start = time.perf_counter()
        for ti, yi in zip(t, y, strict=True):
            function(ti, yi, sim)
        best = min(best, time.perf_counter() - start)
    return 1e6 * best / len(t)


PRIMITIVE_SAMPLES = 1_000_000


def check_primitives(n=PRIMITIVE_SAMPLES, seed=20261216) -> dict:
    """Differences of the kernels' pieces from what the Python form calls, on ``n`` inputs.

    The products against NumPy's own calls one by one (``c.T @ x``, ``c @ x`` on a fresh
    C-ordered 3x3 matrix, ``q @ q`` on a 4-vector), with random magnitudes and a third of
    the entries zeros of either sign; the C-library functions compiled by Numba against
    ``math`` (exp, cos, sin, atan2, degrees) and ``np.hypot``. Returns {piece: differ}.
    """
    import numba

    from trailblazer.motion import kernels

    @numba.njit
    def libm(a, b):
        out = np.empty((6, a.size))
        for i in range(a.size):
            out[0, i], out[1, i] = math.exp(a[i] * 1e-3), math.cos(a[i])
            out[2, i], out[3, i] = math.sin(a[i]), math.atan2(abs(b[i]), a[i])
            out[4, i], out[5, i] = math.degrees(a[i]), math.hypot(a[i], b[i])
        return out

    rng = np.random.default_rng(seed)
    mats = rng.standard_normal((n, 3, 3)) * 10.0 ** rng.integers(-4, 5, (n, 3, 3))
    vecs = rng.standard_normal((n, 4)) * 10.0 ** rng.integers(-4, 5, (n, 4))
    for a in (mats, vecs):
        zero = rng.random(a.shape) < 1 / 3
        a[zero] = np.where(rng.random(a.shape) < 0.5, 0.0, -0.0)[zero]
    counts = {"c.T @ x": 0, "c @ x": 0, "q @ q": 0}
    for c, q in zip(mats, vecs, strict=True):
        x = q[:3].copy()
        counts["c.T @ x"] += (c.T @ x).tobytes() != kernels.matvec_transposed(c, x).tobytes()
        counts["c @ x"] += (c @ x).tobytes() != kernels.matvec(c, x).tobytes()
        counts["q @ q"] += np.float64(q @ q).tobytes() != np.float64(
            kernels.squared_norm4(q[0], q[1], q[2], q[3])).tobytes()
    a = rng.standard_normal(n) * 10.0 ** rng.uniform(-4, 4, n)
    b = rng.standard_normal(n) * 10.0 ** rng.uniform(-4, 4, n)
    out = libm(a, b)
    a_list, b_list = a.tolist(), b.tolist()
    python = {
        "exp": [math.exp(x * 1e-3) for x in a_list],
        "cos": [math.cos(x) for x in a_list], "sin": [math.sin(x) for x in a_list],
        "atan2": [math.atan2(abs(y), x) for x, y in zip(a_list, b_list, strict=True)],
        "degrees": [math.degrees(x) for x in a_list],
        "np.hypot": [float(np.hypot(x, y)) for x, y in zip(a_list, b_list, strict=True)],
    }
    for row, (name, values) in enumerate(python.items()):
        counts[name] = int(np.count_nonzero(out[row].view(np.int64)
                                            != np.array(values).view(np.int64)))
    return counts


def _digest(array) -> str:
    a = np.ascontiguousarray(np.asarray(array))
    h = hashlib.sha256()
    h.update(f"{a.dtype.str}{a.shape}".encode())
    h.update(a.tobytes())
    return h.hexdigest()


def _record_result(result, table) -> dict:
    """Hashes of one SimulationResult and of its NESC time history ``table``."""
    return {"time_s": _digest(result.time_s), "state": _digest(result.state),
            "nfev": int(result.n_function_evaluations), "status": result.status,
            "rows": int(result.time_s.size),
            "history": {c: _digest(table[c].to_numpy()) for c in table.columns}}


def _rhs_record(sim, result, derivatives) -> dict:
    """Hashes of derivatives() on every output row, as is and with |q| != 1."""
    rows = np.asarray(result.state)
    skew = rows.copy()
    skew[:, 6:10] *= 1.0 + 2.0 ** -20
    out = {}
    for name, states in (("rhs_rows", rows), ("rhs_rows_skew_q", skew)):
        values = []
        for t, y in zip(result.time_s, states, strict=True):
            try:
                values.append(derivatives(float(t), y, sim))
            except Exception as exc:   # a trial state beyond the table: keep the message
                values.append(np.full(13, np.nan))
                out.setdefault(f"{name}_errors", []).append(f"{type(exc).__name__}: {exc}")
        out[name] = _digest(np.array(values))
    return out


def _reentry_cases():
    """(name, simulation factory) of notebook 08's runs, built as reentry.run_case does."""
    from trailblazer.note import reentry
    from trailblazer.note.conditions import cn_slope_factor
    from trailblazer.note.study import afterbody
    from trailblazer.note.study.register import primary_point, reading_value

    primary = primary_point()
    theory = {m: afterbody.motion_table(m, primary["boundary_reading"],
                                        reading_value("lip_radius", primary["lip_radius"]))
              for m in reentry.MODELS}

    def sim(model, *, cn_factor=None, cmq_per_rad=None, yawing_velocity_rad_s=None,
            diameter_ft=None, altitude_floor_ft=reentry.GROUND_FLOOR_FT):
        inputs = reentry.table1_inputs(model)
        factor = cn_slope_factor(model) if cn_factor is None else cn_factor
        aero = reentry.motion_aero(
            inputs, reentry.line_aero_table(theory[model], factor),
            theory[model]["base_diameter_ft"] if diameter_ft is None else diameter_ft,
            cmq_per_rad=cmq_per_rad)
        return reentry.reentry_simulation(inputs, aero, altitude_floor_ft=altitude_floor_ft,
                                          rtol=RTOL, output_step_s=0.005,
                                          yawing_velocity_rad_s=yawing_velocity_rad_s)

    base = reentry.table1_inputs("model1")
    m2 = reentry.table1_inputs("model2")
    main = [(f"reentry {m} {case}", (lambda m=m, kw=kw: sim(m, **kw)))
            for m in reentry.MODELS
            for case, kw in (("damped", {}), ("undamped", {"cmq_per_rad": 0.0}))]
    floor = {"altitude_floor_ft": VARIANT_FLOOR_FT}
    variants = [
        ("CN factor 1.0", "model1", {"cn_factor": 1.0}),
        ("CN factor 0.4", "model1", {"cn_factor": 0.4}),
        ("CN factor 0.6", "model1", {"cn_factor": 0.6}),
        ("Cmq x 2", "model1", {"cmq_per_rad": 2 * base.cmq_per_rad}),
        ("yawing velocity flipped", "model1",
         {"yawing_velocity_rad_s": -base.yawing_velocity_rad_s}),
        ("swap yawing velocity and Cmq", "model1",
         {"yawing_velocity_rad_s": base.cmq_per_rad, "cmq_per_rad": base.yawing_velocity_rad_s}),
        ("base diameter 1.60 ft", "model1", {"diameter_ft": 1.60}),
        ("swap yawing velocity and Cmq", "model2",
         {"yawing_velocity_rad_s": m2.cmq_per_rad, "cmq_per_rad": m2.yawing_velocity_rad_s}),
    ]
    variant_cases = [(f"variant {m} {label}", (lambda m=m, kw=kw: sim(m, **kw, **floor)))
                     for label, m, kw in variants]
    return {"theory": {m: {k: _digest(v) for k, v in theory[m].items()
                           if isinstance(v, np.ndarray)} for m in theory},
            "groups": {"reentry": main, "variants": variant_cases}}


def _scenario_cases():
    from trailblazer.motion.scenario import load_scenario

    return [(f"scenario {p.stem}", (lambda p=p: load_scenario(p)))
            for p in sorted((ROOT / "scenarios").glob("*.toml"))]


def _error_messages(rhs_of, sim) -> dict:
    """The messages of the guards of ``rhs_of(sim)`` (part of derivatives' behaviour)."""
    import dataclasses

    from trailblazer.atmosphere.tabulated import AmbientState
    from trailblazer.motion.integrate import initial_state_vector

    class NegativeAir:
        name = "negative"
        altitude_range_m = (-1e4, 1e6)

        def __call__(self, altitude_m):
            return AmbientState(200.0, 1.0, -1e-3, 300.0)

    y0 = initial_state_vector(sim.planet, sim.initial)
    out = {}
    nan = y0.copy()
    nan[4] = np.nan
    tries = {"non-finite": (sim, nan),
             "negative density": (dataclasses.replace(sim, atmosphere=NegativeAir()), y0)}
    steep = y0.copy()                       # body axis turned 90 deg from the velocity
    steep[6:10] = (np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0)
    tries["above the table"] = (sim, steep)
    for key, (s, y) in tries.items():
        try:
            rhs_of(s)(1.25, y, s)
            out[key] = "no error"
        except Exception as exc:
            out[key] = f"{type(exc).__name__}: {exc}"
    return out


def run(record: bool) -> dict:
    """Run every case; return hashes (when ``record``) and timings."""
    from trailblazer.motion.integrate import SimulationError, derivatives, simulate
    from trailblazer.motion.outputs import time_history

    reentries = _reentry_cases()
    groups = dict(reentries["groups"])
    groups["scenarios"] = _scenario_cases()
    out = {"theory": reentries["theory"], "cases": {}, "seconds": {}}
    timing_case = None
    rng = np.random.default_rng(20261215)
    numpy_form = {}
    history_seconds = 0.0
    for group, cases in groups.items():
        total = 0.0
        for name, make in cases:
            sim = make()
            start = time.perf_counter()
            try:
                result, error = simulate(sim), None
            except (SimulationError, ValueError) as exc:
                result, error = getattr(exc, "result", None), exc
            total += time.perf_counter() - start
            if timing_case is None and group == "reentry":
                timing_case = (sim, result)
            if result is not None:
                start = time.perf_counter()
                table = time_history(result)
                history_seconds += time.perf_counter() - start
            if not record:
                continue
            entry = {}
            if error is not None:
                entry["error"] = f"{type(error).__name__}: {error}"
            if result is not None:
                entry.update(_record_result(result, table))
                entry.update(_rhs_record(sim, result, derivatives))
                functions = {"derivatives": derivatives}
                rhs = simulate_rhs(sim, derivatives)
                if rhs is not derivatives:
                    functions["compiled"] = rhs
                for function, (n, d) in compare_with_numpy_form(sim, result, functions,
                                                                rng).items():
                    numpy_form.setdefault(function, [0, 0])
                    numpy_form[function][0] += n
                    numpy_form[function][1] += d
            out["cases"][name] = entry
            print(f"  {name}: {entry.get('status', '')} {entry.get('error', '')[:70]}",
                  flush=True)
        out["seconds"][group] = total
        print(f"{group}: {len(cases)} runs, {total:.2f} s", flush=True)
    out["seconds"]["time histories"] = history_seconds
    print(f"time histories of all runs (outputs.time_history): {history_seconds:.2f} s",
          flush=True)
    sim, result = timing_case
    if record:
        out["errors"] = _error_messages(lambda s: derivatives, sim)
        out["numpy_form"] = numpy_form
        out["numpy_form_errors"] = _error_messages(lambda s: numpy_derivatives, sim)
        out["compiled_errors"] = _error_messages(lambda s: simulate_rhs(s, derivatives), sim)
    out["derivatives_us_per_call"] = _time_per_call(derivatives, sim, result)
    out["rhs_us_per_call"] = _time_per_call(simulate_rhs(sim, derivatives), sim, result)
    print(f"derivatives: {out['derivatives_us_per_call']:.2f} us per call; the right-hand "
          f"side simulate uses: {out['rhs_us_per_call']:.2f} us per call (best of 5 over "
          f"{min(RHS_TIMING_ROWS, result.time_s.size)} states of the model 1 damped run)",
          flush=True)
    return out


def _compare(reference, now) -> tuple[int, int]:
    """(arrays and values compared, differences), printing each difference."""
    compared = differ = 0

    def walk(path, a, b):
        nonlocal compared, differ
        if isinstance(a, dict) and isinstance(b, dict):
            for key in sorted(set(a) | set(b)):
                walk(f"{path}/{key}", a.get(key), b.get(key))
            return
        compared += 1
        if a != b:
            differ += 1
            print(f"DIFFERS {path}: reference {str(a)[:80]!r}, now {str(b)[:80]!r}")

    for key in ("theory", "cases", "errors"):
        walk(key, reference[key], now[key])
    return compared, differ


def _old_timings(old_root) -> dict:
    env = dict(os.environ, PYTHONPATH=str(old_root))
    with subprocess.Popen([sys.executable, __file__, "--times-only"], env=env, cwd=old_root,
                          stdout=subprocess.PIPE, text=True) as proc:
        text, _ = proc.communicate()
    if proc.returncode:
        raise SystemExit(f"old run in {old_root} failed ({proc.returncode})")
    return json.loads(text.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-reference", action="store_true")
    parser.add_argument("--old-root", type=Path, help="checkout whose package gives old times")
    parser.add_argument("--times-only", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--primitives", action="store_true",
                        help=f"also check the kernels' pieces on {PRIMITIVE_SAMPLES} inputs")
    args = parser.parse_args()
    if args.times_only:
        now = run(record=False)
        print(json.dumps({k: now[k] for k in ("seconds", "derivatives_us_per_call",
                                              "rhs_us_per_call")}))
        return 0
    old = None
    if args.old_root is not None:
        print(f"== old: {args.old_root}", flush=True)
        old = _old_timings(args.old_root)
        print("== new", flush=True)
    now = run(record=True)
    primitives = check_primitives() if args.primitives else None
    if args.write_reference:
        REFERENCE.write_text(json.dumps({k: v for k, v in now.items()
                                         if not k.startswith(("numpy_form", "compiled",
                                                              "rhs_us"))},
                                        indent=1, sort_keys=True) + "\n")
        print(f"wrote {REFERENCE}")
        return 0
    reference = json.loads(REFERENCE.read_text())
    compared, differ = _compare(reference, now)
    runs = len(now["cases"])
    print(f"bit-identity: {compared} hashes and values of {runs} runs compared with "
          f"{REFERENCE.name}, {differ} differ")
    same_errors = now["numpy_form_errors"] == now["errors"] == now["compiled_errors"]
    for name, (states, count) in now["numpy_form"].items():
        print(f"NumPy form: {name} on {states} states (output rows, |q| != 1, perturbed "
              f"copies) compared with the replaced NumPy form, {count} differ")
        differ += count
    print(f"error messages of derivatives, the compiled right-hand side and the NumPy form: "
          f"{'the same' if same_errors else 'DIFFER'}")
    differ += not same_errors
    if primitives is not None:
        print(f"kernel pieces on {PRIMITIVE_SAMPLES} random inputs each, differences: "
              + ", ".join(f"{k} {v}" for k, v in primitives.items()))
        differ += sum(primitives.values())
    base = old if old is not None else reference
    label = "old (--old-root, this session)" if old is not None else "reference file"
    groups = [g for g in now["seconds"] if g in base["seconds"]]
    for group in groups:
        old_s, new_s = base["seconds"][group], now["seconds"][group]
        print(f"time {group}: old {old_s:.2f} s, new {new_s:.2f} s, ratio {old_s / new_s:.2f}")
    total_old = sum(base["seconds"][g] for g in groups)
    total_new = sum(now["seconds"][g] for g in groups)
    print(f"time all runs: old {total_old:.2f} s, new {total_new:.2f} s, ratio "
          f"{total_old / total_new:.2f} (old from the {label})")
    old_call = base["derivatives_us_per_call"]
    for key, label in (("derivatives_us_per_call", "derivatives (Python floats)"),
                       ("rhs_us_per_call", "right-hand side simulate uses")):
        print(f"per call, old derivatives {old_call:.2f} us, new {label} {now[key]:.2f} us, "
              f"ratio {old_call / now[key]:.2f}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
