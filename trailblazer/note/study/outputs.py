"""The numbers the note states about one reentry run, from a batched trajectory record.

The note's motion statements (pp. 5, 9, Fig. 11) are read off one run each: the total-yaw
envelope at 80 000 ft, the largest total angle, the neck of the envelope (judged on its width,
:func:`trailblazer.note.flight.envelope_neck`) against the altitude of maximum dynamic
pressure, the speed and Mach number at 100 000 ft, and the full-scale Reynolds numbers at the
two tunnel Mach numbers (p. 4). :func:`run_outputs` returns them as plain floats (NaN when a
run does not give one, e.g. when it left the 0-30 deg aerodynamic table).
"""

from __future__ import annotations

import math

import numpy as np

from trailblazer.motion.envelope import crossing, envelope_at
from trailblazer.note.conditions import condition, medium
from trailblazer.note.flight import envelope_neck, reynolds_per_ft_from_state
from trailblazer.note.study.batch import TrajectoryRecord

__all__ = ["EVALUATION_ALTITUDE_FT", "RUN_OUTPUTS", "run_outputs"]

#: Altitude of the note's envelope values (p. 9: "at 80 000 feet altitude"), ft.
EVALUATION_ALTITUDE_FT = 80000.0

#: Output name -> how it is computed from a run of the batch integrator.
RUN_OUTPUTS = {
    "envelope_max_deg_80kft": "upper total-yaw envelope at 80 000 ft, deg",
    "envelope_min_deg_80kft": "lower total-yaw envelope at 80 000 ft, deg",
    "max_total_alpha_deg": "largest total angle of attack of the run, deg",
    "max_q_lbf_ft2": "largest dynamic pressure, lbf/ft^2",
    "max_q_altitude_ft": "altitude of the largest dynamic pressure, ft",
    "neck_altitude_ft": "altitude of the envelope neck (width minimum that reopens), ft",
    "neck_width_deg": "envelope width at the neck, deg",
    "narrowest_altitude_ft": "altitude where the envelope width is smallest over the run, ft",
    "neck_minus_max_q_altitude_ft": "neck altitude minus the altitude of maximum q, ft",
    "speed_ft_s_100kft": "speed at 100 000 ft, ft/s",
    "mach_100kft": "Mach number at 100 000 ft",
    "reynolds_per_ft_at_air_mach": "Reynolds number per ft at the air tunnel's Mach number",
    "reynolds_per_ft_at_helium_mach": "Reynolds number per ft at the helium tunnel's Mach number",
    "reynolds_per_ft_at_tunnel_equivalent_mach": "Reynolds number per ft where the body passes "
                                                 "the flight Mach number the note matches to "
                                                 "the helium tunnel's Re/ft (p. 4)",
    "final_altitude_ft": "altitude where the run ended, ft",
    "initial_total_alpha_deg": "total angle of attack at the start, deg",
    "left_table": "1 if the total angle left the 0-30 deg table, else 0",
}


def _nan(value):
    return math.nan if value is None else float(value)


def run_outputs(record: TrajectoryRecord, thresholds_deg=()) -> dict:
    """The :data:`RUN_OUTPUTS` of one run, plus ``exposure_altitude_ft.<angle>`` per threshold.

    ``exposure_altitude_ft.<angle>`` is the lowest altitude at which the total angle still
    exceeded ``<angle>`` (NaN if never).
    """
    env = record.envelope()
    try:
        top, bottom = envelope_at(env, EVALUATION_ALTITUDE_FT)
    except ValueError:          # the envelope does not reach 80 000 ft (run stopped above it)
        top = bottom = math.nan
    c = record.coarse
    h, q = c["altitude_ft"], c["dynamic_pressure_lbf_ft2"]
    i_q = int(np.argmax(q)) if q.size else 0
    neck = envelope_neck(env)
    neck_h = _nan(neck["neck_altitude_ft"])
    reynolds = reynolds_per_ft_from_state(c["density_kg_m3"], c["temperature_K"],
                                          c["speed_ft_s"])
    altitude_100 = condition("flow_turn.altitude")
    h_up = h[::-1]
    reached = h.size > 1 and h.min() <= altitude_100 <= h.max()
    out = {
        "envelope_max_deg_80kft": top, "envelope_min_deg_80kft": bottom,
        "max_total_alpha_deg": record.max_total_alpha_deg,
        "max_q_lbf_ft2": float(q[i_q]) if q.size else math.nan,
        "max_q_altitude_ft": float(h[i_q]) if q.size else math.nan,
        "neck_altitude_ft": neck_h, "neck_width_deg": _nan(neck["neck_width_deg"]),
        "narrowest_altitude_ft": _nan(neck["narrowest_altitude_ft"]),
        "neck_minus_max_q_altitude_ft": neck_h - float(h[i_q]) if q.size else math.nan,
        "speed_ft_s_100kft": (float(np.interp(altitude_100, h_up, c["speed_ft_s"][::-1]))
                              if reached else math.nan),
        "mach_100kft": float(np.interp(altitude_100, h_up, c["mach"][::-1])) if reached
        else math.nan,
        "reynolds_per_ft_at_air_mach": _nan(crossing(reynolds, c["mach"], medium("air").mach)),
        "reynolds_per_ft_at_helium_mach": _nan(crossing(reynolds, c["mach"],
                                                        medium("helium").mach)),
        "reynolds_per_ft_at_tunnel_equivalent_mach": _nan(crossing(
            reynolds, c["mach"], condition("helium.flight_mach_at_tunnel_reynolds"))),
        "final_altitude_ft": record.final_altitude_ft,
        "initial_total_alpha_deg": float(c["total_alpha_deg"][0]),
        "left_table": 1.0 if record.status == "left table" else 0.0,
    }
    for angle in thresholds_deg:
        out[f"exposure_altitude_ft.{float(angle):g}"] = record.exposure_altitude_ft.get(
            float(angle), math.nan)
    if record.status != "ground":   # the run stopped early: no neck can be judged
        for key in ("neck_altitude_ft", "neck_width_deg", "narrowest_altitude_ft",
                    "neck_minus_max_q_altitude_ft"):
            out[key] = math.nan
    return out
