"""The study's sensitivity entries, checked against closed forms, notebook 07's register
values and the scorecard that reads them."""

import json

import numpy as np
import pytest

from trailblazer.flow.gasdynamics import cp_max
from trailblazer.note import bodies, claims
from trailblazer.note.conditions import medium, physical_boundary_angle_deg
from trailblazer.note.study import afterbody, sensitivity, tables
from trailblazer.note.study.afterbody_task import afterbody_task
from trailblazer.note.study.register import (
    geometry_label,
    parameters,
    primary_point,
    reading_value,
)
from trailblazer.note.study.statements import STATEMENTS

COARSE = (24, 12)


@pytest.fixture(scope="module")
def geometry():
    """Entries from the study's own afterbody tasks for all 2 x 4 antenna geometries."""
    lips = next(p for p in parameters() if p.name == "lip_radius").readings
    outputs = {geometry_label(r, lip): afterbody_task(r, reading_value("lip_radius", lip), COARSE)
               for r in afterbody.BOUNDARY_READINGS for lip in lips}
    return sensitivity.geometry_entries({"geometry": outputs,
                                         "settings": {"afterbody_mesh": list(COARSE)}})


def test_base_disk_axial_force_at_180_is_cp_max(fast_build):
    """At 180 deg the base disk faces the flow: |CA| = Cp,max (S = base area), for the body
    alone and with the nozzle (its side lies in the lee); the antenna's skirt takes less.
    For notebook 07's geometry (the register's primary antenna, the same mesh) the study's
    code repeats notebook 07's own values, computed through its PanelSweep."""
    air = medium("air")
    primary = primary_point()
    out = afterbody.near_base_outputs("model1", primary["boundary_reading"],
                                      reading_value("lip_radius", primary["lip_radius"]))
    ca = out["ca_at_180"]
    assert -ca["body"] == pytest.approx(cp_max(air.mach, air.gamma), rel=3e-3)
    assert ca["nozzle"] == pytest.approx(ca["body"], rel=1e-6)
    results = json.loads((fast_build / "results" / "07_aerodynamics_fig05_08.json").read_text())
    panel = results["model1"]["panel"]
    for k in ("body", "nozzle", "nozzle_antenna"):
        assert ca[k] == pytest.approx(panel["ca_at_180"][k], rel=1e-4), k
    assert out["abs_ca_order_at_180"] == panel["abs_ca_order_at_180"]
    assert out["ca_body_minus_antenna_at_180"] == pytest.approx(ca["body"] - ca["nozzle_antenna"])


def test_geometry_table_has_every_geometry_once_per_claim(geometry):
    table = tables.geometry_sensitivity_table(geometry)
    for cid, entry in geometry.items():
        rows = table[table["claim"] == cid]
        listed = [g for cell in rows["antenna geometries"] for g in cell.split("; ")]
        assert sorted(listed) == sorted(entry["readings"]), cid
        assert rows["value"].is_unique, cid            # one row per distinct printed value


def test_geometry_entries_cover_every_antenna_reading(geometry):
    assert set(geometry) == set(sensitivity.GEOMETRY_CLAIMS)
    lips = next(p for p in parameters() if p.name == "lip_radius").readings
    for entry in geometry.values():
        assert len(entry["readings"]) == len(afterbody.BOUNDARY_READINGS) * len(lips)
        assert "primary" in entry["readings"]
    onsets = geometry["C76"]["readings"]
    # the axis reading puts the onset at the boundary angle itself (closed form), the cone
    # reading lower by the cone half angle
    assert onsets["primary"] == pytest.approx(physical_boundary_angle_deg(), abs=1e-9)
    assert onsets["primary"] - onsets["boundary_reading=cone"] == pytest.approx(
        bodies.body("model1").half_angle_deg, abs=1e-9)
    nozzle = {json.dumps(v) for v in geometry["C74"]["readings"].values()}
    assert len(nozzle) == 1                          # the nozzle is the same in every reading


