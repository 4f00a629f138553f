"""Newtonian panel method with ray-cast shadowing, for any triangulated configuration.

Each flat triangle carries the Newtonian pressure of its own law (p. 5 of the note, after
its ref. 5):

- ``"impact"``: Cp = 2 sin^2(delta) (cone frustums),
- ``"modified"``: Cp = Cp,max sin^2(delta) (spherical segments and flat bases, Lees 1955),

where sin(delta) = -n . V_hat for the outward unit normal n, and Cp = 0 on faces turned
away from the flow (sin(delta) <= 0) and on the parts of faces hidden from the free stream
by another part of the body (the ray from a point upstream, along -V_hat, meets another
face; see :mod:`trailblazer.geometry.raycast`). This is what makes afterbodies in the wake of the
base (nozzle, antenna flare) carry no load until the body is pitched far enough for the
free stream to reach them.

Two shadow rules (:data:`~trailblazer.aero.shadow.SHADOW_RULES`): ``"fraction"`` (default) loads
the visible part of
each face, found from its vertex rays, bisection of the shadow edge along its edges and a
straight cut (:func:`~trailblazer.aero.shadow.visible_fraction`; second order in the facet size,
checked against
the exact shadowed integral of :mod:`trailblazer.aero.exact_shadow`); ``"centroid"`` loads a face
wholly or not at all by the ray from its centroid (:func:`~trailblazer.aero.shadow.wetted_mask`;
first order where a
shadow edge crosses the surface, kept for comparison).

Selectable pressure laws (``laws=``)
------------------------------------
:func:`coefficients`, :func:`pressure_coefficients` and :func:`coefficients_by_law` take an
optional :class:`trailblazer.aero.pressure_laws.LawSet`. Without it (``laws=None``, the
default) the code path and every number are those described above. With it, each face's
surface kind comes from :func:`trailblazer.aero.pressure_laws.panel_kinds` (mesh law,
component, normal) and its Cp from :func:`trailblazer.aero.pressure_laws.surface_cp_fraction`
(``"fraction"`` rule: the windward law on the visible part of a face that faces the flow, the
wake law on its hidden part, the leeward law on faces turned away) or
:func:`~trailblazer.aero.pressure_laws.surface_cp` (``"centroid"`` rule: a face is wholly
windward, wake or leeward). The free stream (M, gamma, hence Cp,max) is the LawSet's; the
positional ``cp_max`` may then be ``None``, and a number given there must agree with
``laws.cp_max`` to a relative 1e-9, else ValueError (two different stagnation values in one
call would be a silent mistake). Under the fraction rule the lit part's load acts at the
centroid of the visible part and the wake load at the centroid of the hidden part, so a
nonzero wake law moves the load point of a partly hidden face accordingly; with a zero wake
law (the note's) the load point is the visible centroid, as without ``laws``.
A LawSet of Newtonian laws only (an impact or modified windward law, zero leeward and wake
laws on every kind; :meth:`~trailblazer.aero.pressure_laws.LawSet.note` is one) takes the
path of ``laws=None``, with ``K`` per kind from the LawSet, so ``LawSet.note`` with Cp,max of
the same M, gamma gives the default results (tests/test_panel.py); every preset agrees with
the exact body-alone theory of
:mod:`trailblazer.aero.body_laws` within 0.5 % on the figure mesh (tests/test_pressure_laws.py).

Axes and signs (shared with :mod:`trailblazer.aero.newtonian`)
--------------------------------------------------------------
Body axes: x along the axis from the nose tip towards the base (aft), z in the pitch
plane, y = z cross x. The free-stream velocity direction in body axes is

    V_hat = (cos(alpha), 0, sin(alpha)),

so alpha = 0 is flow from the nose towards the base, alpha = 180 deg flow onto the base,
and at a small positive alpha the flow meets the lower (z < 0) side. With the aerodynamic
force F = -sum(Cp A n) q:

- CA = F_x / (q S): positive (drag) at alpha = 0,
- CN = F_z / (q S): positive at small positive alpha,
- Cm = M_y / (q S l), M_y = sum((z - z_c) F_x - (x - x_c) F_z) about the moment centre
  (x_c, 0, 0): positive nose up (a normal force ahead of the centre gives Cm > 0).

Lengths: any unit, the same for the mesh vertices, ``moment_center_x``, ``ref_length``
(and ``ref_area`` in that unit squared).
"""

