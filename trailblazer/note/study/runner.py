"""Evaluating points of the register: runs in batches, on local cores or a Dask cluster, cached.

For a list of points (:mod:`~trailblazer.note.study.register`) :func:`evaluate_points` builds the
three runs of each
(:data:`trailblazer.note.study.trajectories.RUNS`), drops duplicate runs (a parameter that only
touches model 2 leaves the model 1 runs unchanged), groups the distinct runs into batches in a
fixed order and integrates each batch with :func:`trailblazer.motion.batch.run_batch`.

- **Parallel**: batches run with joblib on ``workers`` local processes, or, when a Dask
  scheduler address is given (argument or the environment variable
  :data:`SCHEDULER_ENV`), on that cluster through ``dask.distributed``.
- **Deterministic**: the batches depend only on the points and the settings, never on the
  number of workers or the executor, and a fixed-step run does not depend on its neighbours;
  so 1 and 2 workers and a Dask cluster give identical motion numbers. The afterbody numbers
  come from the panel method, whose sums are BLAS matrix-vector products, and those depend
  in their last bits on BLAS's thread count: joblib's workers run single-threaded BLAS,
  ``workers=1`` runs in the calling process with its own thread count. Most numbers then
  differ in the ninth digit; a search for a flat maximum (model 2's angle of CN max with
  the cone reading and lip radius 0.7) moves by 0.002 deg. The build's kernels run BLAS on
  one thread (``trailblazer.publish.pipeline.KERNEL_ENV``), so in the book 1 and 2 workers
  agree as well.
- **Resumable**: each finished batch is written to ``<cache_dir>/<hash>.json``, the hash
  (SHA-256) being that of its runs' inputs; an interrupted study skips them when restarted.
- **Progress**: a tqdm bar counts runs, with rate and time left.

The afterbody numbers of each antenna geometry
(:func:`~trailblazer.note.study.afterbody.afterbody_outputs`) are
tasks of the same executor and cache.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from trailblazer.note.study import afterbody, trajectories
from trailblazer.note.study.batch import DEFAULT_STEP_S, SLOW_BELOW_FT, SLOW_STEP_S, run_batch
from trailblazer.note.study.outputs import run_outputs
from trailblazer.note.study.register import reading_value
from trailblazer.publish import lifetime
from trailblazer.validate import check_greater

__all__ = ["SCHEDULER_ENV", "MAX_BATCH", "STUDY_VERSION", "StudySettings", "evaluate_points",
           "onset_thresholds_deg", "run_key"]

#: Environment variable with a Dask scheduler address (``tcp://host:8786``).
SCHEDULER_ENV = "TRAILBLAZER_DASK_SCHEDULER"
_VERSION = "study-5"     # change when the meaning of a cached result changes
STUDY_VERSION = _VERSION
#: Largest automatic batch: one NumPy call costs about as much for 256 runs as for 64.
MAX_BATCH = 512


@dataclass(frozen=True)
class StudySettings:
    """How the runs of a study are integrated and stored.

    Attributes
    ----------
    step_s : float
        Fixed RK4 step, s (checked against the adaptive engine in the tests and benchmark).
    slow_below_ft, slow_step_s : float
        Below this altitude the runs continue with the longer step (see
        :func:`trailblazer.motion.batch.run_batch`).
    floor_ft : float
        Altitude at which runs end, ft (0: the ground, the bottom of Fig. 11's axis).
    batch_size : int or None
        Runs integrated together; None: half the distinct runs of the call (two batches, one
        per core of the 2-core machine), at most :data:`MAX_BATCH`. It never depends on the
        number of workers, so the batches (and the numbers) are the same for any executor.
    cache_dir : pathlib.Path or None
        Where finished batches are kept (None: no cache).
    afterbody_mesh : tuple of int
        Panel mesh of the afterbody numbers.
    """

    step_s: float = DEFAULT_STEP_S
    slow_below_ft: float = SLOW_BELOW_FT
    slow_step_s: float = SLOW_STEP_S
    floor_ft: float = 0.0
    batch_size: int | None = None
    cache_dir: Path | None = None
    afterbody_mesh: tuple = afterbody.AFTERBODY_MESH


def onset_thresholds_deg() -> tuple:
    """Antenna onsets of the two readings of 19.8 deg (register values), deg."""
    return tuple(reading_value("boundary_reading", r) for r in afterbody.BOUNDARY_READINGS)


def _digest(payload) -> str:
    return hashlib.sha256(payload).hexdigest()


def run_key(case, settings: StudySettings) -> str:
    """SHA-256 of everything that determines a run's result (inputs and integration)."""
    h = hashlib.sha256()
    h.update(_VERSION.encode())
    for array in (case.y0, case.ca, case.cn, case.xcp_over_diameter):
        h.update(np.ascontiguousarray(array, dtype=float).tobytes())
    scalars = (case.mass_kg, *case.inertia_kg_m2, case.gm_m3_s2, case.radius_m,
               *case.alpha_deg, *case.mach, case.xcg_over_diameter, case.diameter_m,
               case.reference_area_m2, case.reference_length_m, case.cmq_per_rad,
               settings.step_s, settings.slow_below_ft, settings.slow_step_s,
               settings.floor_ft, *onset_thresholds_deg())
    h.update(np.array(scalars, dtype=float).tobytes())
    h.update(case.atmosphere.name.encode())
    return h.hexdigest()


def _motion_task(task):
    """Worker: integrate one batch; return {run key: outputs}."""
    _, names, items, steps, floor_ft, thresholds = task
    cases = [replace(case, atmosphere=trajectories.atmosphere(name))
             for (_, case), name in zip(items, names, strict=True)]
    step_s, slow_below_ft, slow_step_s = steps
    records = run_batch(cases, step_s=step_s, floor_ft=floor_ft, thresholds_deg=thresholds,
                        slow_below_ft=slow_below_ft, slow_step_s=slow_step_s)
    return {key: run_outputs(rec, thresholds) for (key, _), rec in zip(items, records,
                                                                       strict=True)}


def _afterbody_task(task):
    """Worker: afterbody numbers of one geometry for both models."""
    _, reading, lip_reading, mesh = task
    lip = reading_value("lip_radius", lip_reading)
    return {model: {**afterbody.afterbody_outputs(model, reading, lip, mesh=tuple(mesh)),
                    **afterbody.near_base_outputs(model, reading, lip, mesh=tuple(mesh))}
            for model in ("model1", "model2")}


def _run_task(task):
    return _motion_task(task) if task[0] == "motion" else _afterbody_task(task)


def _task_key(task) -> str:
    if task[0] == "motion":
        return _digest(("motion:" + ",".join(k for k, _ in task[2])).encode())
    return _digest(json.dumps([_VERSION, *task[:3], list(task[3])]).encode())


def _jsonable(value):
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _from_json(value):
    if isinstance(value, dict):
        return {k: _from_json(v) for k, v in value.items()}
    return math.nan if value is None else value


def _execute(tasks, sizes, workers, scheduler, progress, description):
    """Yield ``(index, result)`` of each task as it completes."""
    from tqdm.auto import tqdm

    bar = tqdm(total=int(sum(sizes)), unit="run", desc=description, disable=not progress,
               smoothing=0.1)
    try:
        if scheduler:
            from dask.distributed import as_completed

            from trailblazer.note.study.scheduler import connect

            with connect(scheduler) as client:   # short timeout; checks the peer and workers
                futures = {client.submit(_run_task, t, pure=False): i
                           for i, t in enumerate(tasks)}
                for future in as_completed(futures):
                    i = futures[future]
                    bar.update(sizes[i])
                    yield i, future.result()
        else:
            from joblib import Parallel, delayed

            # each loky worker ends with the study, even when the study is killed (-9),
            # and leaves Ctrl-C to the study
            parallel = Parallel(n_jobs=workers, return_as="generator_unordered",
                                initializer=lifetime.pool_worker_initializer)
            for i, result in parallel(delayed(_indexed)(i, t) for i, t in enumerate(tasks)):
                bar.update(sizes[i])
                yield i, result
    finally:
        bar.close()


def _indexed(i, task):
    lifetime.end_with_parent()   # a joblib worker ends with the study, even on kill -9
    return i, _run_task(task)


def evaluate_points(points, settings: StudySettings | None = None, *, workers: int = 1,
                    scheduler: str | None = None, progress: bool = True,
                    known: dict | None = None, afterbody_outputs: bool = True) -> dict:
    """Run every point's runs and afterbody geometries; return their outputs.

    Parameters
    ----------
    points : sequence of dict
        Points of the register (validated by :func:`.trajectories.simulation`).
    settings : StudySettings
    workers : int
        Local processes for joblib (ignored with a scheduler).
    scheduler : str, optional
        Dask scheduler address; default the environment variable :data:`SCHEDULER_ENV`
        (unset: joblib on local cores).
    progress : bool
        Show a tqdm progress bar.
    known : dict, optional
        Outputs of runs already done (``outputs`` of an earlier call), by run key: not rerun.
    afterbody_outputs : bool
        Also compute the afterbody numbers of each antenna geometry (False: motion only, an
        empty dict per point; for timing the runs).

    Returns
    -------
    dict
        ``runs``: one dict per point, ``{(model, damped): outputs}``; ``afterbody``: one dict
        per point, ``{model: afterbody outputs}``; ``n_runs`` (distinct runs), ``n_computed``
        (runs integrated now, the rest came from the cache or ``known``), ``run_keys`` per
        point, ``outputs`` by run key.
    """
    known = dict(known or {})
    workers = int(check_greater("workers", workers, 0))
    settings = settings or StudySettings()
    if scheduler is None:
        scheduler = os.environ.get(SCHEDULER_ENV) or None
    thresholds = onset_thresholds_deg()
    keys_of_point, cases = [], {}
    for point in points:
        keys = {}
        for model, damped in trajectories.RUNS:
            case = trajectories.batch_case(point, model, damped)
            key = run_key(case, settings)
            keys[(model, damped)] = key
            cases.setdefault(key, case)
        keys_of_point.append(keys)
    # the atmosphere travels by name: the workers rebuild (and cache) the tables
    new = [(key, replace(case, atmosphere=None), case.atmosphere.name)
           for key, case in cases.items() if key not in known]
    tasks = []
    size = settings.batch_size or max(1, min(MAX_BATCH, math.ceil(len(new) / 2)))
    for start in range(0, len(new), size):
        chunk = new[start:start + size]
        tasks.append(("motion", [n for _, _, n in chunk], [(k, c) for k, c, _ in chunk],
                      (settings.step_s, settings.slow_below_ft, settings.slow_step_s),
                      settings.floor_ft, thresholds))
    geometries = sorted({(p["boundary_reading"], p["lip_radius"]) for p in points}
                        if afterbody_outputs else ())
    tasks += [("afterbody", r, lip, tuple(settings.afterbody_mesh)) for r, lip in geometries]

    results, todo = {}, []
    cache = Path(settings.cache_dir) if settings.cache_dir is not None else None
    if cache is not None:
        cache.mkdir(parents=True, exist_ok=True)
    for i, task in enumerate(tasks):
        path = cache / f"{_task_key(task)}.json" if cache is not None else None
        if path is not None and path.is_file():
            results[i] = _from_json(json.loads(path.read_text()))
        else:
            todo.append(i)
    sizes = [len(tasks[i][2]) if tasks[i][0] == "motion" else 0 for i in todo]
    n_computed = int(sum(sizes))
    for j, result in _execute([tasks[i] for i in todo], sizes, workers, scheduler, progress,
                              "motion runs"):
        i = todo[j]
        results[i] = result
        if cache is not None:
            path = cache / f"{_task_key(tasks[i])}.json"
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(_jsonable(result), sort_keys=True))
            tmp.replace(path)
    outputs, geometry_outputs = dict(known), {}
    for i, task in enumerate(tasks):
        if task[0] == "motion":
            outputs.update(results[i])
        else:
            geometry_outputs[(task[1], task[2])] = results[i]
    runs = [{run: outputs[key] for run, key in keys.items()} for keys in keys_of_point]
    after = [geometry_outputs.get((p["boundary_reading"], p["lip_radius"]), {})
             for p in points]
    return {"runs": runs, "afterbody": after, "n_runs": len(cases), "n_computed": n_computed,
            "run_keys": keys_of_point, "outputs": {k: outputs[k] for k in cases}}
