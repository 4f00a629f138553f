"""Exact (modified) Newtonian force and moment coefficients of a spherically blunted cone.

The note's theory (p. 5): the impact law ``Cp = 2 sin^2(delta)`` on the cone frustum, the
modified law ``Cp = Cp,max sin^2(delta)`` (Lees 1955) on the spherical nose segment and on
the flat base disk, and ``Cp = 0`` wherever the surface faces away from the flow. Here
``delta`` is the angle between the local surface and the free-stream velocity, so
``sin(delta) = -u . n`` for the unit free-stream direction ``u`` and outward unit normal
``n``. The note evaluated the integrals with the tables of Wells and Armstrong (NASA TR
R-127, 1962; its ref. 6); this module evaluates the same integrals afresh: the azimuthal
integral over one ring of surface is done in closed form (:func:`ring_integrals`), the
meridian integral along the sphere by Gauss-Legendre quadrature split at the angle where the
rings start to be shadowed, and the cone's meridian integral in closed form.

Axes and signs (used everywhere in the project)
-----------------------------------------------
Body axes: ``x`` along the axis from the nose tip towards the base (aft), ``z`` in the pitch
plane, "up", ``y = z cross x``. At angle of attack ``alpha`` (nose up) the free stream
moves along ``u = (cos alpha, 0, sin alpha)``: at ``alpha = 0`` it hits the nose, at
``alpha = 180 deg`` the base, and for ``0 < alpha < 180 deg`` the lower (``-z``) side is
windward. Coefficients are referred to the base area ``A = pi R_b^2`` and the base diameter
``d = 2 R_b`` (p. 3, symbols):

- ``CA = F_x / (q A)``: positive aft, i.e. positive (drag) at ``alpha = 0``; the flat base
  at ``alpha = 180 deg`` gives ``CA = -Cp,max``.
- ``CN = F_z / (q A)``: positive up, i.e. positive for small positive ``alpha``.
- ``Cm = M_y / (q A d)`` about the moment centre on the axis: positive nose up, so a normal
  force aft of the moment centre gives a negative (restoring) ``Cm``.

Why only local shadowing
------------------------
The body alone (sphere segment, tangent cone frustum, flat base) is a convex solid. A line
meets a convex solid in one segment. At a surface point whose normal faces the flow
(``-u . n > 0``) a step upstream leaves the solid, so the point is the upstream end of that
segment and nothing upstream of it belongs to the body: no part of the body can shadow
another part. Points with ``-u . n <= 0`` are in the shadow by the Newtonian rule. Hence the
exact Newtonian integral needs only the local test ``-u . n > 0``; afterbodies (nozzle,
antenna flare) break convexity and are handled by :mod:`trailblazer.aero.panel`.

Lengths are in any one unit (metres inside the project); the coefficients are
dimensionless. Angles of attack are in degrees at the interface (``alpha_deg``) and must lie
in [0, 180] deg.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from trailblazer.flow.gasdynamics import cp_max as _cp_max
from trailblazer.validate import (
    check_finite,
    check_greater,
    check_integer,
    check_ndim,
    check_range,
)

__all__ = [
    "Coefficients",
    "BodyCoefficients",
    "PressureLaw",
    "check_alpha_deg",
    "SphereConeGeometry",
    "sphere_cone_geometry",
    "impact_cp",
    "ring_integrals",
    "sphere_segment",
    "frustum_generator_moments",
    "cone_frustum",
    "base_disk",
    "body_alone",
    "sphere_cone_coefficients",
]


@dataclass(frozen=True)
class Coefficients:
    """Force and moment coefficients on an angle-of-attack grid (see module for axes).

    Attributes
    ----------
    alpha_deg, CN, CA, Cm : numpy.ndarray
        Angle of attack (deg) and the coefficients at each angle, same shape.
    """

    alpha_deg: np.ndarray
    CN: np.ndarray
    CA: np.ndarray
    Cm: np.ndarray

    def __add__(self, other: Coefficients) -> Coefficients:
        if not np.array_equal(self.alpha_deg, other.alpha_deg):
            raise ValueError("alpha_deg grids of the two Coefficients differ")
        return Coefficients(self.alpha_deg, self.CN + other.CN, self.CA + other.CA,
                            self.Cm + other.Cm)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in ("alpha_deg", "CN", "CA", "Cm"):
            raise KeyError(name)
        return getattr(self, name)

    def as_dict(self) -> dict[str, np.ndarray]:
        """Return ``{"alpha_deg", "CN", "CA", "Cm"}`` as arrays."""
        return {"alpha_deg": self.alpha_deg, "CN": self.CN, "CA": self.CA, "Cm": self.Cm}


@dataclass(frozen=True)
class BodyCoefficients(Coefficients):
    """Coefficients of the whole body plus the per-component breakdown.

    ``components`` maps ``"nose"``, ``"cone"`` and ``"base"`` to :class:`Coefficients`;
    their sum is the total.
    """

    components: dict = field(default_factory=dict)


@dataclass(frozen=True)
class PressureLaw:
    """Coefficient ``K`` of ``Cp = K sin^2(delta)`` on each component.

    Attributes
    ----------
    nose, cone, base : float
        ``K`` on the spherical nose segment, the cone frustum and the flat base. The note's
        combination (p. 5) is ``nose = base = Cp,max`` and ``cone = 2`` (plain impact
        theory); see :meth:`note`.
    """

    nose: float
    cone: float
    base: float

    def __post_init__(self):
        for name in ("nose", "cone", "base"):
            check_greater(f"PressureLaw.{name}", getattr(self, name), 0.0)

    @classmethod
    def note(cls, mach: float, gamma: float) -> PressureLaw:
        """The note's law (p. 5): Cp,max(M, gamma) on the sphere and base, 2 on the cone.

        Cp,max is the Rayleigh-pitot stagnation pressure coefficient
        (:func:`trailblazer.flow.gasdynamics.cp_max`); the note used
        its air tunnel's values (trailblazer.note.conditions.medium).
        Raises ValueError for M <= 1 or gamma <= 1 (or NaN).
        """
        mach = check_greater("mach", mach, 1.0)
        gamma = check_greater("gamma", gamma, 1.0)
        k = float(_cp_max(mach, gamma))
        return cls(nose=k, cone=2.0, base=k)

    @classmethod
    def modified(cls, mach: float, gamma: float) -> PressureLaw:
        """Modified Newtonian everywhere (Cp,max on every component), for comparison."""
        k = cls.note(mach, gamma).nose
        return cls(nose=k, cone=k, base=k)


def check_alpha_deg(alpha_deg) -> np.ndarray:
    """Return ``alpha_deg`` as a 1-D float array; ValueError unless finite and in [0, 180].

    A scalar or a 1-D array is accepted; more axes are refused (the coefficients are
    vectorised along one axis of angles).
    """
    check_ndim("alpha_deg", alpha_deg, 1)
    values = check_range("alpha_deg", alpha_deg, 0.0, 180.0, unit="deg")
    return np.atleast_1d(np.asarray(values, dtype=float))


_SINE_SLACK = 1e-9


def impact_cp(sin_delta, cp_max=2.0):
    """Newtonian pressure coefficient ``Cp = cp_max sin^2(delta)``, zero in the shadow.

    Parameters
    ----------
    sin_delta : array_like
        Sine of the local inclination of the surface to the flow, ``-u . n``; values
        ``<= 0`` face away from the flow (shadow).
    cp_max : float
        2 for the impact law, Cp,max for the modified law (p. 5); in (0, 2] (the bound of
        :func:`trailblazer.aero.panel.pressure_coefficients`: Cp,max = 2 is the Newtonian limit
        of the stagnation pressure coefficient as M -> infinity, gamma -> 1).

    Examples
    --------
    >>> float(impact_cp(1.0)), float(impact_cp(0.5))  # 2 sin^2: head-on, and at 30 deg
    (2.0, 0.5)
    """
    cp_max = check_range("cp_max", cp_max, 1e-12, 2.0)
    # a sine: [-1, 1], with room for the rounding of -u . n from unit vectors
    s = np.asarray(check_finite("sin_delta", sin_delta), dtype=float)
    if np.any(np.abs(s) > 1.0 + _SINE_SLACK):
        bad = s[np.abs(s) > 1.0 + _SINE_SLACK].ravel()[0] if s.ndim else float(s)
        raise ValueError(f"sin_delta must be in [-1, 1] (the sine of an angle), got {bad}")
    return cp_max * np.where(s > 0.0, s * s, 0.0)


def ring_integrals(a, b):
    """Azimuthal integrals of the Newtonian pressure over one ring of an axisymmetric surface.

    On a ring whose outward normal has ``-u . n = a - b sin(phi)`` (``phi`` the azimuth,
    ``sin(phi) = -1`` on the windward ray, ``b >= 0``), returns

    ``P0 = integral of max(a - b sin phi, 0)^2 dphi`` and
    ``P1 = integral of max(a - b sin phi, 0)^2 sin(phi) dphi`` over ``0 <= phi < 2 pi``.

    The wetted arc is ``|psi| <= w`` about the windward ray, ``psi = phi - 3 pi / 2``,
    with ``w = pi/2 + arcsin(clip(a/b, -1, 1))``, so that (closed form)

    ``P0 = 2 a^2 w + 4 a b sin w + b^2 (w + sin w cos w)``,
    ``P1 = -[2 a^2 sin w + 2 a b (w + sin w cos w) + 2 b^2 (sin w - sin^3 w / 3)]``.

    ``w = pi`` (fully wetted) gives ``P0 = pi (2 a^2 + b^2)``, ``P1 = -2 pi a b``;
    ``w = 0`` (fully shadowed) gives zero; both limits are continuous.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(b > 0.0, a / np.where(b > 0.0, b, 1.0), np.where(a > 0.0, 2.0, -2.0))
    w = 0.5 * np.pi + np.arcsin(np.clip(ratio, -1.0, 1.0))
    sw, cw = np.sin(w), np.cos(w)
    p0 = 2.0 * a * a * w + 4.0 * a * b * sw + b * b * (w + sw * cw)
    p1 = -(2.0 * a * a * sw + 2.0 * a * b * (w + sw * cw) + 2.0 * b * b * (sw - sw**3 / 3.0))
    return p0, p1


