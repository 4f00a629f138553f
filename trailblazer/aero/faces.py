"""Per-face geometry of a triangulated body for the Newtonian panel method, and the flow.

:class:`FaceGeometry` holds the centroids, outward normals, areas, pressure laws and
components of a closed triangle mesh; :func:`exposed_faces` marks the faces no other part of
the body can hide; :func:`flow_direction` is the free-stream direction in body axes for an
angle of attack. Axes and signs: :mod:`trailblazer.aero` and :mod:`trailblazer.aero.panel`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trailblazer.validate import check_finite, check_range

__all__ = ["PRESSURE_LAWS", "FaceGeometry", "face_geometry", "exposed_faces", "flow_direction"]

#: Pressure laws a face may carry (``mesh.law``): impact 2 sin^2 or modified Cp,max sin^2.
PRESSURE_LAWS = ("impact", "modified")


@dataclass(frozen=True)
class FaceGeometry:
    """Per-face quantities of a triangle mesh used by the panel method.

    Attributes
    ----------
    centroid : numpy.ndarray, shape (m, 3)
        Face centroids (the points where the pressure acts and shadowing is tested).
    normal : numpy.ndarray, shape (m, 3)
        Outward unit normals (faces counter-clockwise seen from outside).
    area : numpy.ndarray, shape (m,)
        Face areas, length unit squared.
    law : numpy.ndarray of str, shape (m,)
        Pressure law per face, ``"impact"`` or ``"modified"``.
    component : numpy.ndarray of str, shape (m,)
        Component name per face (``"body"``, ``"nozzle"``, ``"antenna"``, ...).
    vertices : numpy.ndarray, shape (n, 3)
        Mesh vertices (for ray casting).
    faces : numpy.ndarray of int, shape (m, 3)
        Vertex indices per face.
    exposed : numpy.ndarray of bool, shape (m,)
        Faces that no other part of the mesh can hide from any flow they face (see
        :func:`exposed_faces`); the ray casting skips them.
    """

    centroid: np.ndarray
    normal: np.ndarray
    area: np.ndarray
    law: np.ndarray
    component: np.ndarray
    vertices: np.ndarray
    faces: np.ndarray
    exposed: np.ndarray


def face_geometry(mesh) -> FaceGeometry:
    """Return the per-face geometry of a triangle mesh.

    Parameters
    ----------
    mesh : object
        Any object with ``vertices`` (n, 3), ``faces`` (m, 3) int counter-clockwise seen
        from outside, ``law`` (m,) str and ``component`` (m,) str, such as
        ``trailblazer.geometry.mesh.TriMesh``.

    Returns
    -------
    FaceGeometry

    Raises
    ------
    ValueError
        If the arrays have the wrong shapes, a face index is out of range, a law is not
        one of :data:`PRESSURE_LAWS`, or a face has zero area.
    """
    vertices = np.asarray(check_finite("mesh.vertices", mesh.vertices), dtype=float)
    faces = np.asarray(mesh.faces)
    if vertices.ndim != 2 or vertices.shape[1] != 3:
        raise ValueError(f"mesh.vertices must have shape (n, 3), got {vertices.shape}")
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise ValueError(f"mesh.faces must have shape (m, 3) with m >= 1, got {faces.shape}")
    if not np.issubdtype(faces.dtype, np.integer):
        raise ValueError(f"mesh.faces must be integers, got dtype {faces.dtype}")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise ValueError(
            f"mesh.faces must index vertices in [0, {len(vertices) - 1}], "
            f"got [{faces.min()}, {faces.max()}]")
    law = np.asarray(mesh.law).astype(str)
    component = np.asarray(mesh.component).astype(str)
    for name, arr in (("mesh.law", law), ("mesh.component", component)):
        if arr.shape != (len(faces),):
            raise ValueError(f"{name} must have shape ({len(faces)},), got {arr.shape}")
    bad = ~np.isin(law, PRESSURE_LAWS)
    if np.any(bad):
        raise ValueError(f"mesh.law must be one of {PRESSURE_LAWS}, got {law[bad][0]!r}")
    p0, p1, p2 = (vertices[faces[:, k]] for k in range(3))
    cross = np.cross(p1 - p0, p2 - p0)
    twice_area = np.linalg.norm(cross, axis=1)
    scale = float(np.ptp(vertices, axis=0).max()) or 1.0
    if np.any(twice_area <= 1e-14 * scale * scale):
        index = int(np.argmin(twice_area))
        raise ValueError(f"mesh face {index} has zero area; remove degenerate faces")
    centroid = (p0 + p1 + p2) / 3.0
    normal = cross / twice_area[:, None]
    return FaceGeometry(
        centroid=centroid,
        normal=normal,
        area=0.5 * twice_area,
        law=law,
        component=component,
        vertices=vertices,
        faces=faces.astype(np.int64),
        exposed=exposed_faces(centroid, normal, vertices),
    )

def exposed_faces(centroid, normal, vertices):
    """Faces lying on a supporting plane of the whole mesh, with their normal outward.

    A face is exposed when its plane is a supporting plane of the mesh (the whole mesh lies
    behind it): a ray leaving its centroid on the side its normal points to (the upstream
    ray of a face that meets the flow) can then never meet the mesh. Every face of a convex
    body is exposed; faces in concave regions (the base around a nozzle, the nozzle, the
    antenna) are not, and only they need ray casting.

    The supporting planes are the facets of the convex hull of the vertices (Qhull,
    Barber, Dobkin and Huhdanpaa, ACM TOMS 22, 1996, through :class:`scipy.spatial.ConvexHull`).
    A face is exposed if a hull facet has its outward normal (to 1e-8) and its centroid lies
    on that facet's plane (to 1e-8 of the mesh size); the pairs of close normals come from
    two k-d trees (``scipy.spatial.cKDTree.sparse_distance_matrix``). A face that
    matches no facet is treated as not exposed, which costs time but never changes a result.

    Parameters
    ----------
    centroid, normal : numpy.ndarray, shape (m, 3)
        Face centroids and outward unit normals.
    vertices : numpy.ndarray, shape (n, 3)
        Mesh vertices.

    Returns
    -------
    numpy.ndarray of bool, shape (m,)
    """
    from scipy.spatial import ConvexHull, QhullError, cKDTree

    scale = float(np.ptp(vertices, axis=0).max()) or 1.0
    try:
        hull = ConvexHull(vertices)
    except (QhullError, ValueError):
        # Flat or degenerate meshes (a single disk): no volume, so no hull facets.
        return np.zeros(len(normal), dtype=bool)
    # Coplanar hull facets (the triangles of a flat base) repeat one plane equation: each
    # distinct plane is tested once.
    planes = np.unique(hull.equations, axis=0)
    facet_normal = planes[:, :3]
    facet_offset = planes[:, 3]
    # All (face, plane) pairs whose normals are within 1e-8 (a face may match several
    # planes of nearly the same normal, so take every match, not only the nearest).
    pairs = cKDTree(normal).sparse_distance_matrix(cKDTree(facet_normal), 1e-8,
                                                   output_type="ndarray")
    face, facet = pairs["i"].astype(np.int64), pairs["j"].astype(np.int64)
    dist = np.einsum("ij,ij->i", facet_normal[facet], centroid[face]) + facet_offset[facet]
    on_plane = face[np.abs(dist) <= 1e-8 * scale]
    return np.bincount(on_plane, minlength=len(normal)) > 0

def alpha_array(alpha_deg):
    """Angles of attack checked in [0, 180] deg, as a 1-D float array, and whether a scalar
    was given (so a function can return scalars for a scalar)."""
    alpha = check_range("alpha_deg", alpha_deg, 0.0, 180.0, unit="deg")
    return np.atleast_1d(np.asarray(alpha, dtype=float)), np.ndim(alpha_deg) == 0

def flow_direction(alpha_deg):
    """Free-stream velocity direction in body axes, V_hat = (cos alpha, 0, sin alpha).

    Parameters
    ----------
    alpha_deg : float or array_like
        Angle of attack, deg, in [0, 180].

    Returns
    -------
    numpy.ndarray, shape (3,) or (k, 3)
        Unit vectors; alpha = 0 points from the nose towards the base (+x).
    """
    alpha, scalar = alpha_array(alpha_deg)
    a = np.radians(alpha)
    v = np.stack([np.cos(a), np.zeros_like(a), np.sin(a)], axis=1)
    return v[0] if scalar else v

def sin_delta(geometry, v_hat):
    """``sin(delta) = -n . V_hat`` of every face (k, m) for flow directions ``v_hat`` (k, 3):
    positive on faces the flow meets (Newtonian inclination, note p. 5)."""
    return -(v_hat @ geometry.normal.T)

def as_face_geometry(mesh):
    """``mesh`` itself if it is a :class:`FaceGeometry`, else :func:`face_geometry` of it."""
    return mesh if isinstance(mesh, FaceGeometry) else face_geometry(mesh)
