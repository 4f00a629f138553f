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
- **Cached by content**: each finished run is written to ``<cache_dir>/motion-<key>.json``
  and each antenna geometry to ``<cache_dir>/afterbody-<key>.json``. The key (SHA-256) hashes
  the task's inputs (:func:`run_key`: the run's aerodynamic tables, mass properties, start
  and integration settings; a geometry's reading, lip radius and mesh), the source of every
  package module the task's import closure holds (:mod:`.motion_task`,
  :mod:`.afterbody_task`) and every data file those modules name
  (:func:`trailblazer.publish.provenance.data_references`); the entry also lists, with their
  hashes, the data files the task was seen to open while it ran, and is recomputed when one
  of them changed. So a change to a module, a data file or an input recomputes exactly the
  entries that depend on it, and an interrupted study resumes. Entries are written to a
  temporary file and renamed; an unreadable entry is recomputed with a warning naming it.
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
import warnings
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from trailblazer.note import data, reentry
from trailblazer.note.study import afterbody, trajectories
from trailblazer.note.study.afterbody_task import afterbody_task
from trailblazer.note.study.batch import DEFAULT_STEP_S, SLOW_BELOW_FT, SLOW_STEP_S
from trailblazer.note.study.engine_task import engine_task
from trailblazer.note.study.motion_task import motion_task
from trailblazer.note.study.register import reading_value, validate_point
from trailblazer.publish import lifetime, provenance
from trailblazer.validate import check_greater

__all__ = ["SCHEDULER_ENV", "MAX_BATCH", "CacheWarning", "StudySettings", "evaluate_points",
           "evaluate_engine_runs", "onset_thresholds_deg", "run_key", "task_provenance",
           "study_version"]

