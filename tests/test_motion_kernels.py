"""The engine's one right-hand side (trailblazer.motion.kernels) against a plain NumPy form.

The reference below is written here, in NumPy, from the equations of the module docstring of
:mod:`trailblazer.motion.integrate` (matrices, cross products, ``np.interp``); the kernel
must agree with it within 1e-13 relative (per group of the state derivative, relative to
the group's largest term) on random states of every model the scenario format has (the
altitude excepted, see ``reference_derivatives``). The
last test runs this module again with ``NUMBA_DISABLE_JIT=1`` (the kernel as Python), so it
holds on every CPU and coverage sees the kernel's lines.
"""

import dataclasses
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from trailblazer.atmosphere.tabulated import US1976, Exponential, TabulatedAtmosphere, ambient
from trailblazer.motion import kernels
from trailblazer.motion.aero import AxisymmetricTableAero, Drag, NoAero, RateDamping
from trailblazer.motion.integrate import (
    InitialState,
    Simulation,
    SimulationError,
    derivatives,
    initial_state_vector,
    right_hand_side,
)
from trailblazer.motion.planet import (
    NESC_ROUND_ROTATING,
    SPHERICAL_TN_D641,
    WGS84_J2,
    dcm_ned_to_ecef,
    ecef_from_geodetic,
    geodetic_from_ecef,
)
from trailblazer.motion.rigidbody import MassProperties
from trailblazer.motion.wind import ConstantWind, LinearShear

ROOT = Path(__file__).resolve().parent.parent
RTOL = 1e-13
ALPHA = tuple(float(a) for a in range(0, 31, 3))
MACH = (2.0, 6.0, 12.0, 25.0)


def _table(rng, rows=None):
    shape = (len(ALPHA),) if rows is None else (rows, len(ALPHA))
    return tuple(map(tuple, rng.uniform(0.1, 2.0, shape))) if rows else \
        tuple(rng.uniform(0.1, 2.0, shape))


def _axisymmetric(rng, mach=False):
    rows = len(MACH) if mach else None
    return AxisymmetricTableAero(
        alpha_deg=ALPHA, ca=_table(rng, rows), cn=_table(rng, rows),
        xcp_over_diameter=_table(rng, rows), xcg_over_diameter=0.9, diameter_m=0.25,
        reference_area_m2=0.049, reference_length_m=0.25, cmq_per_rad=-0.6,
        mach=MACH if mach else None)


DAMPING = RateDamping(reference_area_m2=0.3, span_m=0.4, chord_m=0.2, clp_per_rad=-1.1,
                      cmq_per_rad=-0.7, cnr_per_rad=-0.4)


def _models():
    rng = np.random.default_rng(5)
    shear = LinearShear(0.0, (-2.0, 6.0, 0.5), 9000.0, (4.0, 21.0, -1.0))
    return {
        "axisymmetric 1-D, US 1976, sphere": (_axisymmetric(rng), US1976(), SPHERICAL_TN_D641,
                                              None),
        "axisymmetric 2-D Mach, exponential, WGS-84 J2, constant wind": (
            _axisymmetric(rng, mach=True), Exponential(), WGS84_J2,
            ConstantWind((3.0, -4.0, 1.0))),
        "drag + damping, US 1976, rotating sphere, shear": (
            Drag(reference_area_m2=0.02, cd=0.1, damping=DAMPING), US1976(),
            NESC_ROUND_ROTATING, shear),
        "drag CD(Mach), US 1976, WGS-84 J2": (
            Drag(reference_area_m2=0.02, mach=(0.0, 0.8, 1.2, 3.0),
                 cd_mach=(0.2, 0.25, 0.5, 0.3)), US1976(), WGS84_J2, None),
        "rate damping, exponential, WGS-84 J2, shear": (DAMPING, Exponential(), WGS84_J2,
                                                        shear),
        "no aerodynamics, WGS-84 J2": (NoAero(), US1976(), WGS84_J2, None),
    }


MODELS = _models()


def _sim(name):
    aero, atmosphere, planet, wind = MODELS[name]
    return Simulation(MassProperties(18.65, (0.29, 1.17, 1.21)),
                      InitialState(altitude_m=30000.0), duration_s=1.0, planet=planet,
                      atmosphere=atmosphere, aero=aero, wind=wind)


