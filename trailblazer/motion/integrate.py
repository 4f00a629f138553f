"""Equations of motion and their integration (compiled DOP853) with stop events and guards.

State vector (SI), following the flat structure of NASA TN D-641 (the note's ref. 16) but
with a quaternion instead of Euler angles so that no attitude is singular:

``y = [r_eci (3, m), v_eci (3, m/s), q_body_to_eci (4), omega_body_wrt_eci (3, rad/s)]``

Translational equations in the inertial (ECI) frame, ``dv/dt = g(r) + C(q) F_b / m``;
attitude ``dq/dt = q * (0, omega) / 2`` (the attitude is taken from ``q / |q|``, so the
drift of ``|q|`` never enters the physics; outputs are normalised); rotation by Euler's equations
about principal axes. The air moves with the rotating planet plus an optional wind
(:mod:`~trailblazer.motion.wind`); aerodynamic forces see the air-relative velocity.

The right-hand side is one compiled function, :func:`trailblazer.motion.kernels.rhs`, for
every model of a scenario. :func:`simulate` integrates it with the compiled DOP853 of
:mod:`~trailblazer.motion.dop853` (a whole flight in one call,
:func:`~trailblazer.motion.stepping.fly_compiled`) when the kernel knows every model and the
method is DOP853; otherwise, for a user's atmosphere, wind or aerodynamic class or another
method, with SciPy's ``solve_ivp`` through :func:`right_hand_side`, which turns the kernel's
status into the engine's errors and fills in the models the kernel does not know. Both
paths stop, report and fail with the same events and messages (:func:`budget_error`,
:func:`failure_error`, :func:`stop_error`, :func:`status_error`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from trailblazer.atmosphere.tabulated import Vacuum, ambient
from trailblazer.motion import rigidbody
from trailblazer.motion.aero import NoAero
from trailblazer.motion.planet import (
    WGS84_J2,
    Planet,
    dcm_ned_to_ecef,
    ecef_from_geodetic,
    height_from_ecef,
)
from trailblazer.motion.rigidbody import MassProperties
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "InitialState",
    "IntegratorSettings",
    "Simulation",
    "SimulationResult",
    "SimulationError",
    "MAX_OUTPUT_ROWS",
    "MAX_STEPS",
    "output_rows",
    "start_problems",
    "initial_state_vector",
    "euler_for_flight_path",
    "derivatives",
    "right_hand_side",
    "air_relative",
    "simulate",
    "output_instants",
    "make_result",
    "budget_error",
    "failure_error",
    "stop_error",
    "status_error",
    "position_altitude",
]


#: Largest planned time history, rows (duration_s / output_step_s + 1). The time history
#: needs about 1.2 kB of memory per row (state, frames and the NESC columns), so the
#: budget is about 1.2 GB.
MAX_OUTPUT_ROWS = 1_000_000
#: Default budget of accepted integrator steps (also the largest duration_s / max_step_s).
#: One DOP853 step costs 12 evaluations of the equations of motion, about 0.6 ms here, so
#: the budget is about ten minutes of computing.
MAX_STEPS = 1_000_000


class SimulationError(RuntimeError):
    """The integration was stopped by a guard (NaN state, negative density, runaway rate,
    step budget, integrator failure, leaving the atmosphere model).

    ``result`` holds the time history up to the stop when it is known (a
    :class:`SimulationResult` whose ``status`` names the guard), else None.
    """

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


@dataclass(frozen=True)
class InitialState:
    """Initial conditions relative to the planet (SI, radians).

    Parameters
    ----------
    latitude_rad, longitude_rad : float
        Geodetic latitude in [-pi/2, pi/2] and longitude, rad.
    altitude_m : float
        Height above the ellipsoid (the sphere for a spherical planet), m.
    euler_rad : tuple of float
        (yaw, pitch, roll) of the body relative to local north-east-down, rad (3-2-1).
    velocity_ned_m_s : tuple of float
        Velocity relative to the rotating Earth, north-east-down components, m/s.
    body_rate_wrt_inertial_rad_s : tuple of float
        (p, q, r): body angular velocity relative to inertial space, body axes, rad/s.
    """

    latitude_rad: float = 0.0
    longitude_rad: float = 0.0
    altitude_m: float = 0.0
    euler_rad: tuple = (0.0, 0.0, 0.0)
    velocity_ned_m_s: tuple = (0.0, 0.0, 0.0)
    body_rate_wrt_inertial_rad_s: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        check_range("latitude_rad", self.latitude_rad, -math.pi / 2, math.pi / 2)
        check_finite("longitude_rad", self.longitude_rad)
        check_range("altitude_m", self.altitude_m, -1.0e4, 1.0e7, unit="m")
        for name in ("euler_rad", "velocity_ned_m_s", "body_rate_wrt_inertial_rad_s"):
            value = tuple(float(v) for v in getattr(self, name))
            if len(value) != 3:
                raise ValueError(f"{name} must have 3 components, got {len(value)}")
            check_finite(name, value)
            object.__setattr__(self, name, value)


@dataclass(frozen=True)
class IntegratorSettings:
    """Integrator choice and tolerances for :func:`simulate`.

    Parameters
    ----------
    method : str
        A ``solve_ivp`` method ('DOP853', 'RK45', 'Radau', ...).
    rtol : float
        Relative tolerance, in (0, 1e-2].
    atol_position_m, atol_velocity_m_s, atol_attitude, atol_rate_rad_s : float
        Absolute tolerances of the state groups.
    max_step_s : float
        Largest step, s.
    max_rate_rad_s : float
        Guard: stop when ``|omega|`` exceeds this (runaway rates), rad/s.
    max_steps : int
        Guard: stop after this many accepted steps (a run that crawls, e.g. a stiff or
        diverging model); also the largest ``duration_s / max_step_s`` a
        :class:`Simulation` accepts. Default :data:`MAX_STEPS`.
    """

    method: str = "DOP853"
    rtol: float = 1e-10
    atol_position_m: float = 1e-6
    atol_velocity_m_s: float = 1e-9
    atol_attitude: float = 1e-12
    atol_rate_rad_s: float = 1e-12
    max_step_s: float = math.inf
    max_rate_rad_s: float = 1.0e3
    max_steps: int = MAX_STEPS

    def __post_init__(self):
        check_range("rtol", self.rtol, 1e-14, 1e-2)
        if isinstance(self.max_steps, bool) or not isinstance(self.max_steps, int) \
                or not 1 <= self.max_steps <= 100 * MAX_STEPS:
            raise ValueError(f"max_steps must be an integer in [1, {100 * MAX_STEPS}], "
                             f"got {self.max_steps!r}")
        for name in ("atol_position_m", "atol_velocity_m_s", "atol_attitude",
                     "atol_rate_rad_s", "max_rate_rad_s"):
            check_greater(name, getattr(self, name), 0.0)
        if not self.max_step_s > 0.0:
            raise ValueError(f"max_step_s must be > 0 (inf allowed), got {self.max_step_s}")

    def atol_vector(self):
        """Absolute tolerance per state component."""
        return np.array([self.atol_position_m] * 3 + [self.atol_velocity_m_s] * 3
                        + [self.atol_attitude] * 4 + [self.atol_rate_rad_s] * 3)


@dataclass(frozen=True)
class Simulation:
    """Everything a run needs.

    Parameters
    ----------
    mass : MassProperties
    initial : InitialState
    duration_s : float
        End time, s (> 0); the run may stop earlier on an altitude event.
    output_step_s : float
        Spacing of the output time history, s.
    planet : Planet
    atmosphere : callable
        Altitude (m) -> AmbientState; see :mod:`trailblazer.atmosphere.tabulated`.
    aero : object
        Aerodynamic model with ``forces_and_moments``; see :mod:`trailblazer.motion.aero`.
    integrator : IntegratorSettings
    altitude_floor_m : float or None
        Stop when the altitude falls through this value (terminal event); ground impact
        (altitude 0) always stops the run.
    name : str
    wind : callable or None
        ``wind(altitude_m)`` -> (north, east, down) velocity of the air relative to the
        planet, m/s (:mod:`~trailblazer.motion.wind`); None: the air moves with the planet.

    Raises
    ------
    ValueError
        For a start the events could never stop (below the ground, at or below the floor,
        spinning at or above the runaway guard), a start outside the atmosphere model, or a
        run above the output or step budgets (:data:`MAX_OUTPUT_ROWS`, ``max_steps``).
    """

    mass: MassProperties
    initial: InitialState
    duration_s: float
    output_step_s: float = 0.1
    planet: Planet = WGS84_J2
    atmosphere: object = field(default_factory=Vacuum)
    aero: object = field(default_factory=NoAero)
    integrator: IntegratorSettings = field(default_factory=IntegratorSettings)
    altitude_floor_m: float | None = None
    name: str = "simulation"
    wind: object = None

    def __post_init__(self):
        check_greater("duration_s", self.duration_s, 0.0)
        check_greater("output_step_s", self.output_step_s, 0.0)
        if self.altitude_floor_m is not None:
            check_range("altitude_floor_m", self.altitude_floor_m, 0.0, 1.0e7, unit="m")
        for problem in start_problems(self):
            raise ValueError(problem)


def output_rows(duration_s, output_step_s):
    """Number of rows of the planned time history (t = 0, step, ..., duration)."""
    return int(math.floor(duration_s / output_step_s + 1e-9)) + 1


def start_problems(sim) -> list:
    """Why ``sim`` cannot start (empty list when it can), each a sentence naming the values.

    The events of :func:`simulate` fire on a crossing, so a run that starts on the wrong side
    of one would never be stopped by it; the budgets bound memory and computing time.
    """
    problems = []
    altitude = sim.initial.altitude_m
    if altitude < 0.0:
        problems.append(f"initial altitude_m must be >= 0 m (the ground), got {altitude} m")
    floor = sim.altitude_floor_m
    if floor is not None and floor >= altitude:
        problems.append(f"altitude_floor_m = {floor} m must be below the initial altitude "
                        f"{altitude} m")
    lo, hi = getattr(sim.atmosphere, "altitude_range_m", (-math.inf, math.inf))
    if not lo <= altitude <= hi:
        problems.append(f"initial altitude_m must be in [{lo:.0f}, {hi:.0f}] m for atmosphere "
                        f"{getattr(sim.atmosphere, 'name', '?')!r}, got {altitude} m")
    rate = math.sqrt(sum(v * v for v in sim.initial.body_rate_wrt_inertial_rad_s))
    if rate >= sim.integrator.max_rate_rad_s:
        problems.append(f"initial body rate |omega| = {rate:.6g} rad/s must be below the "
                        f"runaway guard max_rate_rad_s = {sim.integrator.max_rate_rad_s:.6g} "
                        "rad/s")
    rows = output_rows(sim.duration_s, sim.output_step_s)
    if rows > MAX_OUTPUT_ROWS:
        problems.append(f"duration_s / output_step_s = {sim.duration_s:g} / "
                        f"{sim.output_step_s:g} gives {rows} output rows, above the budget "
                        f"of {MAX_OUTPUT_ROWS} rows (about 1.2 kB of memory each)")
    steps = sim.duration_s / sim.integrator.max_step_s
    if steps > sim.integrator.max_steps:
        problems.append(f"duration_s / max_step_s = {sim.duration_s:g} / "
                        f"{sim.integrator.max_step_s:g} = {steps:.3g} steps, above the budget "
                        f"max_steps = {sim.integrator.max_steps}")
    return problems


@dataclass(frozen=True)
class SimulationResult:
    """Output of :func:`simulate`: time (s), state rows (n, 13), why it stopped, solver stats.

    ``dense`` is the integrator's continuous solution (the state at any time between 0 and
    the end: a :class:`~trailblazer.motion.stepping.DenseSolution`, or SciPy's
    ``OdeSolution`` on the ``solve_ivp`` path, called the same way) when :func:`simulate`
    was asked for it, else None; :func:`trailblazer.motion.envelope.dense_envelope` reads it.
    """

    simulation: Simulation
    time_s: np.ndarray
    state: np.ndarray
    status: str
    n_function_evaluations: int
    dense: object = None


def euler_for_flight_path(flight_path_from_vertical_rad, heading_rad, alpha_rad, beta_rad=0.0):
    """Euler angles (yaw, pitch, roll; rad, wrt NED) and the velocity direction (NED unit vector).

    The velocity descends at ``flight_path_from_vertical_rad`` from the local downward
    vertical (the note's gamma, "measured from local vertical", p. 3) with heading
    ``heading_rad``; the body x axis sits at angle of attack ``alpha_rad`` (nose above the
    velocity in the vertical plane) and sideslip ``beta_rad``; wind-axis bank zero.
    """
    gamma = -(0.5 * math.pi - float(flight_path_from_vertical_rad))   # above the horizontal
    cg, sg = math.cos(gamma), math.sin(gamma)
    ch, sh = math.cos(heading_rad), math.sin(heading_rad)
    direction = np.array([cg * ch, cg * sh, -sg])
    # NED -> wind axes (heading, flight-path angle, zero bank), then wind -> body (alpha, beta).
    c_wind_from_ned = rigidbody.dcm_from_euler_321(heading_rad, gamma, 0.0).T
    ca, sa = math.cos(alpha_rad), math.sin(alpha_rad)
    cb, sb = math.cos(beta_rad), math.sin(beta_rad)
    c_body_from_wind = np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0],
                                 [sa * cb, -sa * sb, ca]])
    c_body_from_ned = c_body_from_wind @ c_wind_from_ned
    yaw, pitch, roll = rigidbody.euler_321_from_dcm(c_body_from_ned.T)
    return (float(yaw), float(pitch), float(roll)), direction


def initial_state_vector(planet: Planet, initial: InitialState):
    """The 13-component initial state (ECI aligned with ECEF at t = 0)."""
    r = ecef_from_geodetic(planet, initial.latitude_rad, initial.longitude_rad,
                           initial.altitude_m)
    c_ned_to_ecef = dcm_ned_to_ecef(initial.latitude_rad, initial.longitude_rad)
    omega_e = np.array([0.0, 0.0, planet.rotation_rate_rad_s])
    v = c_ned_to_ecef @ np.asarray(initial.velocity_ned_m_s) + np.cross(omega_e, r)
    c_body_to_ned = rigidbody.dcm_from_euler_321(*initial.euler_rad)
    q = rigidbody.quaternion_from_dcm(c_ned_to_ecef @ c_body_to_ned)
    return np.concatenate([r, v, q, np.asarray(initial.body_rate_wrt_inertial_rad_s)])


def position_altitude(planet, time_s, r_eci):
    """Height above the ellipsoid of an ECI position at ``time_s``, m.

    ``r_eci`` holds three numbers (a list of floats is the fastest).
    """
    angle = planet.rotation_rate_rad_s * time_s
    c, s = math.cos(angle), math.sin(angle)
    r_ecef = (c * r_eci[0] + s * r_eci[1], -s * r_eci[0] + c * r_eci[1], r_eci[2])
    return height_from_ecef(planet, r_ecef)


def status_error(sim, status, time_s, y, ext, work) -> Exception:
    """The engine's error for a nonzero kernel ``status`` at ``(time_s, y)``.

    ``ext`` and ``work`` are the kernel's arrays of the failing call. For an altitude the
    atmosphere refuses and an angle above the aerodynamic table, the model's own call raises
    its error here; otherwise the error is returned for the caller to raise.
    """
    from trailblazer.motion import kernel_data as kd

    if status == kd.NON_FINITE:
        return SimulationError(f"non-finite state at t = {time_s:.6f} s: {np.asarray(y).tolist()}")
    if status == kd.NEGATIVE_DENSITY:
        return SimulationError(
            f"atmosphere {getattr(sim.atmosphere, 'name', '?')} returned density "
            f"{ext[0]} at altitude {work[kd.W.H]:.1f} m (t = {time_s:.6f} s)")
    if status == kd.OUTSIDE_ATMOSPHERE:
        ambient(sim.atmosphere, work[kd.W.H])      # raises the model's own error
    if status == kd.ABOVE_TABLE:
        sim.aero.coefficients(work[kd.W.ALPHA], work[kd.W.MACH])   # raises
    return SimulationError(f"right-hand side status {status} at t = {time_s:.6f} s")


def right_hand_side(sim: Simulation, air: bool = False):
    """``f(time_s, y) -> dy/dt`` of ``sim``: the compiled kernel with the engine's errors.

    ``f.work`` holds the kernel's intermediate values of the last call (gravity, DCM,
    altitude, air, loads; :class:`~trailblazer.motion.kernel_data.W`); with ``air`` true the air
    is evaluated even for a model without aerodynamics (for the time-history outputs).

    Raises
    ------
    SimulationError
        A non-finite state, or a negative density from the atmosphere.
    ValueError
        An altitude the atmosphere refuses, or a total angle of attack above the
        aerodynamic table (the models' own messages).
    """
    from trailblazer.motion import kernels

    data = kernels.pack(sim)
    ext, work = np.zeros(kernels.EXT_SIZE), np.zeros(kernels.WORK_SIZE)
    rhs, empty = kernels.rhs, np.empty

    def failed(status, time_s, y):
        raise status_error(sim, status, time_s, y, ext, work)

    if not kernels.is_external(data) and not air:
        def f(time_s, y):
            dy = empty(13)
            status = rhs(time_s, y, data, ext, work, dy)
            if status:
                failed(status, time_s, y)
            return dy
        f.work = work
        return f

    stage_position, stage_air, stage_derivatives = (
        kernels.stage_position, kernels.stage_air, kernels.stage_derivatives)
    aero_kind, atm_kind, wind_kind = kernels.kinds(data)
    W = kernels.W

    def f_external(time_s, y):
        dy = empty(13)
        status = stage_position(time_s, y, data, work)
        if status == 0 and (air or kernels.needs_air(data)):
            h = work[W.H]
            if wind_kind == kernels.WIND_EXTERNAL:
                ext[2:5] = np.asarray(sim.wind(h), dtype=float)
            ambient_state = None
            if atm_kind == kernels.ATM_EXTERNAL:
                ambient_state = ambient(sim.atmosphere, h)
                ext[0], ext[1] = ambient_state.density_kg_m3, ambient_state.speed_of_sound_m_s
            status = stage_air(time_s, y, data, ext, work)
            if status == 0 and aero_kind == kernels.AERO_EXTERNAL:
                if ambient_state is None:
                    ambient_state = ambient(sim.atmosphere, h)
                force, moment = sim.aero.forces_and_moments(
                    work[W.UVW:W.UVW + 3].copy(), work[W.PQR:W.PQR + 3].copy(), ambient_state)
                ext[5:8], ext[8:11] = force, moment
        if status == 0:
            status = stage_derivatives(y, data, ext, work, dy)
        if status:
            failed(status, time_s, y)
        return dy
    f_external.work = work
    return f_external


def air_relative(planet, time_s, y, wind=None):
    """Air-relative velocity and angular velocity in body axes, the body DCM and altitude.

    The air moves with the planet, plus ``wind(altitude_m)`` (north, east, down, m/s) when
    a wind is given. Returns ``(v_air_body, omega_air_body, c_body_to_eci, altitude_m)``.
    """
    from trailblazer.motion import kernels

    data = kernels.pack(SimpleNamespace(planet=planet, mass=MassProperties(1.0, (1.0,) * 3),
                                        aero=NoAero(), atmosphere=Vacuum(), wind=wind))
    y = np.asarray(y, dtype=float)
    work, ext = np.zeros(kernels.WORK_SIZE), np.zeros(kernels.EXT_SIZE)
    kernels.stage_position(time_s, y, data, work)
    if wind is not None and kernels.kinds(data)[2] == kernels.WIND_EXTERNAL:
        ext[2:5] = np.asarray(wind(work[kernels.W.H]), dtype=float)
    kernels.stage_air(time_s, y, data, ext, work)
    W = kernels.W
    return (work[W.UVW:W.UVW + 3].copy(), work[W.PQR:W.PQR + 3].copy(),
            work[W.C:W.C + 9].reshape(3, 3).copy(), float(work[W.H]))


_CACHE: dict = {}


def derivatives(time_s, y, sim: Simulation):
    """Right-hand side dy/dt of the equations of motion (see the module docstring).

    ``y`` is the state array (13); the kernel of :func:`right_hand_side`.
    """
    key = id(sim)
    entry = _CACHE.get(key)
    if entry is None or entry[0] is not sim:
        if len(_CACHE) > 16:
            _CACHE.clear()
        entry = _CACHE[key] = (sim, right_hand_side(sim))
    return entry[1](time_s, np.asarray(y, dtype=float))


def output_instants(sim) -> np.ndarray:
    """The planned output times: 0, ``output_step_s``, ... and ``duration_s`` itself."""
    n_out = output_rows(sim.duration_s, sim.output_step_s) - 1
    # k * step can round past the duration (e.g. 99 000 * 1e-5 s > 0.99 s): held at it
    t_eval = np.minimum(np.arange(n_out + 1) * sim.output_step_s, sim.duration_s)
    if t_eval[-1] < sim.duration_s - 1e-12:
        t_eval = np.append(t_eval, sim.duration_s)
    return t_eval


def make_result(sim, time_s, state, status, n_function_evaluations, dense=None):
    """A :class:`SimulationResult` with the quaternion of every row normalised."""
    rows = np.array(state, dtype=float)
    if rows.size:
        rows[:, 6:10] /= np.linalg.norm(rows[:, 6:10], axis=1, keepdims=True)
    return SimulationResult(sim, time_s, rows, status, int(n_function_evaluations), dense)


def budget_error(sim, time_s, y) -> SimulationError:
    """The error of a run stopped by its step budget at ``(time_s, y)``."""
    return SimulationError(
        f"{sim.name}: stopped after {sim.integrator.max_steps} integrator steps at "
        f"t = {time_s:.6g} s of duration_s = {sim.duration_s:g} s (step budget max_steps; "
        f"altitude {position_altitude(sim.planet, time_s, list(y[0:3])):.1f} m)")


def failure_error(sim, message, time_s, state, result) -> SimulationError:
    """The error of an integrator failure (``message``), naming the last output row."""
    last = (f" (last output row t = {time_s[-1]:.6g} s, altitude "
            f"{position_altitude(sim.planet, time_s[-1], state[-1, 0:3]):.1f} m, speed "
            f"{np.linalg.norm(state[-1, 3:6]):.1f} m/s, |omega| "
            f"{np.linalg.norm(state[-1, 10:13]):.4g} rad/s; the model may be diverging, "
            "e.g. a negative axial-force coefficient is a thrust)") if len(time_s) else ""
    return SimulationError(f"{sim.name}: integrator failed: {message}{last}",
                           result if len(time_s) else None)


def stop_error(sim, status, time_s, result):
    """The error of an event that ends a run abnormally (runaway rates, the atmosphere's
    top) at ``time_s``, holding ``result``; None for the other stops."""
    if status == "runaway rates":
        return SimulationError(
            f"{sim.name}: body rate exceeded max_rate_rad_s = "
            f"{sim.integrator.max_rate_rad_s} rad/s at t = {time_s:.4f} s (runaway rates)",
            result)
    if status == "atmosphere top":
        top = getattr(sim.atmosphere, "altitude_range_m", (-math.inf, math.inf))[1]
        return SimulationError(
            f"{sim.name}: climbed through the top of atmosphere "
            f"{getattr(sim.atmosphere, 'name', '?')!r} ({top:.0f} m) at "
            f"t = {time_s:.4f} s", result)
    return None


def simulate(sim: Simulation, progress=None, progress_interval_s: float = 1.0,
             dense: bool = False) -> SimulationResult:
    """Integrate ``sim`` from t = 0 to ``duration_s`` or the first altitude event.

    Parameters
    ----------
    sim : Simulation
    progress : callable, optional
        Called during the run as ``progress(time_s, altitude_m)`` at the first accepted
        integrator step after each further ``progress_interval_s`` of simulated time (real
        states, not trial evaluations).
    progress_interval_s : float
        Simulated seconds between progress calls.
    dense : bool
        Keep the integrator's continuous solution in ``result.dense`` (the steps' DOP853
        interpolants; about 0.7 kB per step).

    Returns
    -------
    SimulationResult
        The state sampled every ``output_step_s`` up to the end (plus the final instant).
        ``status`` says what ended the run: "completed" (``duration_s`` reached),
        "ground impact" (altitude 0) or "altitude floor" (``altitude_floor_m``); the last
        row is the located event.

    Raises
    ------
    SimulationError
        When a guard trips: non-finite state, negative density, a body rate above
        ``integrator.max_rate_rad_s``, leaving the top of the atmosphere model, more than
        ``integrator.max_steps`` steps, or an integrator failure (the message names the
        time and the quantity). For the runaway rate, the atmosphere top and an integrator
        failure, ``exc.result`` holds the time history up to the stop.
    """
    from trailblazer.motion import kernel_data

    data = kernel_data.pack(sim)
    if sim.integrator.method == "DOP853" and not kernel_data.is_external(data):
        from trailblazer.motion.stepping import fly_compiled

        return fly_compiled(sim, progress, progress_interval_s, dense, data=data)
    from trailblazer.motion import kernels

    planet = sim.planet
    y0 = initial_state_vector(planet, sim.initial)
    settings = sim.integrator
    data, height = kernels.pack(sim), kernels.altitude

    def ground(t, y, *_):
        return height(t, y, data)
    ground.terminal, ground.direction = True, -1.0

    def runaway(t, y, *_):
        return settings.max_rate_rad_s - math.sqrt(y[10] ** 2 + y[11] ** 2 + y[12] ** 2)
    runaway.terminal, runaway.direction = True, -1.0

    events = [ground, runaway]
    if sim.altitude_floor_m is not None:
        floor = sim.altitude_floor_m

        def altitude_floor(t, y, *_):
            return height(t, y, data) - floor
        altitude_floor.terminal, altitude_floor.direction = True, -1.0
        events.append(altitude_floor)
    top = getattr(sim.atmosphere, "altitude_range_m", (-math.inf, math.inf))[1]
    if math.isfinite(top):
        def atmosphere_top(t, y, *_):
            return height(t, y, data) - top
        atmosphere_top.terminal, atmosphere_top.direction = True, 1.0
        events.append(atmosphere_top)

    # Called by solve_ivp once per accepted step (as an event that never fires): counts the
    # steps against the budget and reports progress from real states.
    steps = [0]
    next_report = [0.0]

    def step_watch(t, y, *_):
        steps[0] += 1
        if steps[0] > settings.max_steps + 1:
            raise budget_error(sim, t, y)
        if progress is not None and t >= next_report[0]:
            progress(float(t), position_altitude(planet, t, y[0:3]))
            next_report[0] = t + progress_interval_s
        return 1.0
    events.append(step_watch)

    t_eval = output_instants(sim)

    from scipy.integrate import solve_ivp

    solution = solve_ivp(
        right_hand_side(sim), (0.0, sim.duration_s), y0, method=settings.method,
        t_eval=t_eval,
        rtol=settings.rtol, atol=settings.atol_vector(), max_step=settings.max_step_s,
        events=events, dense_output=dense,
    )
    time_s, state = solution.t, solution.y.T

    def result(status):
        return make_result(sim, time_s, state, status, solution.nfev,
                           solution.sol if dense else None)

    if not solution.success:
        raise failure_error(sim, solution.message, time_s, state, result("integrator failed"))
    status = "completed"
    for event, (t_ev, y_ev) in zip(events, zip(solution.t_events, solution.y_events,
                                               strict=True), strict=True):
        if len(t_ev) and event is not step_watch:
            status = {ground: "ground impact", runaway: "runaway rates"}.get(
                event, "atmosphere top" if event.__name__ == "atmosphere_top"
                else "altitude floor")
            if time_s.size == 0 or t_ev[0] > time_s[-1]:
                time_s = np.append(time_s, t_ev[0])
                state = np.vstack([state, y_ev[0]])
            error = stop_error(sim, status, float(t_ev[0]), result(status))
            if error is not None:
                raise error
    return result(status)
