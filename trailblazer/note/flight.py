"""Flight conditions along one of the note's reentry runs: speed, Mach, q and Reynolds number.

The note quotes the Reynolds number of its runs in the ARDC 1959 atmosphere (p. 9); the
engine's time history carries speed, Mach and dynamic pressure, and this module adds the
Reynolds number per foot from the layered ARDC 1959 model with Sutherland viscosity.
"""

from __future__ import annotations

import numpy as np

from trailblazer.atmosphere.layered import ardc1959_ft
from trailblazer.flow.transport import sutherland_viscosity
from trailblazer.motion.envelope import crossing
from trailblazer.note.conditions import condition, medium
from trailblazer.units import FT

__all__ = ["reynolds_per_ft", "reynolds_per_ft_from_state", "flight_conditions",
           "stated_flight_numbers", "envelope_width", "envelope_neck", "NECK_REOPENING_DEG",
           "NECK_REOPENING_FRACTION"]

#: A narrowing of the total-yaw envelope counts as a neck only if the envelope opens again
#: below it by at least this many degrees and this fraction of the width at the neck (our
#: rule: the note's word "necking down", p. 9, implies a visible narrowing and reopening).
NECK_REOPENING_DEG = 0.05
#: The fraction of the width at the neck by which the envelope must open again (as above).
NECK_REOPENING_FRACTION = 0.10


def reynolds_per_ft(altitude_ft, speed_ft_s):
    """Free-stream Reynolds number per foot, rho V / mu, in the ARDC 1959 atmosphere.

    Density and Sutherland viscosity from :func:`trailblazer.atmosphere.layered.ardc1959_ft`.
    """
    state = ardc1959_ft(np.asarray(altitude_ft, dtype=float))
    speed_m_s = np.asarray(speed_ft_s, dtype=float) * FT
    return np.asarray(state.density_kg_m3) * speed_m_s / np.asarray(
        state.dynamic_viscosity_Pa_s) * FT


def flight_conditions(history):
    """Speed, Mach, dynamic pressure and Reynolds number per foot along a time history.

    ``history`` is a NESC-named DataFrame (:func:`trailblazer.motion.outputs.time_history`).
    Returns a dict of arrays: ``time_s``, ``altitude_ft``, ``speed_ft_s``, ``mach``,
    ``dynamic_pressure_lbf_ft2``, ``reynolds_per_ft``.
    """
    v = np.sqrt(history["feVelocity_ft_s_X"] ** 2 + history["feVelocity_ft_s_Y"] ** 2
                + history["feVelocity_ft_s_Z"] ** 2).to_numpy()
    h = history["altitudeMsl_ft"].to_numpy()
    return {"time_s": history["time"].to_numpy(), "altitude_ft": h, "speed_ft_s": v,
            "mach": history["mach"].to_numpy(),
            "dynamic_pressure_lbf_ft2": history["dynamicPressure_lbf_ft2"].to_numpy(),
            "reynolds_per_ft": reynolds_per_ft(np.clip(h, 0.0, None), v)}


def stated_flight_numbers(history) -> dict:
    """The flight numbers the note states for its model 1 run (pp. 5, 9), from a time history.

    Returns
    -------
    dict
        ``speed_100kft_ft_s`` and ``mach_100kft``: speed and Mach number at the altitude of
        the note's flow-turn estimate (100 000 ft, p. 5); ``re_at_air_mach`` and
        ``re_at_helium_mach``: Reynolds number per ft where the Mach number crosses the air
        and helium tunnel values (None if not crossed); ``re_at_flight_mach``: Reynolds
        number per ft where the Mach number crosses the flight Mach number the note matches
        to the helium tunnel, 17.4 (p. 4; None if not crossed); ``mach_at_helium_re``: Mach number
        where Re/ft crosses the helium tunnel's rounded 8.6e6 (p. 9); ``re_max_per_ft``,
        ``mach_min``: the run's largest Re/ft and smallest Mach number.
    """
    fc = flight_conditions(history)
    h_up = fc["altitude_ft"][::-1]
    altitude = condition("flow_turn.altitude")
    return {
        "speed_100kft_ft_s": float(np.interp(altitude, h_up, fc["speed_ft_s"][::-1])),
        "mach_100kft": float(np.interp(altitude, h_up, fc["mach"][::-1])),
        "re_at_air_mach": crossing(fc["reynolds_per_ft"], fc["mach"], medium("air").mach),
        "re_at_helium_mach": crossing(fc["reynolds_per_ft"], fc["mach"],
                                      medium("helium").mach),
        "re_at_flight_mach": crossing(fc["reynolds_per_ft"], fc["mach"],
                                      condition("helium.flight_mach_at_tunnel_reynolds")),
        "mach_at_helium_re": crossing(fc["mach"], fc["reynolds_per_ft"],
                                      condition("helium.reynolds_per_ft_rounded")),
        "re_max_per_ft": float(fc["reynolds_per_ft"].max()),
        "mach_min": float(fc["mach"].min()),
    }


