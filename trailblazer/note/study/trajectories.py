"""From a point of the register to the reentry runs it needs: engine inputs for each reading.

A point (:mod:`trailblazer.note.study.register`) fixes every lost input of the motion study;
three runs test the note's statements (p. 9): model 1 with its pitch damping, model 1 without
(Cmq = 0, the note's undamped case) and model 2 with damping (:data:`RUNS`). How each
parameter enters a run:

- ``cn_reading``, ``cn_deficit_offset.<model>``: the factor on CN (and Cm, c.p. kept) at
  alpha = 0, ``1 - deficit`` (literal) or ``1 / (1 + deficit)`` (ratio), deficit = the
  note's 50 / 60 percent (p. 7, ``data/note_statements.csv``) plus the offset;
- ``cn_recovery``: the factor rises linearly to ``factor + recovery (1 - factor)`` at the top
  of the 0-30 deg table;
- ``xcp_mach_shift.model1``: the c.p. moves by this many body diameters between the air
  tunnel's Mach number and the Fig. 10 label Mach number (linear, held outside);
- ``boundary_reading``, ``lip_radius``: model 1's antenna (:mod:`.afterbody`);
- ``base_diameter``, ``reference_area``, ``damping_length``, ``arm_length``, ``cmq_rate``:
  lengths and area that turn coefficients into forces and moments;
- ``table1_rates.<model>``, ``table1_weight.model1``: the Table I decode;
- ``atmosphere``: ARDC 1959 (p. 8) or U.S. 1976.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace

import numpy as np

from trailblazer.atmosphere.tabulated import ARDC1959, US1976
from trailblazer.motion.aero import AxisymmetricTableAero
from trailblazer.motion.integrate import Simulation
from trailblazer.note import reentry
from trailblazer.note.conditions import cn_slope_below_theory, medium
from trailblazer.note.study import afterbody
from trailblazer.note.study.batch import BatchCase, case_from_simulation
from trailblazer.note.study.register import fact, reading_value, validate_point
from trailblazer.units import FT
from trailblazer.validate import check_choice

__all__ = ["RUNS", "cn_factor", "line_table", "run_inputs", "simulation", "batch_case",
           "atmosphere", "point_outputs"]

#: The runs of one point: (model, damped).
RUNS = (("model1", True), ("model1", False), ("model2", True))


@functools.cache
def atmosphere(name: str):
    """The engine's tabulated atmosphere of the ``atmosphere`` reading (one object per name)."""
    check_choice("atmosphere", name, ("ardc1959", "us1976"))
    return ARDC1959() if name == "ardc1959" else US1976()


def cn_factor(point: dict, model: str) -> float:
    """Measured over theoretical CN slope at alpha = 0 under the point's reading (p. 7)."""
    deficit = cn_slope_below_theory(model) + point[f"cn_deficit_offset.{model}"] / 100.0
    if point["cn_reading"] == "literal":
        return 1.0 - deficit
    return 1.0 / (1.0 + deficit)


def _theory(point: dict, model: str) -> dict:
    if model == "model1":
        lip = reading_value("lip_radius", point["lip_radius"])
        return afterbody.motion_table(model, point["boundary_reading"], lip)
    return afterbody.motion_table(model)


def line_table(point: dict, model: str) -> dict:
    """The straight-line table of ``model`` under ``point``: Mach grid and 2-D c.p.

    Returns ``alpha_deg``, ``mach`` (air tunnel Mach number, Fig. 10 label), ``CA``, ``CN``
    and ``xcp_over_diameter`` of shape (2, n_alpha), and ``base_diameter_ft`` of the theory.
    """
    theory = _theory(point, model)
    alpha = np.asarray(theory["alpha_deg"], dtype=float)
    f0 = cn_factor(point, model)
    factor = f0 + point["cn_recovery"] * (1.0 - f0) * alpha / alpha[-1]
    line = reentry.line_aero_table(theory, 1.0)
    cn = factor * np.asarray(line["CN"])
    xcp = np.asarray(line["xcp_over_diameter"])
    shift = point["xcp_mach_shift.model1"] if model == "model1" else 0.0
    return {"alpha_deg": alpha, "mach": (medium("air").mach, fact("fig10_label_mach")),
            "CA": np.vstack([line["CA"]] * 2), "CN": np.vstack([cn, cn]),
            "xcp_over_diameter": np.vstack([xcp, xcp + shift]),
            "base_diameter_ft": theory["base_diameter_ft"]}