from __future__ import annotations

import numba
import numpy as np

from trailblazer.aero.convergence import max_relative_error, richardson_extrapolate
from trailblazer.aero.faces import (
    PRESSURE_LAWS,
    FaceGeometry,
    alpha_array,
    as_face_geometry,
    exposed_faces,
    face_geometry,
    flow_direction,
    sin_delta,
)
from trailblazer.aero.pressure_laws import (
    KINDS,
    LawSet,
    panel_kinds,
    surface_cp,
    surface_cp_fraction,
)
from trailblazer.aero.shadow import (
    SHADOW_RULES,
    RayCache,
    check_shadow_rule,
    loaded_fractions,
    visible_fraction,
    wetted_faces,
    wetted_mask,
)
from trailblazer.bisection import bisect_switch
from trailblazer.geometry.raycast import ParallelRays
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = [
    "shielded_fraction",
    "PRESSURE_LAWS",
    "FaceGeometry",
    "face_geometry",
    "law_loads",
    "exposed_faces",
    "flow_direction",
    "SHADOW_RULES",
    "RayCache",
    "wetted_mask",
    "visible_fraction",
    "pressure_coefficients",
    "coefficients",
    "coefficients_by_law",
    "onset_alpha_deg",
    "max_relative_error",
    "richardson_extrapolate",
]



def _check_laws(laws, cp_max):
    """``(cp_max, laws)`` checked: without laws cp_max is required; with laws it may be None."""
    if laws is None:
        if cp_max is None:
            raise ValueError("cp_max is required when laws is None; got None")
        return check_range("cp_max", cp_max, 1e-12, 2.0), None
    if not isinstance(laws, LawSet):
        raise ValueError(f"laws must be a pressure_laws.LawSet or None, got "
                         f"{type(laws).__name__}")
    if cp_max is not None:
        cp_max = check_range("cp_max", cp_max, 1e-12, 2.0)
        if abs(cp_max - laws.cp_max) > 1e-9 * laws.cp_max:
            raise ValueError(f"cp_max {cp_max!r} disagrees with the LawSet's Cp,max "
                             f"{laws.cp_max!r} (M {laws.mach:g}, gamma {laws.gamma:g}); pass "
                             "cp_max=None to use the LawSet's, or a LawSet of that medium")
    return laws.cp_max, laws


def _shadow(geometry, alpha, shadowing, shadow, rays=None):
    """sin(delta) (k, m), loaded fraction (k, m) and visible-part centroids (k, m, 3) or None."""
    v_hat = flow_direction(alpha)
    s = sin_delta(geometry, v_hat)
    fraction, centroid = _shadow_of(geometry, v_hat, s, shadowing, shadow, rays)
    return s, fraction, centroid


def _shadow_of(geometry, v_hat, s, shadowing, shadow, rays):
    """Loaded fraction (k, m) and visible-part centroids (k, m, 3) or None, given sin(delta)
    ``s`` (k, m) of the flow directions ``v_hat`` (k, 3):
    :func:`~trailblazer.aero.shadow.visible_fraction` or
    :func:`~trailblazer.aero.shadow.wetted_mask` without computing the facing faces again."""
    if shadow == "fraction":
        return loaded_fractions(geometry, v_hat, s > 0.0, shadowing, rays)
    return wetted_faces(geometry, v_hat, s > 0.0, shadowing, rays).astype(float), None


