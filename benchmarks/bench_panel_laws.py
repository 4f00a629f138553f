"""Timing of the panel method per pressure law: 2 models x 3 configurations x 181 angles, air.

Plain script (no asserts on time; run by ``benchmarks/run_all.py`` like every
``bench_*.py``)::

    python benchmarks/bench_panel_laws.py [n_around n_along] [--jobs N]

For the default law (``laws=None``, the note's law on the mesh labels) and for each preset
of :data:`trailblazer.aero.pressure_laws.PRESETS` (``laws=LawSet.preset(name, ...)``), the
whole sweep of Figs. 5-7 (six configurations at 181 angles on ``PANEL_MESH``, air) is run as
separate :func:`trailblazer.aero.panel.coefficients` calls, the configurations spread over
``--jobs`` processes (default 2), and the wall time printed with its ratio to the default.
Then all the presets at once through :func:`trailblazer.aero.panel.coefficients_by_law`,
which ray-casts once: its time over the default's is what a comparison of laws costs; and the
default before and after each law, whose mean is the ratio's reference (on a shared machine
the load drifts between sweeps).
Each worker builds the tangent-cone table (Taylor-Maccoll, once per M and gamma) before
timing; that one-off cost is printed separately.

A second part, in one process, splits the cost: the ray casting (visible fractions, law-free)
once per configuration, then the pressure-and-integration step of each law alone. These small
steps are less disturbed by other load than whole sweeps are.

Target (ours; project issue 19 asks for the numbers, not a limit): a LawSet costs at most 1.5
times the default sweep (the ray casting dominates and does not depend on the law); all seven
laws together at most twice.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from trailblazer.aero import panel
from trailblazer.aero.panel import coefficients, coefficients_by_law, face_geometry
from trailblazer.aero.pressure_laws import PRESETS, LawSet, panel_kinds
from trailblazer.flow import local_inclination
from trailblazer.geometry.mesh import PANEL_MESH
from trailblazer.note.bodies import body, configuration_mesh, moment_center_x
from trailblazer.note.conditions import medium

CASES = [(m, c) for m in ("model1", "model2") for c in ("body", "nozzle", "nozzle_antenna")]
ALPHA = np.linspace(0.0, 180.0, 181)


def _job(args):
    """One configuration at 181 angles under one law (None: default; "*": all at once)."""
    model, config, n_around, n_along, name = args
    air = medium("air")
    b = body(model)
    geometry = face_geometry(configuration_mesh(model, config, n_around, n_along))
    reference = (moment_center_x(model), b.base_area, b.base_diameter)
    t0 = time.perf_counter()
    if name is None:
        coefficients(geometry, ALPHA, LawSet.note(air.mach, air.gamma).cp_max, *reference)
    elif name == "*":
        coefficients_by_law(geometry, ALPHA, [LawSet.preset(n, air.mach, air.gamma)
                                              for n in PRESETS], *reference)
    else:
        coefficients(geometry, ALPHA, None, *reference,
                     laws=LawSet.preset(name, air.mach, air.gamma))
    return time.perf_counter() - t0


def _warm():
    air = medium("air")
    local_inclination.max_cone_angle(air.mach, air.gamma)


def sweep(name, n_around, n_along, jobs):
    """Wall time of the six configurations (mesh set-up excluded, s) and the slowest one."""
    tasks = [(m, c, n_around, n_along, name) for m, c in CASES]
    t0 = time.perf_counter()
    if jobs > 1:
        with ProcessPoolExecutor(max_workers=jobs, initializer=_warm) as pool:
            times = list(pool.map(_job, tasks))
    else:
        _warm()
        times = [_job(t) for t in tasks]
    wall = time.perf_counter() - t0
    return wall, sum(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="*", type=int, default=list(PANEL_MESH),
                        help="n_around n_along (default: trailblazer.geometry.mesh.PANEL_MESH)")
    parser.add_argument("--jobs", type=int, default=2, help="processes for the sweep")
    args = parser.parse_args()
    n_around, n_along = (args.mesh + list(PANEL_MESH))[:2]
    print(f"mesh n_around={n_around} n_along={n_along}, 6 configurations x {len(ALPHA)} "
          f"angles, air, {args.jobs} process(es); wall s includes building the meshes, "
          "compute s is the sum of the coefficient calls")
    print(f"{'law':>22s} {'wall s':>8s} {'compute s':>10s} {'ratio':>7s}")
    air = medium("air")
    t0 = time.perf_counter()
    _warm()
    print(f"tangent-cone table, once per process: {time.perf_counter() - t0:.1f} s")
    # A default sweep before and after every law: on a shared machine the load drifts, so
    # each law is compared with the mean of its two neighbouring default sweeps.
    previous = sweep(None, n_around, n_along, args.jobs)
    print(f"{'default (laws=None)':>22s} {previous[0]:8.1f} {previous[1]:10.1f} {1.0:7.2f}",
          flush=True)
    for name in [*PRESETS, "*"]:
        wall, compute = sweep(name, n_around, n_along, args.jobs)
        after = sweep(None, n_around, n_along, args.jobs)
        base = 0.5 * (previous[1] + after[1])
        label = "all 7 (by_law)" if name == "*" else name
        print(f"{label:>22s} {wall:8.1f} {compute:10.1f} {compute / base:7.2f}   (defaults "
              f"around it: {previous[1]:.1f}, {after[1]:.1f} s)", flush=True)
        previous = after
    print("target: each law <= 1.5 x default, all seven together <= 2 x default (compute s)")

    print("\none process: ray casting once per configuration, then each law's pressure and "
          "integration step (6 configurations x 181 angles)")
    shadow_s = 0.0
    step = {name: 0.0 for name in [None, *PRESETS]}
    for model, config in CASES:
        b = body(model)
        geometry = face_geometry(configuration_mesh(model, config, n_around, n_along))
        reference = (moment_center_x(model), b.base_area, b.base_diameter)
        t0 = time.perf_counter()
        s, fraction, centroid = panel._shadow(geometry, ALPHA, True, "fraction")
        shadow_s += time.perf_counter() - t0
        kinds = panel_kinds(geometry.law, geometry.component, geometry.normal)
        for name in step:
            t0 = time.perf_counter()
            if name is None:
                peak = np.where(geometry.law == "impact", 2.0,
                                LawSet.note(air.mach, air.gamma).cp_max)
                cp, point = np.where(s > 0.0, peak * s * s, 0.0) * fraction, centroid
            else:
                cp, point = panel._law_loads(geometry, s, fraction, centroid,
                                             LawSet.preset(name, air.mach, air.gamma), kinds)
            panel._result(geometry, ALPHA, False, cp, fraction, point, *reference)
            step[name] += time.perf_counter() - t0
    print(f"ray casting: {shadow_s:.1f} s")
    total0 = shadow_s + step[None]
    for name, seconds in step.items():
        label = "default (laws=None)" if name is None else name
        print(f"{label:>22s} step {seconds:6.2f} s, with the ray casting "
              f"{(shadow_s + seconds) / total0:5.2f} x default")


if __name__ == "__main__":
    main()