def _gauss_interval(lo, hi, nodes, weights):
    """Gauss-Legendre abscissae and weights on [lo, hi], clustered towards both ends.

    The map ``eta = lo + (hi - lo) (1 - cos(pi tau)) / 2``, ``tau`` in [0, 1], turns an
    endpoint behaviour ``(eta - lo)^(5/2)`` into a smooth ``tau^6``, so the Gauss rule keeps
    its fast convergence on sub-intervals that end where rings become partly shadowed.
    """
    tau = 0.5 * (nodes + 1.0)
    span = (hi - lo)[..., None]
    eta = lo[..., None] + span * 0.5 * (1.0 - np.cos(np.pi * tau))
    weight = span * 0.25 * np.pi * np.sin(np.pi * tau) * weights
    return eta, weight


def sphere_segment(alpha_deg, *, radius, cap_half_angle_deg, center_x, moment_center_x,
                   ref_area, ref_length, cp_max, n_nodes=32) -> Coefficients:
    """Coefficients of a forward-facing spherical segment (the blunt nose).

    The segment is the part of a sphere of ``radius`` centred on the axis at ``center_x``
    whose outward normals lie within ``cap_half_angle_deg`` (``eta_0``) of the forward axis
    ``-x``; for a sphere-cone nose ``eta_0 = 90 deg - theta_c`` and ``center_x = R_n``.

    With ``eta`` the polar angle of the normal from ``-x`` and ``phi`` its azimuth,
    ``-u . n = cos(eta) cos(alpha) - sin(eta) sin(alpha) sin(phi)``, ``dA = R^2 sin(eta)
    deta dphi``. The ``phi`` integral is :func:`ring_integrals`; the ``eta`` integral uses
    ``n_nodes``-point Gauss-Legendre quadrature on the sub-intervals cut at
    ``eta* = |90 deg - alpha|`` and ``180 deg - eta*``, where the rings change from fully
    wetted (or fully shadowed) to partly wetted (the integrand behaves like
    ``(eta - eta*)^(5/2)`` there; a cosine map of the nodes towards the sub-interval ends
    removes that endpoint singularity, and 32 nodes give about 1e-13). All pressure forces
    pass through the sphere centre, so the moment is
    ``Cm = (x_m - center_x) CN / ref_length``.

    Parameters
    ----------
    alpha_deg : array_like
        Angle of attack, deg, in [0, 180].
    radius, center_x, moment_center_x, ref_area, ref_length : float
        Lengths (one consistent unit) and the reference area (that unit squared).
    cap_half_angle_deg : float
        ``eta_0`` in (0, 180) deg.
    cp_max : float
        ``K`` in ``Cp = K sin^2(delta)`` (Cp,max for the note's law, p. 5).

    Examples
    --------
    A hemisphere head-on carries ``CA = K / 2`` on its projected area:

    >>> import math
    >>> c = sphere_segment(0.0, radius=1.0, cap_half_angle_deg=90.0, center_x=1.0,
    ...                    moment_center_x=0.0, ref_area=math.pi, ref_length=2.0, cp_max=2.0)
    >>> round(float(c.CA[0]), 12)
    1.0
    """
    alpha_deg = check_alpha_deg(alpha_deg)
    alpha = np.radians(alpha_deg)
    radius = check_greater("radius", radius, 0.0)
    eta0 = np.radians(check_range("cap_half_angle_deg", cap_half_angle_deg, 0.0, 180.0,
                                  unit="deg"))
    center_x = check_finite("center_x", center_x)
    moment_center_x = check_finite("moment_center_x", moment_center_x)
    ref_area = check_greater("ref_area", ref_area, 0.0)
    ref_length = check_greater("ref_length", ref_length, 0.0)
    cp_max = check_greater("cp_max", cp_max, 0.0)

    nodes, weights = np.polynomial.legendre.leggauss(check_integer("n_nodes", n_nodes, 1))
    # rings change between fully and partly wetted/shadowed where |a/b| = 1
    first = np.clip(np.abs(0.5 * np.pi - alpha), 0.0, eta0)
    second = np.clip(np.pi - np.abs(0.5 * np.pi - alpha), 0.0, eta0)
    zero = np.zeros_like(alpha)
    force_x = zero.copy()
    force_z = zero.copy()
    for lo, hi in ((zero, first), (first, second), (second, zero + eta0)):
        eta, w = _gauss_interval(lo, hi, nodes, weights)
        a = np.cos(eta) * np.cos(alpha)[:, None]
        b = np.sin(eta) * np.sin(alpha)[:, None]
        p0, p1 = ring_integrals(a, b)
        # dF = -Cp n dA with n_x = -cos(eta), n_z = sin(eta) sin(phi)
        force_x += np.sum(w * p0 * np.cos(eta) * np.sin(eta), axis=1)
        force_z -= np.sum(w * p1 * np.sin(eta) ** 2, axis=1)
    scale = cp_max * radius**2 / ref_area
    cn = scale * force_z
    ca = scale * force_x
    cm = (moment_center_x - center_x) * cn / ref_length
    return Coefficients(alpha_deg, cn, ca, cm)