def reynolds_per_ft_from_state(density_kg_m3, temperature_K, speed_ft_s):
    """Reynolds number per foot, rho V / mu, from an atmosphere state with Sutherland viscosity.

    The same law as :func:`reynolds_per_ft` uses for ARDC 1959
    (:func:`trailblazer.flow.transport.sutherland_viscosity`), for any atmosphere.
    """
    speed_m_s = np.asarray(speed_ft_s, dtype=float) * FT
    mu = sutherland_viscosity(np.asarray(temperature_K, dtype=float))
    return np.asarray(density_kg_m3, dtype=float) * speed_m_s / mu * FT


def envelope_width(envelope, step_ft: float = 500.0):
    """Width (maximum minus minimum) of a total-yaw envelope on a uniform altitude grid.

    Parameters
    ----------
    envelope : dict
        As :func:`trailblazer.motion.envelope.yaw_envelope` returns.
    step_ft : float
        Grid spacing, ft.

    Returns
    -------
    tuple of numpy.ndarray
        ``(altitude_ft, width_deg)``, altitude decreasing, over the span both envelopes
        cover; the envelopes are interpolated linearly in altitude; empty arrays when one
        envelope has fewer than two points.
    """
    h_max, v_max = np.asarray(envelope["max_altitude_ft"]), np.asarray(envelope["max_deg"])
    h_min, v_min = np.asarray(envelope["min_altitude_ft"]), np.asarray(envelope["min_deg"])
    if h_max.size < 2 or h_min.size < 2:
        return np.array([]), np.array([])
    top = min(h_max.max(), h_min.max())
    bottom = max(h_max.min(), h_min.min())
    if not top > bottom:
        return np.array([]), np.array([])
    grid = np.arange(top, bottom, -abs(step_ft))
    order_max, order_min = np.argsort(h_max), np.argsort(h_min)
    upper = np.interp(grid, h_max[order_max], v_max[order_max])
    lower = np.interp(grid, h_min[order_min], v_min[order_min])
    return grid, np.maximum(upper - lower, 0.0)


def envelope_neck(envelope, step_ft: float = 500.0) -> dict:
    """Where the total-yaw envelope necks down: the highest qualifying minimum of its width.

    A local minimum of :func:`envelope_width` (width no larger than its neighbours) is a neck
    when the width somewhere below it exceeds the minimum by at least
    :data:`NECK_REOPENING_DEG` and :data:`NECK_REOPENING_FRACTION` of the minimum width. The
    note says the envelope "necks down" at maximum dynamic pressure (p. 9); the width, not the
    upper envelope alone, measures a neck (fidelity audit, section 5d).

    Returns
    -------
    dict
        ``neck_altitude_ft`` and ``neck_width_deg`` (None when there is no neck),
        ``reopening_deg`` (how far the width opens again below the neck), and
        ``narrowest_altitude_ft`` / ``narrowest_width_deg``: where the width is smallest
        over the whole run, neck or not (for an envelope that never reopens this is where
        it ends up narrowest).
    """
    grid, width = envelope_width(envelope, step_ft)
    none = {"neck_altitude_ft": None, "neck_width_deg": None, "reopening_deg": None,
            "narrowest_altitude_ft": None, "narrowest_width_deg": None}
    if grid.size < 3:
        return none
    k = int(np.argmin(width))
    none.update(narrowest_altitude_ft=float(grid[k]), narrowest_width_deg=float(width[k]))
    below_max = np.maximum.accumulate(width[::-1])[::-1]   # largest width at or below each
    for i in range(1, grid.size - 1):
        if width[i] <= width[i - 1] and width[i] <= width[i + 1]:
            reopening = below_max[i + 1] - width[i]
            if reopening >= max(NECK_REOPENING_DEG, NECK_REOPENING_FRACTION * width[i]):
                return {**none, "neck_altitude_ft": float(grid[i]),
                        "neck_width_deg": float(width[i]), "reopening_deg": float(reopening)}
    return none
