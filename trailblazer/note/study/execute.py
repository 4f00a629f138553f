"""A whole reconstruction study: designs, runs and analysis, in two phases.

Phase 1 runs the primary reading, every alternative one at a time and (with a large enough
budget) a Morris screening over all parameters. The parameters that matter (largest relative
Morris mu*, or one-at-a-time change when Morris is skipped) then choose phase 2: a two-level
factorial design crossing the top half of that ranking jointly (at most 8 parameters, each at
its primary reading and its most influential alternative; a 2^(8-2) fractional factorial of
resolution V for 8), the full crossing of the antenna geometries, and a Sobol design over the
most important motion parameters. :func:`run_study` returns everything as JSON-ready data.
"""

from __future__ import annotations

import math
import time

import numpy as np

from trailblazer.note.study import analysis, design
from trailblazer.note.study.batch import run_batch
from trailblazer.note.study.register import geometry_label, parameters
from trailblazer.note.study.runner import (
    StudySettings,
    evaluate_engine_runs,
    evaluate_points,
    onset_thresholds_deg,
    study_version,
)
from trailblazer.note.study.statements import statements
from trailblazer.note.study.tables import register_digest
from trailblazer.note.study.trajectories import RUNS
from trailblazer.publish.lock import directory_lock
from trailblazer.validate import check_greater

__all__ = ["run_study", "oat_importance", "envelope_records", "point_of_label",
           "MAX_FACTORIAL_POINTS", "SOBOL_PARAMETERS"]

#: Points of the largest two-level design
#: (2^(8-2), :data:`~trailblazer.note.study.design.GENERATORS`).
MAX_FACTORIAL_POINTS = 64
SOBOL_PARAMETERS = 4
#: Largest Sobol base sample, 2^9: over two-reading parameters most points repeat.
MAX_SOBOL_EXPONENT = 9
#: The antenna geometry parameters: always crossed in full (they alone set the afterbody
#: statements, and the geometries are few).
GEOMETRY = ("boundary_reading", "lip_radius")


def oat_importance(tornado: dict, keys=None) -> dict:
    """Parameters ranked by their one-at-a-time changes measured in tolerances.

    For each statement a change is divided by the statement's tolerance scale
    (:func:`trailblazer.note.study.analysis.tolerance_scale`) and capped at 1; a change
    between a value and no value (NaN: e.g. a neck that appears or vanishes) counts 1. A
    parameter's score is the sum over statements (``keys``: only those, default all).
    """
    scores = {p.name: 0.0 for p in parameters()}
    for key, entry in tornado.items():
        if keys is not None and key not in keys:
            continue
        base = entry["primary"]
        scale = analysis.tolerance_scale(key, base)
        for name, alts in entry["parameters"].items():
            moves = [1.0 if math.isfinite(v) != math.isfinite(base) else
                     min(1.0, abs(v - base) / scale) if math.isfinite(v) else 0.0
                     for _, v in alts]
            scores[name] += max(moves, default=0.0)
    return dict(sorted(scores.items(), key=lambda kv: -kv[1]))