def law_loads(geometry, s, fraction, centroid, laws, kinds=None):
    """Face Cp under a general ``laws`` set and where each face's load acts.

    Fraction rule (``centroid`` given): the lit part ``f W`` acts at the visible centroid
    c_v, the wake part ``(1 - f) H`` at the hidden centroid, ``(c - f c_v) / (1 - f)``; their
    resultant acts at ``(f W c_v + H (c - f c_v)) / (f W + H)``, which is c_v where H = 0.
    Used by :func:`~trailblazer.aero.panel.coefficients` and by
    :mod:`trailblazer.aero.attitude` at sideslip.

    Parameters
    ----------
    geometry : trailblazer.aero.faces.FaceGeometry
        The mesh's faces (:func:`~trailblazer.aero.faces.face_geometry`).
    s : numpy.ndarray
        (k, m) sine of the local inclination of each face to the flow, for k flow
        directions.
    fraction : numpy.ndarray
        (k, m) lit fraction of each face, in [0, 1].
    centroid : numpy.ndarray or None
        (k, m, 3) visible centroids of the fraction rule, or None for the centroid rule (a
        face is wholly lit when its fraction exceeds one half).
    laws : trailblazer.aero.pressure_laws.LawSet
    kinds : numpy.ndarray, optional
        Surface kind of each face (:func:`~trailblazer.aero.pressure_laws.panel_kinds`);
        computed from ``geometry`` when omitted.

    Returns
    -------
    cp : numpy.ndarray
        (k, m) pressure coefficient of each face.
    load_point : numpy.ndarray or None
        (k, m, 3) point where each face's load acts (same length unit as the mesh), or None
        with the centroid rule.
    """
    if kinds is None:
        kinds = panel_kinds(geometry.law, geometry.component, geometry.normal)
    if centroid is None:
        return surface_cp(s, kinds, fraction > 0.5, laws), None
    cp = surface_cp_fraction(s, kinds, fraction, laws)
    if all(laws.law(kind).wake == "zero" for kind in KINDS):
        return cp, centroid
    wake = np.where(s > 0.0, surface_cp(s, kinds, np.zeros(s.shape, dtype=bool), laws), 0.0)
    # only the (few) facing faces with a wake load move their load point
    k, m = np.nonzero((wake != 0.0) & (cp != 0.0))
    if len(k) == 0:
        return cp, centroid
    f, h, c_v = fraction[k, m], wake[k, m], centroid[k, m]
    lit = cp[k, m] - (1.0 - f) * h
    load_point = centroid.copy()
    load_point[k, m] = (lit[:, None] * c_v + h[:, None] * (geometry.centroid[m]
                                                           - f[:, None] * c_v)) / cp[k, m, None]
    return cp, load_point


def _newtonian_peaks(geometry, cp_max, laws, kinds=None):
    """``K`` of ``Cp = K sin^2(delta)`` per face (m,), or None when ``laws`` is not Newtonian.

    Without ``laws`` the mesh labels give K: 2 on ``"impact"`` faces, ``cp_max`` on
    ``"modified"`` ones (the note's law, p. 5). A LawSet whose every kind on the mesh has an
    impact or modified windward law, zero leeward and zero wake law (the note's,
    :meth:`~trailblazer.aero.pressure_laws.LawSet.note`, is one) gives K per face from its
    :meth:`~trailblazer.aero.pressure_laws.LawSet.coefficient`: the same numbers, so both
    go through one Newtonian path. Other LawSets return None (their general path).
    """
    if laws is None:
        return np.where(geometry.law == "impact", 2.0, cp_max)
    if kinds is None:
        kinds = panel_kinds(geometry.law, geometry.component, geometry.normal)
    present = sorted(set(kinds.tolist()))
    if not all(laws.is_newtonian(kind) and laws.law(kind).wake == "zero" for kind in present):
        return None
    peak = np.empty(len(kinds))
    for kind in present:
        peak[kinds == kind] = laws.coefficient(kind)
    return peak


def _face_loads(geometry, s, fraction, centroid, cp_max, laws, kinds=None):
    """Face Cp (k, m) and load centroids (k, m, 3) or None: the Newtonian path where the
    laws allow it (:func:`_newtonian_peaks`), else the LawSet's general path."""
    peak = _newtonian_peaks(geometry, cp_max, laws, kinds)
    if peak is not None:
        return _newtonian_cp(s, peak, fraction), centroid
    return law_loads(geometry, s, fraction, centroid, laws, kinds)