def frustum_generator_moments(theta, x_start, r_start, r_end, moment_center_x):
    """Moments of the generator of a cone frustum about its axis, for its ring integrals.

    Along the slant length ``s`` of a frustum of half angle ``theta`` starting at
    ``(x_start, r_start)`` (radius ``r = r_start + s sin(theta)``, station
    ``x = x_start + s cos(theta)``) up to radius ``r_end``:

    - ``I1 = int r ds``,
    - ``Ir = int r^2 ds = (r_end^3 - r_start^3) / (3 sin(theta))``,
    - ``Ix = int (x - x_m) r ds``,

    in closed form. They weight the ring integrals of :func:`cone_frustum` and of
    :func:`trailblazer.aero.body_laws.frustum_coefficients`.

    Parameters
    ----------
    theta : float
        Half angle, rad, in (0, pi/2).
    x_start, r_start, r_end, moment_center_x : float
        Station and radii of the frustum's start and end and the moment centre's station
        ``x_m``, one length unit.

    Returns
    -------
    tuple of float
        ``(I1, Ir, Ix)``, in that unit squared, cubed and cubed.

    Examples
    --------
    A 45-deg cone from its apex to radius 1 (slant length ``sqrt(2)``) has
    ``I1 = sin(theta) s^2 / 2 = sqrt(2) / 2``, its lateral area over ``2 pi``:

    >>> import math
    >>> i1, i_r, i_x = frustum_generator_moments(math.radians(45.0), 0.0, 0.0, 1.0, 0.0)
    >>> bool(round(i1, 12) == round(math.sqrt(2.0) / 2.0, 12))
    True
    """
    st, ct = np.sin(theta), np.cos(theta)
    slant = (r_end - r_start) / st
    i1 = r_start * slant + 0.5 * st * slant**2
    i_r = (r_end**3 - r_start**3) / (3.0 * st)
    i_x = (x_start - moment_center_x) * i1 + ct * (0.5 * r_start * slant**2
                                                   + st * slant**3 / 3.0)
    return i1, i_r, i_x


