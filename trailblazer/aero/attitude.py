"""Panel method at any attitude: angle of attack and sideslip, six force and moment coefficients.

The pitch-plane panel method (:mod:`trailblazer.aero.panel`) takes the free stream in the x-z
plane; a closed mesh that is not a body of revolution also needs sideslip. Here the flow
direction in body axes (x aft from the nose, z up, y = z x x; :mod:`trailblazer.aero`) is

    V_hat = (cos(alpha) cos(beta), -sin(beta), sin(alpha) cos(beta)),

which is the 6-DOF engine's convention (:mod:`trailblazer.motion.aero`: x forward, z down,
the body's air-relative velocity (cos alpha cos beta, sin beta, sin alpha cos beta)) turned
by 180 deg about y; at beta = 0 it is :func:`trailblazer.aero.faces.flow_direction`. The faces'
pressures are those of the panel method (the visible fraction of each face by
:mod:`trailblazer.aero.shadow`, the laws of a :class:`~trailblazer.aero.pressure_laws.LawSet`).

Coefficients, with the force F = -sum(Cp A n) q and the moment M = sum((c - c_m) x F) about
the moment centre c_m (c the load point of each face):

- CA = F_x / (q S) (positive aft), CY = F_y / (q S), CN = F_z / (q S) (positive up);
- Cm = M_y / (q S l) (positive nose up, as in :mod:`trailblazer.aero.panel`);
- Cl = -M_x / (q S l) and Cn = -M_z / (q S l): rolling and yawing moments in the
  flight-mechanics axes (x forward, z down), so that Cl, Cm, Cn have their usual signs.
"""

from __future__ import annotations

import numpy as np

from trailblazer.aero.faces import as_face_geometry, sin_delta
from trailblazer.aero.panel import law_loads
from trailblazer.aero.pressure_laws import LawSet, panel_kinds
from trailblazer.aero.shadow import loaded_fractions
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = ["flow_direction", "coefficients"]

# Faces times angles per chunk of the sweep (memory, not accuracy: each angle is independent).
_CHUNK_FACES = 2**20


def flow_direction(alpha_deg, beta_deg):
    """Free-stream direction in body axes for angles of attack and sideslip, shape (k, 3).

    Parameters
    ----------
    alpha_deg : array_like
        Angle of attack, deg, in [0, 180].
    beta_deg : array_like
        Sideslip, deg, in [-90, 90]; broadcast with ``alpha_deg``.
    """
    alpha = np.radians(check_range("alpha_deg", alpha_deg, 0.0, 180.0, unit="deg"))
    beta = np.radians(check_range("beta_deg", beta_deg, -90.0, 90.0, unit="deg"))
    alpha, beta = np.broadcast_arrays(np.atleast_1d(alpha), np.atleast_1d(beta))
    return np.stack([np.cos(alpha) * np.cos(beta), -np.sin(beta),
                     np.sin(alpha) * np.cos(beta)], axis=1)


def coefficients(mesh, alpha_deg, beta_deg, laws, moment_center, ref_area, ref_length, *,
                 shadowing=True):
    """Six panel coefficients of a closed mesh at each (alpha, beta).

    Parameters
    ----------
    mesh : object or trailblazer.aero.faces.FaceGeometry
        Closed triangle mesh with outward normals and per-face ``law`` and ``component``
        (:func:`trailblazer.aero.faces.face_geometry`).
    alpha_deg, beta_deg : array_like
        Angles of attack (deg, [0, 180]) and sideslip (deg, [-90, 90]), broadcast together.
    laws : trailblazer.aero.pressure_laws.LawSet
        Pressure law per surface kind and the free stream (Cp,max).
    moment_center : sequence of 3 float
        Moment centre in body axes, mesh length unit.
    ref_area, ref_length : float
        Reference area (length unit squared) and length (> 0).
    shadowing : bool
        Hide the parts of faces the body screens from the free stream (default True).

    Returns
    -------
    dict
        ``alpha_deg``, ``beta_deg``, ``CA``, ``CY``, ``CN``, ``Cl``, ``Cm``, ``Cn`` (arrays
        over the angles, signs in the module docstring) and ``wetted_fraction`` (loaded
        area over the mesh's area).
    """
    if not isinstance(laws, LawSet):
        raise ValueError(f"laws must be a pressure_laws.LawSet, got {type(laws).__name__}")
    geometry = as_face_geometry(mesh)
    centre = np.asarray(check_finite("moment_center", moment_center), dtype=float)
    if centre.shape != (3,):
        raise ValueError(f"moment_center must hold 3 numbers, got shape {centre.shape}")
    ref_area = check_greater("ref_area", ref_area, 0.0)
    ref_length = check_greater("ref_length", ref_length, 0.0)
    v_hat = flow_direction(alpha_deg, beta_deg)
    alpha, beta = np.broadcast_arrays(np.atleast_1d(np.asarray(alpha_deg, dtype=float)),
                                      np.atleast_1d(np.asarray(beta_deg, dtype=float)))
    kinds = panel_kinds(geometry.law, geometry.component, geometry.normal)
    # Force per unit Cp of each face, -A n / S: (m, 3); the load acts at the visible part's
    # centroid, so the moment arm depends on the angle. Angles go in chunks to bound memory.
    force = -(geometry.normal * (geometry.area / ref_area)[:, None])
    total = np.zeros((len(v_hat), 3))
    moment = np.zeros((len(v_hat), 3))
    wetted = np.zeros(len(v_hat))
    chunk = max(1, _CHUNK_FACES // len(geometry.area))
    for lo in range(0, len(v_hat), chunk):
        part = slice(lo, lo + chunk)
        s = sin_delta(geometry, v_hat[part])
        fraction, centroid = loaded_fractions(geometry, v_hat[part], s > 0.0, shadowing)
        cp, centroid = law_loads(geometry, s, fraction, centroid, laws, kinds)
        total[part] = cp @ force
        arm = centroid - centre
        moment[part] = np.einsum("km,kmj->kj", cp, np.cross(arm, force[None, :, :]))
        wetted[part] = (fraction * geometry.area).sum(axis=1) / geometry.area.sum()
    moment /= ref_length
    return {"alpha_deg": alpha.astype(float), "beta_deg": beta.astype(float),
            "CA": total[:, 0], "CY": total[:, 1], "CN": total[:, 2],
            "Cl": -moment[:, 0], "Cm": moment[:, 1], "Cn": -moment[:, 2],
            "wetted_fraction": wetted}
