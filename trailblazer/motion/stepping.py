"""A flight on the compiled DOP853 integrator: the Python around one compiled call.

:func:`fly_compiled` is what :func:`trailblazer.motion.integrate.simulate` runs for every
scenario whose models the kernel evaluates itself and whose method is DOP853 (the default):
it sets up the arrays, calls the compiled :func:`~trailblazer.motion.dop853.advance` until
the run ends (coming back for each progress line and for more room for the continuous
solution), and turns what it returns into the engine's result or error, with the same
statuses and messages as the ``solve_ivp`` path that the other scenarios take.
"""

from __future__ import annotations

import math

import numpy as np

from trailblazer.motion import dop853_slots as s
from trailblazer.motion import kernel_data

__all__ = ["ADVANCE_ARGS", "DenseSolution", "fly_compiled", "run_arrays"]

#: The smallest relative tolerance DOP853 is run at (as ``solve_ivp``: 100 machine epsilon).
RTOL_FLOOR = 100 * np.finfo(float).eps
_STATUS = {s.GROUND: "ground impact", s.RUNAWAY: "runaway rates", s.FLOOR: "altitude floor",
           s.TOP: "atmosphere top"}


class DenseSolution:
    """The continuous solution of a compiled run: the steps' DOP853 interpolants.

    Called like ``scipy.integrate.OdeSolution``: ``sol(t)`` is the state (13,) at a time, or
    (13, n) at n times, between ``t_min`` and ``t_max``; ``ts`` are the
    breakpoints (steps, the last one the stop).
    """

    def __init__(self, engine, breaks, ends, start_y, stages):
        self._engine = engine
        self.ts, self._ends, self._y, self._stages = breaks, ends, start_y, stages
        self.t_min, self.t_max = float(breaks[0]), float(breaks[-1])
        self.n_segments = len(ends)

    def __call__(self, t):
        times = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        out = np.empty((times.size, 13))
        self._engine.interpolate_many(self.ts, self._ends, self._y, self._stages,
                                      self.n_segments, times, out)
        return out[0] if np.ndim(t) == 0 else out.T


def run_arrays(sim, dense, data=None):
    """The run's settings and working arrays, as :func:`~trailblazer.motion.dop853.advance`
    takes them (``data``: ``sim`` packed, when the caller has it)."""
    from trailblazer.motion.integrate import initial_state_vector, output_instants

    settings = sim.integrator
    reals, ints = np.zeros(s.N_REALS), np.zeros(s.N_INTS, dtype=np.int64)
    reals[s.R_T_BOUND], reals[s.R_RTOL] = sim.duration_s, max(settings.rtol, RTOL_FLOOR)
    reals[s.R_MAX_STEP], reals[s.R_MAX_RATE] = settings.max_step_s, settings.max_rate_rad_s
    reals[s.R_NEXT_REPORT] = math.inf
    if sim.altitude_floor_m is not None:
        ints[s.I_HAS_FLOOR], reals[s.R_FLOOR] = 1, sim.altitude_floor_m
    top = getattr(sim.atmosphere, "altitude_range_m", (-math.inf, math.inf))[1]
    if math.isfinite(top):
        ints[s.I_HAS_TOP], reals[s.R_TOP] = 1, top
    ints[s.I_MAX_STEPS], ints[s.I_DENSE] = settings.max_steps, int(dense)
    t_eval = output_instants(sim)
    capacity = 512 if dense else 0
    vec = [np.zeros(13) for _ in range(5)]
    y = np.array(initial_state_vector(sim.planet, sim.initial), dtype=float)
    return {
        "y": y, "yold": vec[0], "f": vec[1], "K": np.zeros((s.N_EXTENDED, 13)),
        "ynew": vec[2], "ytmp": vec[3], "atol": np.asarray(settings.atol_vector(), float),
        "data": kernel_data.pack(sim) if data is None else data,
        "ext": np.zeros(kernel_data.EXT_SIZE),
        "work": np.zeros(kernel_data.WORK_SIZE), "g": np.zeros(s.N_EVENTS),
        "gnew": np.zeros(s.N_EVENTS), "t_eval": t_eval, "out_t": np.empty(t_eval.size),
        "out_y": np.empty((t_eval.size, 13)), "y_event": vec[4],
        "dense_t": np.zeros(capacity + 1), "dense_y": np.zeros((capacity, 13)),
        "dense_F": np.zeros((capacity, s.N_POWER, 13)), "reals": reals, "ints": ints,
    }


