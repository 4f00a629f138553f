"""Closed triangle meshes from STL, OBJ or PLY files, checked before the panel method sees them.

The file is read with trimesh (``trimesh.load(..., force="mesh")``, which merges the
repeated vertices of STL triangles). The panel method needs a closed surface with outward
normals, so the mesh must be

- watertight: every edge shared by exactly two faces (no holes, no fins);
- consistently oriented: each shared edge runs one way in one face and the other way in
  the other (no face with an inverted normal);
- outward: the enclosed volume, sum of a . (b x c) / 6 over the faces, positive;
- free of zero-area faces and non-finite coordinates.

Each failure is reported in one line saying what is wrong and how much (edges, faces).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from trailblazer.geometry.mesh import TriMesh

__all__ = ["load_mesh", "check_closed_mesh"]


def check_closed_mesh(vertices, faces) -> str | None:
    """What is wrong with a triangle mesh as a closed outward surface, or None.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 3)
    faces : numpy.ndarray of int, shape (m, 3)

    Returns
    -------
    str or None
        A one-line description of the first problem found, or None for a good mesh.
    """
    if len(faces) == 0:
        return "holds no triangles"
    if not np.all(np.isfinite(vertices)):
        return "has vertex coordinates that are not finite (NaN or inf)"
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    undirected, counts = np.unique(np.sort(edges, axis=1), axis=0, return_counts=True)
    open_edges, fins = int(np.sum(counts == 1)), int(np.sum(counts > 2))
    if open_edges or fins:
        return (f"is not watertight: {open_edges} edges belong to one face only (holes) and "
                f"{fins} to more than two faces")
    directed, dir_counts = np.unique(edges, axis=0, return_counts=True)
    same_way = int(np.sum(dir_counts > 1))
    if same_way:
        return (f"is not consistently oriented: {same_way} shared edges run the same way in "
                "both of their faces (a face with an inverted normal)")
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    twice_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    scale = float(np.ptp(vertices, axis=0).max()) or 1.0
    degenerate = int(np.sum(twice_area <= 1e-14 * scale * scale))
    if degenerate:
        return f"has {degenerate} faces of zero area"
    volume = float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)
    if volume <= 0.0:
        return (f"has its normals pointing inward (enclosed volume {volume:.6g} <= 0); reverse "
                "the order of every face's vertices")
    return None


def load_mesh(path, law="modified", fail=None) -> TriMesh:
    """Read a closed mesh file as a :class:`~trailblazer.geometry.mesh.TriMesh`.

    Parameters
    ----------
    path : str or pathlib.Path
        ``.stl``, ``.obj`` or ``.ply`` file; coordinates in body axes (x aft from the nose).
    law : {"modified", "impact"}
        Newtonian label of every face (component ``"body"``).
    fail : callable, optional
        Called with a one-line problem to raise the caller's error; default ValueError.

    Raises
    ------
    ValueError
        (or what ``fail`` raises) for a file that cannot be read or a mesh that fails
        :func:`check_closed_mesh`.
    """
    import trimesh

    def _fail(problem):
        if fail is not None:
            fail(problem)
        raise ValueError(problem)

    path = Path(path)
    if not path.is_file():
        _fail(f"{path.name}: file not found")
    try:
        loaded = trimesh.load(str(path), force="mesh", process=True, validate=False)
    except Exception as exc:  # trimesh raises many types for a bad file
        _fail(f"{path.name}: cannot be read as a mesh: {exc}")
    vertices = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=float)
    faces = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))), dtype=np.int64)
    if faces.ndim != 2 or faces.shape[1:] != (3,):
        _fail(f"{path.name}: holds no triangles")
    problem = check_closed_mesh(vertices, faces)
    if problem:
        _fail(f"{path.name} {problem}")
    m = len(faces)
    return TriMesh(vertices, faces, np.full(m, law), np.full(m, "body"))