def cone_frustum(alpha_deg, *, half_angle_deg, x_start, r_start, r_end, moment_center_x,
                 ref_area, ref_length, cp_max=2.0) -> Coefficients:
    """Coefficients of a cone frustum widening aft, closed form.

    The frustum starts at ``x_start`` with radius ``r_start`` and ends where the radius is
    ``r_end``; the slant coordinate ``s`` runs from 0 to ``S = (r_end - r_start) /
    sin(theta)``, with ``r = r_start + s sin(theta)`` and ``x = x_start + s cos(theta)``.
    The outward normal ``n = (-sin theta, cos theta cos phi, cos theta sin phi)`` does not
    depend on ``s``, so ``-u . n = sin(theta) cos(alpha) - cos(theta) sin(alpha) sin(phi)``
    and the surface integrals separate into :func:`ring_integrals` times the moments of the
    generator ``I1 = int r ds``, ``Ir = int r^2 ds``, ``Ix = int (x - x_m) r ds``:

    ``CA = K sin(theta) I1 P0 / A``, ``CN = -K cos(theta) I1 P1 / A``,
    ``Cm = K (sin(theta) Ir + cos(theta) Ix) P1 / (A d)``.

    This is the impact-theory cone result of Wells and Armstrong (NASA TR R-127) written in
    our own variables; the sharp cone (``r_start = 0``) agrees with
    ``pygasflow.atd.newton.sharp_cone_solver`` (tests).

    Parameters
    ----------
    alpha_deg : array_like
        Angle of attack, deg, in [0, 180].
    half_angle_deg : float
        Cone half angle ``theta``, deg, in (0, 90).
    x_start, r_start, r_end, moment_center_x, ref_area, ref_length : float
        Geometry (one length unit), ``0 <= r_start < r_end``.
    cp_max : float
        ``K``: 2 for the impact law the note used on the cone (p. 5).
    """
    alpha_deg = check_alpha_deg(alpha_deg)
    alpha = np.radians(alpha_deg)
    theta = np.radians(check_range("half_angle_deg", half_angle_deg, 1e-9, 90.0 - 1e-9,
                                   unit="deg"))
    x_start = check_finite("x_start", x_start)
    r_start = check_range("r_start", r_start, 0.0, np.inf)
    r_end = check_greater("r_end", r_end, r_start)
    moment_center_x = check_finite("moment_center_x", moment_center_x)
    ref_area = check_greater("ref_area", ref_area, 0.0)
    ref_length = check_greater("ref_length", ref_length, 0.0)
    cp_max = check_greater("cp_max", cp_max, 0.0)

    st, ct = np.sin(theta), np.cos(theta)
    i1, i_r, i_x = frustum_generator_moments(theta, x_start, r_start, r_end, moment_center_x)
    p0, p1 = ring_integrals(st * np.cos(alpha), ct * np.sin(alpha))
    ca = cp_max * st * i1 * p0 / ref_area
    cn = -cp_max * ct * i1 * p1 / ref_area
    cm = cp_max * (st * i_r + ct * i_x) * p1 / (ref_area * ref_length)
    return Coefficients(alpha_deg, cn, ca, cm)