def _loads(geometry, alpha, cp_max, shadowing, shadow, rays=None, laws=None):
    """Face-averaged Cp (k, m), loaded fraction (k, m) and load centroids (k, m, 3) or None."""
    s, fraction, centroid = _shadow(geometry, alpha, shadowing, shadow, rays)
    cp, centroid = _face_loads(geometry, s, fraction, centroid, cp_max, laws)
    return cp, fraction, centroid


@numba.njit(cache=True, nogil=True)
def _newtonian_cp(s, peak, fraction):
    """Cp (k, m): ``np.where(s > 0, peak * s * s, 0) * fraction`` in one pass (the same
    operations in the same order)."""
    cp = np.empty(s.shape)
    for i in range(s.shape[0]):
        for j in range(s.shape[1]):
            v = s[i, j]
            cp[i, j] = (peak[j] * v * v if v > 0.0 else 0.0) * fraction[i, j]
    return cp


def pressure_coefficients(mesh, alpha_deg, cp_max, *, shadowing=True, shadow="fraction",
                          laws=None):
    """Newtonian pressure coefficient of every face, averaged over the face's area.

    Parameters
    ----------
    mesh : object or FaceGeometry
        Triangle mesh (see :func:`~trailblazer.aero.faces.face_geometry`).
    alpha_deg : float or array_like
        Angle(s) of attack, deg, in [0, 180].
    cp_max : float or None
        Stagnation pressure coefficient for the ``"modified"`` faces, in (0, 2]
        (:func:`trailblazer.flow.gasdynamics.cp_max`). May be None when ``laws`` is given; a
        number must then agree with ``laws.cp_max`` (module docstring).
    shadowing : bool
        Apply ray-cast shadowing.
    shadow : {"fraction", "centroid"}
        Shadow rule (see :data:`~trailblazer.aero.shadow.SHADOW_RULES`).
    laws : trailblazer.aero.pressure_laws.LawSet, optional
        Pressure law per surface kind; None (default) is the note's law on the mesh labels.

    Returns
    -------
    numpy.ndarray, shape (m,) or (k, m)
        Without ``laws``: Cp = 2 sin^2(delta) on ``"impact"`` faces, Cp,max sin^2(delta) on
        ``"modified"`` faces (note p. 5), times the loaded fraction of the face; 0 on faces
        turned away from the flow or hidden. With ``laws``: the area mean of the windward
        law on the visible part and the wake law on the hidden part of a facing face, the
        leeward law on a face turned away.

    Raises
    ------
    ValueError
        For bad input, or a ``cp_max`` that disagrees with ``laws.cp_max``.
    """
    geometry = as_face_geometry(mesh)
    cp_max, laws = _check_laws(laws, cp_max)
    alpha, scalar = alpha_array(alpha_deg)
    cp, _, _ = _loads(geometry, alpha, cp_max, shadowing, check_shadow_rule(shadow), laws=laws)
    return cp[0] if scalar else cp

def _integrate(geometry, cp, centroid, moment_center_x, ref_area, ref_length, mask=None):
    """CN, CA, Cm from face pressures (rows: angles) acting at ``centroid``; optional mask."""
    weight = geometry.area / ref_area
    if mask is not None:
        weight = np.where(mask, weight, 0.0)
    # Force coefficient per face: -Cp A n / S.
    fx = -(geometry.normal[:, 0] * weight)
    fz = -(geometry.normal[:, 2] * weight)
    if centroid is None:
        arm_x = geometry.centroid[:, 0] - moment_center_x
        arm_z = geometry.centroid[:, 2]
        my = (arm_z * fx - arm_x * fz) / ref_length
        cm = cp @ my
    else:
        cm = np.einsum("km,km->k", cp, _moment_arms(centroid, fx, fz, float(moment_center_x),
                                                      float(ref_length)))
    return {"CN": cp @ fz, "CA": cp @ fx, "Cm": cm}