def _dcm(q):
    q0, q1, q2, q3 = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
        [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)]])


def _reference_loads(aero, v_air, w_air, air):
    """Force and moment (body axes) of ``aero`` in NumPy, from the models' formulas."""
    speed = np.linalg.norm(v_air)
    rho = air.density_kg_m3
    force, moment = np.zeros(3), np.zeros(3)
    damping = aero if isinstance(aero, RateDamping) else getattr(aero, "damping", None)
    if damping is not None:
        b, c = damping.span_m, damping.chord_m
        moment = rho * speed * damping.reference_area_m2 / 4 * np.array(
            [b * b * damping.clp_per_rad, c * c * damping.cmq_per_rad,
             b * b * damping.cnr_per_rad]) * w_air
    if isinstance(aero, Drag):
        mach = speed / air.speed_of_sound_m_s
        cd = aero.cd if aero.cd is not None else np.interp(mach, aero.mach, aero.cd_mach)
        force = -0.5 * rho * speed * aero.reference_area_m2 * cd * v_air
    if isinstance(aero, AxisymmetricTableAero):
        alpha = np.degrees(np.arctan2(np.hypot(v_air[1], v_air[2]), v_air[0]))
        mach = speed / air.speed_of_sound_m_s
        if aero.mach is None:
            ca, cn, xcp = (np.interp(alpha, aero.alpha_deg, t)
                           for t in (aero.ca, aero.cn, aero.xcp_over_diameter))
        else:
            columns = [[np.interp(alpha, aero.alpha_deg, row) for row in t]
                       for t in (aero.ca, aero.cn, aero.xcp_over_diameter)]
            m = np.clip(mach, aero.mach[0], aero.mach[-1])
            ca, cn, xcp = (np.interp(m, aero.mach, col) for col in columns)
        qs = 0.5 * rho * speed**2 * aero.reference_area_m2
        cross = np.array([0.0, v_air[1], v_air[2]])
        normal = -qs * cn * cross / np.linalg.norm(cross)
        force = np.array([-qs * ca, 0.0, 0.0]) + normal
        arm = np.array([(aero.xcg_over_diameter - xcp) * aero.diameter_m, 0.0, 0.0])
        length = aero.reference_length_m
        moment = np.cross(arm, normal) + qs * length * aero.cmq_per_rad * length / (
            2 * speed) * np.array([0.0, w_air[1], w_air[2]])
    return force, moment


def reference_derivatives(time_s, y, sim):
    """dy/dt in plain NumPy (independent of the kernel)."""
    planet = sim.planet
    r, v, q, w = y[0:3], y[3:6], y[6:10], y[10:13]
    rn = np.linalg.norm(r)
    j2 = 1.5 * planet.j2 * (planet.equatorial_radius_m / rn) ** 2
    zz = 5.0 * (r[2] / rn) ** 2
    g = -planet.gm_m3_s2 * r / rn**3 * (1.0 + j2 * np.array([1 - zz, 1 - zz, 3 - zz]))
    c = _dcm(q)
    omega_e = np.array([0.0, 0.0, planet.rotation_rate_rad_s])
    angle = planet.rotation_rate_rad_s * time_s
    c_ie = np.array([[np.cos(angle), np.sin(angle), 0.0],
                     [-np.sin(angle), np.cos(angle), 0.0], [0.0, 0.0, 1.0]])
    lat, lon, _ = (float(x) for x in geodetic_from_ecef(planet, c_ie @ r))
    # The height is a difference of two numbers of 6.4e6 m, rounded to about 1e-9 m each
    # way it is computed, which is 1e-13 of a 7 km density scale height: it is taken from
    # the kernel here and checked against the planet's own by itself (test below).
    h = kernels.altitude(time_s, y, kernels.pack(sim))
    force, moment = np.zeros(3), np.zeros(3)
    if sim.aero.needs_atmosphere:
        v_rel = v - np.cross(omega_e, r)
        if sim.wind is not None:
            v_rel = v_rel - c_ie.T @ dcm_ned_to_ecef(lat, lon) @ np.asarray(sim.wind(h))
        air = ambient(sim.atmosphere, h)
        force, moment = _reference_loads(sim.aero, c.T @ v_rel, w - c.T @ omega_e, air)
    inertia = np.array(sim.mass.inertia_kg_m2)
    qdot = 0.5 * np.array([-q[1:] @ w,
                           q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                           q[0] * w[1] - q[1] * w[2] + q[3] * w[0],
                           q[0] * w[2] + q[1] * w[1] - q[2] * w[0]])
    wdot = (moment - np.cross(w, inertia * w)) / inertia
    return np.concatenate([v, g + c @ force / sim.mass.mass_kg, qdot, wdot])