def _factorial_names(ranking: dict) -> list:
    """The top half of ``ranking`` (parameters that moved a statement), at most 8: the
    parameters the default study crosses jointly (:func:`design.two_level_points`)."""
    names = [n for n, score in ranking.items() if score > 0.0]
    return names[:min(len(ranking) // 2, max(design.GENERATORS))]


def _two_levels(tornado: dict, names) -> dict:
    """``{name: (primary, alternative)}``: of each parameter's alternatives the one that moved
    the statements most one at a time (in tolerances, as :func:`oat_importance`)."""
    by_name = {p.name: p for p in parameters()}
    out = {}
    for name in names:
        p = by_name[name]
        scores = {}
        for key, entry in tornado.items():
            base = entry["primary"]
            scale = analysis.tolerance_scale(key, base)
            for alt, v in entry["parameters"].get(name, []):
                move = (1.0 if math.isfinite(v) != math.isfinite(base) else
                        min(1.0, abs(v - base) / scale) if math.isfinite(v) else 0.0)
                scores[alt] = scores.get(alt, 0.0) + move
        alternatives = p.alternatives()
        best = max(alternatives, key=lambda a: (scores.get(a, 0.0), -alternatives.index(a)))
        out[name] = (p.primary, best)
    return out


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def run_study(n_runs: int = 1000, *, workers: int = 1, scheduler: str | None = None,
              seed: int = 13, settings: StudySettings | None = None, progress: bool = True,
              morris: bool = True, sobol: bool = True, factorial: bool = True) -> dict:
    """Run a reconstruction study within a budget of about ``n_runs`` motion runs.

    Parameters
    ----------
    n_runs : int
        Budget of motion runs (three per point; duplicates are run once).
    workers, scheduler, settings, progress
        See :func:`trailblazer.note.study.runner.evaluate_points`.
    seed : int
        Seed of the Morris and Sobol designs and of SALib's bootstrap of the Morris
        confidence intervals (the same seed gives the same study, every stored number).
    morris, sobol, factorial : bool
        Which stages to run besides one-at-a-time.

    Returns
    -------
    dict
        JSON-ready: ``design`` (stage, label, point per point), ``values`` and ``passes`` per
        statement, ``tornado``, ``morris``, ``importance``, ``factorial_parameters``,
        ``sobol_parameters``, ``sobol``, ``feasible``, ``summary`` (per statement, see
        :func:`~trailblazer.note.study.analysis.claim_summary`), ``geometry`` (the afterbody
        outputs of every antenna
        geometry of the listed points, by :func:`~trailblazer.note.study.register.geometry_label`,
        then model),
        ``counts`` and ``seconds``.

    Raises
    ------
    trailblazer.publish.lock.DirectoryLocked
        When another process runs a study on the same cache (``settings.cache_dir``).
    """
    n_runs = int(check_greater("n_runs", n_runs, 0))
    settings = settings or StudySettings()
    if settings.cache_dir is None:
        return _run_study(n_runs, workers, scheduler, seed, settings, progress, morris, sobol,
                          factorial)
    # one study at a time per cache: a second one would redo every run beside the first
    with directory_lock(settings.cache_dir, "study"):
        return _run_study(n_runs, workers, scheduler, seed, settings, progress, morris, sobol,
                          factorial)


def _run_study(n_runs, workers, scheduler, seed, settings, progress, morris, sobol,
               factorial) -> dict:
    start = time.perf_counter()
    oat = design.oat_points()
    n_params = len(parameters())
    n_geometry = len(design.factorial_points(list(GEOMETRY)))
    budget = design.allocate(n_runs, len(RUNS), len(oat), n_params,
                             MAX_FACTORIAL_POINTS + n_geometry, SOBOL_PARAMETERS)
    phase1 = list(oat)
    if morris:
        phase1 += design.morris_points(budget["morris_trajectories"], seed)
    eval1 = evaluate_points([d.point for d in phase1], settings, workers=workers,
                            scheduler=scheduler, progress=progress)
    table1 = analysis.statement_values(phase1, eval1)
    tornado = analysis.tornado(phase1, table1)
    # SALib's bootstrap of mu_star_conf draws random numbers: seed it from the study's seed
    morris_result = analysis.morris_indices(phase1, table1, seed=seed) if morris else {}
    motion_keys = [s.key for s in statements() if s.group == "motion"]
    ranking = analysis.importance(morris_result) if morris else oat_importance(tornado)
    motion_ranking = (analysis.importance(morris_result, motion_keys) if morris
                      else oat_importance(tornado, motion_keys))
    factorial_names = _factorial_names(ranking) if factorial else []
    factorial_levels = _two_levels(tornado, factorial_names)
    sobol_names = list(motion_ranking)[:SOBOL_PARAMETERS] if sobol else []
    phase2 = design.two_level_points(factorial_levels) if factorial_names else []
    if factorial:
        known_labels = {d.label for d in phase2}
        phase2 += [d for d in design.factorial_points(list(GEOMETRY))
                   if d.label not in known_labels]
    sobol_base = 0
    if sobol_names:
        # a Sobol point repeating one already in the design costs nothing: take the largest
        # base sample whose new distinct points fit the budget left (three runs each)
        known = {d.label for d in phase1 + phase2}
        left = n_runs - len(RUNS) * len(known)
        for n in (2 ** e for e in range(MAX_SOBOL_EXPONENT, 2, -1)):
            candidate = design.sobol_points(sobol_names, n, seed)
            new = {d.label for d in candidate} - known
            if len(RUNS) * len(new) <= left:
                phase2 += candidate
                sobol_base = n
                break
    budget["sobol_base"] = sobol_base
    eval2 = (evaluate_points([d.point for d in phase2], settings, workers=workers,
                             scheduler=scheduler, progress=progress,
                             known=eval1["outputs"]) if phase2 else
             {"runs": [], "afterbody": [], "n_runs": 0, "n_computed": 0, "run_keys": []})
    full = phase1 + phase2
    merged = {"runs": eval1["runs"] + eval2["runs"],
              "afterbody": eval1["afterbody"] + eval2["afterbody"]}
    engine = None
    if settings.engine_rtol is not None:
        engine = _engine_primary(full, merged, eval1["run_keys"] + eval2["run_keys"],
                                 settings, workers, scheduler, progress)
    table = analysis.statement_values(full, merged)
    sobol_result = analysis.sobol_indices(full, table, sobol_names, seed) if sobol_names else {}
    distinct = {k for keys in eval1["run_keys"] + eval2["run_keys"] for k in keys.values()}
    geometry = {}
    for d, outputs in zip(full, merged["afterbody"], strict=True):
        if d.stage in ("primary", "oat", "factorial") and outputs:
            label = geometry_label(d.point["boundary_reading"], d.point["lip_radius"])
            geometry.setdefault(label, outputs)
    feasible = {"all": analysis.feasible_set(full, table),
                "motion": analysis.feasible_set(full, table, motion_keys)}
    return _jsonable({
        "register_digest": register_digest(), "version": study_version(),
        "settings": {"step_s": settings.step_s, "floor_ft": settings.floor_ft,
                     "slow_below_ft": settings.slow_below_ft,
                     "slow_step_s": settings.slow_step_s,
                     "batch_size": settings.batch_size, "seed": seed, "n_runs_budget": n_runs,
                     "afterbody_mesh": list(settings.afterbody_mesh),
                     "engine_rtol": settings.engine_rtol,
                     "engine_floor_ft": settings.engine_floor_ft},
        "budget": budget,
        "design": [{"stage": d.stage, "label": d.label, "point": d.point} for d in full],
        "values": {k: t["values"] for k, t in table.items()},
        "passes": {k: t["passes"] for k, t in table.items()},
        "tornado": tornado, "morris": morris_result, "importance": ranking,
        "motion_importance": motion_ranking,
        "factorial_parameters": factorial_names,
        "factorial_levels": {n: list(v) for n, v in factorial_levels.items()},
        "factorial_design": (f"2^{len(factorial_names)} full factorial" if
                             len(factorial_names) not in design.GENERATORS else
                             f"2^({len(factorial_names)}-"
                             f"{len(design.GENERATORS[len(factorial_names)])}) fractional "
                             f"factorial") if factorial_names else "",
        "sobol_parameters": sobol_names,
        "sobol": sobol_result, "feasible": feasible, "engine_primary": engine,
        "summary": analysis.claim_summary(full, table),
        "geometry": geometry,
        "counts": {"points": len(full), "runs_in_design": len(full) * len(RUNS),
                   "runs_distinct": len(distinct),
                   "runs_computed": eval1["n_computed"] + eval2["n_computed"]},
        "seconds": time.perf_counter() - start,
    })


def _engine_primary(full, merged, run_keys, settings, workers, scheduler, progress) -> dict:
    """Fly the primary point's runs with the adaptive engine and put its outputs in place of
    the batch integrator's, in ``merged``, for every point that shares one of those runs.

    The design choices of phase 2 (the tornado, the factorial levels) were made on the batch
    numbers alone, so every change they compare comes from one integrator. Returns what the
    study stores: the engine's settings and, per motion statement, the batch integrator's
    value at the primary point and its distance from the engine's in tolerances
    (:func:`.analysis.tolerance_scale`): the integrator's part of any reading's change from
    the primary.
    """
    primary = next(i for i, d in enumerate(full) if d.stage == "primary")
    batch_table = analysis.statement_values([full[primary]],
                                            {"runs": [dict(merged["runs"][primary])],
                                             "afterbody": [merged["afterbody"][primary]]})
    runs = evaluate_engine_runs(full[primary].point, settings, workers=workers,
                                scheduler=scheduler, progress=progress)
    shared = 0
    for i, keys in enumerate(run_keys):
        for run, key in keys.items():
            if key == run_keys[primary][run]:
                merged["runs"][i][run] = runs[run]
                shared += 1
    batch = {s.key: float(batch_table[s.key]["values"][0])
             for s in statements() if s.group == "motion"}
    engine = analysis.statement_values([full[primary]], {
        "runs": [merged["runs"][primary]], "afterbody": [merged["afterbody"][primary]]})
    gaps = {}
    for key, value in batch.items():
        ours = float(engine[key]["values"][0])
        if math.isfinite(value) and math.isfinite(ours):
            gaps[key] = abs(value - ours) / analysis.tolerance_scale(key, ours)
    return {"rtol": settings.engine_rtol, "floor_ft": settings.engine_floor_ft,
            "runs_replaced": shared, "batch_at_primary": batch,
            # |batch - engine| at the primary point over each statement's tolerance scale
            "batch_gap_tolerances": gaps}


def point_of_label(result: dict, label: str) -> dict:
    """The point of the first design entry labelled ``label`` in a study result."""
    for entry in result["design"]:
        if entry["label"] == label:
            return dict(entry["point"])
    raise KeyError(f"no design point labelled {label!r}")


def envelope_records(points: dict, settings: StudySettings | None = None) -> dict:
    """Full batched records of the runs of a few points, for figures.

    ``points`` maps a name to a point; returns ``{(name, model, damped): TrajectoryRecord}``.
    """
    from trailblazer.note.study.trajectories import batch_case

    settings = settings or StudySettings()
    items = [(name, model, damped) for name in points for model, damped in RUNS]
    by_atmosphere: dict[str, list] = {}
    for item in items:
        case = batch_case(points[item[0]], item[1], item[2])
        by_atmosphere.setdefault(case.atmosphere.name, []).append((item, case))
    out = {}
    for group in by_atmosphere.values():
        records = run_batch([c for _, c in group], step_s=settings.step_s,
                            floor_ft=settings.floor_ft, thresholds_deg=onset_thresholds_deg(),
                            slow_below_ft=settings.slow_below_ft,
                            slow_step_s=settings.slow_step_s)
        out.update({item: rec for (item, _), rec in zip(group, records, strict=True)})
    return out
