"""The study's sensitivity entries for the scorecard: our value under every admissible reading.

The claims register (``data/claims.csv``) names, for each claim a lost input can move, an
entry ``11_reconstruction:sensitivity.<claim id>``; the scorecard
(:mod:`trailblazer.note.claims.evaluate`, "Sensitivity entries") applies the claim's own
tolerance to the value of every reading listed there. Two sources fill them:

- :func:`statement_entries`: the claims the study's statements judge
  (:func:`~trailblazer.note.study.statements.statements`), from the primary,
  one-at-a-time and factorial points of a study result (the Morris and Sobol samples are
  random mixtures and are left out of the list; they count in ``low`` and ``high``);
- :func:`geometry_entries`: the afterbody claims near 180 deg (the ``|CA|`` orderings, the CA
  differences, the trims with the nozzle and with the antenna, the antenna onset), which
  depend only on the antenna geometry, from every geometry (reading of the 19.8-deg
  boundary angle and lip radius) the study ran (:func:`.afterbody.near_base_outputs`,
  computed with the study's afterbody tasks).
"""

from __future__ import annotations

import math

from trailblazer.note.study.statements import statements

__all__ = ["LISTED_STAGES", "GEOMETRY_CLAIMS", "statement_entries", "geometry_entries"]

#: Design stages whose points are listed reading by reading.
LISTED_STAGES = ("primary", "oat", "factorial")

#: Geometry claims: claim id -> (model, output of :func:`.afterbody.near_base_outputs` or
#: ``"antenna_onset_alpha_deg"``).
GEOMETRY_CLAIMS = {
    "C45": ("model1", "abs_ca_order_at_180"),
    "C46": ("model2", "abs_ca_order_at_174"),
    "C78": ("model1", "ca_body_minus_antenna_at_180"),
    "C79": ("model2", "ca_body_minus_antenna_at_174"),
    "C74": ("model1", "nozzle_stable_trim_angles_deg"),
    "C75": ("model2", "nozzle_stable_trim_angles_deg"),
    "C81": ("model1", "nozzle_antenna_stable_trim_angles_deg"),
    "C80": ("model2", "nozzle_antenna_stable_trim_angles_deg"),
    "C76": ("model1", "antenna_onset_alpha_deg"),
}


def _finite(value):
    return value is not None and isinstance(value, (int, float)) and math.isfinite(value)


def statement_entries(result: dict) -> dict:
    """``{claim id: entry}`` for every study statement that has a claim.

    ``readings`` maps each listed design point's label to our value; points whose runs give
    no value (NaN: e.g. no neck) are listed in ``undefined_readings``; ``low``/``high`` and
    ``note_inside`` are those of the study's summary over all its points;
    ``reproducing_readings`` are the study's own judgement.
    """
    stage_of = [(d["stage"], d["label"]) for d in result["design"]]
    out = {}
    for s in statements():
        if s.claim_id is None:
            continue
        values = result["values"][s.key]
        readings, undefined = {}, []
        for (stage, label), value in zip(stage_of, values, strict=True):
            if stage not in LISTED_STAGES or label in readings or label in undefined:
                continue
            if _finite(value):
                readings[label] = float(value)
            else:
                undefined.append(label)
        summary = result["summary"][s.key]
        entry = {"readings": readings, "note_inside": bool(summary["note_inside"]),
                 "reproducing_readings": list(summary["readings_reproducing"]),
                 "comment": (f"reconstruction study: {len(readings) + len(undefined)} listed "
                             f"readings (primary, one at a time, factorial); range over all "
                             f"{summary['n_points']} points")
                 + (f"; {len(undefined)} give no value ({s.description})" if undefined
                    else "")}
        if undefined:
            entry["undefined_readings"] = undefined
        if summary["min"] is not None:
            entry.update(low=summary["min"], high=summary["max"])
        out[s.claim_id] = entry
    return out


def geometry_entries(result: dict) -> dict:
    """``{claim id: entry}`` for :data:`GEOMETRY_CLAIMS` over the antenna geometries a study ran.

    Parameters
    ----------
    result : dict
        A study result (:func:`.execute.run_study`): its ``geometry`` holds the afterbody
        outputs (:func:`.afterbody.afterbody_outputs` and :func:`.afterbody.near_base_outputs`,
        on the study's afterbody mesh) of every geometry of its primary, one-at-a-time and
        factorial points, by label.
    """
    outputs = result["geometry"]
    mesh = result["settings"]["afterbody_mesh"]
    out = {}
    for claim_id, (model, key) in GEOMETRY_CLAIMS.items():
        readings = {label: values[model][key] for label, values in outputs.items()
                    if key in values.get(model, {})}
        if not readings:
            continue
        entry = {"readings": readings,
                 "comment": (f"antenna geometries the study ran ({len(readings)}: readings of "
                             f"the boundary angle x lip radii), panel theory on the "
                             f"{mesh[0]} x {mesh[1]} mesh, air")}
        numbers = [v for v in readings.values() if _finite(v)]
        if numbers and len(numbers) == len(readings):
            entry.update(low=min(numbers), high=max(numbers))
        if key.startswith("nozzle_stable"):
            entry["comment"] += "; the nozzle is the same in every reading"
        out[claim_id] = entry
    return out