def _random_states(sim, rng, n):
    """States around a start at 20-40 km with random attitude, speed, rates, latitude."""
    states = []
    for _ in range(n):
        start = InitialState(latitude_rad=rng.uniform(-1.4, 1.4),
                             longitude_rad=rng.uniform(-3, 3),
                             altitude_m=rng.uniform(2e4, 4e4),
                             euler_rad=tuple(rng.uniform(-3, 3, 3)),
                             velocity_ned_m_s=tuple(rng.uniform(-1500, 1500, 3)),
                             body_rate_wrt_inertial_rad_s=tuple(rng.uniform(-20, 20, 3)))
        y = initial_state_vector(sim.planet, start)
        y[6:10] *= rng.uniform(0.9, 1.1)           # |q| off one: the DCM normalises it
        states.append((rng.uniform(0.0, 500.0), y))
    return states


def _assert_close(ours, ref, y, sim):
    """Within RTOL of each group's largest term (the terms of dq/dt and of Euler's equations
    can cancel: their size is |q||omega| and |omega x I omega| / I, not the result's)."""
    w, inertia = y[10:13], np.array(sim.mass.inertia_kg_m2)
    terms = ((slice(0, 3), 0.0), (slice(3, 6), 0.0),
             (slice(6, 10), 0.5 * np.linalg.norm(y[6:10]) * np.linalg.norm(w)),
             (slice(10, 13), np.max(np.abs(np.cross(w, inertia * w) / inertia))))
    for group, term in terms:
        scale = max(np.max(np.abs(ref[group])), term)
        np.testing.assert_allclose(ours[group], ref[group], rtol=0, atol=RTOL * scale)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_kernel_is_the_numpy_equations_on_random_states(name):
    sim = _sim(name)
    f = right_hand_side(sim)
    rng = np.random.default_rng(abs(hash(name)) % 2**32)
    for time_s, y in _random_states(sim, rng, 60):
        aero = sim.aero
        if isinstance(aero, AxisymmetricTableAero):     # keep inside the 30-deg table
            c = _dcm(y[6:10])
            y[3:6] = c @ np.array([1500.0, 100.0, -200.0]) + np.cross(
                [0.0, 0.0, sim.planet.rotation_rate_rad_s], y[0:3])
        _assert_close(f(time_s, y), reference_derivatives(time_s, y, sim), y, sim)


def test_external_models_give_the_kernels_own_numbers():
    """A user's atmosphere, wind and aerodynamic class (unknown to the kernel, filled in by
    Python between its stages) give what the kernel's own models give."""

    class OwnAtmosphere(TabulatedAtmosphere):
        def __init__(self, base):
            self.__dict__.update(base.__dict__)

        def __call__(self, altitude_m):
            return TabulatedAtmosphere.__call__(self, altitude_m)

    class OwnAero:
        needs_atmosphere = True

        def __init__(self, model):
            self.model = model

        def forces_and_moments(self, v, w, air):
            return _reference_loads(self.model, v, w, air)

    shear = MODELS["drag + damping, US 1976, rotating sphere, shear"][3]
    base = _sim("axisymmetric 2-D Mach, exponential, WGS-84 J2, constant wind")
    # centres of pressure well aft of the c.g. (0.9 d): no cancellation in the moment arm
    aero = dataclasses.replace(base.aero, xcp_over_diameter=tuple(
        tuple(1.5 + 0.25 * np.asarray(row)) for row in base.aero.xcp_over_diameter))
    base = dataclasses.replace(base, atmosphere=US1976(), wind=shear, aero=aero)
    own = dataclasses.replace(base, atmosphere=OwnAtmosphere(base.atmosphere),
                              aero=OwnAero(base.aero), wind=lambda h: shear(h))
    assert not kernels.is_external(kernels.pack(base))
    assert kernels.is_external(kernels.pack(own))
    rng = np.random.default_rng(8)
    for time_s, y in _random_states(base, rng, 20):
        c = _dcm(y[6:10])
        y[3:6] = c @ np.array([1500.0, 100.0, -200.0])
        _assert_close(derivatives(time_s, y, own), derivatives(time_s, y, base), y, base)


