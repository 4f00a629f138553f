"""Bit-identity check and timing of the 6-DOF engine's right-hand side.

Plain script (no asserts on time)::

    python benchmarks/bench_engine.py                      # compare with the reference
    python benchmarks/bench_engine.py --old-root /work/main   # also time an old checkout
    python benchmarks/bench_engine.py --write-reference    # only from unmodified code

The engine (:mod:`trailblazer.motion.integrate`) must give the same doubles after any
speed-up. This script runs

- the reentries of notebook 08 (models 1 and 2, Table I damping and none, to the ground at
  rtol 1e-8, on the primary reading's theory table, as ``reentry.run_case`` builds them),
  and the notebook's sensitivity variants of model 1 (to 75 000 ft; some stop on a guard or
  the 30-deg table limit, and then the error and its message are what is compared);
- every scenario file of ``scenarios/`` (the NESC check-cases 1-9 of the tests, the
  closed-form checks and the Trailblazer scenarios);
- the right-hand side :func:`~trailblazer.motion.integrate.derivatives` itself on every
  output row of those runs (and on the rows with the quaternion scaled off unit length),
  and its error messages (non-finite state, negative density, angle above the table);

and writes the SHA-256 of every output array (time, state, the NESC time history's
columns, the right-hand sides), the function-evaluation count and the status into
``bench_engine_reference.json`` (``--write-reference``, made from the unmodified engine of
main at e9e4d70), or compares them with it and counts the differences (the goal is none).
It also reports the time of each group of runs and of one ``derivatives`` call; with
``--old-root`` the same timings are taken first with the package of that checkout (in a
subprocess) and the old/new ratios printed. Times depend on the load of the machine:
compare ratios taken in the same session.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = Path(__file__).resolve().parent / "bench_engine_reference.json"
RTOL = 1e-8                         # notebook 08's full build
VARIANT_FLOOR_FT = 75000.0          # notebook 08's sensitivity variants
RHS_TIMING_ROWS = 4000              # rows of the model 1 damped run timed in derivatives


def _digest(array) -> str:
    a = np.ascontiguousarray(np.asarray(array))
    h = hashlib.sha256()
    h.update(f"{a.dtype.str}{a.shape}".encode())
    h.update(a.tobytes())
    return h.hexdigest()


def _record_result(result, time_history) -> dict:
    """Hashes of one SimulationResult and of its NESC time history."""
    table = time_history(result)
    return {"time_s": _digest(result.time_s), "state": _digest(result.state),
            "nfev": int(result.n_function_evaluations), "status": result.status,
            "rows": int(result.time_s.size),
            "history": {c: _digest(table[c].to_numpy()) for c in table.columns}}


def _rhs_record(sim, result, derivatives) -> dict:
    """Hashes of derivatives() on every output row, as is and with |q| != 1."""
    rows = np.asarray(result.state)
    skew = rows.copy()
    skew[:, 6:10] *= 1.0 + 2.0 ** -20
    out = {}
    for name, states in (("rhs_rows", rows), ("rhs_rows_skew_q", skew)):
        values = []
        for t, y in zip(result.time_s, states, strict=True):
            try:
                values.append(derivatives(float(t), y, sim))
            except Exception as exc:   # a trial state beyond the table: keep the message
                values.append(np.full(13, np.nan))
                out.setdefault(f"{name}_errors", []).append(f"{type(exc).__name__}: {exc}")
        out[name] = _digest(np.array(values))
    return out


def _reentry_cases():
    """(name, simulation factory) of notebook 08's runs, built as reentry.run_case does."""
    from trailblazer.note import reentry
    from trailblazer.note.conditions import cn_slope_factor
    from trailblazer.note.study import afterbody
    from trailblazer.note.study.register import primary_point, reading_value

    primary = primary_point()
    theory = {m: afterbody.motion_table(m, primary["boundary_reading"],
                                        reading_value("lip_radius", primary["lip_radius"]))
              for m in reentry.MODELS}

    def sim(model, *, cn_factor=None, cmq_per_rad=None, yawing_velocity_rad_s=None,
            diameter_ft=None, altitude_floor_ft=reentry.GROUND_FLOOR_FT):
        inputs = reentry.table1_inputs(model)
        factor = cn_slope_factor(model) if cn_factor is None else cn_factor
        aero = reentry.motion_aero(
            inputs, reentry.line_aero_table(theory[model], factor),
            theory[model]["base_diameter_ft"] if diameter_ft is None else diameter_ft,
            cmq_per_rad=cmq_per_rad)
        return reentry.reentry_simulation(inputs, aero, altitude_floor_ft=altitude_floor_ft,
                                          rtol=RTOL, output_step_s=0.005,
                                          yawing_velocity_rad_s=yawing_velocity_rad_s)

    base = reentry.table1_inputs("model1")
    m2 = reentry.table1_inputs("model2")
    main = [(f"reentry {m} {case}", (lambda m=m, kw=kw: sim(m, **kw)))
            for m in reentry.MODELS
            for case, kw in (("damped", {}), ("undamped", {"cmq_per_rad": 0.0}))]
    floor = {"altitude_floor_ft": VARIANT_FLOOR_FT}
    variants = [
        ("CN factor 1.0", "model1", {"cn_factor": 1.0}),
        ("CN factor 0.4", "model1", {"cn_factor": 0.4}),
        ("CN factor 0.6", "model1", {"cn_factor": 0.6}),
        ("Cmq x 2", "model1", {"cmq_per_rad": 2 * base.cmq_per_rad}),
        ("yawing velocity flipped", "model1",
         {"yawing_velocity_rad_s": -base.yawing_velocity_rad_s}),
        ("swap yawing velocity and Cmq", "model1",
         {"yawing_velocity_rad_s": base.cmq_per_rad, "cmq_per_rad": base.yawing_velocity_rad_s}),
        ("base diameter 1.60 ft", "model1", {"diameter_ft": 1.60}),
        ("swap yawing velocity and Cmq", "model2",
         {"yawing_velocity_rad_s": m2.cmq_per_rad, "cmq_per_rad": m2.yawing_velocity_rad_s}),
    ]
    variant_cases = [(f"variant {m} {label}", (lambda m=m, kw=kw: sim(m, **kw, **floor)))
                     for label, m, kw in variants]
    return {"theory": {m: {k: _digest(v) for k, v in theory[m].items()
                           if isinstance(v, np.ndarray)} for m in theory},
            "groups": {"reentry": main, "variants": variant_cases}}