def _grow(a):
    """Twice the room for the continuous solution (``dense_*``), the steps so far kept."""
    n = a["dense_y"].shape[0]
    for key, shape in (("dense_t", (2 * n + 1,)), ("dense_y", (2 * n, 13)),
                       ("dense_F", (2 * n, s.N_POWER, 13))):
        grown = np.zeros(shape)
        grown[:a[key].shape[0]] = a[key]
        a[key] = grown


ADVANCE_ARGS = ("y", "yold", "f", "K", "ynew", "ytmp", "atol", "A", "B", "C", "E3", "E5",
                 "D", "data", "ext", "work", "g", "gnew", "t_eval", "out_t", "out_y",
                 "y_event", "dense_t", "dense_y", "dense_F", "reals", "ints")
_TABLEAU: dict = {}


def fly_compiled(sim, progress=None, progress_interval_s: float = 1.0, dense: bool = False,
                 data=None):
    """Fly ``sim`` on the compiled DOP853; as :func:`trailblazer.motion.integrate.simulate`
    (``data``: ``sim`` packed by :func:`~trailblazer.motion.kernel_data.pack`, if at hand).

    Raises
    ------
    SimulationError
        As :func:`~trailblazer.motion.integrate.simulate`, with the same messages.
    """
    from trailblazer.motion.engine_core import coefficients, load
    from trailblazer.motion.integrate import (
        budget_error,
        failure_error,
        make_result,
        position_altitude,
        status_error,
        stop_error,
    )

    engine = load()
    if not _TABLEAU:
        _TABLEAU.update(coefficients())
    a = run_arrays(sim, dense, data)
    a.update(_TABLEAU)
    reals, ints, y, planet = a["reals"], a["ints"], a["y"], sim.planet
    if engine.start(y, a["f"], a["ytmp"], a["atol"], a["data"], a["ext"], a["work"], reals,
                    ints, a["g"]) != 0:
        raise status_error(sim, int(ints[s.I_RHS_STATUS]), float(reals[s.R_T_FAIL]),
                           a["ytmp"], a["ext"], a["work"])

    def report():
        progress(float(reals[s.R_T]), position_altitude(planet, float(reals[s.R_T]),
                                                        y[0:3].tolist()))

    if progress is not None:
        report()
        reals[s.R_NEXT_REPORT] = progress_interval_s
        reals[s.R_INTERVAL] = progress_interval_s
    while True:
        code = engine.advance(*(a[k] for k in ADVANCE_ARGS))
        if code == s.DENSE_FULL:
            _grow(a)
            continue
        if code == s.PROGRESS or (code in (s.EVENT, s.FINISHED) and ints[s.I_PROGRESS_DUE]):
            report()
        if code != s.PROGRESS:
            break
    n_out = int(ints[s.I_N_OUT])
    time_s, state = a["out_t"][:n_out], a["out_y"][:n_out]
    solution = None
    if dense:
        n = int(ints[s.I_N_DENSE])
        breaks = a["dense_t"][:n + 1].copy()
        ends = a["dense_t"][1:n + 1].copy()
        if code == s.EVENT:
            breaks[-1] = reals[s.R_T_EVENT]
        solution = DenseSolution(engine, breaks, ends, a["dense_y"][:n].copy(),
                                 a["dense_F"][:n].copy())
    nfev = int(ints[s.I_NFEV])

    def result(status):
        return make_result(sim, time_s, state, status, nfev, solution)

    if code == s.RHS_FAILED:
        raise status_error(sim, int(ints[s.I_RHS_STATUS]), float(reals[s.R_T_FAIL]),
                           a["ytmp"], a["ext"], a["work"])
    if code == s.STEP_BUDGET:
        raise budget_error(sim, float(reals[s.R_T]), y)
    if code == s.STEP_TOO_SMALL:
        raise failure_error(sim, "Required step size is less than spacing between numbers.",
                            time_s, state, result("integrator failed"))
    if code == s.FINISHED:
        return result("completed")
    t_event = float(reals[s.R_T_EVENT])
    if n_out == 0 or t_event > time_s[-1]:
        time_s = np.append(time_s, t_event)
        state = np.vstack([state, a["y_event"]])
    status = _STATUS[int(ints[s.I_EVENT])]
    error = stop_error(sim, status, t_event, result(status))
    if error is not None:
        raise error
    return result(status)
