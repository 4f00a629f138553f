"""The study's engine task: fly one run of a point with the adaptive engine, as notebook 08 does.

The batch integrator (:mod:`.motion_task`) flies every run of a study; the runs of the
register's primary point are flown again here, by the adaptive engine (DOP853 with dense
output, through :func:`trailblazer.note.reentry.fly` as notebook 08's runs) at the tolerance
and floor of notebook 08, and reduced by the same functions notebook 08 uses
(:func:`trailblazer.motion.envelope.summary`, :func:`trailblazer.note.flight.envelope_neck`,
:func:`trailblazer.note.flight.stated_flight_numbers`). So the study's value of a claim at
its primary point and the scorecard's value come from one code path and agree to rounding
(a test holds them to 1e-9), while every other point keeps the batch integrator, whose
difference from the engine at the primary the study stores beside it.
"""

from __future__ import annotations

import math

import numpy as np

from trailblazer.motion.envelope import summary
from trailblazer.motion.integrate import SimulationError
from trailblazer.note.flight import envelope_neck, stated_flight_numbers
from trailblazer.note.reentry import engine_stop, fly
from trailblazer.note.study.outputs import EVALUATION_ALTITUDE_FT, RUN_OUTPUTS
from trailblazer.note.study.trajectories import simulation

__all__ = ["engine_task", "engine_outputs"]


def _nan(value):
    return math.nan if value is None else float(value)


def engine_outputs(history, thresholds_deg=()) -> dict:
    """The :data:`~trailblazer.note.study.outputs.RUN_OUTPUTS` of one engine run.

    Parameters
    ----------
    history : pandas.DataFrame
        NESC-named time history with ``attrs["envelope"]`` from
        :func:`~trailblazer.motion.envelope.dense_envelope`.
    thresholds_deg : sequence of float
        Antenna onset angles, deg: ``exposure_altitude_ft.<angle>`` is the lowest sampled
        altitude at which the total angle still exceeded ``<angle>`` (NaN if never).
    """
    env = history.attrs["envelope"]
    h = history["altitudeMsl_ft"].to_numpy()
    alpha = history["totalAngleOfAttack_deg"].to_numpy()
    # NaN envelope values when the run ended above 80 000 ft
    s = summary(history, EVALUATION_ALTITUDE_FT, envelope=env, nan_outside=True)
    neck = envelope_neck(env)
    flight = stated_flight_numbers(history)
    neck_h = _nan(neck["neck_altitude_ft"])
    out = {
        "envelope_max_deg_80kft": s["envelope_max_deg_at"],
        "envelope_min_deg_80kft": s["envelope_min_deg_at"],
        "max_total_alpha_deg": s["max_total_alpha_deg"],
        "max_q_lbf_ft2": s["max_q_lbf_ft2"], "max_q_altitude_ft": s["max_q_altitude_ft"],
        "neck_altitude_ft": neck_h, "neck_width_deg": _nan(neck["neck_width_deg"]),
        "narrowest_altitude_ft": _nan(neck["narrowest_altitude_ft"]),
        "neck_minus_max_q_altitude_ft": neck_h - s["max_q_altitude_ft"],
        "speed_ft_s_100kft": flight["speed_100kft_ft_s"], "mach_100kft": flight["mach_100kft"],
        "reynolds_per_ft_at_air_mach": _nan(flight["re_at_air_mach"]),
        "reynolds_per_ft_at_helium_mach": _nan(flight["re_at_helium_mach"]),
        "reynolds_per_ft_at_tunnel_equivalent_mach": _nan(flight["re_at_flight_mach"]),
        "final_altitude_ft": s["final_altitude_ft"],
        "initial_total_alpha_deg": float(alpha[0]),
        "left_table": 0.0,
    }
    assert set(out) == set(RUN_OUTPUTS), sorted(set(out) ^ set(RUN_OUTPUTS))
    for angle in thresholds_deg:
        above = h[alpha > float(angle)]
        out[f"exposure_altitude_ft.{float(angle):g}"] = (float(above.min()) if above.size
                                                          else math.nan)
    return out


def engine_task(point: dict, model: str, damped: bool, rtol: float, floor_ft: float,
                thresholds_deg) -> dict:
    """Fly one run of ``point`` with the adaptive engine; return its outputs.

    Parameters
    ----------
    point : dict
        A register point (:mod:`~trailblazer.note.study.register`).
    model : str
    damped : bool
        Table I's Cmq (True) or Cmq = 0.
    rtol : float
        The engine's relative tolerance (notebook 08: 1e-8, fast build 1e-6).
    floor_ft : float
        Altitude at which the run ends, ft.
    thresholds_deg : sequence of float
        Antenna onset angles, deg.

    Returns
    -------
    dict
        :func:`engine_outputs`; when the engine stops the run (a guard, or the total angle
        leaves the 0-30 deg table) every output is NaN and ``left_table`` is 1.
    """
    sim = simulation(point, model, damped, floor_ft=floor_ft, rtol=rtol)
    try:
        history = fly(sim, dense=True)
    except (SimulationError, ValueError) as exc:
        if not engine_stop(exc):
            raise
        out = dict.fromkeys(RUN_OUTPUTS, math.nan) | {"left_table": 1.0}
        return out | {f"exposure_altitude_ft.{float(a):g}": math.nan for a in thresholds_deg}
    return engine_outputs(history, np.asarray(thresholds_deg, dtype=float).tolist())
