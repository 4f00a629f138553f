"""The note's base flow-turn estimate (p. 5): how far the flow turns at model 1's base.

The note quotes, from its refs. 7 and 8 (not available), a turn of 13.5 deg (equilibrium) and
9.0 deg (frozen flow) at the base of the full-scale model 1 body alone at alpha = 0,
100 000 ft, 15 900 ft/s, M = 16.0, against the 19.8-deg physical boundary angle. This module
estimates the frozen value with perfect-gas relations (:mod:`trailblazer.flow.baseflow`) for
three readings of the gas at the base shoulder and two base-pressure rules.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from trailblazer.flow import baseflow

__all__ = ["SHOULDER_GASES", "shoulder_states", "turn_deg", "turn_summary",
           "TURN_CURVE_COLUMNS", "turn_curves", "headline_turns"]

#: The three readings of the shoulder gas, with their labels.
SHOULDER_GASES = {"sharp_cone_edge": "sharp-cone edge gas (Taylor-Maccoll)",
                  "normal_shock_gas": "normal-shock gas, Newtonian $p_e$",
                  "normal_shock_gas_tm_pressure": "normal-shock gas, Taylor-Maccoll $p_e$"}


def shoulder_states(mach: float, cone_half_angle_rad: float) -> dict:
    """The gas at the base shoulder under each reading of :data:`SHOULDER_GASES`."""
    return {
        "sharp_cone_edge": baseflow.sharp_cone_shoulder_state(mach, cone_half_angle_rad),
        "normal_shock_gas": baseflow.normal_shock_shoulder_state(mach, cone_half_angle_rad),
        "normal_shock_gas_tm_pressure": baseflow.normal_shock_shoulder_state(
            mach, cone_half_angle_rad, surface_pressure="taylor_maccoll"),
    }


def turn_deg(state, base_pressure_ratio):
    """Prandtl-Meyer turn at the shoulder to ``base_pressure_ratio`` = p_b / p_inf, deg."""
    return np.degrees(baseflow.shoulder_turn_angle(state, base_pressure_ratio))


def turn_summary(states: dict, states_other_mach: dict, base_pressure_ratio: float,
                 free_temperature_K: float, frozen_deg: float, boundary_deg: float) -> dict:
    """Per shoulder gas: its state, the turns under both base-pressure rules, inversions.

    Parameters
    ----------
    states, states_other_mach : dict
        :func:`shoulder_states` at the note's Mach number and at a second one (the ARDC 1959
        Mach number of the note's speed).
    base_pressure_ratio : float
        p_b / p_inf of the free-stream rule (Cp,b = -1/M^2).
    free_temperature_K : float
        Free-stream temperature, K (for the shoulder temperature).
    frozen_deg, boundary_deg : float
        The note's frozen turn and physical boundary angle, deg (inverted for the base
        pressure that would give them).

    Returns
    -------
    dict
        ``{gas: {local_mach, local_pressure_ratio, local_total_pressure_ratio,
        local_temperature_K, turn_deg_free_stream_rule, turn_deg_local_rule,
        local_rule_base_pressure_ratio, base_pressure_ratio_for_9deg,
        base_over_local_pressure_for_9deg, base_pressure_ratio_for_boundary_angle,
        turn_deg_free_stream_rule_at_ardc_mach}}``.
    """
    summary = {}
    for key, st in states.items():
        local_pb = baseflow.base_pressure_ratio_local_rule(st)
        pb_frozen = baseflow.base_pressure_ratio_for_turn(st, math.radians(frozen_deg))
        summary[key] = {
            "local_mach": st.mach, "local_pressure_ratio": st.pressure_ratio,
            "local_total_pressure_ratio": st.total_pressure_ratio,
            "local_temperature_K": st.temperature_ratio * free_temperature_K,
            "turn_deg_free_stream_rule": turn_deg(st, base_pressure_ratio),
            "turn_deg_local_rule": turn_deg(st, local_pb),
            "local_rule_base_pressure_ratio": local_pb,
            "base_pressure_ratio_for_9deg": pb_frozen,
            "base_over_local_pressure_for_9deg": pb_frozen / st.pressure_ratio,
            "base_pressure_ratio_for_boundary_angle": baseflow.base_pressure_ratio_for_turn(
                st, math.radians(boundary_deg)),
            "turn_deg_free_stream_rule_at_ardc_mach": turn_deg(states_other_mach[key],
                                                               base_pressure_ratio),
        }
    return summary


#: What each column of :func:`turn_curves` holds (the CSV column notes of its figure).
TURN_CURVE_COLUMNS = {
    "shoulder_gas": "method for the gas at the shoulder (trailblazer.baseflow): "
                    "sharp_cone_edge, normal_shock_gas (Newtonian surface pressure), "
                    "normal_shock_gas_tm_pressure (Taylor-Maccoll surface pressure)",
    "base_pressure_ratio": "base pressure over free-stream pressure, p_b / p_inf, 1",
    "turn_angle_deg": "Prandtl-Meyer turn from the cone generator, deg",
    "local_mach": "Mach number ahead of the shoulder, M_e, 1",
    "local_pressure_ratio": "static pressure ahead of the shoulder, p_e / p_inf, 1"}


def turn_curves(states: dict, n_points: int, lowest_base_pressure_ratio: float = 0.02):
    """The turn at the shoulder against the base pressure, for each shoulder gas.

    Parameters
    ----------
    states : dict
        :func:`shoulder_states`.
    n_points : int
        Base pressures per gas, geometrically spaced from ``lowest_base_pressure_ratio``
        to the gas's own pressure p_e / p_inf (no expansion, no turn).
    lowest_base_pressure_ratio : float
        Smallest p_b / p_inf.

    Returns
    -------
    pandas.DataFrame
        The columns of :data:`TURN_CURVE_COLUMNS`, gases in the order of ``states``.
    """
    frames = []
    for key, st in states.items():
        pb = np.geomspace(lowest_base_pressure_ratio, st.pressure_ratio, n_points)
        frames.append(pd.DataFrame({
            "shoulder_gas": key, "base_pressure_ratio": pb, "turn_angle_deg": turn_deg(st, pb),
            "local_mach": st.mach, "local_pressure_ratio": st.pressure_ratio}))
    return pd.concat(frames, ignore_index=True)


def headline_turns(summary: dict, states: dict) -> dict:
    """The entries of :func:`turn_summary` that the notebook's results name one by one.

    Parameters
    ----------
    summary : dict
        :func:`turn_summary` of ``states``.
    states : dict
        :func:`shoulder_states` at the note's Mach number.

    Returns
    -------
    dict
        The Mach number at the sharp-cone surface (``cone_surface_mach``, also
        ``local_mach_sharp``) and behind the normal shock (``local_mach_normal_shock``);
        the turns, deg, of the sharp-cone and normal-shock gases under the free-stream
        rule (``frozen_deg_<gas>``, and with the Taylor-Maccoll surface pressure) and the
        local rule (``..._local_rule``); the base pressures p_b / p_inf that give the
        note's frozen turn (``base_pressure_ratio_for_9deg_sharp`` and ``_normal_shock``).
    """
    sharp, normal = summary["sharp_cone_edge"], summary["normal_shock_gas"]
    return {
        "cone_surface_mach": states["sharp_cone_edge"].mach,
        "frozen_deg_sharp_cone_edge": sharp["turn_deg_free_stream_rule"],
        "frozen_deg_normal_shock_gas": normal["turn_deg_free_stream_rule"],
        "frozen_deg_sharp_cone_edge_local_rule": sharp["turn_deg_local_rule"],
        "frozen_deg_normal_shock_gas_local_rule": normal["turn_deg_local_rule"],
        "frozen_deg_normal_shock_gas_taylor_maccoll_pressure":
            summary["normal_shock_gas_tm_pressure"]["turn_deg_free_stream_rule"],
        "base_pressure_ratio_for_9deg_sharp": sharp["base_pressure_ratio_for_9deg"],
        "base_pressure_ratio_for_9deg_normal_shock": normal["base_pressure_ratio_for_9deg"],
        "local_mach_sharp": states["sharp_cone_edge"].mach,
        "local_mach_normal_shock": states["normal_shock_gas"].mach,
    }
