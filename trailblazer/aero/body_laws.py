"""Exact body-alone coefficients of a sphere-cone under selectable pressure laws.

:mod:`trailblazer.aero.newtonian` integrates the note's law (p. 5) in closed form. Here each
surface kind (nose cap, cone frustum, flat base) may carry any law of
:mod:`trailblazer.aero.pressure_laws` (tangent cone or wedge on the frustum, Prandtl-Meyer
expansion, vacuum or base pressure on surfaces turned away from the flow). A component whose
law is the note's kind of law (``K sin^2`` with the Newtonian shadow) is computed by the
closed forms of :mod:`trailblazer.aero.newtonian` unchanged, so
:meth:`~trailblazer.aero.pressure_laws.LawSet.note` gives
exactly (bit for bit) :func:`trailblazer.aero.newtonian.body_alone`.

Other laws: the pressure depends on the local inclination only, and on a ring of an
axisymmetric surface (azimuth ``psi`` measured from the windward ray)
``sin(delta) = a + b cos(psi)``. The azimuthal moments

``Q0 = integral of Cp d phi``, ``Q1 = integral of Cp sin(phi) d phi`` over the ring

are integrated by Gauss-Legendre quadrature (nodes clustered towards the ends by a cosine
map) on the sub-arcs between the points where
``sin(delta)`` crosses a change of law (0: windward/leeward; the detachment angle of the
tangent laws; the vacuum turn of the Prandtl-Meyer law), where the integrand has a kink or a
jump. On the frustum the normal does not change along the generator, so the surface integral
is ``Q0, Q1`` times the moments of the generator (as in
:func:`trailblazer.aero.newtonian.cone_frustum`); on the sphere the meridian integral uses
the clustered Gauss rule of :func:`trailblazer.aero.newtonian.sphere_segment` on the
sub-intervals cut where rings change regime. With the ``K sin^2`` law the quadrature
reproduces the closed forms to about 1e-13 (tests).

The body alone is convex, so no part hides another (see :mod:`trailblazer.aero.newtonian`):
wake laws do not enter. Axes, signs, reference area and length are those of
:mod:`trailblazer.aero` (base area, base diameter).
"""

from __future__ import annotations

import numpy as np

from trailblazer.aero import newtonian as nt
from trailblazer.aero.pressure_laws import LawSet, leeward_cp, windward_cp
from trailblazer.flow import local_inclination as li
from trailblazer.validate import check_greater, check_range

__all__ = ["law_breakpoints", "ring_moments", "frustum_coefficients", "nose_coefficients",
           "base_coefficients", "body_alone_laws", "sphere_cone_laws"]


def law_breakpoints(kind: str, laws: LawSet) -> np.ndarray:
    """Values of ``sin(delta)`` at which the law of ``kind`` changes form (sorted).

    Always 0 (windward/leeward); the sine of the detachment angle for the tangent-cone and
    tangent-wedge laws; ``-sin(turn_max)`` for the Prandtl-Meyer law when its vacuum turn
    ``nu_max - nu(M)`` is below 90 deg.
    """
    law = laws.law(kind)
    points = [0.0]
    if law.windward == "tangent_cone":
        points.append(np.sin(li.max_cone_angle(laws.mach, laws.gamma)))
    elif law.windward == "tangent_wedge":
        points.append(np.sin(li.max_wedge_angle(laws.mach, laws.gamma)))
    if law.leeward == "prandtl_meyer":
        turn = li.max_expansion_turn(laws.mach, laws.gamma)
        if turn < 0.5 * np.pi:
            points.append(-np.sin(turn))
    return np.array(sorted(points))


def _cp(kind, s, laws):
    law = laws.law(kind)
    wind = windward_cp(law.windward, np.maximum(s, 0.0), laws)
    lee = leeward_cp(law.leeward, np.minimum(s, 0.0), laws)
    return np.where(s > 0.0, wind, lee)