def base_disk(alpha_deg, *, radius, ref_area, cp_max) -> Coefficients:
    """Coefficients of a flat aft-facing disk on the axis (the note's base, p. 5).

    The outward normal is ``+x``, so ``-u . n = -cos(alpha)``: the disk is wetted only for
    ``alpha > 90 deg``, with uniform ``Cp = K cos^2(alpha)``. The force is axial and acts on
    the axis, so ``CN = Cm = 0`` and ``CA = -K cos^2(alpha) pi radius^2 / A``; at
    ``alpha = 180 deg`` with ``A = pi radius^2``, ``CA = -K``.
    """
    alpha_deg = check_alpha_deg(alpha_deg)
    alpha = np.radians(alpha_deg)
    radius = check_greater("radius", radius, 0.0)
    ref_area = check_greater("ref_area", ref_area, 0.0)
    cp_max = check_greater("cp_max", cp_max, 0.0)
    ca = -np.pi * radius**2 / ref_area * impact_cp(-np.cos(alpha), cp_max)
    zero = np.zeros_like(alpha)
    return Coefficients(alpha_deg, zero, ca, zero.copy())


@dataclass(frozen=True)
class SphereConeGeometry:
    """Checked dimensions of a spherically blunted cone and its reference quantities.

    ``half_angle_deg`` (deg), ``nose_radius`` and ``base_radius`` (body length unit, 0 <=
    nose <= base); ``ref_area`` = pi R^2 and ``ref_length`` = 2 R (the base, p. 3);
    ``x_tangency``, ``r_tangency``: the station and radius where the nose meets the cone.
    """

    half_angle_deg: float
    nose_radius: float
    base_radius: float
    ref_area: float
    ref_length: float
    x_tangency: float
    r_tangency: float