#: Environment variable with a Dask scheduler address (``tcp://host:8786``).
SCHEDULER_ENV = "TRAILBLAZER_DASK_SCHEDULER"
#: The modules whose import closures make the two kinds of cached task.
TASK_MODULES = {"motion": "trailblazer.note.study.motion_task",
                "afterbody": "trailblazer.note.study.afterbody_task",
                "engine": "trailblazer.note.study.engine_task"}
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
    engine_rtol : float or None
        The primary point's runs are flown again by the adaptive engine at this relative
        tolerance (:func:`evaluate_engine_runs`), as notebook 08 flies them; None: the batch
        integrator's numbers stand for the primary point too.
    engine_floor_ft : float
        Altitude at which those engine runs end, ft
        (:func:`trailblazer.note.reentry.engine_settings`).
    """

    step_s: float = DEFAULT_STEP_S
    slow_below_ft: float = SLOW_BELOW_FT
    slow_step_s: float = SLOW_STEP_S
    floor_ft: float = 0.0
    batch_size: int | None = None
    cache_dir: Path | None = None
    afterbody_mesh: tuple = afterbody.AFTERBODY_MESH
    engine_rtol: float | None = reentry.engine_settings()[0]
    engine_floor_ft: float = reentry.engine_settings()[1]


def onset_thresholds_deg() -> tuple:
    """Antenna onsets of the two readings of 19.8 deg (register values), deg."""
    return tuple(reading_value("boundary_reading", r) for r in afterbody.BOUNDARY_READINGS)


class CacheWarning(UserWarning):
    """A cache entry could not be read and is recomputed; the message names its file."""


def task_provenance(module: str) -> dict:
    """What a task of ``module`` depends on besides its inputs, with hashes.

    Returns
    -------
    dict
        ``modules``: ``{path relative to the repository: SHA-256}`` of every module of the
        import closure (:func:`trailblazer.publish.provenance.module_closure`); ``data``: the
        same for the data files those modules name; ``key``: one SHA-256 of both.
    """
    root = provenance.PACKAGE_DIR.parent
    closure = provenance.module_closure([module])
    files = [provenance.module_file(m) for m in closure]
    modules = provenance.digest_manifest(files, root)
    data_files = provenance.digest_manifest(
        provenance.data_references(closure, data.DATA_DIR), data.DATA_DIR)
    return {"modules": modules, "data": data_files,
            "key": provenance.manifest_digest(modules, data_files)}


def study_version() -> str:
    """SHA-256 of the sources and data of a whole study (:mod:`.execute` and its closure).

    A stored study result whose ``version`` differs came from other code or data.
    """
    return task_provenance("trailblazer.note.study.execute")["key"]


def __getattr__(name):
    if name == "STUDY_VERSION":   # computed on use: hashing reads files, never at import
        return study_version()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def run_key(case, settings: StudySettings) -> str:
    """SHA-256 of a run's inputs: tables, mass properties, start, integration settings.

    The cache key of the run adds the sources and data of the motion task
    (:func:`task_provenance`).
    """
    h = hashlib.sha256()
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


def _run_task(task):
    """Worker: run one task; return ``(result, data files it opened, relative to data/)``."""
    data_dir = data.DATA_DIR
    with provenance.FileRecorder([data_dir]) as recorder:
        if task[0] == "motion":
            result = motion_task(*task[1:])
        elif task[0] == "engine":
            result = engine_task(*task[1:])
        else:
            result = afterbody_task(*task[1:])
    read = sorted(p.relative_to(data_dir.resolve()).as_posix() for p in recorder.files)
    return result, read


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
        (runs integrated now, the rest came from the cache or ``known``),
        ``n_afterbody_computed`` (geometries computed now), ``run_keys`` per point,
        ``outputs`` by run key.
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
    cache = _Cache(settings.cache_dir)
    outputs = dict(known)
    for key in cases:
        if key not in outputs:
            hit = cache.get("motion", key)
            if hit is not None:
                outputs[key] = hit
    # the atmosphere travels by name: the workers rebuild (and cache) the tables
    new = [(key, replace(case, atmosphere=None), case.atmosphere.name)
           for key, case in cases.items() if key not in outputs]
    tasks = []
    size = settings.batch_size or max(1, min(MAX_BATCH, math.ceil(len(new) / 2)))
    for start in range(0, len(new), size):
        chunk = new[start:start + size]
        tasks.append(("motion", [n for _, _, n in chunk], [(k, c) for k, c, _ in chunk],
                      (settings.step_s, settings.slow_below_ft, settings.slow_step_s),
                      settings.floor_ft, thresholds))
    geometries = sorted({(p["boundary_reading"], p["lip_radius"]) for p in points}
                        if afterbody_outputs else ())
    geometry_outputs, geometry_keys = {}, {}
    for reading, lip_reading in geometries:
        lip = reading_value("lip_radius", lip_reading)
        key = provenance.manifest_digest(reading, lip, list(settings.afterbody_mesh))
        hit = cache.get("afterbody", key)
        if hit is not None:
            geometry_outputs[(reading, lip_reading)] = hit
        else:
            geometry_keys[len(tasks)] = ((reading, lip_reading), key)
            tasks.append(("afterbody", reading, lip, tuple(settings.afterbody_mesh)))
    sizes = [len(t[2]) if t[0] == "motion" else 0 for t in tasks]
    n_computed = int(sum(sizes))
    for i, (result, read) in _execute(tasks, sizes, workers, scheduler, progress,
                                      "motion runs"):
        if tasks[i][0] == "motion":
            outputs.update(result)
            for key, value in result.items():
                cache.put("motion", key, value, read)
        else:
            geometry, key = geometry_keys[i]
            geometry_outputs[geometry] = result
            cache.put("afterbody", key, result, read)
    runs = [{run: outputs[key] for run, key in keys.items()} for keys in keys_of_point]
    after = [geometry_outputs.get((p["boundary_reading"], p["lip_radius"]), {})
             for p in points]
    return {"runs": runs, "afterbody": after, "n_runs": len(cases), "n_computed": n_computed,
            "n_afterbody_computed": len(geometry_keys),
            "run_keys": keys_of_point, "outputs": {k: outputs[k] for k in cases}}


def evaluate_engine_runs(point: dict, settings: StudySettings, *, workers: int = 1,
                         scheduler: str | None = None, progress: bool = True) -> dict:
    """Fly the runs of ``point`` with the adaptive engine (:mod:`.engine_task`), cached.

    Parameters
    ----------
    point : dict
        A register point (the study passes its primary point).
    settings : StudySettings
        ``engine_rtol`` and ``engine_floor_ft`` set the runs; ``cache_dir`` where they are
        kept (kind ``engine``, keyed as the other entries: inputs, sources and data).
    workers, scheduler, progress
        As :func:`evaluate_points`.

    Returns
    -------
    dict
        ``{(model, damped): outputs}`` with the keys of
        :data:`~trailblazer.note.study.outputs.RUN_OUTPUTS`.
    """
    if settings.engine_rtol is None:
        raise ValueError("settings.engine_rtol is None: no engine runs are asked for")
    rtol = float(check_greater("engine_rtol", settings.engine_rtol, 0.0))
    if scheduler is None:
        scheduler = os.environ.get(SCHEDULER_ENV) or None
    point = validate_point(point)
    thresholds = onset_thresholds_deg()
    cache = _Cache(settings.cache_dir)
    out, tasks, keys = {}, [], []
    for run in trajectories.RUNS:
        key = provenance.manifest_digest(point, list(run), rtol, settings.engine_floor_ft,
                                         list(thresholds))
        hit = cache.get("engine", key)
        if hit is not None:
            out[run] = hit
        else:
            tasks.append(("engine", dict(point), *run, rtol, settings.engine_floor_ft,
                          thresholds))
            keys.append((run, key))
    done = _execute(tasks, [1] * len(tasks), min(workers, len(tasks)), scheduler, progress,
                    "engine runs") if tasks else ()
    for i, (result, read) in done:
        run, key = keys[i]
        out[run] = result
        cache.put("engine", key, result, read)
    return {run: out[run] for run in trajectories.RUNS}


class _Cache:
    """Entries ``<folder>/<kind>-<key>.json`` keyed by inputs, sources and data (see top)."""

    def __init__(self, folder):
        self.folder = Path(folder) if folder is not None else None
        self.provenance = {}
        if self.folder is not None:
            self.folder.mkdir(parents=True, exist_ok=True)

    def _path(self, kind: str, key: str) -> Path:
        if kind not in self.provenance:
            self.provenance[kind] = task_provenance(TASK_MODULES[kind])
        digest = provenance.manifest_digest(key, self.provenance[kind]["key"])
        return self.folder / f"{kind}-{digest}.json"

    def get(self, kind: str, key: str):
        """The cached result, or None (missing, unreadable: warned, or its data changed)."""
        if self.folder is None:
            return None
        path = self._path(kind, key)
        if not path.is_file():
            return None
        try:
            entry = json.loads(path.read_text(encoding="utf-8"))
            result, read = entry["result"], entry["read"]
            if not isinstance(read, dict):
                raise TypeError("'read' is not an object")
        except (OSError, ValueError, KeyError, TypeError) as exc:
            warnings.warn(f"study cache entry {path} is unreadable ({exc}); recomputing it",
                          CacheWarning, stacklevel=3)
            return None
        if provenance.changed_entries(read, data.DATA_DIR):
            return None
        return _from_json(result)

    def put(self, kind: str, key: str, result, read) -> None:
        """Write an entry atomically (a temporary file of this process, then a rename)."""
        if self.folder is None:
            return
        path = self._path(kind, key)
        manifest = provenance.digest_manifest([data.DATA_DIR / rel for rel in read],
                                              data.DATA_DIR)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            tmp.write_text(json.dumps({"kind": kind, "result": _jsonable(result),
                                       "read": manifest}, sort_keys=True), encoding="utf-8")
            os.replace(tmp, path)
        finally:
            if tmp.exists():
                tmp.unlink()