def _clustered(lo, hi, nodes, weights):
    """Gauss nodes on [lo, hi] clustered towards both ends (cosine map), with weights."""
    tau = 0.5 * (nodes + 1.0)
    span = (hi - lo)[..., None]
    x = lo[..., None] + span * 0.5 * (1.0 - np.cos(np.pi * tau))
    return x, span * 0.25 * np.pi * np.sin(np.pi * tau) * weights


def ring_moments(a, b, kind: str, laws: LawSet, n_nodes: int = 24):
    """Azimuthal moments ``Q0, Q1`` of the law of ``kind`` on rings ``sin(delta) = a - b sin(phi)``.

    Parameters
    ----------
    a, b : array_like, same shape
        Ring constants, ``b >= 0`` (``phi`` the azimuth, ``sin(phi) = -1`` windward).
    kind : str
        Surface kind whose law is used (:data:`trailblazer.aero.pressure_laws.KINDS`).
    laws : LawSet
    n_nodes : int
        Gauss-Legendre nodes per sub-arc.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``Q0 = integral of Cp d phi`` and ``Q1 = integral of Cp sin(phi) d phi`` over
        ``[0, 2 pi)``; for ``Cp = K max(sin delta, 0)^2`` they are ``K`` times
        :func:`trailblazer.aero.newtonian.ring_integrals`.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a, b = np.broadcast_arrays(a, b)
    nodes, weights = np.polynomial.legendre.leggauss(int(n_nodes))
    # psi in [0, pi] from the windward ray; the ring is symmetric about it, so double.
    with np.errstate(divide="ignore", invalid="ignore"):
        cuts = [np.where(b > 0.0, np.arccos(np.clip((c - a) / np.where(b > 0, b, 1.0), -1, 1)),
                         0.0) for c in law_breakpoints(kind, laws)]
    edges = np.sort(np.stack([np.zeros_like(a)] + cuts + [np.full_like(a, np.pi)], axis=-1),
                    axis=-1)
    q0 = np.zeros_like(a)
    q1 = np.zeros_like(a)
    for k in range(edges.shape[-1] - 1):
        # Clustered towards the sub-arc ends: the tangent laws' Cp(delta) has a square-root
        # end at detachment (the shock angle folds), which the cosine map makes smooth.
        psi, w = _clustered(edges[..., k], edges[..., k + 1], nodes, weights)
        cp = _cp(kind, a[..., None] + b[..., None] * np.cos(psi), laws)
        q0 += 2.0 * np.sum(w * cp, axis=-1)
        q1 -= 2.0 * np.sum(w * cp * np.cos(psi), axis=-1)
    return q0, q1


def frustum_coefficients(alpha_deg, *, half_angle_deg, x_start, r_start, r_end,
                         moment_center_x, ref_area, ref_length, laws: LawSet,
                         kind: str = "frustum", n_nodes: int = 24) -> nt.Coefficients:
    """Coefficients of a cone frustum widening aft under the law of ``kind``.

    ``CA = sin(theta) I1 Q0 / A``, ``CN = -cos(theta) I1 Q1 / A``,
    ``Cm = (sin(theta) Ir + cos(theta) Ix) Q1 / (A d)`` with the ring moments of
    :func:`ring_moments` at ``a = sin(theta) cos(alpha)``, ``b = cos(theta) sin(alpha)``
    (derivation as :func:`trailblazer.aero.newtonian.cone_frustum`). Arguments as there.
    """
    alpha_deg = nt.check_alpha_deg(alpha_deg)
    theta = np.radians(check_range("half_angle_deg", half_angle_deg, 1e-9, 90.0 - 1e-9,
                                   unit="deg"))
    r_start = check_range("r_start", r_start, 0.0, np.inf)
    r_end = check_greater("r_end", r_end, r_start)
    ref_area = check_greater("ref_area", ref_area, 0.0)
    ref_length = check_greater("ref_length", ref_length, 0.0)
    alpha = np.radians(alpha_deg)
    st, ct = np.sin(theta), np.cos(theta)
    i1, i_r, i_x = nt.frustum_generator_moments(theta, x_start, r_start, r_end, moment_center_x)
    q0, q1 = ring_moments(st * np.cos(alpha), ct * np.sin(alpha), kind, laws, n_nodes)
    return nt.Coefficients(alpha_deg, -ct * i1 * q1 / ref_area, st * i1 * q0 / ref_area,
                           (st * i_r + ct * i_x) * q1 / (ref_area * ref_length))


def nose_coefficients(alpha_deg, *, radius, cap_half_angle_deg, center_x, moment_center_x,
                      ref_area, ref_length, laws: LawSet, kind: str = "nose",
                      n_nodes: int = 32, n_ring_nodes: int = 24) -> nt.Coefficients:
    """Coefficients of a forward-facing spherical segment under the law of ``kind``.

    On the ring at polar angle ``eta`` of the normal, ``a = cos(eta) cos(alpha)``,
    ``b = sin(eta) sin(alpha)``; ``CA = R^2 / A int Q0 cos(eta) sin(eta) d eta``,
    ``CN = -R^2 / A int Q1 sin^2(eta) d eta``, and, as every pressure force passes through
    the sphere centre, ``Cm = (x_m - x_c) CN / d``
    (:func:`trailblazer.aero.newtonian.sphere_segment`). The meridian integral is cut where
    a ring first or last meets a change of law: ``sin(delta)`` spans
    ``[cos(eta + alpha), cos(eta - alpha)]`` on the ring.
    """
    alpha_deg = nt.check_alpha_deg(alpha_deg)
    alpha = np.radians(alpha_deg)
    radius = check_greater("radius", radius, 0.0)
    eta0 = np.radians(check_range("cap_half_angle_deg", cap_half_angle_deg, 0.0, 180.0,
                                  unit="deg"))
    ref_area = check_greater("ref_area", ref_area, 0.0)
    ref_length = check_greater("ref_length", ref_length, 0.0)
    nodes, weights = np.polynomial.legendre.leggauss(int(n_nodes))
    cuts = []
    for c in law_breakpoints(kind, laws):
        g = np.arccos(c)  # ring extremes cos(eta -/+ alpha) = c
        cuts += [g - alpha, alpha - g, g + alpha]
    cuts = [np.clip(c, 0.0, eta0) for c in cuts]
    edges = np.sort(np.stack([np.zeros_like(alpha)] + cuts + [np.full_like(alpha, eta0)],
                             axis=-1), axis=-1)
    force_x = np.zeros_like(alpha)
    force_z = np.zeros_like(alpha)
    for k in range(edges.shape[-1] - 1):
        eta, w = _clustered(edges[:, k], edges[:, k + 1], nodes, weights)
        q0, q1 = ring_moments(np.cos(eta) * np.cos(alpha)[:, None],
                              np.sin(eta) * np.sin(alpha)[:, None], kind, laws, n_ring_nodes)
        force_x += np.sum(w * q0 * np.cos(eta) * np.sin(eta), axis=1)
        force_z -= np.sum(w * q1 * np.sin(eta) ** 2, axis=1)
    scale = radius**2 / ref_area
    cn = scale * force_z
    return nt.Coefficients(alpha_deg, cn, scale * force_x,
                           (moment_center_x - center_x) * cn / ref_length)


def base_coefficients(alpha_deg, *, radius, ref_area, laws: LawSet,
                      kind: str = "flat") -> nt.Coefficients:
    """Coefficients of the flat aft-facing base disk under the law of ``kind``.

    ``sin(delta) = -cos(alpha)`` everywhere on the disk: windward law for ``alpha > 90 deg``,
    leeward law (zero, Prandtl-Meyer, vacuum or base pressure) otherwise;
    ``CA = -Cp pi R^2 / A``, ``CN = Cm = 0``.
    """
    alpha_deg = nt.check_alpha_deg(alpha_deg)
    radius = check_greater("radius", radius, 0.0)
    ref_area = check_greater("ref_area", ref_area, 0.0)
    cp = _cp(kind, -np.cos(np.radians(alpha_deg)), laws)
    zero = np.zeros_like(alpha_deg)
    return nt.Coefficients(alpha_deg, zero, -np.pi * radius**2 / ref_area * cp, zero.copy())


def body_alone_laws(alpha_deg, *, half_angle_deg, nose_radius, base_radius, moment_center_x,
                    laws: LawSet, n_nodes: int = 32) -> nt.BodyCoefficients:
    """Body-alone coefficients (nose + frustum + base) under the laws of ``laws``.

    Geometry and arguments as :func:`trailblazer.aero.newtonian.body_alone`. A component
    whose kind has a ``K sin^2`` windward law and the zero leeward law uses the closed form
    of :mod:`trailblazer.aero.newtonian` (same call, same numbers); the others are integrated
    by :func:`nose_coefficients`, :func:`frustum_coefficients` and
    :func:`base_coefficients`.

    Returns
    -------
    trailblazer.aero.newtonian.BodyCoefficients
        Totals with ``components["nose"|"cone"|"base"]``.
    """
    if not isinstance(laws, LawSet):
        raise ValueError(f"laws must be a pressure_laws.LawSet, got {type(laws).__name__}")
    if all(laws.is_newtonian(k) for k in ("nose", "frustum", "flat")):
        law = nt.PressureLaw(nose=laws.coefficient("nose"), cone=laws.coefficient("frustum"),
                             base=laws.coefficient("flat"))
        return nt.body_alone(alpha_deg, half_angle_deg=half_angle_deg, nose_radius=nose_radius,
                             base_radius=base_radius, moment_center_x=moment_center_x,
                             law=law, n_nodes=n_nodes)
    alpha_deg = nt.check_alpha_deg(alpha_deg)
    g = nt.sphere_cone_geometry(half_angle_deg, nose_radius, base_radius)
    theta_deg, nose_radius, base_radius = g.half_angle_deg, g.nose_radius, g.base_radius
    ref_area, ref_length, x_t, r_t = g.ref_area, g.ref_length, g.x_tangency, g.r_tangency
    zero = np.zeros_like(alpha_deg)
    empty = nt.Coefficients(alpha_deg, zero, zero.copy(), zero.copy())
    parts = {"nose": empty, "cone": empty}
    if nose_radius > 0.0:
        common = dict(radius=nose_radius, cap_half_angle_deg=90.0 - theta_deg,
                      center_x=nose_radius, moment_center_x=moment_center_x,
                      ref_area=ref_area, ref_length=ref_length)
        if laws.is_newtonian("nose"):
            parts["nose"] = nt.sphere_segment(alpha_deg, cp_max=laws.coefficient("nose"),
                                              n_nodes=n_nodes, **common)
        else:
            parts["nose"] = nose_coefficients(alpha_deg, laws=laws, n_nodes=n_nodes, **common)
    if r_t < base_radius:
        common = dict(half_angle_deg=theta_deg, x_start=x_t, r_start=r_t, r_end=base_radius,
                      moment_center_x=moment_center_x, ref_area=ref_area,
                      ref_length=ref_length)
        if laws.is_newtonian("frustum"):
            parts["cone"] = nt.cone_frustum(alpha_deg, cp_max=laws.coefficient("frustum"),
                                            **common)
        else:
            parts["cone"] = frustum_coefficients(alpha_deg, laws=laws, **common)
    if laws.is_newtonian("flat"):
        parts["base"] = nt.base_disk(alpha_deg, radius=base_radius, ref_area=ref_area,
                                     cp_max=laws.coefficient("flat"))
    else:
        parts["base"] = base_coefficients(alpha_deg, radius=base_radius, ref_area=ref_area,
                                          laws=laws)
    total = parts["nose"] + parts["cone"] + parts["base"]
    return nt.BodyCoefficients(total.alpha_deg, total.CN, total.CA, total.Cm, components=parts)


def sphere_cone_laws(body, alpha_deg, *, laws: LawSet, moment_center_x,
                     n_nodes: int = 32) -> nt.BodyCoefficients:
    """:func:`body_alone_laws` for a :class:`trailblazer.geometry.shapes.SphereCone`-like body."""
    return body_alone_laws(alpha_deg, half_angle_deg=body.half_angle_deg,
                           nose_radius=body.nose_radius, base_radius=body.base_radius,
                           moment_center_x=moment_center_x, laws=laws, n_nodes=n_nodes)