def run_inputs(point: dict, model: str):
    """Table I inputs of ``model`` under the point's decode (rates, weight)."""
    inputs = reentry.table1_inputs(model)
    if point[f"table1_rates.{model}"] == "swapped":
        inputs = replace(inputs, yawing_velocity_rad_s=inputs.cmq_per_rad,
                         cmq_per_rad=inputs.yawing_velocity_rad_s)
    if model == "model1":
        inputs = replace(inputs, weight_lb=reading_value("table1_weight.model1",
                                                         point["table1_weight.model1"]))
    return inputs


def simulation(point: dict, model: str, damped: bool, *, floor_ft: float = 0.0,
               rtol: float = 1e-8, mach_rows: bool = False) -> Simulation:
    """The engine :class:`Simulation` of one run of ``point`` (to ``floor_ft``; the adaptive
    integrator's relative tolerance ``rtol``, which the batch integrator ignores).

    The table has two Mach rows (air tunnel, Fig. 10 label) when they differ or when
    ``mach_rows`` is set (a batch needs one grid for all its cases); otherwise one row, the
    engine's one-dimensional table, which is how notebook 08 flies the note's runs.
    """
    point = validate_point(point)
    check_choice("model", model, reentry.MODELS)
    inputs = run_inputs(point, model)
    table = line_table(point, model)
    if not mach_rows:
        table = _one_row_if_equal(table)
    diameter_ft = _base_diameter_ft(point)
    area_ft2 = (inputs.reference_area_ft2 if point["reference_area"] == "table1"
                else math.pi * diameter_ft ** 2 / 4.0)
    length_ft = (inputs.reference_length_ft if point["damping_length"] == "table1"
                 else diameter_ft)
    arm_ft = diameter_ft if point["arm_length"] == "base_diameter" else inputs.reference_length_ft
    cmq_factor = reading_value("cmq_rate", point["cmq_rate"]) / reading_value("cmq_rate", "half")
    cmq = inputs.cmq_per_rad * cmq_factor if damped else 0.0
    def rows(key):   # one row per Mach number, or the one-dimensional table
        return tuple(map(tuple, table[key])) if table["mach"] else tuple(table[key])

    aero = AxisymmetricTableAero(
        alpha_deg=tuple(table["alpha_deg"]), ca=rows("CA"), cn=rows("CN"),
        xcp_over_diameter=rows("xcp_over_diameter"),
        xcg_over_diameter=inputs.cg_body_diameters, diameter_m=arm_ft * FT,
        reference_area_m2=area_ft2 * FT * FT, reference_length_m=length_ft * FT,
        cmq_per_rad=cmq, mach=tuple(table["mach"]) or None)
    return reentry.reentry_simulation(inputs, aero, altitude_floor_ft=max(floor_ft, 0.0),
                                      atmosphere=atmosphere(point["atmosphere"]), rtol=rtol,
                                      name=f"{model} {'damped' if damped else 'undamped'}")


def _base_diameter_ft(point: dict) -> float:
    """The base diameter of the point's reading, ft (the register gives inches; 12 in/ft
    exactly, so 19.5 in is 1.625 ft to the bit, as the geometry's own value)."""
    return reading_value("base_diameter", point["base_diameter"]) / 12.0


def _one_row_if_equal(table: dict) -> dict:
    """``table`` with its two Mach rows folded into one when they are equal (no c.p. shift),
    so that the run is the engine's one-dimensional table, as notebook 08 flies it."""
    keys = ("CA", "CN", "xcp_over_diameter")
    if all(np.array_equal(table[k][0], table[k][1]) for k in keys):
        return {**table, **{k: table[k][0] for k in keys}, "mach": ()}
    return table


def batch_case(point: dict, model: str, damped: bool) -> BatchCase:
    """The :class:`~trailblazer.motion.batch.BatchCase` of one run of ``point``."""
    return case_from_simulation(simulation(point, model, damped, mach_rows=True))


def point_outputs(point: dict) -> dict:
    """Inputs of ``point`` that statements check directly: ``{model: {base_area_ft2,
    weight_lb}}`` (base area of the base-diameter reading, Table I weight of the decode)."""
    diameter_ft = _base_diameter_ft(point)
    return {model: {"base_area_ft2": math.pi * diameter_ft ** 2 / 4.0,
                    "weight_lb": run_inputs(point, model).weight_lb}
            for model in reentry.MODELS}