def _scenario_cases():
    from trailblazer.motion.scenario import load_scenario

    return [(f"scenario {p.stem}", (lambda p=p: load_scenario(p)))
            for p in sorted((ROOT / "scenarios").glob("*.toml"))]


def _error_messages(derivatives, sim) -> dict:
    """The messages of derivatives()'s guards (they are part of its behaviour)."""
    import dataclasses

    from trailblazer.atmosphere.tabulated import AmbientState
    from trailblazer.motion.integrate import initial_state_vector

    class NegativeAir:
        name = "negative"
        altitude_range_m = (-1e4, 1e6)

        def __call__(self, altitude_m):
            return AmbientState(200.0, 1.0, -1e-3, 300.0)

    y0 = initial_state_vector(sim.planet, sim.initial)
    out = {}
    nan = y0.copy()
    nan[4] = np.nan
    tries = {"non-finite": (sim, nan),
             "negative density": (dataclasses.replace(sim, atmosphere=NegativeAir()), y0)}
    steep = y0.copy()                       # body axis turned 90 deg from the velocity
    steep[6:10] = (np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0)
    tries["above the table"] = (sim, steep)
    for key, (s, y) in tries.items():
        try:
            derivatives(1.25, y, s)
            out[key] = "no error"
        except Exception as exc:
            out[key] = f"{type(exc).__name__}: {exc}"
    return out


