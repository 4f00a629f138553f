"""One baseline: the scorecard's value of every claim is the study's value at its primary point.

The scorecard reads the notebooks' results (Figs. 5-8, the motion study of notebook 08, the
test conditions); the reconstruction study (notebook 11) recomputes every statement it knows
at the register's primary reading. It flies its primary runs with the adaptive engine at
notebook 08's settings (:mod:`trailblazer.note.study.engine_task`), from the register point
through its own input path (:func:`trailblazer.note.study.trajectories.simulation`); so every
claim, motion ones included, must agree to 1e-9 relative. The batch integrator's own numbers
at the primary point are held to its measured agreement with the engine.
"""

import dataclasses
import json
import math

import pytest

from trailblazer.note import reentry
from trailblazer.note.conditions import cn_slope_factor
from trailblazer.note.study import afterbody, trajectories
from trailblazer.note.study.register import primary_point, reading_value
from trailblazer.note.study.statements import STATEMENTS

#: One code path (the engine's primary runs, the afterbody numbers, the point's inputs).
SAME_PATH_RTOL = 1e-9
#: The batch integrator (fixed-step RK4 in non-rolling axes, turning points by a parabola
#: through its step samples) against the adaptive engine at the primary point, relative, as
#: measured on this session's builds (fast: 8 ms steps against rtol 1e-6 / full: 4 ms
#: against 1e-8): C66 1.8e-3 / 3.3e-5, C67 4.6e-3 / 1.6e-4, C68 4.3e-2 / 7.3e-3, C69 9.6e-2
#: / 1.2e-2, C70 4.7e-3 / 5.9e-3, C71 1.9e-2 / 2.0e-2, C72 7.8e-5 / 1.1e-4, C73 3.5e-4 /
#: 3.6e-4, C09 1.1e-4 / 9.7e-5, C10 4.7e-4 / 5.0e-4, C11 2.9e-4 / 2.9e-4, C64 1.6e-4 /
#: 3.0e-6. The minimum side and the necks are ill-conditioned: a flat minimum of the
#: envelope width over altitude, where 1e-4 deg of width moves the neck by hundreds of feet.
BATCH_RTOL = {"C66": 3e-3, "C67": 1e-2, "C68": 6e-2, "C69": 0.15, "C70": 1e-2,
              "C71": 5e-2, "C72": 1e-3, "C73": 1e-3, "C09": 2e-4, "C10": 2e-3, "C11": 1e-3,
              "C64": 5e-4}
#: Goal for the others.
BATCH_GOAL_RTOL = 1e-4
#: Absolute floor for values that are zero at the primary (e.g. a difference of 0 deg).
ABS_FLOOR = {"deg": 1e-4, "ft": 1.0}


@pytest.fixture(scope="module")
def both(fast_build):
    card = json.loads((fast_build / "results" / "scorecard.json").read_text())
    study = json.loads((fast_build / "results" / "11_reconstruction.json").read_text())
    return {row["id"]: row for row in card["claims"]}, study["sensitivity"]


def _cases():
    for s in STATEMENTS:
        if s.claim_id is not None:
            yield pytest.param(s, id=f"{s.claim_id}-{s.key}")


@pytest.mark.parametrize("statement", list(_cases()))
def test_scorecard_value_equals_the_study_value_at_the_primary_point(both, statement):
    rows, sensitivity = both
    row = rows[statement.claim_id]
    entry = sensitivity.get(statement.claim_id)
    assert entry is not None, f"{statement.claim_id}: the study stores no entry"
    readings = entry["readings"]
    if "primary" not in readings:
        assert "primary" in entry.get("undefined_readings", []), entry
        assert row["ours"] is None or (isinstance(row["ours"], float)
                                       and not math.isfinite(row["ours"])), row["ours"]
        return
    ours, study = row["ours"], readings["primary"]
    assert isinstance(ours, (int, float)) and not isinstance(ours, bool), (ours, study)
    assert study == pytest.approx(ours, rel=SAME_PATH_RTOL), (
        f"{statement.claim_id} ({statement.description}): scorecard {ours!r}, study at its "
        f"primary point {study!r}")


def test_the_batch_integrator_at_the_primary_point_agrees_with_the_engine(fast_build):
    """The study keeps the batch integrator's numbers at the primary point beside the
    engine's: they agree within the integrator's measured agreement (:data:`BATCH_RTOL`)."""
    study = json.loads((fast_build / "results" / "11_reconstruction.json").read_text())
    engine = study["engine_primary"]
    assert engine["rtol"] == reentry.engine_settings(fast=True)[0]
    assert engine["runs_replaced"] >= len(trajectories.RUNS)
    checked = 0
    for s in STATEMENTS:
        if s.group != "motion" or s.claim_id is None:
            continue
        batch = engine["batch_at_primary"][s.key]
        ours = study["sensitivity"][s.claim_id]["readings"].get("primary")
        if batch is None or ours is None:   # e.g. a neck the batch's envelope never shows
            continue
        rtol = BATCH_RTOL.get(s.claim_id, BATCH_GOAL_RTOL)
        assert batch == pytest.approx(ours, rel=rtol, abs=ABS_FLOOR.get(s.unit, 0.0)), (
            s.claim_id, batch, ours)
        checked += 1
    assert checked >= 15


@pytest.mark.parametrize("model", reentry.MODELS)
@pytest.mark.parametrize("damped", [True, False])
def test_the_study_builds_notebook_08s_engine_inputs_from_the_primary_point(model, damped):
    """The study's input path (register point -> :func:`trajectories.simulation`) and
    notebook 08's (Table I, the primary antenna, the note's CN reduction) build the same
    engine run, field by field (the run's name aside), so the engine flies both alike."""
    point = primary_point()
    theory = afterbody.motion_table(model, point["boundary_reading"],
                                    reading_value("lip_radius", point["lip_radius"]))
    inputs = reentry.table1_inputs(model)
    aero = reentry.motion_aero(inputs, reentry.line_aero_table(theory, cn_slope_factor(model)),
                               theory["base_diameter_ft"], cmq_per_rad=None if damped else 0.0)
    rtol, floor = reentry.engine_settings()
    ours = reentry.reentry_simulation(inputs, aero, altitude_floor_ft=floor, rtol=rtol)
    study = trajectories.simulation(point, model, damped, floor_ft=floor, rtol=rtol)
    # the atmospheres are two instances of one tabulated model (no value equality)
    assert type(study.atmosphere) is type(ours.atmosphere)
    assert dataclasses.replace(study, name=ours.name, atmosphere=ours.atmosphere) == ours
