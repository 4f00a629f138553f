"""Timing of the panel method: 2 models x 3 configurations x 181 angles, air and helium.

Plain script (no asserts on time)::

    python benchmarks/bench_panel.py [n_around n_along] [--jobs N] [--no-embree]

Goal (project issue 15): the converged sweep, all six configurations at 181 angles on the
mesh of Figs. 5-8 (``trailblazer.geometry.mesh.PANEL_MESH``, within 0.5 % / 0.005 of the exact
shadow, tests/test_panel.py), in at most 60 s on two cores, in air; helium is timed too.
The configurations are spread over ``--jobs`` processes (default 2); the wall time is the
figure of merit.

It then measures the project's ray caster (``trailblazer.geometry.raycast.ParallelRays``, NumPy,
double precision) side by side with trimesh's Embree binding (``trimesh.ray.ray_pyembree``
over ``embreex``, Intel Embree, single precision) on the same meshes and the same rays (the
vertex rays of every facing, non-exposed face at every angle), reports the time ratio and
how many rays the two decide differently, and reruns the whole sweep with Embree to show
what the differences do to the coefficients. The project keeps the caster that is exact;
the output says which one that is and by what factor the other is faster or slower.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from trailblazer.aero.panel import coefficients, face_geometry, flow_direction, onset_alpha_deg
from trailblazer.flow.gasdynamics import cp_max
from trailblazer.geometry.mesh import PANEL_MESH
from trailblazer.geometry.raycast import ParallelRays
from trailblazer.note.bodies import body, configuration_mesh, moment_center_x

CASES = [(m, c) for m in ("model1", "model2") for c in ("body", "nozzle", "nozzle_antenna")]
ALPHA = np.linspace(0.0, 180.0, 181)
GASES = {"air": (6.8, 1.4), "helium": (21.2, 5.0 / 3.0)}  # p. 4


class EmbreeRays:
    """Same interface as ParallelRays, backed by trimesh + embreex (one scene per mesh)."""

    _scenes: dict = {}

    def __init__(self, direction, vertices, faces):
        import trimesh
        from trimesh.ray.ray_pyembree import RayMeshIntersector

        key = (id(vertices), id(faces))
        if key not in self._scenes:
            mesh = trimesh.Trimesh(vertices, faces, process=False)
            self._scenes[key] = (RayMeshIntersector(mesh), float(np.ptp(vertices, axis=0).max()))
        self.intersector, scale = self._scenes[key]
        self.direction = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
        # Embree has no minimum ray distance here: step the origin off its own surface by
        # 1e-6 of the mesh size (trimesh's own offset for repeated hits).
        self.offset = 1e-6 * scale

    def occluded(self, points, *, self_faces=None):
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if len(pts) == 0:
            return np.zeros(0, dtype=bool)
        d = np.broadcast_to(self.direction, pts.shape)
        return self.intersector.intersects_any(pts + self.offset * d, d)


def sweep_one(model, config, n_around, n_along, gas, rays=None):
    """One configuration at 181 angles: (wall s, faces, result, CPU s of this process)."""
    t0 = time.perf_counter()
    c0 = time.process_time()
    b = body(model)
    geometry = face_geometry(configuration_mesh(model, config, n_around, n_along))
    result = coefficients(geometry, ALPHA, float(cp_max(*GASES[gas])), moment_center_x(model),
                          b.base_area, b.base_diameter, rays=rays)
    return (time.perf_counter() - t0, len(geometry.area),
            {k: result[k] for k in ("CN", "CA", "Cm")}, time.process_time() - c0)


def _sweep_job(args):
    return sweep_one(*args)


def converged_sweep(n_around, n_along, gas, jobs):
    """Wall time of the six configurations and per-configuration times and results."""
    t0 = time.perf_counter()
    tasks = [(m, c, n_around, n_along, gas) for m, c in CASES]
    if jobs > 1:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            out = list(pool.map(_sweep_job, tasks))
    else:
        out = [_sweep_job(t) for t in tasks]
    return time.perf_counter() - t0, out


def caster_comparison(n_around, n_along):
    """Same rays through both casters: times, ray count and disagreements per configuration."""
    rows = []
    for model, config in CASES:
        g = face_geometry(configuration_mesh(model, config, n_around, n_along))
        t_build = time.perf_counter()
        EmbreeRays(np.array([1.0, 0.0, 0.0]), g.vertices, g.faces)  # scene, once per mesh
        t_build = time.perf_counter() - t_build
        t_np = t_em = 0.0
        n_rays = n_diff = 0
        for v in flow_direction(ALPHA):
            idx = np.nonzero((-(g.normal @ v) > 0.0) & ~g.exposed)[0]
            if len(idx) == 0:
                continue
            pts = g.vertices[np.unique(g.faces[idx])]
            t0 = time.perf_counter()
            a = ParallelRays(-v, g.vertices, g.faces).occluded(pts)
            t1 = time.perf_counter()
            e = EmbreeRays(-v, g.vertices, g.faces).occluded(pts)
            t2 = time.perf_counter()
            t_np += t1 - t0
            t_em += t2 - t1
            n_rays += len(pts)
            n_diff += int(np.sum(a != e))
        rows.append((model, config, n_rays, t_np, t_em + t_build, n_diff))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="*", type=int, default=list(PANEL_MESH),
                        help="n_around n_along (default: trailblazer.geometry.mesh.PANEL_MESH)")
    parser.add_argument("--jobs", type=int, default=2, help="processes for the sweep")
    parser.add_argument("--no-embree", action="store_true", help="skip the Embree comparison")
    args = parser.parse_args()
    n_around, n_along = (args.mesh + list(PANEL_MESH))[:2]
    print(f"mesh n_around={n_around} n_along={n_along}, {len(ALPHA)} angles, "
          f"{args.jobs} process(es)")
    sweeps = {}
    for gas in GASES:
        wall, out = converged_sweep(n_around, n_along, gas, args.jobs)
        sweeps[gas] = out
        print(f"\n{gas}: {'model':8s} {'configuration':16s} {'faces':>7s} {'wall s':>7s} "
              f"{'CPU s':>7s}")
        for (model, config), (seconds, n_faces, _, cpu) in zip(CASES, out, strict=True):
            print(f"{'':{len(gas) + 2}s}{model:8s} {config:16s} {n_faces:7d} {seconds:7.2f} "
                  f"{cpu:7.2f}")
        cpu = sum(o[3] for o in out)
        print(f"converged sweep, {gas}, 6 configurations x {len(ALPHA)} angles: {wall:.1f} s "
              f"wall on {args.jobs} process(es), {cpu:.1f} CPU s ({cpu / args.jobs:.1f} s if "
              f"the {args.jobs} cores were free)")

    t0 = time.perf_counter()
    geometry = face_geometry(configuration_mesh("model1", "nozzle_antenna", n_around, n_along))
    onset = onset_alpha_deg(geometry, "antenna")
    print(f"\nantenna onset (model 1): {onset:.3f} deg in {time.perf_counter() - t0:.2f} s")

    if args.no_embree:
        return
    try:
        import embreex  # noqa: F401
        import trimesh  # noqa: F401
    except ImportError as exc:
        print(f"\nEmbree comparison skipped: {exc}")
        return
    print("\nray casters on the same meshes and rays (vertex rays of facing, non-exposed "
          "faces, 181 angles):")
    print(f"{'model':8s} {'configuration':16s} {'rays':>8s} {'NumPy s':>8s} {'Embree s':>9s} "
          f"{'differ':>7s}")
    rows = caster_comparison(n_around, n_along)
    for model, config, n_rays, t_np, t_em, n_diff in rows:
        print(f"{model:8s} {config:16s} {n_rays:8d} {t_np:8.2f} {t_em:9.2f} {n_diff:7d}")
    t_np = sum(r[3] for r in rows)
    t_em = sum(r[4] for r in rows)
    n_rays = sum(r[2] for r in rows)
    n_diff = sum(r[5] for r in rows)
    print(f"caster ratio (NumPy time / Embree time, same rays): {t_np / t_em:.1f}; "
          f"rays decided differently: {n_diff} of {n_rays}")
    t0 = time.perf_counter()
    worst = {"CN": 0.0, "CA": 0.0, "Cm": 0.0}
    for (model, config), (_, _, ref, _) in zip(CASES, sweeps["air"], strict=True):
        _, _, emb, _ = sweep_one(model, config, n_around, n_along, "air", rays=EmbreeRays)
        for k in worst:
            worst[k] = max(worst[k], float(np.max(np.abs(emb[k] - ref[k]))))
    print(f"air sweep with Embree (1 process): {time.perf_counter() - t0:.1f} s; largest "
          "coefficient change against the NumPy caster: "
          + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    exact = "NumPy (double precision, decides every ray as the brute-force test does)"
    print(f"kept: {exact}" if n_diff else "kept: either (no ray decided differently)")


if __name__ == "__main__":
    main()
