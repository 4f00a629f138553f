"""Checker and timing of the batch integrator loop (plain script; prints, asserts nothing).

Runs the study of notebook 11 (``run_study(200)``, one-at-a-time stage only, one worker, no
cache) and records every batch :func:`trailblazer.note.study.batch.run_batch` integrates.
Every field of every :class:`~trailblazer.note.study.batch.TrajectoryRecord` is hashed
(SHA-256 of the array bytes, the status string, the bytes of each float).

- ``--write``: store the hashes in ``bench_batch_reference.json`` (written from the code
  before the compiled loop, commit 9cc6f6b).
- default: compare the hashes with the stored ones, then run the same batches with
  :func:`numpy_run_batch` (the replaced NumPy form of the loop, kept here) and compare with
  those too; print the number of records and fields compared, the differences and the time
  of the batches with each form.

Run: OPENBLAS_NUM_THREADS=1 python benchmarks/bench_batch.py [--write]
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from trailblazer.note.study import batch, execute, motion_task
from trailblazer.note.study.batch import TrajectoryRecord, _Atmosphere, _Model
from trailblazer.note.study.runner import StudySettings
from trailblazer.units import FT, LBF_FT2
from trailblazer.validate import check_greater, check_range

REFERENCE = Path(__file__).with_name("bench_batch_reference.json")
N_RUNS = 200
_EXTREMA_CAPACITY = 6000


# -- the replaced NumPy form of run_batch's loop (as in commit 9cc6f6b) ------------------------

class _Extrema:
    """Growing per-trajectory lists of envelope points (altitude, value)."""

    def __init__(self, k):
        self.count = np.zeros(k, dtype=np.int64)
        self.altitude = np.full((k, _EXTREMA_CAPACITY), np.nan)
        self.value = np.full((k, _EXTREMA_CAPACITY), np.nan)

    def add(self, mask, altitude, value):
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        if self.count[idx].max() >= self.altitude.shape[1]:
            extra = np.full((self.count.size, self.altitude.shape[1]), np.nan)
            self.altitude = np.hstack([self.altitude, extra])
            self.value = np.hstack([self.value, extra.copy()])
        self.altitude[idx, self.count[idx]] = altitude[idx]
        self.value[idx, self.count[idx]] = value[idx]
        self.count[idx] += 1

    def points(self, j):
        n = self.count[j]
        return self.altitude[j, :n].copy(), self.value[j, :n].copy()


class _Series:
    """Per-trajectory coarse time histories in preallocated arrays."""

    def __init__(self, k, capacity):
        self.count = np.zeros(k, dtype=np.int64)
        self.data = np.full((7, k, capacity), np.nan)

    def add(self, mask, columns):
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        if self.count[idx].max() >= self.data.shape[2]:
            self.data = np.concatenate([self.data, np.full_like(self.data, np.nan)], axis=2)
        for row, column in enumerate(columns):
            self.data[row, idx, self.count[idx]] = column[idx]
        self.count[idx] += 1

    def of(self, j):
        return self.data[:, j, :self.count[j]]


def numpy_run_batch(cases, *, step_s=batch.DEFAULT_STEP_S, floor_ft=0.0, duration_s=400.0,
                    coarse_step_s=0.1, thresholds_deg=(), slow_below_ft=batch.SLOW_BELOW_FT,
                    slow_step_s=batch.SLOW_STEP_S):
    """:func:`trailblazer.note.study.batch.run_batch` with its loop in NumPy (the old form)."""
    cases = list(cases)
    if not cases:
        return []
    h_fast = float(check_range("step_s", step_s, 1e-5, 0.05, unit="s"))
    h_slow = float(check_range("slow_step_s", slow_step_s, h_fast, 0.05, unit="s"))
    check_greater("duration_s", duration_s, 0.0)
    check_range("floor_ft", floor_ft, 0.0, 2.0e5, unit="ft")
    check_range("coarse_step_s", coarse_step_s, h_slow, 10.0, unit="s")
    atmospheres = list({id(c.atmosphere): c.atmosphere for c in cases}.values())
    index = [next(i for i, a in enumerate(atmospheres) if a is c.atmosphere) for c in cases]
    model = _Model(cases, _Atmosphere(atmospheres, index))
    k = len(cases)
    y = np.stack([np.asarray(c.y0, dtype=float) for c in cases], axis=1)
    floor_m, slow_m = floor_ft * FT, slow_below_ft * FT
    thresholds = np.asarray(thresholds_deg, dtype=float)

    active = np.ones(k, dtype=bool)
    status = np.array(["time limit"] * k, dtype=object)
    final_t = np.full(k, np.nan)
    final_h = np.full(k, np.nan)
    t = np.zeros(k)
    h = np.full(k, h_fast)
    maxima, minima = _Extrema(k), _Extrema(k)
    series = _Series(k, int(duration_s / coarse_step_s) + 3)
    exposure = np.full((thresholds.size, k), np.nan)
    altitude, alpha, speed, density, temperature, sound = model.flight(y)
    max_alpha = alpha.copy()
    prev = [(altitude.copy(), alpha.copy()), None]   # samples n-1 and n-2
    series.add(active, (t, altitude, alpha, speed, density, temperature, sound))
    next_sample = np.full(k, coarse_step_s)
    for i, angle in enumerate(thresholds):
        exposure[i] = np.where(alpha > angle, altitude / FT, np.nan)
    for _ in range(int(math.ceil(duration_s / h_fast))):
        k1 = model(y)
        k2 = model(y + 0.5 * h * k1)
        k3 = model(y + 0.5 * h * k2)
        k4 = model(y + h * k3)
        y_new = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        bad = ~np.all(np.isfinite(y_new), axis=0) & active
        status[bad] = "non-finite"
        final_t[bad] = t[bad]
        final_h[bad] = prev[0][0][bad] / FT
        active &= ~bad
        y = np.where(active, y_new, y)
        t_prev = t
        t = np.where(active, t + h, t)
        altitude, alpha, speed, density, temperature, sound = model.flight(y)
        left = active & (alpha > model.tables.alpha_max + 1e-9)
        landed = active & (altitude <= floor_m) | (active & (t > duration_s))
        for mask, label in ((left, "left table"), (active & (altitude <= floor_m), "ground")):
            status[mask] = label
        ended = left | landed
        if ended.any():
            h_prev = prev[0][0]
            drop = np.where(h_prev - altitude != 0, h_prev - altitude, 1.0)
            frac = np.clip(np.where(altitude <= floor_m, (h_prev - floor_m) / drop, 1.0),
                           0.0, 1.0)
            final_t[ended] = (t_prev + frac * h)[ended]
            final_h[ended] = np.where(altitude <= floor_m, floor_m, altitude)[ended] / FT
        live = active & ~left      # the landing step still counts for the envelope
        max_alpha = np.where(live, np.maximum(max_alpha, alpha), max_alpha)
        for i, angle in enumerate(thresholds):
            exposure[i] = np.where(live & (alpha > angle), altitude / FT, exposure[i])
        if prev[1] is not None:
            (h1, a1), (h0, a0) = prev
            rising, falling = a1 - a0 > 0.0, alpha - a1 > 0.0
            peak = live & rising & ~falling
            trough = live & ~rising & (a1 - a0 < 0.0) & (alpha - a1 >= 0.0)
            if peak.any() or trough.any():
                denom = a0 - 2.0 * a1 + alpha
                shift = np.where(denom != 0.0, 0.5 * (a0 - alpha) / np.where(
                    denom != 0.0, denom, 1.0), 0.0)
                shift = np.clip(shift, -1.0, 1.0)
                value = a1 - 0.25 * (a0 - alpha) * shift
                position = h1 + shift * (altitude - h0) / 2.0
                maxima.add(peak, position / FT, value)
                minima.add(trough, position / FT, value)
        prev = [(altitude, alpha), prev[0]]
        due = live & ((t >= next_sample - 1e-9) | ended)
        if due.any():
            series.add(due, (t, altitude, alpha, speed, density, temperature, sound))
            next_sample = np.where(due, next_sample + coarse_step_s, next_sample)
        active &= ~ended
        h = np.where(altitude < slow_m, h_slow, h)
        if not active.any():
            break
    records = []
    for j in range(k):
        time_s, alt_m, alp, spd, rho, temp, snd = series.of(j)
        coarse = {"time_s": time_s, "altitude_ft": alt_m / FT, "total_alpha_deg": alp,
                  "dynamic_pressure_lbf_ft2": 0.5 * rho * spd * spd / LBF_FT2,
                  "speed_ft_s": spd / FT, "mach": spd / snd, "density_kg_m3": rho,
                  "temperature_K": temp}
        h_max, v_max = maxima.points(j)
        h_min, v_min = minima.points(j)
        records.append(TrajectoryRecord(
            status=str(status[j]), max_altitude_ft=h_max, max_deg=v_max,
            min_altitude_ft=h_min, min_deg=v_min, coarse=coarse,
            max_total_alpha_deg=float(max_alpha[j]),
            exposure_altitude_ft={float(a): float(exposure[i, j])
                                  for i, a in enumerate(thresholds)},
            final_time_s=float(final_t[j]), final_altitude_ft=float(final_h[j])))
    return records


# -- hashing ---------------------------------------------------------------------------------

def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _array(value) -> str:
    arr = np.asarray(value)
    return _sha(f"{arr.dtype.str}{arr.shape}".encode() + np.ascontiguousarray(arr).tobytes())


def _float(value) -> str:
    return np.float64(value).tobytes().hex()


def record_fields(record: TrajectoryRecord) -> dict:
    """Every field of a record as a string: SHA-256 of arrays, float bytes, the status."""
    out = {"status": record.status}
    for name in ("max_altitude_ft", "max_deg", "min_altitude_ft", "min_deg"):
        out[name] = _array(getattr(record, name))
    out["coarse keys"] = ",".join(record.coarse)
    for name, values in record.coarse.items():
        out[f"coarse.{name}"] = _array(values)
    out["max_total_alpha_deg"] = _float(record.max_total_alpha_deg)
    out["exposure keys"] = ",".join(_float(a) for a in record.exposure_altitude_ft)
    for angle, value in record.exposure_altitude_ft.items():
        out[f"exposure.{angle!r}"] = _float(value)
    out["final_time_s"] = _float(record.final_time_s)
    out["final_altitude_ft"] = _float(record.final_altitude_ft)
    return out


def compare(new: list, old: list) -> tuple[int, int, list]:
    """(records compared, fields compared, differences) of two lists of hashed records."""
    fields, differ = 0, []
    if len(new) != len(old):
        differ.append(f"{len(new)} records against {len(old)}")
    for i, (a, b) in enumerate(zip(new, old, strict=False)):
        for key in sorted(set(a) | set(b)):
            fields += 1
            if a.get(key) != b.get(key):
                differ.append(f"record {i}: {key}")
    return min(len(new), len(old)), fields, differ


# -- the study's batches ---------------------------------------------------------------------

def study_batches():
    """Run the study of notebook 11 (OAT stage); return [(cases, kwargs, records, seconds)]."""
    calls = []
    original = batch.run_batch

    def recording(cases, **kwargs):
        cases = list(cases)
        start = time.perf_counter()
        records = original(cases, **kwargs)
        calls.append((cases, kwargs, records, time.perf_counter() - start))
        return records

    motion_task.run_batch = execute.run_batch = recording
    try:
        with tempfile.TemporaryDirectory() as tmp:
            execute.run_study(N_RUNS, settings=StudySettings(cache_dir=tmp), progress=False,
                              morris=False, sobol=False, workers=1)
    finally:
        motion_task.run_batch = execute.run_batch = original
    return calls


def main(argv):
    start = time.perf_counter()
    calls = study_batches()
    study_s = time.perf_counter() - start
    hashed = [record_fields(r) for _, _, records, _ in calls for r in records]
    new_s = sum(c[3] for c in calls)
    print(f"study ({N_RUNS} runs budget, OAT, 1 worker): {study_s:.1f} s; {len(calls)} "
          f"batches, {len(hashed)} records; run_batch {new_s:.2f} s")
    if "--write" in argv:
        REFERENCE.write_text(json.dumps({"n_runs": N_RUNS, "seconds": new_s,
                                         "records": hashed}, indent=0) + "\n")
        print(f"wrote {REFERENCE.name}")
        return
    reference = json.loads(REFERENCE.read_text())
    n, fields, differ = compare(hashed, reference["records"])
    print(f"against {REFERENCE.name}: {n} records, {fields} fields compared, "
          f"{len(differ)} differ {differ[:5]}")
    old_s, old = 0.0, []
    for cases, kwargs, _, _ in calls:
        t0 = time.perf_counter()
        records = numpy_run_batch(cases, **kwargs)
        old_s += time.perf_counter() - t0
        old += [record_fields(r) for r in records]
    n, fields, differ = compare(hashed, old)
    print(f"against numpy_run_batch: {n} records, {fields} fields compared, "
          f"{len(differ)} differ {differ[:5]}")
    print(f"batches: NumPy loop {old_s:.2f} s, run_batch {new_s:.2f} s, "
          f"ratio {old_s / new_s:.2f}  (reference run {reference['seconds']:.2f} s)")


if __name__ == "__main__":
    main(sys.argv[1:])