@numba.njit(cache=True, nogil=True)
def _moment_arms(centroid, fx, fz, xm, ref_length):
    """Pitching moment per unit Cp of each face at each angle, (k, m): the NumPy form
    ``(arm_z * fx - arm_x * fz) / ref_length`` with arm = load point - (xm, 0, 0), in one
    pass (the same operations in the same order)."""
    k, m = centroid.shape[0], centroid.shape[1]
    out = np.empty((k, m))
    for i in range(k):
        for j in range(m):
            out[i, j] = (centroid[i, j, 2] * fx[j] - (centroid[i, j, 0] - xm) * fz[j]) / ref_length
    return out

def _result(geometry, alpha, scalar, cp, fraction, centroid, moment_center_x, ref_area,
            ref_length):
    """The result dict of :func:`coefficients` from the face loads."""

    def pick(value):
        return float(value[0]) if scalar else value

    wet_area = fraction * geometry.area
    result = {"alpha_deg": pick(alpha)}
    total = _integrate(geometry, cp, centroid, moment_center_x, ref_area, ref_length)
    result.update({k: pick(v) for k, v in total.items()})
    result["wetted_fraction"] = pick(wet_area.sum(axis=1) / geometry.area.sum())
    components = {}
    for name in sorted(set(geometry.component.tolist())):
        mask = geometry.component == name
        part = _integrate(geometry, cp, centroid, moment_center_x, ref_area, ref_length, mask)
        part = {k: pick(v) for k, v in part.items()}
        part["wetted_fraction"] = pick(
            wet_area[:, mask].sum(axis=1) / geometry.area[mask].sum())
        components[name] = part
    result["components"] = components
    return result


def _check_reference(moment_center_x, ref_area, ref_length):
    return (check_finite("moment_center_x", moment_center_x),
            check_greater("ref_area", ref_area, 0.0),
            check_greater("ref_length", ref_length, 0.0))


def coefficients(mesh, alpha_deg, cp_max, moment_center_x, ref_area, ref_length, *,
                 shadowing=True, shadow="fraction", rays=None, laws=None):
    """Normal-force, axial-force and pitching-moment coefficients by the panel method.

    Parameters
    ----------
    mesh : object or FaceGeometry
        Triangle mesh with per-face ``law`` and ``component`` (see
        :func:`~trailblazer.aero.faces.face_geometry`),
        x aft along the axis from the nose tip.
    alpha_deg : float or array_like
        Angle(s) of attack, deg, in [0, 180].
    cp_max : float or None
        Cp,max of the modified Newtonian law, in (0, 2]. May be None when ``laws`` is
        given (the LawSet's Cp,max is used); a number must agree with ``laws.cp_max`` to a
        relative 1e-9.
    moment_center_x : float
        Axial station of the moment centre (on the axis), mesh length unit.
    ref_area : float
        Reference area S, mesh length unit squared (> 0).
    ref_length : float
        Reference length l for Cm, mesh length unit (> 0).
    shadowing : bool
        Apply ray-cast shadowing (default True).
    shadow : {"fraction", "centroid"}
        Shadow rule: ``"fraction"`` (default) loads the visible part of each face
        (:func:`~trailblazer.aero.shadow.visible_fraction`, second order); ``"centroid"`` loads a
        face wholly or not
        at all by its centroid's ray (:func:`~trailblazer.aero.shadow.wetted_mask`, first order
        near shadow edges).
    rays : callable, optional
        Ray caster factory of both rules (see :func:`~trailblazer.aero.shadow.visible_fraction` and
        :func:`~trailblazer.aero.shadow.wetted_mask`; :class:`trailblazer.aero.shadow.RayCache`
        reuses grids).
    laws : trailblazer.aero.pressure_laws.LawSet, optional
        Pressure law per surface kind (module docstring); None (default) keeps the note's
        law on the mesh's ``law`` labels, unchanged.

    Returns
    -------
    dict
        ``"alpha_deg"``: the angles; ``"CN"``, ``"CA"``, ``"Cm"``: arrays over alpha (signs
        in the module docstring); ``"components"``: name -> dict of ``"CN"``, ``"CA"``,
        ``"Cm"`` and ``"wetted_fraction"`` (loaded area over component area);
        ``"wetted_fraction"``: the same for the whole mesh (the part the free stream
        reaches, whatever the laws). Scalars in, scalars out.

    Raises
    ------
    ValueError
        For bad input, or a ``cp_max`` that disagrees with ``laws.cp_max``.
    """
    geometry = as_face_geometry(mesh)
    cp_max, laws = _check_laws(laws, cp_max)
    reference = _check_reference(moment_center_x, ref_area, ref_length)
    alpha, scalar = alpha_array(alpha_deg)
    cp, fraction, centroid = _loads(geometry, alpha, cp_max, shadowing, check_shadow_rule(shadow),
                                    rays, laws)
    return _result(geometry, alpha, scalar, cp, fraction, centroid, *reference)