def run(record: bool) -> dict:
    """Run every case; return hashes (when ``record``) and timings."""
    from trailblazer.motion.integrate import SimulationError, derivatives, simulate
    from trailblazer.motion.outputs import time_history

    reentries = _reentry_cases()
    groups = dict(reentries["groups"])
    groups["scenarios"] = _scenario_cases()
    out = {"theory": reentries["theory"], "cases": {}, "seconds": {}}
    timing_case = None
    for group, cases in groups.items():
        total = 0.0
        for name, make in cases:
            sim = make()
            start = time.perf_counter()
            try:
                result, error = simulate(sim), None
            except (SimulationError, ValueError) as exc:
                result, error = getattr(exc, "result", None), exc
            total += time.perf_counter() - start
            if timing_case is None and group == "reentry":
                timing_case = (sim, result)
            if not record:
                continue
            entry = {}
            if error is not None:
                entry["error"] = f"{type(error).__name__}: {error}"
            if result is not None:
                entry.update(_record_result(result, time_history))
                entry.update(_rhs_record(sim, result, derivatives))
            out["cases"][name] = entry
            print(f"  {name}: {entry.get('status', '')} {entry.get('error', '')[:70]}",
                  flush=True)
        out["seconds"][group] = total
        print(f"{group}: {len(cases)} runs, {total:.2f} s", flush=True)
    sim, result = timing_case
    if record:
        out["errors"] = _error_messages(derivatives, sim)
    t = result.time_s[:RHS_TIMING_ROWS].tolist()
    y = list(result.state[:RHS_TIMING_ROWS])
    best = np.inf
    for _ in range(5):
        start = time.perf_counter()
        for ti, yi in zip(t, y, strict=True):
            derivatives(ti, yi, sim)
        best = min(best, time.perf_counter() - start)
    out["derivatives_us_per_call"] = 1e6 * best / len(t)
    print(f"derivatives: {out['derivatives_us_per_call']:.2f} us per call "
          f"(best of 5 over {len(t)} states of the model 1 damped run)", flush=True)
    return out


def _compare(reference, now) -> tuple[int, int]:
    """(arrays and values compared, differences), printing each difference."""
    compared = differ = 0

    def walk(path, a, b):
        nonlocal compared, differ
        if isinstance(a, dict) and isinstance(b, dict):
            for key in sorted(set(a) | set(b)):
                walk(f"{path}/{key}", a.get(key), b.get(key))
            return
        compared += 1
        if a != b:
            differ += 1
            print(f"DIFFERS {path}: reference {str(a)[:80]!r}, now {str(b)[:80]!r}")

    for key in ("theory", "cases", "errors"):
        walk(key, reference[key], now[key])
    return compared, differ


def _old_timings(old_root) -> dict:
    env = dict(os.environ, PYTHONPATH=str(old_root))
    with subprocess.Popen([sys.executable, __file__, "--times-only"], env=env, cwd=old_root,
                          stdout=subprocess.PIPE, text=True) as proc:
        text, _ = proc.communicate()
    if proc.returncode:
        raise SystemExit(f"old run in {old_root} failed ({proc.returncode})")
    return json.loads(text.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-reference", action="store_true")
    parser.add_argument("--old-root", type=Path, help="checkout whose package gives old times")
    parser.add_argument("--times-only", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.times_only:
        now = run(record=False)
        print(json.dumps({"seconds": now["seconds"],
                          "derivatives_us_per_call": now["derivatives_us_per_call"]}))
        return 0
    old = None
    if args.old_root is not None:
        print(f"== old: {args.old_root}", flush=True)
        old = _old_timings(args.old_root)
        print("== new", flush=True)
    now = run(record=True)
    if args.write_reference:
        REFERENCE.write_text(json.dumps(now, indent=1, sort_keys=True) + "\n")
        print(f"wrote {REFERENCE}")
        return 0
    reference = json.loads(REFERENCE.read_text())
    compared, differ = _compare(reference, now)
    runs = len(now["cases"])
    print(f"bit-identity: {compared} hashes and values of {runs} runs compared with "
          f"{REFERENCE.name}, {differ} differ")
    base = old if old is not None else reference
    label = "old (--old-root, this session)" if old is not None else "reference file"
    for group, seconds in now["seconds"].items():
        print(f"time {group}: old {base['seconds'][group]:.2f} s, new {seconds:.2f} s, "
              f"ratio {base['seconds'][group] / seconds:.2f}")
    total_old, total_new = sum(base["seconds"].values()), sum(now["seconds"].values())
    print(f"time all runs: old {total_old:.2f} s, new {total_new:.2f} s, ratio "
          f"{total_old / total_new:.2f} (old from the {label})")
    print(f"derivatives per call: old {base['derivatives_us_per_call']:.2f} us, new "
          f"{now['derivatives_us_per_call']:.2f} us, ratio "
          f"{base['derivatives_us_per_call'] / now['derivatives_us_per_call']:.2f}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
