"""Many reentry runs at once: the engine's equations, vectorised over trajectories, fixed step.

The reconstruction study flies a thousand variants of the note's reentry (pp. 8-9) to the
ground. One run of :func:`trailblazer.motion.integrate.simulate` takes 10-16 s on this
machine (about 130 000 right-hand-side calls of ~100 us each: the 87 rad/s spin of Table I
limits the step for the whole 175 s descent), so a thousand runs would take hours. This
module integrates the engine's equations (the same physics, another formulation: see
below) for K trajectories at once, each state a column of a (13, K) array:

- state ``[r_eci, v_eci, q_body_to_eci, omega_body]`` (SI), as in
  :mod:`trailblazer.motion.integrate`; spherical, non-rotating planet with inverse-square
  gravity (:data:`~trailblazer.motion.planet.SPHERICAL_TN_D641`, the note's ref. 16);
- atmosphere sampled at the grid nodes of the engine's tabulated model and interpolated the
  same way (linear in temperature and speed of sound, log-linear in density);
- :class:`~trailblazer.motion.aero.AxisymmetricTableAero` forces and moments: axial force,
  normal force at the centre of pressure, constant Cmq on the transverse rates;
- Euler's equations about principal axes; quaternion kinematics, in *non-rolling* axes
  (body x, but y and z not spinning with the body; the roll rate p stays constant since no
  roll moment acts and Iyy = Izz).

The non-rolling formulation stays because it takes the 87 rad/s spin of Table I out of the
integrated attitude, so that the fixed 4 ms Runge-Kutta step has to resolve only the 2-3
rad/s coning (0.35 rad of spin per step in body axes would need a step ten times shorter);
it therefore has its own right-hand side (:mod:`~trailblazer.motion.batch_kernels`), not the
engine's :mod:`~trailblazer.motion.kernels`, and is checked against the adaptive engine
(``tests/test_study_batch.py``).

The integrator is the classical fourth-order Runge-Kutta method with a fixed step, so every
trajectory follows its own step sequence whatever else is in the batch: results do not
depend on how runs are grouped. The step (default 4 ms) is checked against the adaptive
engine in ``tests/test_study_batch.py`` and in ``benchmarks/bench_study.py``.

While integrating, each trajectory keeps what the note's statements need (instead of a full
time history, which would not fit in memory for hundreds of runs): the local maxima and
minima of the total angle of attack (the envelope of Fig. 11, refined by a parabola as in
:func:`trailblazer.motion.envelope.yaw_envelope`), a coarse time history, its largest total
angle and the lowest altitude at which it still exceeded given angles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trailblazer.motion import batch_kernels as _kernels
from trailblazer.motion.aero import AxisymmetricTableAero
from trailblazer.motion.batch_kernels import flight_terms as _flight_terms
from trailblazer.motion.batch_kernels import rhs as _rhs
from trailblazer.motion.batch_kernels import rhs_terms as _rhs_terms
from trailblazer.motion.integrate import Simulation, initial_state_vector
from trailblazer.units import FT, LBF_FT2
from trailblazer.validate import check_greater, check_range

__all__ = ["BatchCase", "TrajectoryRecord", "case_from_simulation", "run_batch",
           "DEFAULT_STEP_S", "SLOW_BELOW_FT", "SLOW_STEP_S"]

DEFAULT_STEP_S = 0.004
#: Below this altitude (ft) runs continue with :data:`SLOW_STEP_S` (see :func:`run_batch`).
SLOW_BELOW_FT = 40000.0
SLOW_STEP_S = 0.016
_EXTREMA_CAPACITY = 6000
#: Status of a run by its code in the compiled loop (see :class:`TrajectoryRecord`).
STATUS = {_kernels.TIME_LIMIT: "time limit", _kernels.NON_FINITE: "non-finite",
          _kernels.LEFT_TABLE: "left table", _kernels.GROUND: "ground"}


@dataclass(frozen=True)
class BatchCase:
    """One trajectory of a batch, flattened from an engine :class:`Simulation`.

    Attributes
    ----------
    y0 : numpy.ndarray
        Initial state (13,), SI (see :func:`trailblazer.motion.integrate.initial_state_vector`).
    mass_kg : float
    inertia_kg_m2 : tuple of float
        Principal moments (roll, pitch, yaw), kg m^2.
    gm_m3_s2, radius_m : float
        Gravitational parameter and radius of the spherical, non-rotating planet.
    atmosphere : object
        The engine's tabulated atmosphere (``name``, ``altitude_range_m``, callable).
    alpha_deg, mach : tuple of float
        Aerodynamic grids (``mach`` empty for Mach-independent tables).
    ca, cn, xcp_over_diameter : numpy.ndarray
        Tables of shape (len(mach) or 1, len(alpha_deg)).
    xcg_over_diameter, diameter_m, reference_area_m2, reference_length_m, cmq_per_rad : float
        As :class:`~trailblazer.motion.aero.AxisymmetricTableAero`.
    """

    y0: np.ndarray
    mass_kg: float
    inertia_kg_m2: tuple
    gm_m3_s2: float
    radius_m: float
    atmosphere: object
    alpha_deg: tuple
    mach: tuple
    ca: np.ndarray
    cn: np.ndarray
    xcp_over_diameter: np.ndarray
    xcg_over_diameter: float
    diameter_m: float
    reference_area_m2: float
    reference_length_m: float
    cmq_per_rad: float


@dataclass
class TrajectoryRecord:
    """What one batched trajectory keeps (note's units: ft, deg, lbf/ft^2, ft/s).

    Attributes
    ----------
    status : str
        ``"ground"`` (reached the altitude floor), ``"left table"`` (total angle above the
        aerodynamic table, as the engine's ValueError), ``"non-finite"`` or ``"time limit"``.
    max_altitude_ft, max_deg, min_altitude_ft, min_deg : numpy.ndarray
        Envelope points (local maxima and minima of the total angle), in time order.
    coarse : dict of numpy.ndarray
        Every ``coarse_step_s``: ``time_s``, ``altitude_ft``, ``total_alpha_deg``,
        ``dynamic_pressure_lbf_ft2``, ``speed_ft_s``, ``mach``, ``density_kg_m3``,
        ``temperature_K``.
    max_total_alpha_deg : float
        Largest total angle of the run (every step).
    exposure_altitude_ft : dict
        For each angle of ``thresholds_deg``: the lowest altitude at which the total angle
        still exceeded it (NaN if it never did).
    final_time_s, final_altitude_ft : float
    """

    status: str
    max_altitude_ft: np.ndarray
    max_deg: np.ndarray
    min_altitude_ft: np.ndarray
    min_deg: np.ndarray
    coarse: dict
    max_total_alpha_deg: float
    exposure_altitude_ft: dict
    final_time_s: float
    final_altitude_ft: float

    def envelope(self) -> dict:
        """The envelope in the format of :func:`trailblazer.motion.envelope.yaw_envelope`."""
        return {"max_altitude_ft": self.max_altitude_ft, "max_deg": self.max_deg,
                "min_altitude_ft": self.min_altitude_ft, "min_deg": self.min_deg}


def case_from_simulation(sim: Simulation) -> BatchCase:
    """Flatten an engine :class:`Simulation` of the note's reentry into a :class:`BatchCase`.

    Raises ValueError unless the planet is spherical and non-rotating without J2 and the aero
    model is an :class:`AxisymmetricTableAero`: the batch integrates only that case.
    """
    planet, aero = sim.planet, sim.aero
    if planet.flattening != 0.0 or planet.j2 != 0.0 or planet.rotation_rate_rad_s != 0.0:
        raise ValueError(f"batch runs need a spherical, non-rotating planet without J2; got "
                         f"{planet.name!r}")
    if not isinstance(aero, AxisymmetricTableAero):
        raise ValueError(f"batch runs need AxisymmetricTableAero, got {type(aero).__name__}")

    def table(values):
        arr = np.asarray(values, dtype=float)
        return arr.reshape(1, -1) if aero.mach is None else arr

    return BatchCase(
        y0=initial_state_vector(planet, sim.initial), mass_kg=float(sim.mass.mass_kg),
        inertia_kg_m2=tuple(float(i) for i in sim.mass.inertia_kg_m2),
        gm_m3_s2=planet.gm_m3_s2, radius_m=planet.equatorial_radius_m,
        atmosphere=sim.atmosphere, alpha_deg=tuple(float(a) for a in aero.alpha_deg),
        mach=() if aero.mach is None else tuple(float(m) for m in aero.mach),
        ca=table(aero.ca), cn=table(aero.cn), xcp_over_diameter=table(aero.xcp_over_diameter),
        xcg_over_diameter=aero.xcg_over_diameter, diameter_m=aero.diameter_m,
        reference_area_m2=aero.reference_area_m2, reference_length_m=aero.reference_length_m,
        cmq_per_rad=aero.cmq_per_rad)


class _Atmosphere:
    """The engine's tabulated atmospheres on their 10-m grid nodes, vectorised, clamped.

    Each trajectory has its own atmosphere (an index into ``atmospheres``); the tables are
    sampled at the grid nodes of the engine's models, from 0 m up, so the interpolation is
    the engine's.
    """

    def __init__(self, atmospheres, index, step_m: float = 10.0):
        tops = [a.altitude_range_m[1] for a in atmospheres]
        lo = max(0.0, max(a.altitude_range_m[0] for a in atmospheres))
        n = int(round((min(tops) - lo) / step_m)) + 1
        h = lo + step_m * np.arange(n)
        t, a, lr = [], [], []
        for atmosphere in atmospheres:
            states = [atmosphere(float(x)) for x in h]
            t.append([st.temperature_K for st in states])
            a.append([st.speed_of_sound_m_s for st in states])
            lr.append(np.log([st.density_kg_m3 for st in states]))
        self.h0, self.dh, self.n = lo, step_m, n
        self.temperature = np.concatenate(t)
        self.sound = np.concatenate(a)
        self.ln_density = np.concatenate(lr)
        self.offset = np.asarray(index, dtype=np.int64) * n
        self._arrays = (float(lo), float(step_m), int(n), self.offset, self.temperature,
                        self.ln_density, self.sound)

    def arrays(self):
        """Grid origin, step, nodes, offsets and the three tables, for the compiled loops."""
        return self._arrays


class _Tables:
    """Per-trajectory aerodynamic tables on a common uniform alpha grid and Mach grid."""

    def __init__(self, cases):
        alpha = np.asarray(cases[0].alpha_deg)
        mach = np.asarray(cases[0].mach, dtype=float)
        for c in cases:
            if c.alpha_deg != cases[0].alpha_deg or c.mach != cases[0].mach:
                raise ValueError("every case of a batch needs the same alpha and Mach grids")
        step = np.diff(alpha)
        if np.ptp(step) > 1e-9 * step.mean() or alpha[0] != 0.0:
            raise ValueError("batch runs need a uniform alpha grid starting at 0 deg")
        self.dalpha, self.alpha_max, self.na = float(step.mean()), float(alpha[-1]), alpha.size
        if mach.size == 1:
            raise ValueError("a Mach grid needs >= 2 points (or none)")
        self.mach = mach if mach.size else np.array([0.0, 1.0])
        self.nm = self.mach.size
        # (3, K * n_mach * n_alpha): CA, CN, x_cp; a Mach-independent table is repeated
        stacked = []
        for c in cases:
            rows = [np.asarray(t, dtype=float) for t in (c.ca, c.cn, c.xcp_over_diameter)]
            rows = [np.repeat(r, self.nm, axis=0) if r.shape[0] == 1 else r for r in rows]
            stacked.append(np.stack(rows))
        self.flat = np.concatenate([t.reshape(3, -1) for t in stacked], axis=1)
        self.base = np.arange(len(cases)) * (self.nm * self.na)
        self._arrays = (self.dalpha, int(self.na), np.ascontiguousarray(self.mach, dtype=float),
                        self.base, np.ascontiguousarray(self.flat))

    def arrays(self):
        """Alpha step, alpha nodes, Mach grid, offsets and the stacked tables, for _rhs."""
        return self._arrays


class _Model:
    """Right-hand side of the engine's equations of motion for a batch (arrays of shape (K,))."""

    def __init__(self, cases, atmosphere):
        def col(name):
            return np.array([getattr(c, name) for c in cases], dtype=float)

        self.gm, self.radius = cases[0].gm_m3_s2, cases[0].radius_m
        self.mass = col("mass_kg")
        inertia = np.array([c.inertia_kg_m2 for c in cases], dtype=float)
        if np.any(np.abs(inertia[:, 1] - inertia[:, 2]) > 1e-12 * inertia[:, 1]):
            raise ValueError("batch runs need a body of revolution: pitch inertia = yaw inertia")
        self.ix, self.inv_it = inertia[:, 0], 1.0 / inertia[:, 1]
        self.xcg, self.diameter = col("xcg_over_diameter"), col("diameter_m")
        self.area, self.length = col("reference_area_m2"), col("reference_length_m")
        self.cmq = col("cmq_per_rad")
        self.atmosphere = atmosphere
        self.tables = _Tables(cases)
        # per-trajectory constants of the right-hand side, one row each (see _rhs)
        self.parameters = np.ascontiguousarray(np.stack([
            1.0 / self.mass, self.ix, self.inv_it, self.xcg, self.diameter, self.area,
            self.length, self.cmq]))

    def air_data(self, altitude, speed, u, v, w, temperature, ln_density, sound):
        """Altitude, total alpha (deg), speed, rho, T, a from :func:`_flight_terms`."""
        cross = np.hypot(v, w)
        return (altitude, np.degrees(np.arctan2(cross, u)), speed, np.exp(ln_density),
                temperature, sound)

    def flight(self, y):
        """Air data of states ``y`` (13, K): altitude, total alpha (deg), speed, rho, T, a."""
        return self.air_data(*_flight_terms(y, self.radius, self.atmosphere.arrays()))

    def derivative(self, y, u, v, w, ln_density, sound):
        """dy/dt of states ``y`` (13, K) from their :func:`_rhs_terms` (u, v, w, ln rho, a)."""
        cross = np.hypot(v, w)
        alpha_deg = np.degrees(np.arctan2(cross, u))
        return _rhs(y, u, v, w, cross, alpha_deg, np.exp(ln_density), sound, self.gm,
                    self.parameters, self.tables.arrays())

    def __call__(self, y):
        # The arithmetic runs in two compiled loops; the transcendental functions (hypot,
        # arctan2, exp) stay NumPy calls between them, so every bit is NumPy's.
        return self.derivative(y, *_rhs_terms(y, self.radius, self.atmosphere.arrays()))


class _Extrema:
    """Per-trajectory lists of envelope points: (2, K, capacity) altitude (ft) and value."""

    def __init__(self, k):
        self.count = np.zeros(k, dtype=np.int64)
        self.data = np.full((2, k, _EXTREMA_CAPACITY), np.nan)

    def make_room(self, largest):
        """Double the capacity if a run's list may be full after the next step."""
        if largest >= self.data.shape[2]:
            self.data = np.concatenate([self.data, np.full_like(self.data, np.nan)], axis=2)

    def points(self, j):
        n = self.count[j]
        return self.data[0, j, :n].copy(), self.data[1, j, :n].copy()


def run_batch(cases, *, step_s: float = DEFAULT_STEP_S, floor_ft: float = 0.0,
              duration_s: float = 400.0, coarse_step_s: float = 0.1, thresholds_deg=(),
              slow_below_ft: float = SLOW_BELOW_FT, slow_step_s: float = SLOW_STEP_S
              ) -> list[TrajectoryRecord]:
    """Integrate ``cases`` together from t = 0 until each reaches ``floor_ft``.

    Parameters
    ----------
    cases : sequence of BatchCase
        Same planet, alpha and Mach grids for all (atmospheres may differ).
    step_s : float
        Fixed RK4 step, s.
    floor_ft : float
        Altitude at which a run ends, ft (0: the ground; the atmosphere is held at its sea
        level values for the last step's probes below 0).
    duration_s : float
        Time limit, s.
    coarse_step_s : float
        Spacing of the coarse time history, s (>= the largest step).
    thresholds_deg : sequence of float
        Angles whose lowest exceedance altitude is recorded (the antenna onsets).
    slow_below_ft, slow_step_s : float
        Below ``slow_below_ft`` a run continues with the step ``slow_step_s``: the subsonic
        descent, where the dynamic pressure is a hundredth of its peak and nothing the note
        states happens, takes four fifths of the flight time (``benchmarks/bench_study.py``
        shows the stated numbers do not move).

    Returns
    -------
    list of TrajectoryRecord
        In the order of ``cases``.
    """
    cases = list(cases)
    if not cases:
        return []
    h_fast = float(check_range("step_s", step_s, 1e-5, 0.05, unit="s"))
    h_slow = float(check_range("slow_step_s", slow_step_s, h_fast, 0.05, unit="s"))
    check_greater("duration_s", duration_s, 0.0)
    check_range("floor_ft", floor_ft, 0.0, 2.0e5, unit="ft")
    check_range("coarse_step_s", coarse_step_s, h_slow, 10.0, unit="s")
    for c in cases:
        if c.gm_m3_s2 != cases[0].gm_m3_s2 or c.radius_m != cases[0].radius_m:
            raise ValueError("every case of a batch needs the same planet")
    atmospheres = list({id(c.atmosphere): c.atmosphere for c in cases}.values())
    index = [next(i for i, a in enumerate(atmospheres) if a is c.atmosphere) for c in cases]
    model = _Model(cases, _Atmosphere(atmospheres, index))
    k = len(cases)
    y = np.stack([np.asarray(c.y0, dtype=float) for c in cases], axis=1)
    floor_m, slow_m = floor_ft * FT, slow_below_ft * FT
    thresholds = np.asarray(thresholds_deg, dtype=float)

    active = np.ones(k, dtype=bool)
    status = np.full(k, _kernels.TIME_LIMIT, dtype=np.int64)
    final_t = np.full(k, np.nan)
    final_h = np.full(k, np.nan)
    t = np.zeros(k)
    t_prev = np.zeros(k)
    h = np.full(k, h_fast)
    maxima, minima = _Extrema(k), _Extrema(k)
    series = _Series(k, int(duration_s / coarse_step_s) + 3)
    exposure = np.full((thresholds.size, k), np.nan)
    altitude, alpha, speed, density, temperature, sound = model.flight(y)
    max_alpha = alpha.copy()
    h1, a1 = altitude.copy(), alpha.copy()          # sample n-1
    h0, a0 = np.full(k, np.nan), np.full(k, np.nan)  # sample n-2 (from the second step)
    series.add(active, (t, altitude, alpha, speed, density, temperature, sound))
    next_sample = np.full(k, coarse_step_s)
    for i, angle in enumerate(thresholds):
        exposure[i] = np.where(alpha > angle, altitude / FT, np.nan)
    radius, air = model.radius, model.atmosphere.arrays()
    limits = (float(model.tables.alpha_max + 1e-9), float(floor_m), float(duration_s),
              float(coarse_step_s), float(slow_m), h_slow, float(FT))
    for step in range(int(math.ceil(duration_s / h_fast))):
        # the arithmetic runs in compiled loops; hypot, arctan2, degrees and exp are NumPy's
        k1 = model.derivative(y, *_kernels.rhs_terms(y, radius, air))
        k2 = model.derivative(*_kernels.stage_terms(y, k1, h, 0.5, radius, air))
        k3 = model.derivative(*_kernels.stage_terms(y, k2, h, 0.5, radius, air))
        k4 = model.derivative(*_kernels.stage_terms(y, k3, h, 1.0, radius, air))
        terms = _kernels.advance(y, k1, k2, k3, k4, h, t, t_prev, active, status, final_t,
                                 final_h, h1, float(FT), radius, air)
        altitude, alpha, speed, density, temperature, sound = model.air_data(*terms)
        n_active, most_points, most_samples = _kernels.bookkeep(
            step > 0, altitude, alpha, speed, density, temperature, sound, t, t_prev, h,
            active, status, final_t, final_h, max_alpha, exposure, thresholds, h1, a1, h0,
            a0, maxima.data, maxima.count, minima.data, minima.count, series.data,
            series.count, next_sample, limits)
        if n_active == 0:
            break
        maxima.make_room(most_points)
        minima.make_room(most_points)
        series.make_room(most_samples)
    status = np.array([STATUS[code] for code in status], dtype=object)
    return [_record(j, status, series, maxima, minima, max_alpha, exposure, thresholds,
                    final_t, final_h) for j in range(k)]


class _Series:
    """Per-trajectory coarse time histories in preallocated arrays."""

    def __init__(self, k, capacity):
        self.count = np.zeros(k, dtype=np.int64)
        self.data = np.full((7, k, capacity), np.nan)

    def add(self, mask, columns):
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        self.make_room(self.count[idx].max())
        for row, column in enumerate(columns):
            self.data[row, idx, self.count[idx]] = column[idx]
        self.count[idx] += 1

    def make_room(self, largest):
        """Double the capacity if a run's history may be full after the next step."""
        if largest >= self.data.shape[2]:
            self.data = np.concatenate([self.data, np.full_like(self.data, np.nan)], axis=2)

    def of(self, j):
        return self.data[:, j, :self.count[j]]


def _record(j, status, series, maxima, minima, max_alpha, exposure, thresholds, final_t,
            final_h) -> TrajectoryRecord:
    time_s, alt_m, alpha, speed, density, temperature, sound = series.of(j)
    coarse = {"time_s": time_s, "altitude_ft": alt_m / FT, "total_alpha_deg": alpha,
              "dynamic_pressure_lbf_ft2": 0.5 * density * speed * speed / LBF_FT2,
              "speed_ft_s": speed / FT, "mach": speed / sound, "density_kg_m3": density,
              "temperature_K": temperature}
    h_max, v_max = maxima.points(j)
    h_min, v_min = minima.points(j)
    return TrajectoryRecord(
        status=str(status[j]), max_altitude_ft=h_max, max_deg=v_max, min_altitude_ft=h_min,
        min_deg=v_min, coarse=coarse, max_total_alpha_deg=float(max_alpha[j]),
        exposure_altitude_ft={float(a): float(exposure[i, j]) for i, a in enumerate(thresholds)},
        final_time_s=float(final_t[j]), final_altitude_ft=float(final_h[j]))