def test_kernel_table_interpolation_is_numpys():
    """The kernel's 1-D lookup against np.interp at nodes, between, outside and at the ends."""
    rng = np.random.default_rng(7)
    grid = np.arange(0.0, 181.0, 1.0)
    values = rng.normal(size=grid.size)
    values[40:60] = 0.37
    data = np.concatenate([grid, values])
    xs = np.r_[grid, grid[:-1] + 0.5, rng.uniform(-5.0, 185.0, 400), -1.0, 181.0,
               np.nextafter(180.0, 0.0), np.nextafter(0.0, 1.0)]
    ours = np.array([kernels._interp(float(x), data, 0, grid.size, grid.size) for x in xs])
    np.testing.assert_allclose(ours, np.interp(xs, grid, values), rtol=0,
                               atol=RTOL * np.max(np.abs(values)))


def test_states_off_the_models_give_the_engines_errors():
    sim = _sim("axisymmetric 1-D, US 1976, sphere")
    y = initial_state_vector(sim.planet, InitialState(altitude_m=30000.0,
                                                      velocity_ned_m_s=(0, 0, 900.0)))
    bad = y.copy()
    bad[4] = np.nan
    with pytest.raises(SimulationError, match="non-finite state at t = 1.000000 s"):
        derivatives(1.0, bad, sim)
    # velocity down, body x north: 90 deg total angle, above the 30-deg table
    with pytest.raises(ValueError, match="above the aerodynamic table"):
        derivatives(1.0, y, sim)
    high = initial_state_vector(sim.planet, InitialState(altitude_m=30000.0))
    high[0:3] *= 1.0 + 1e5 / np.linalg.norm(high[0:3])     # above 81 km: held at the top
    assert np.all(np.isfinite(derivatives(0.0, high, dataclasses.replace(
        sim, aero=DAMPING))))

    class NegativeAir(Exponential):
        def __call__(self, altitude_m):
            air = super().__call__(altitude_m)
            return dataclasses.replace(air, density_kg_m3=-1.0)

    negative = dataclasses.replace(sim, aero=DAMPING, atmosphere=NegativeAir())
    with pytest.raises(SimulationError, match="returned density -1.0"):
        derivatives(0.0, y, negative)


def test_geodetic_height_of_the_kernel_is_the_planets():
    rng = np.random.default_rng(2)
    for planet in (WGS84_J2, SPHERICAL_TN_D641):
        data = kernels.pack(dataclasses.replace(_sim("no aerodynamics, WGS-84 J2"),
                                                planet=planet))
        for _ in range(200):
            lat, lon = rng.uniform(-math.pi / 2, math.pi / 2), rng.uniform(-3, 3)
            h = rng.uniform(-1e4, 1e6)
            y = np.zeros(13)
            y[0:3] = ecef_from_geodetic(planet, lat, lon, h)    # ECI = ECEF at t = 0
            assert kernels.altitude(0.0, y, data) == pytest.approx(h, abs=1e-6)


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1",
                    reason="already running without the JIT")
def test_engine_tests_pass_with_the_kernel_as_python():
    """This module and the NESC checks again with NUMBA_DISABLE_JIT=1 (any CPU, coverage)."""
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                           str(ROOT / "tests" / "test_motion_kernels.py"),
                           str(ROOT / "tests" / "test_motion_nesc_spheres.py")],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]


def test_long_time_history_table_has_a_row_per_output_step():
    """0.99 s at an output step of 1e-6 s: 990 001 rows (t = 0 .. 0.99 s), the table built
    by the kernel's one compiled loop (its time is in benchmarks/bench_outputs.py)."""
    from trailblazer.motion.integrate import simulate
    from trailblazer.motion.outputs import time_history
    from trailblazer.motion.scenario import load_scenario

    sim = dataclasses.replace(load_scenario(ROOT / "scenarios" / "nesc_case02.toml"),
                              duration_s=0.99, output_step_s=1e-6)
    table = time_history(simulate(sim))
    assert len(table) == 990_001
    assert table["time"].iloc[-1] == 0.99
    assert np.all(np.diff(table["time"].to_numpy()) > 0)