def sphere_cone_geometry(half_angle_deg, nose_radius, base_radius) -> SphereConeGeometry:
    """Check a sphere-cone's dimensions and derive its reference and tangency quantities.

    Raises
    ------
    ValueError
        Naming the dimension and its allowed range: base radius > 0, nose radius in
        [0, base radius], half angle in (0, 90) deg.
    """
    base_radius = check_greater("base_radius", base_radius, 0.0)
    nose_radius = check_range("nose_radius", nose_radius, 0.0, base_radius)
    theta_deg = check_range("half_angle_deg", half_angle_deg, 1e-9, 90.0 - 1e-9, unit="deg")
    theta = np.radians(theta_deg)
    return SphereConeGeometry(theta_deg, nose_radius, base_radius, np.pi * base_radius**2,
                              2.0 * base_radius, nose_radius * (1.0 - np.sin(theta)),
                              nose_radius * np.cos(theta))


def body_alone(alpha_deg, *, half_angle_deg, nose_radius, base_radius, moment_center_x,
               law: PressureLaw, n_nodes=32) -> BodyCoefficients:
    """Exact Newtonian coefficients of the body alone: nose segment + cone frustum + base.

    The sphere of radius ``R_n`` touches the nose tip at ``x = 0``; it is tangent to the cone
    of half angle ``theta`` at ``x_t = R_n (1 - sin theta)``, ``r_t = R_n cos theta``; the
    cone ends at the flat base of radius ``R_b``. Reference area ``pi R_b^2``, reference
    length ``2 R_b`` (p. 3).

    Parameters
    ----------
    alpha_deg : array_like
        Angle of attack, deg, in [0, 180].
    half_angle_deg : float
        Cone half angle, deg (9 for both models, p. 4).
    nose_radius : float
        ``R_n``, in [0, R_b]: the bluntness ratio ``R_n / R_b`` (p. 3) is in [0, 1];
        0 gives the sharp cone.
    base_radius : float
        ``R_b`` > 0.
    moment_center_x : float
        Moment centre on the axis, measured aft from the nose tip (same unit).
    law : PressureLaw
        ``K`` per component; :meth:`PressureLaw.note` is the note's combination.

    Returns
    -------
    BodyCoefficients
        Totals with ``components["nose"|"cone"|"base"]``.
    """
    alpha_deg = check_alpha_deg(alpha_deg)
    n_nodes = check_integer("n_nodes", n_nodes, 1)
    g = sphere_cone_geometry(half_angle_deg, nose_radius, base_radius)
    theta_deg, nose_radius, base_radius = g.half_angle_deg, g.nose_radius, g.base_radius
    ref_area, ref_length, x_t, r_t = g.ref_area, g.ref_length, g.x_tangency, g.r_tangency
    parts = {}
    if nose_radius > 0.0:
        parts["nose"] = sphere_segment(
            alpha_deg, radius=nose_radius, cap_half_angle_deg=90.0 - theta_deg,
            center_x=nose_radius, moment_center_x=moment_center_x, ref_area=ref_area,
            ref_length=ref_length, cp_max=law.nose, n_nodes=n_nodes)
    else:
        zero = np.zeros_like(alpha_deg)
        parts["nose"] = Coefficients(alpha_deg, zero, zero.copy(), zero.copy())
    if r_t < base_radius:
        parts["cone"] = cone_frustum(
            alpha_deg, half_angle_deg=theta_deg, x_start=x_t, r_start=r_t, r_end=base_radius,
            moment_center_x=moment_center_x, ref_area=ref_area, ref_length=ref_length,
            cp_max=law.cone)
    else:
        zero = np.zeros_like(alpha_deg)
        parts["cone"] = Coefficients(alpha_deg, zero, zero.copy(), zero.copy())
    parts["base"] = base_disk(alpha_deg, radius=base_radius, ref_area=ref_area,
                              cp_max=law.base)
    total = parts["nose"] + parts["cone"] + parts["base"]
    return BodyCoefficients(total.alpha_deg, total.CN, total.CA, total.Cm, components=parts)


def sphere_cone_coefficients(body, alpha_deg, *, law: PressureLaw, moment_center_x,
                             n_nodes=32) -> BodyCoefficients:
    """:func:`body_alone` for a :class:`trailblazer.geometry.shapes.SphereCone`-like object.

    Any object with ``half_angle_deg``, ``nose_radius`` and ``base_radius`` attributes
    works; ``moment_center_x`` is aft of the nose tip in the body's length unit.
    """
    return body_alone(alpha_deg, half_angle_deg=body.half_angle_deg,
                      nose_radius=body.nose_radius, base_radius=body.base_radius,
                      moment_center_x=moment_center_x, law=law, n_nodes=n_nodes)
