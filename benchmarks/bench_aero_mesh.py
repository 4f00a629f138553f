"""Timing of the aero command on a mesh: a 50 000-face STL, 181 angles in air, on two cores.

Plain script (no asserts on time)::

    python benchmarks/bench_aero_mesh.py [--workers N]

Goal (project issue 30): a closed mesh of about 50 000 triangles read from an STL file,
181 angles of attack (0-180 deg, sideslip 0) in air (M 6.8, gamma 1.4, modified
Newtonian), in at most 30 s on two cores, from reading the body file to the table. The
mesh is the note's model 1 with nozzle and flared-skirt antenna revolved finely (180 x 68,
50 760 faces) and written as an STL, so it has the concave afterbody that needs ray
casting, and the body file treats it as any user's mesh.

The sweep is timed on ``--workers`` local processes (default 2) and in one process (wall
and CPU time); the faster wall time is held against the goal. On a loaded machine the
workers' start-up (imports, the mesh sent to each) can cost more than they save.

For comparison the script times the panel sweep of the note's three model 1
configurations on the mesh of Figs. 5-8 (``PANEL_MESH``, 181 angles, one process) and
reports both as time per face and angle, and their ratio (1: the STL costs per face what
the note's configurations cost).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from trailblazer.aero import panel
from trailblazer.aerotable.bodyfile import load_body_file
from trailblazer.aerotable.table import coefficient_table
from trailblazer.flow.gasdynamics import cp_max
from trailblazer.geometry.mesh import PANEL_MESH, revolve
from trailblazer.note import bodies

ALPHA = np.linspace(0.0, 180.0, 181)
STL_MESH = (180, 68)   # 50 760 faces with the axis-reading antenna
GOAL_S = 30.0

BODY_FILE = """[body]
name = "model1_nozzle_antenna_stl"
mesh = "model1.stl"

[flow]
mach = 6.8
gas = "air"
laws = "modified"

[angles]
alpha_step_deg = 1.0

[reference]
area_ft2 = {area!r}
length_ft = {length!r}
moment_center_ft = [{xm!r}, 0.0, 0.0]
"""


def write_body(directory: Path) -> Path:
    """The STL of model 1 with nozzle and antenna and a body file that reads it."""
    import trimesh

    mesh = revolve(bodies.configuration("model1", "nozzle_antenna"), *STL_MESH)
    trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(directory / "model1.stl")
    body = bodies.body("model1")
    path = directory / "model1_stl.toml"
    path.write_text(BODY_FILE.format(area=body.base_area, length=body.base_diameter,
                                     xm=bodies.moment_center_x("model1")))
    return path


def note_sweep():
    """Seconds and faces of the panel sweep of model 1's three configurations (PANEL_MESH)."""
    body = bodies.body("model1")
    args = (bodies.moment_center_x("model1"), body.base_area, body.base_diameter)
    faces = 0
    start = time.perf_counter()
    for name in bodies.CONFIGURATIONS:
        mesh = bodies.configuration_mesh("model1", name, *PANEL_MESH)
        faces += len(mesh.faces)
        panel.coefficients(mesh, ALPHA, cp_max(6.8, 1.4), *args)
    return time.perf_counter() - start, faces


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = write_body(Path(tmp))
        # warm-up: the Numba kernels compile once per checkout (cache in __pycache__)
        coefficient_table(replace(load_body_file(path), alpha_deg=(0.0, 90.0, 180.0)))
        start = time.perf_counter()
        spec = load_body_file(path)
        table, _ = coefficient_table(spec, workers=args.workers)
        wall = time.perf_counter() - start
        # the same sweep in this process: CPU seconds, which the machine's load moves less
        cpu_start, one_start = time.process_time(), time.perf_counter()
        coefficient_table(load_body_file(path), workers=1)
        cpu, one_wall = time.process_time() - cpu_start, time.perf_counter() - one_start
    n_faces = len(spec.mesh.faces)
    note_s, note_faces = note_sweep()
    per_note = note_s / (note_faces * len(ALPHA)) * 1e6
    best = min(wall, one_wall)
    print(f"STL mesh: {n_faces} faces, {len(table)} angles: {args.workers} workers {wall:.1f} s, "
          f"1 process {one_wall:.1f} s ({cpu:.1f} CPU s); goal <= {GOAL_S:.0f} s on 2 cores: "
          f"{'met' if best <= GOAL_S else 'NOT met'} ({best:.1f} s)")
    print(f"note's model 1 configurations (PANEL_MESH {PANEL_MESH[0]} x {PANEL_MESH[1]}, "
          f"{note_faces} faces in all), 181 angles, 1 process: {note_s:.1f} s")
    for label, seconds in ((f"{args.workers} workers", wall), ("1 process", one_wall)):
        per_stl = seconds / (n_faces * len(ALPHA)) * 1e6
        print(f"time per face and angle, STL on {label}: {per_stl:.3f} us (wall); note's "
              f"{per_note:.3f} us (1 process); ratio STL / note = {per_stl / per_note:.2f}")
    print(f"load average during the run: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores "
          "(times scale with it; compare the ratio)")
    print(f"CA at 0 deg {table['CA'].iloc[0]:.6f}, CN at 90 deg {table['CN'].iloc[90]:.6f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