def coefficients_by_law(mesh, alpha_deg, laws, moment_center_x, ref_area, ref_length, *,
                        shadowing=True, shadow="fraction", rays=None):
    """:func:`coefficients` under several LawSets, shadowing the mesh only once.

    The ray casting (the costly part) does not depend on the laws, so a comparison of laws
    costs little more than one sweep.

    Parameters
    ----------
    laws : mapping of str to LawSet, or sequence of LawSet
        The laws to evaluate; a sequence is keyed by ``LawSet.name``.
    mesh, alpha_deg, moment_center_x, ref_area, ref_length, shadowing, shadow, rays
        As :func:`coefficients`.

    Returns
    -------
    dict
        name -> the :func:`coefficients` result under that LawSet (the same numbers as a
        separate call with ``laws=`` that LawSet).
    """
    named = dict(laws) if isinstance(laws, dict) else {law.name: law for law in laws}
    if len(named) != (len(laws)):
        raise ValueError(f"laws must have distinct names, got {[x.name for x in laws]}")
    for law in named.values():
        _check_laws(law, None)
    geometry = as_face_geometry(mesh)
    reference = _check_reference(moment_center_x, ref_area, ref_length)
    alpha, scalar = alpha_array(alpha_deg)
    s, fraction, centroid = _shadow(geometry, alpha, shadowing, check_shadow_rule(shadow), rays)
    kinds = panel_kinds(geometry.law, geometry.component, geometry.normal)
    out = {}
    for name, law in named.items():
        cp, load_point = _face_loads(geometry, s, fraction, centroid, None, law, kinds)
        out[name] = _result(geometry, alpha, scalar, cp, fraction, load_point, *reference)
    return out


def _component_wetted(geometry, mask_faces, alpha_deg, shadowing, shadow, rays=None):
    """True if any face of the component faces the flow and (optionally) is reached.

    Centroid rule: some facing face's centroid is reached. Fraction rule: some vertex of a
    facing face is reached (the loaded fraction of such a face is positive).
    """
    v_hat = flow_direction(float(alpha_deg))
    s = sin_delta(geometry, v_hat[None, :])[0]
    idx = np.nonzero(mask_faces & (s > 0.0))[0]
    if len(idx) == 0:
        return False
    if not shadowing or np.any(geometry.exposed[idx]):
        return True
    if shadow == "centroid":
        points, self_faces = geometry.centroid[idx], idx
    else:
        points, self_faces = geometry.vertices[np.unique(geometry.faces[idx])], None
    caster = (rays or ParallelRays)(-v_hat, geometry.vertices, geometry.faces)
    return bool(np.any(~caster.occluded(points, self_faces=self_faces)))

