"""The study's motion task: integrate one batch of runs and reduce each to its outputs.

Kept apart from the rest of the study so that its import closure (what the cache key of a
run hashes, :mod:`trailblazer.publish.provenance`) holds only what a run executes: the
batched integrator, the run outputs and the engine's atmospheres. The aerodynamic tables,
the mass properties and the onset thresholds come in the run's inputs, computed by the
calling process.
"""

from __future__ import annotations

from dataclasses import replace

from trailblazer.atmosphere.tabulated import ARDC1959, US1976
from trailblazer.motion.batch import run_batch
from trailblazer.note.study.outputs import run_outputs

__all__ = ["ATMOSPHERES", "motion_task"]

#: The engine's tabulated atmospheres by reading name.
ATMOSPHERES = {"ardc1959": ARDC1959, "us1976": US1976}


def motion_task(names, items, steps, floor_ft, thresholds) -> dict:
    """Integrate one batch; return ``{run key: outputs}``.

    Parameters
    ----------
    names : list of str
        Atmosphere reading of each run (``"ardc1959"`` or ``"us1976"``).
    items : list of (str, BatchCase)
        Run key and case (its ``atmosphere`` is replaced by the named one, one object
        per name).
    steps : tuple of float
        ``(step_s, slow_below_ft, slow_step_s)``, s, ft, s.
    floor_ft : float
        Altitude at which runs end, ft.
    thresholds : tuple of float
        Antenna onset angles, deg.
    """
    # one atmosphere object per reading: run_batch samples each distinct object once
    # (9 001 grid nodes), so an object per run would sample the same table once per run
    made = {name: ATMOSPHERES[name]() for name in sorted(set(names))}
    cases = [replace(case, atmosphere=made[name])
             for (_, case), name in zip(items, names, strict=True)]
    step_s, slow_below_ft, slow_step_s = steps
    records = run_batch(cases, step_s=step_s, floor_ft=floor_ft, thresholds_deg=thresholds,
                        slow_below_ft=slow_below_ft, slow_step_s=slow_step_s)
    return {key: run_outputs(rec, thresholds)
            for (key, _), rec in zip(items, records, strict=True)}