def _fake_study():
    design = [{"stage": "primary", "label": "primary", "point": {}},
              {"stage": "oat", "label": "cn_reading=ratio", "point": {}},
              {"stage": "morris", "label": "m0", "point": {}}]
    values = {s.key: [1.2, 0.85, None] for s in STATEMENTS}
    summary = {s.key: {"min": 0.85, "max": 1.2, "note_inside": True, "n_points": 3,
                       "readings_reproducing": ["cn_reading=ratio"]} for s in STATEMENTS}
    return {"design": design, "values": values, "summary": summary}


def test_statement_entries_list_primary_oat_and_factorial_points_only():
    entries = sensitivity.statement_entries(_fake_study())
    assert set(entries) == {s.claim_id for s in STATEMENTS if s.claim_id}
    c66 = entries["C66"]
    assert c66["readings"] == {"primary": 1.2, "cn_reading=ratio": 0.85}
    assert "undefined_readings" not in c66
    assert (c66["low"], c66["high"], c66["note_inside"]) == (0.85, 1.2, True)


def test_scorecard_reads_the_entries(tmp_path, geometry, fast_build):
    """Written where the register points, the entries turn 'not studied' into a verdict
    per reading, judged with the claim's own tolerance (C66: 0.8 +/- 0.2 deg)."""
    for path in (fast_build / "results").glob("*.json"):
        (tmp_path / path.name).write_bytes(path.read_bytes())
    study = json.loads((tmp_path / "11_reconstruction.json").read_text())
    study["sensitivity"] = {**sensitivity.statement_entries(_fake_study()), **geometry}
    (tmp_path / "11_reconstruction.json").write_text(json.dumps(study))
    card = claims.scorecard(tmp_path)
    assert not card["sensitivity_problems"]
    rows = {r["id"]: r for r in card["claims"]}
    n_geometries = len(geometry["C45"]["readings"])
    for claim_id in ("C45", "C46", "C78", "C80"):
        assert len(rows[claim_id]["sensitivity"]["study_readings"]) == n_geometries, claim_id
    c66 = {r["label"]: r for r in rows["C66"]["sensitivity"]["study_readings"]}
    assert c66["cn_reading=ratio"]["outcome"] == "reproduced"     # 0.85 inside 0.6-1.0
    assert c66["primary"]["outcome"] == "not_reproduced"         # 1.2 outside
    assert np.isfinite(rows["C78"]["sensitivity"]["low"])


def test_a_reading_without_a_value_counts_as_not_reproducing(tmp_path, fast_build):
    """C71 (model 2 necks at maximum q): a run whose envelope never reopens has no neck."""
    fake = _fake_study()
    fake["values"]["m2_damped_neck"] = [None, None, None]
    entry = sensitivity.statement_entries(fake)["C71"]
    assert entry["readings"] == {} and entry["undefined_readings"] == ["primary",
                                                                      "cn_reading=ratio"]
    for path in (fast_build / "results").glob("*.json"):
        (tmp_path / path.name).write_bytes(path.read_bytes())
    study = json.loads((tmp_path / "11_reconstruction.json").read_text())
    study["sensitivity"] = {"C71": entry}
    (tmp_path / "11_reconstruction.json").write_text(json.dumps(study))
    card = claims.scorecard(tmp_path)
    assert not card["sensitivity_problems"]
    row = next(r for r in card["claims"] if r["id"] == "C71")["sensitivity"]
    assert [r["outcome"] for r in row["study_readings"]] == ["not_reproduced"] * 2


def test_every_motion_and_afterbody_claim_is_studied_in_the_build(fast_build):
    """The done-when of the reconstruction issue, on the fast build's scorecard."""
    card = json.loads((fast_build / "results" / "scorecard.json").read_text())
    rows = {r["id"]: r for r in card["claims"]}
    wanted = {s.claim_id for s in STATEMENTS if s.claim_id} | set(sensitivity.GEOMETRY_CLAIMS)
    unstudied = sorted(c for c in wanted if "reconstruction study" not in
                       rows[c]["sensitivity"].get("source", ""))
    assert not unstudied, unstudied
    assert not card["sensitivity_problems"]