def onset_alpha_deg(mesh, component="antenna", *, alpha_min_deg=0.0, alpha_max_deg=90.0,
                    step_deg=0.5, tol_deg=1e-3, shadowing=True, shadow="fraction", rays=None):
    """Smallest angle of attack at which any face of a component carries Newtonian load.

    The component is loaded when a face of it faces the flow and some of it is reached by
    the free stream: a vertex (``shadow="fraction"``, the default; the vertices of the lip
    lie on the true lip, so the onset converges at second order) or the centroid
    (``"centroid"``, half a facet inside the lip: first order). The angle is bracketed by
    a scan in steps of ``step_deg`` from ``alpha_min_deg`` and refined by bisection to
    ``tol_deg`` (:func:`trailblazer.bisection.bisect_switch`). Compare with the note's
    physical boundary angle (pp. 1, 5; trailblazer.note.conditions.physical_boundary_angle_deg).

    Parameters
    ----------
    mesh : object or FaceGeometry
        Triangle mesh (see :func:`~trailblazer.aero.faces.face_geometry`).
    component : str
        Component name, e.g. ``"antenna"`` or ``"nozzle"``.
    alpha_min_deg, alpha_max_deg : float
        Search interval, deg, within [0, 180].
    step_deg : float
        Scan step, deg (> 0). Loaded intervals narrower than this can be missed.
    tol_deg : float
        Bisection tolerance, deg (> 0).
    shadowing : bool
        Apply ray-cast shadowing (without it the onset is where the first face turns to
        the flow).
    shadow : {"fraction", "centroid"}
        Which points of a face must be reached (see above).
    rays : callable, optional
        Ray caster factory (see :func:`~trailblazer.aero.shadow.wetted_mask`); a
        :class:`trailblazer.aero.shadow.RayCache` shared by the onsets of both rules on one
        mesh builds the grid of each scanned angle once.

    Returns
    -------
    float
        Onset angle, deg (the upper end of the final bracket, so the component is loaded
        there); ``alpha_min_deg`` if it is already loaded there; NaN if it never is in the
        interval.

    Raises
    ------
    ValueError
        If the component is not in the mesh or an angle is out of range.
    """
    geometry = as_face_geometry(mesh)
    names = sorted(set(geometry.component.tolist()))
    if component not in names:
        raise ValueError(f"component must be one of {names}, got {component!r}")
    lo = check_range("alpha_min_deg", alpha_min_deg, 0.0, 180.0, unit="deg")
    hi = check_range("alpha_max_deg", alpha_max_deg, lo, 180.0, unit="deg")
    step = check_greater("step_deg", step_deg, 0.0)
    tol = check_greater("tol_deg", tol_deg, 0.0)
    shadow = check_shadow_rule(shadow)
    mask = geometry.component == component

    def loaded(alpha):
        return _component_wetted(geometry, mask, alpha, shadowing, shadow, rays)

    if loaded(lo):
        return float(lo)
    prev = lo
    current = lo
    while current < hi:
        current = min(current + step, hi)
        if loaded(current):
            break
        prev = current
    else:
        return float("nan")
    return bisect_switch(loaded, prev, current, tol)

def shielded_fraction(mesh, alpha_deg, component="antenna"):
    """Area fraction of a mesh component that the free stream does not reach.

    Uses the panel method's visible fraction of each face
    (:func:`trailblazer.aero.shadow.visible_fraction`: the part of a face that faces the flow and
    that no other part of the body hides, located on the face by its vertex rays and edge
    bisection). Faces turned away from the flow count as not reached, so the fraction is 1
    when the whole component lies in the shadow of the body.

    Parameters
    ----------
    mesh : trailblazer.geometry.mesh.TriMesh
    alpha_deg : float
        Angle of attack, deg, in [0, 180].
    component : str
        Component name in ``mesh.component``.

    Returns
    -------
    float
        1 - (reached area of the component) / (area of the component).
    """
    geometry = face_geometry(mesh)
    names = sorted(set(geometry.component.tolist()))
    if component not in names:
        raise ValueError(f"component must be one of {names}, got {component!r}")
    mask = geometry.component == component
    fraction, _ = visible_fraction(geometry, float(alpha_deg))
    area = geometry.area[mask]
    return float(1.0 - (fraction[mask] * area).sum() / area.sum())
