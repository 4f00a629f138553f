"""The note's motion and afterbody statements the study tests, tied to the claims register.

Each :class:`Statement` names the claim of ``data/claims.csv`` whose note value and tolerance
judge it, and how its value is made from the study's outputs of one point: a run output
(``run``: model, damped, output of :mod:`~trailblazer.note.study.outputs`), a difference of two run
outputs, or an
afterbody output (:func:`trailblazer.note.study.afterbody.afterbody_outputs`). One statement
has no row in the register: the antenna is never exposed (p. 9), judged as the largest total
angle of the damped model 1 run minus the antenna onset of the point's reading, <= 0.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

from trailblazer.note.claims import evaluate_claim, load_claims, parse_tolerance

__all__ = ["Statement", "STATEMENTS", "claim", "judge", "statement_value"]


@dataclass(frozen=True)
class Statement:
    """One stated output: ``key``, its claim id, a description and how to compute it.

    ``terms`` is a tuple of ``(source, model, damped, output)`` with source ``"run"``,
    ``"afterbody"`` or ``"point"`` (inputs of the point itself, :func:`.trajectories.point_outputs`;
    then ``damped`` is ignored); two terms mean first minus second. ``group`` is
    ``"motion"``, ``"afterbody"`` or ``"point"``.
    """

    key: str
    claim_id: str | None
    description: str
    unit: str
    terms: tuple
    group: str = "motion"


def _run(model, damped, output):
    return ("run", model, damped, output)


#: The study's statements of the note, one :class:`Statement` each.
STATEMENTS = (
    Statement("m1_damped_envelope_80kft", "C66", "model 1 damped: envelope at 80 000 ft "
              "(note 0.8 deg)", "deg", (_run("model1", True, "envelope_max_deg_80kft"),)),
    Statement("m1_undamped_envelope_80kft", "C67", "model 1 undamped: envelope at 80 000 ft "
              "(note 2.75 deg)", "deg", (_run("model1", False, "envelope_max_deg_80kft"),)),
    Statement("m1_min_side_difference_80kft", "C68", "model 1: minimum side damped minus "
              "undamped at 80 000 ft (note: the same)", "deg",
              (_run("model1", True, "envelope_min_deg_80kft"),
               _run("model1", False, "envelope_min_deg_80kft"))),
    Statement("m1_damped_neck", "C69", "model 1 damped: neck (width) minus max-q altitude",
              "ft", (_run("model1", True, "neck_minus_max_q_altitude_ft"),)),
    Statement("m1_undamped_neck", "C70", "model 1 undamped: neck (width) minus max-q "
              "altitude", "ft", (_run("model1", False, "neck_minus_max_q_altitude_ft"),)),
    # the register reads model 2's neck as where the width is narrowest (it never reopens
    # by the neck rule in our runs): the same quantity here
    Statement("m2_damped_neck", "C71", "model 2 damped: narrowest envelope width minus "
              "max-q altitude", "ft", (_run("model2", True, "narrowest_altitude_ft"),
                                       _run("model2", True, "max_q_altitude_ft"))),
    Statement("m1_damped_max_alpha", "C62", "model 1 damped: largest total angle (note: "
              "never above the physical boundary angle)", "deg",
              (_run("model1", True, "max_total_alpha_deg"),)),
    Statement("m2_damped_max_alpha", "C63", "model 2 damped: largest total angle (note: "
              "never above the physical boundary angle)", "deg",
              (_run("model2", True, "max_total_alpha_deg"),)),
    Statement("m1_antenna_never_exposed", None, "model 1 damped: largest total angle minus "
              "the antenna onset of the reading (note: never exposed, p. 9)", "deg",
              (_run("model1", True, "max_total_alpha_deg"),
               ("afterbody", "model1", True, "antenna_onset_alpha_deg"))),
    Statement("m1_envelope_decreases", "C64", "model 1 damped: envelope at 80 000 ft minus "
              "the initial total angle (note: decreases)", "deg",
              (_run("model1", True, "envelope_max_deg_80kft"),
               _run("model1", True, "initial_total_alpha_deg"))),
    Statement("m2_envelope_decreases", "C65", "model 2 damped: envelope at 80 000 ft minus "
              "the initial total angle (note: decreases)", "deg",
              (_run("model2", True, "envelope_max_deg_80kft"),
               _run("model2", True, "initial_total_alpha_deg"))),
    Statement("m1_max_q", "C72", "model 1: largest dynamic pressure (Fig. 11 axis "
              "14 000 lb/ft^2)", "lbf/ft^2", (_run("model1", True, "max_q_lbf_ft2"),)),
    Statement("m2_max_q", "C73", "model 2: largest dynamic pressure", "lbf/ft^2",
              (_run("model2", True, "max_q_lbf_ft2"),)),
    Statement("m1_speed_100kft", "C22", "model 1: speed at 100 000 ft (note 15 900 ft/s)",
              "ft/s", (_run("model1", True, "speed_ft_s_100kft"),)),
    Statement("m1_mach_100kft", "C23", "model 1: Mach number at 100 000 ft (note 16.0)", "1",
              (_run("model1", True, "mach_100kft"),)),
    Statement("m1_reynolds_mach_6_8", "C09", "model 1: flight Re/ft at the air Mach number "
              "(note 4.75e6)", "1/ft", (_run("model1", True, "reynolds_per_ft_at_air_mach"),)),
    Statement("m1_reynolds_mach_21_2", "C10", "model 1: flight Re/ft at the helium Mach "
              "number (note 1.79e4)", "1/ft",
              (_run("model1", True, "reynolds_per_ft_at_helium_mach"),)),
    Statement("m1_reynolds_mach_17_4", "C11", "model 1: flight Re/ft where the body passes "
              "M 17.4 (note 8.6e6, the helium tunnel's)", "1/ft",
              (_run("model1", True, "reynolds_per_ft_at_tunnel_equivalent_mach"),)),
    Statement("m1_antenna_onset_air", "C55", "model 1: antenna onset (note 15-20 deg, air)",
              "deg", (("afterbody", "model1", True, "antenna_onset_alpha_deg"),), "afterbody"),
    Statement("m2_antenna_onset_air", "C56", "model 2: antenna onset (note 15-20 deg, air)",
              "deg", (("afterbody", "model2", True, "antenna_onset_alpha_deg"),), "afterbody"),
    Statement("m1_antenna_onset_helium", "C57", "model 1: antenna onset (note 17-22 deg, "
              "helium; Newtonian shadowing is geometric)", "deg",
              (("afterbody", "model1", True, "antenna_onset_alpha_deg"),), "afterbody"),
    Statement("m2_antenna_onset_helium", "C58", "model 2: antenna onset (note 17-22 deg, "
              "helium)", "deg",
              (("afterbody", "model2", True, "antenna_onset_alpha_deg"),), "afterbody"),
    Statement("m1_cn_max_increase", "C35", "model 1: rise of the largest CN with nozzle and "
              "antenna (note 10 %)", "percent",
              (("afterbody", "model1", True, "cn_max_increase_percent"),), "afterbody"),
    Statement("m2_cn_max_increase", "C39", "model 2: rise of the largest CN (note 6 %)",
              "percent", (("afterbody", "model2", True, "cn_max_increase_percent"),),
              "afterbody"),
    Statement("m1_cn_effect_onset", "C30", "model 1: first measurable afterbody effect on CN "
              "(note about 40 deg)", "deg",
              (("afterbody", "model1", True, "cn_effect_onset_alpha_deg"),), "afterbody"),
    Statement("m2_cn_effect_onset", "C31", "model 2: first measurable afterbody effect on CN "
              "(note about 40 deg)", "deg",
              (("afterbody", "model2", True, "cn_effect_onset_alpha_deg"),), "afterbody"),
    Statement("m1_ca_effect_onset", "C42", "model 1: first afterbody effect on CA (note "
              "about 70 deg)", "deg",
              (("afterbody", "model1", True, "ca_effect_onset_alpha_deg"),), "afterbody"),
    Statement("m2_ca_effect_onset", "C43", "model 2: first afterbody effect on CA (note "
              "about 70 deg)", "deg",
              (("afterbody", "model2", True, "ca_effect_onset_alpha_deg"),), "afterbody"),
    Statement("m1_base_area", "C15", "model 1: base area of the base-diameter reading "
              "(Table I reference area 2.0 ft^2)", "ft^2",
              (("point", "model1", True, "base_area_ft2"),), "point"),
    Statement("m1_weight", "C18", "model 1: Table I weight of the reading (note: about "
              "40-pound payload)", "lb", (("point", "model1", True, "weight_lb"),), "point"),
    Statement("m1_alpha_cn_max", "C34", "model 1: angle of the largest CN with nozzle and "
              "antenna (note 90 deg)", "deg",
              (("afterbody", "model1", True, "alpha_cn_max_deg"),), "afterbody"),
    Statement("m2_alpha_cn_max", "C38", "model 2: angle of the largest CN (note 85 deg)",
              "deg", (("afterbody", "model2", True, "alpha_cn_max_deg"),), "afterbody"),
)


@functools.cache
def _claims() -> dict:
    return {c.id: c for c in load_claims()}


def claim(statement: Statement):
    """The register claim that judges ``statement`` (a made-up one for the exposure test)."""
    if statement.claim_id is not None:
        claims = _claims()
        if statement.claim_id not in claims:
            raise KeyError(f"claims register has no {statement.claim_id} for {statement.key}")
        return claims[statement.claim_id]
    template = _claims()["C62"]
    return replace(template, id=statement.key, statement=statement.description,
                   note_value=0.0, tolerance=parse_tolerance("le:0"),
                   tolerance_reason="'will not become exposed' (p. 9): a bound, no slack")


def statement_value(statement: Statement, runs: dict, afterbody: dict,
                    point: dict | None = None) -> float:
    """Value of ``statement`` from ``runs[(model, damped)][output]``,
    ``afterbody[model][output]`` and ``point[model][output]``; NaN when a term is missing or
    NaN."""
    values = []
    for source, model, damped, output in statement.terms:
        table = (runs.get((model, damped), {}) if source == "run" else
                 afterbody.get(model, {}) if source == "afterbody" else
                 (point or {}).get(model, {}))
        value = table.get(output, math.nan)
        values.append(math.nan if value is None else float(value))
    return values[0] if len(values) == 1 else values[0] - values[1]


def judge(statement: Statement, value: float) -> bool:
    """True when ``value`` reproduces the statement under its claim's tolerance (for a
    consistency check of the register: when it is consistent)."""
    if value is None or not math.isfinite(value):
        return False
    c = claim(statement)
    probe = replace(c, result_key="study:value", terms=("study:value",), signs=(1,),
                    readings=())
    # a consistency check (e.g. C72, C15) passes as "consistent", a checked claim as
    # "reproduced"
    verdict = evaluate_claim(probe, {"study": {"value": float(value)}}).verdict
    return verdict in ("reproduced", "consistent")
