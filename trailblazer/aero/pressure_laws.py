"""Selectable surface-pressure laws per kind of surface, for the exact theory and the panel.

The note's theory (p. 5) uses one combination: the impact law ``Cp = 2 sin^2(delta)`` on the
cone frustum, the modified law ``Cp = Cp,max sin^2(delta)`` (Lees 1955) on the spherical
nose and on flat faces, and ``Cp = 0`` where the surface faces away from the flow or is
hidden from it. Engineering impact codes let the user choose a law per surface
(Gentry, Smyth and Oliver, *The Mark IV Supersonic-Hypersonic Arbitrary-Body Program*,
AFFDL-TR-73-159, 1973: impact and shadow methods per component). This module offers the
same choice, one :class:`SurfaceLaw` per surface kind, and evaluates it from the local
inclination only, so that the exact body-alone theory (:mod:`trailblazer.aero.body_laws`)
and the panel method (:func:`surface_cp`) share one definition.

Surface kinds (:data:`KINDS`)
-----------------------------
``"nose"``: the spherical nose cap; ``"frustum"``: the cone frustum of the body;
``"flat"``: flat faces of the body (the base disk); ``"afterbody_frustum"`` and
``"afterbody_flat"``: conical/cylindrical and flat faces of afterbody parts (nozzle,
antenna skirt). :func:`panel_kinds` maps the panel mesh's labels to these kinds.

Windward laws (``sin(delta) > 0``, face seen by the free stream), :data:`WINDWARD_LAWS`
--------------------------------------------------------------------------------------
- ``"impact"``: ``Cp = 2 sin^2 delta`` (Newton; the note's law on the frustum).
- ``"modified"``: ``Cp = Cp,max sin^2 delta``, Cp,max the Rayleigh-pitot stagnation value
  (Lees 1955; the note's law on the nose and flat faces).
- ``"tangent_cone"``: the Taylor-Maccoll surface pressure of a sharp cone of half angle
  ``delta`` (:func:`trailblazer.flow.local_inclination.tangent_cone_cp`).
- ``"tangent_wedge"``: the oblique-shock pressure at deflection ``delta``
  (:func:`trailblazer.flow.local_inclination.tangent_wedge_cp`).

Above the largest inclination with an attached shock (``delta_d``, from
:func:`trailblazer.flow.local_inclination.max_cone_angle` and ``max_wedge_angle``; notebook
07c saves both for the note's air test) no attached solution exists. :attr:`LawSet.detached`
chooses what the tangent laws do there (:data:`DETACHED_RULES`; our choice, no source):
``"bridge"`` (default) runs linearly in ``sin^2 delta`` from the attached value at
``delta_d`` to the stagnation value Cp,max at 90 deg, so that Cp stays continuous;
``"modified"`` switches to ``Cp,max sin^2 delta``, which jumps down at ``delta_d`` (by a
few tenths of Cp in the note's air test, more for the wedge than for the cone) and puts kinks
into the coefficients.

Leeward laws (``sin(delta) <= 0``, face turned away from the flow), :data:`LEEWARD_LAWS`
-------------------------------------------------------------------------------------
- ``"zero"``: ``Cp = 0`` (the Newtonian shadow; the note's choice).
- ``"prandtl_meyer"``: Prandtl-Meyer expansion of the free stream by the turn ``-delta``,
  down to the vacuum limit ``-2 / (gamma M^2)``
  (:func:`trailblazer.flow.local_inclination.prandtl_meyer_cp`).
- ``"vacuum"``: ``Cp = -2 / (gamma M^2)`` (p = 0).
- ``"base_pressure"``: the base-pressure rule ``Cp,b = -1 / M^2``, i.e.
  ``p_b / p_inf = 1 - gamma / 2`` (:func:`trailblazer.flow.baseflow.base_pressure_ratio_high_mach`;
  Hoerner 1965, ch. 16); only on flat and afterbody faces (separated flow), refused on the
  nose and the frustum, where the flow stays attached.

Wake laws (``sin(delta) > 0`` but hidden by another part, panel method only),
:data:`WAKE_LAWS`: ``"zero"``, ``"vacuum"`` or ``"base_pressure"`` (as above; an expansion
law needs a turn from the free stream and is refused here).

Bad combinations (an expansion law as windward law, an impact law as leeward law, tangent
cone/wedge on the sphere or on flat faces, base pressure on attached-flow surfaces) raise
ValueError naming the kind, the law and the allowed laws.

Named combinations (:data:`PRESETS`, :meth:`LawSet.preset`): ``"note"`` (the default of every
kind), ``"modified"`` (modified Newtonian everywhere), ``"tangent_cone"`` and
``"tangent_wedge"`` (on the frustum and conical afterbody parts, the rest as the note's),
``"prandtl_meyer"`` (the note's with the expansion on every leeward surface),
``"base_pressure"`` (the note's with the base rule on flat and afterbody faces in the lee or
the wake) and ``"modified_pm_base"`` (modified, expansion on the nose and frustum, base rule
elsewhere).

Panel interface
---------------
Per mesh, once: ``kinds = panel_kinds(geometry.law, geometry.component, geometry.normal)``.
Per sweep, with the panel's ``s = -V_hat . n`` (k angles x m faces) and its wetted mask
(facing and not hidden): ``cp = surface_cp(s, kinds, wetted, laws)``; with a visible area
fraction per face instead of a mask: ``surface_cp_fraction(s, kinds, fraction, laws)``.
:meth:`LawSet.note` reproduces the panel's ``where(wet, peak s s, 0)`` bit for bit. The panel
method does this itself when given a LawSet: ``trailblazer.aero.panel.coefficients(...,
laws=laws)`` (and ``coefficients_by_law`` for several LawSets at one ray casting).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from trailblazer.flow import baseflow
from trailblazer.flow import local_inclination as li
from trailblazer.flow.gasdynamics import cp_max as _cp_max
from trailblazer.validate import check_choice, check_greater, check_range

__all__ = [
    "KINDS", "BODY_COMPONENTS", "WINDWARD_LAWS", "LEEWARD_LAWS", "WAKE_LAWS", "ALLOWED",
    "DETACHED_RULES",
    "PRESETS", "SurfaceLaw", "LawSet", "windward_cp", "leeward_cp", "wake_cp",
    "surface_cp", "surface_cp_fraction", "panel_kinds",
]

KINDS = ("nose", "frustum", "flat", "afterbody_frustum", "afterbody_flat")
WINDWARD_LAWS = ("impact", "modified", "tangent_cone", "tangent_wedge")
LEEWARD_LAWS = ("zero", "prandtl_meyer", "vacuum", "base_pressure")
WAKE_LAWS = ("zero", "vacuum", "base_pressure")

#: Allowed (windward, leeward, wake) laws per surface kind.
ALLOWED = {
    "nose": (("impact", "modified"), ("zero", "prandtl_meyer", "vacuum"), ("zero", "vacuum")),
    "frustum": (WINDWARD_LAWS, ("zero", "prandtl_meyer", "vacuum"), ("zero", "vacuum")),
    "flat": (("impact", "modified"), LEEWARD_LAWS, WAKE_LAWS),
    "afterbody_frustum": (WINDWARD_LAWS, LEEWARD_LAWS, WAKE_LAWS),
    "afterbody_flat": (("impact", "modified"), LEEWARD_LAWS, WAKE_LAWS),
}

#: Mesh component names of the body alone (the rest are afterbody parts).
BODY_COMPONENTS = ("nose", "cone", "base", "body")

#: What the tangent-cone and tangent-wedge laws may do above their detachment angle.
DETACHED_RULES = ("bridge", "modified")


@dataclass(frozen=True)
class SurfaceLaw:
    """The pressure law of one surface kind.

    Attributes
    ----------
    windward : str
        Law on faces the free stream meets (:data:`WINDWARD_LAWS`).
    leeward : str
        Law on faces turned away from the flow (:data:`LEEWARD_LAWS`).
    wake : str
        Law on faces that face the flow but are hidden by another part (:data:`WAKE_LAWS`;
        panel method only).
    """

    windward: str
    leeward: str = "zero"
    wake: str = "zero"

    def __post_init__(self):
        check_choice("SurfaceLaw.windward", self.windward, WINDWARD_LAWS)
        check_choice("SurfaceLaw.leeward", self.leeward, LEEWARD_LAWS)
        check_choice("SurfaceLaw.wake", self.wake, WAKE_LAWS)


_NOTE = {"nose": SurfaceLaw("modified"), "frustum": SurfaceLaw("impact"),
         "flat": SurfaceLaw("modified"), "afterbody_frustum": SurfaceLaw("impact"),
         "afterbody_flat": SurfaceLaw("modified")}


def _with(base: dict, **changes) -> dict:
    out = dict(base)
    out.update(changes)
    return out


#: Named law combinations: kind -> SurfaceLaw. "note" is the note's theory (p. 5).
PRESETS = {
    "note": _NOTE,
    "modified": {k: SurfaceLaw("modified") for k in KINDS},
    "tangent_cone": _with(_NOTE, frustum=SurfaceLaw("tangent_cone"),
                          afterbody_frustum=SurfaceLaw("tangent_cone")),
    "tangent_wedge": _with(_NOTE, frustum=SurfaceLaw("tangent_wedge"),
                           afterbody_frustum=SurfaceLaw("tangent_wedge")),
    "prandtl_meyer": {k: SurfaceLaw(v.windward, "prandtl_meyer") for k, v in _NOTE.items()},
    "base_pressure": _with(_NOTE, flat=SurfaceLaw("modified", "base_pressure", "base_pressure"),
                           afterbody_frustum=SurfaceLaw("impact", "base_pressure",
                                                        "base_pressure"),
                           afterbody_flat=SurfaceLaw("modified", "base_pressure",
                                                     "base_pressure")),
    "modified_pm_base": {"nose": SurfaceLaw("modified", "prandtl_meyer"),
                         "frustum": SurfaceLaw("modified", "prandtl_meyer"),
                         "flat": SurfaceLaw("modified", "base_pressure", "base_pressure"),
                         "afterbody_frustum": SurfaceLaw("modified", "base_pressure",
                                                         "base_pressure"),
                         "afterbody_flat": SurfaceLaw("modified", "base_pressure",
                                                      "base_pressure")},
}


@dataclass(frozen=True)
class LawSet:
    """One :class:`SurfaceLaw` per surface kind, with the free stream they are evaluated for.

    Attributes
    ----------
    mach, gamma : float
        Free-stream Mach number (> 1) and ratio of specific heats (> 1); they set Cp,max,
        the tangent-cone/wedge and Prandtl-Meyer pressures and the vacuum limit.
    nose, frustum, flat, afterbody_frustum, afterbody_flat : SurfaceLaw
        The law of each kind (:data:`KINDS`); defaults are the note's (p. 5).
    name : str
        Label for tables and figures.
    detached : str
        Tangent laws above detachment (:data:`DETACHED_RULES`): ``"bridge"`` (continuous,
        linear in ``sin^2 delta`` to Cp,max at 90 deg) or ``"modified"``.

    Raises
    ------
    ValueError
        For M <= 1, gamma <= 1, or a law not allowed on its kind (:data:`ALLOWED`).
    """

    mach: float
    gamma: float
    nose: SurfaceLaw = _NOTE["nose"]
    frustum: SurfaceLaw = _NOTE["frustum"]
    flat: SurfaceLaw = _NOTE["flat"]
    afterbody_frustum: SurfaceLaw = _NOTE["afterbody_frustum"]
    afterbody_flat: SurfaceLaw = _NOTE["afterbody_flat"]
    name: str = "custom"
    detached: str = "bridge"

    def __post_init__(self):
        check_choice("LawSet.detached", self.detached, DETACHED_RULES)
        for name in ("mach", "gamma"):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or np.ndim(value) != 0:
                raise ValueError(f"LawSet.{name} must be a single number (one free stream "
                                 f"per LawSet), got {value!r:.80}")
        check_greater("mach", self.mach, 1.0)
        check_greater("gamma", self.gamma, 1.0)
        for kind in KINDS:
            law = getattr(self, kind)
            if not isinstance(law, SurfaceLaw):
                raise ValueError(f"LawSet.{kind} must be a SurfaceLaw, got {law!r}")
            for part, allowed in zip(("windward", "leeward", "wake"), ALLOWED[kind],
                                     strict=True):
                value = getattr(law, part)
                if value not in allowed:
                    raise ValueError(f"{part} law {value!r} is not allowed on surface kind "
                                     f"{kind!r}; allowed: {allowed}")

    @classmethod
    def preset(cls, name: str, mach: float, gamma: float, detached: str = "bridge") -> LawSet:
        """A named combination of :data:`PRESETS` (``"note"`` is the note's theory, p. 5)."""
        check_choice("preset", name, tuple(PRESETS))
        return cls(float(mach), float(gamma), name=name, detached=detached, **PRESETS[name])

    @classmethod
    def note(cls, mach: float, gamma: float) -> LawSet:
        """The note's combination (p. 5); the default of every kind."""
        return cls.preset("note", mach, gamma)

    def law(self, kind: str) -> SurfaceLaw:
        """The :class:`SurfaceLaw` of ``kind`` (one of :data:`KINDS`)."""
        check_choice("kind", kind, KINDS)
        return getattr(self, kind)

    @property
    def cp_max(self) -> float:
        """Cp,max(M, gamma), the stagnation coefficient of the modified law."""
        return float(_cp_max(self.mach, self.gamma))

    def is_newtonian(self, kind: str) -> bool:
        """True if ``kind`` uses a ``K sin^2`` law with the Newtonian shadow (closed forms)."""
        law = self.law(kind)
        return law.windward in ("impact", "modified") and law.leeward == "zero"

    def coefficient(self, kind: str) -> float:
        """``K`` of ``Cp = K sin^2 delta`` for an impact/modified windward law of ``kind``."""
        law = self.law(kind)
        if law.windward not in ("impact", "modified"):
            raise ValueError(f"surface kind {kind!r} uses {law.windward!r}, not a K sin^2 law")
        return 2.0 if law.windward == "impact" else self.cp_max

    def describe(self) -> dict:
        """``{kind: "windward / leeward / wake"}`` for tables."""
        return {f.name: f"{getattr(self, f.name).windward} / {getattr(self, f.name).leeward}"
                        f" / {getattr(self, f.name).wake}"
                for f in fields(self) if f.name in KINDS}


def _base_cp(laws: LawSet) -> float:
    ratio = float(baseflow.base_pressure_ratio_high_mach(laws.mach, laws.gamma))
    return (ratio - 1.0) / (0.5 * laws.gamma * laws.mach**2)


#: Round-off allowed beyond |sin(delta)| = 1 (a dot product of unit vectors), then clipped.
SIN_TOLERANCE = 1e-9


def _sines(sin_delta, lower, upper):
    """``sin_delta`` as floats clipped to [lower, upper]; ValueError beyond [-1, 1].

    Values a round-off beyond +-1 (:data:`SIN_TOLERANCE`) are clipped; a larger one is no
    sine, and clipping it would hide an error. NaN passes through.
    """
    s = np.asarray(sin_delta, dtype=float)
    beyond = np.abs(s) > 1.0 + SIN_TOLERANCE
    if np.any(beyond):
        raise ValueError(f"sin_delta must be in [-1, 1], got {s[beyond].ravel()[0]}")
    return np.clip(s, lower, upper)


def _check_laws(laws) -> None:
    if not isinstance(laws, LawSet):
        raise ValueError(f"laws must be a LawSet (e.g. LawSet.note(mach, gamma)), got "
                         f"{type(laws).__name__} {laws!r:.60}")


def windward_cp(law: str, sin_delta, laws: LawSet):
    """Cp of a windward law at ``sin(delta) >= 0`` (array), for the free stream of ``laws``.

    ``"impact"`` and ``"modified"`` are ``K * s * s`` (the panel's and the exact theory's
    expression, so the note's default is reproduced to the last bit).
    """
    check_choice("windward law", law, WINDWARD_LAWS)
    _check_laws(laws)
    s = _sines(sin_delta, 0.0, 1.0)
    if law == "impact":
        return 2.0 * s * s
    k = laws.cp_max
    if law == "modified":
        return k * s * s
    delta = np.arcsin(s)
    pressure = li.tangent_cone_cp if law == "tangent_cone" else li.tangent_wedge_cp
    top = (li.max_cone_angle if law == "tangent_cone" else li.max_wedge_angle)(laws.mach,
                                                                              laws.gamma)
    attached = pressure(np.minimum(delta, top), laws.mach, laws.gamma)
    if laws.detached == "modified":
        beyond = k * s * s
    else:
        at_top = float(pressure(top, laws.mach, laws.gamma))
        s2_top = np.sin(top) ** 2
        beyond = at_top + (k - at_top) * (s * s - s2_top) / (1.0 - s2_top)
    return np.where(delta <= top, attached, beyond)


def leeward_cp(law: str, sin_delta, laws: LawSet):
    """Cp of a leeward law at ``sin(delta) <= 0`` (array), for the free stream of ``laws``."""
    check_choice("leeward law", law, LEEWARD_LAWS)
    _check_laws(laws)
    s = _sines(sin_delta, -1.0, 0.0)
    if law == "zero":
        return np.zeros_like(s)
    if law == "vacuum":
        return np.full_like(s, li.vacuum_cp(laws.mach, laws.gamma))
    if law == "base_pressure":
        return np.full_like(s, _base_cp(laws))
    return li.prandtl_meyer_cp(-np.arcsin(s), laws.mach, laws.gamma)


def wake_cp(law: str, shape, laws: LawSet):
    """Cp of a wake law (hidden faces that face the flow): a constant array of ``shape``."""
    check_choice("wake law", law, WAKE_LAWS)
    if law == "zero":
        return np.zeros(shape)
    value = li.vacuum_cp(laws.mach, laws.gamma) if law == "vacuum" else _base_cp(laws)
    return np.full(shape, value, dtype=float)


def surface_cp(sin_delta, kinds, wetted, laws: LawSet):
    """Pressure coefficient of every face from its inclination, kind and visibility.

    The interface of the panel method's pressure step: with the panel's
    ``s = -V_hat . n`` (shape (k, m) for k angles and m faces, or (m,)), the face kinds
    (:func:`panel_kinds`, shape (m,)) and the panel's wetted mask (facing the flow *and* not
    hidden, same shape as ``s``), each face gets

    - ``windward(s)`` where ``wetted``;
    - ``leeward(s)`` where ``s <= 0`` (turned away from the flow);
    - ``wake`` where ``s > 0`` but not ``wetted`` (hidden by another part).

    With :meth:`LawSet.note` this is exactly (bit for bit) the panel's current
    ``where(wet, peak * s * s, 0)``.

    Parameters
    ----------
    sin_delta : array_like, shape (k, m) or (m,)
        Sine of the local inclination, ``-V_hat . n``.
    kinds : array_like of str, shape (m,)
        Surface kind of each face (:data:`KINDS`).
    wetted : array_like of bool, same shape as ``sin_delta``
        Faces loaded by the free stream (facing it and visible).
    laws : LawSet
        The law of each kind and the free stream.

    Returns
    -------
    numpy.ndarray
        Cp, same shape as ``sin_delta``.
    """
    _check_laws(laws)
    s = np.asarray(sin_delta, dtype=float)
    _sines(s, -1.0, 1.0)
    kinds = np.asarray(kinds).astype(str)
    wet = np.asarray(wetted, dtype=bool)
    if wet.shape != s.shape:
        raise ValueError(f"wetted must have the shape of sin_delta {s.shape}, got {wet.shape}")
    if kinds.shape != s.shape[-1:]:
        raise ValueError(f"kinds must have shape ({s.shape[-1]},), got {kinds.shape}")
    bad = ~np.isin(kinds, KINDS)
    if np.any(bad):
        raise ValueError(f"kinds must be in {KINDS}, got {kinds[bad][0]!r}")
    cp = np.zeros_like(s)
    lee = s <= 0.0
    hidden = ~lee & ~wet
    for kind in KINDS:
        on_kind = kinds == kind  # per face; compare the strings once, not per angle
        if not np.any(on_kind):
            continue
        here = np.broadcast_to(on_kind, s.shape)
        law = laws.law(kind)
        sel = here & wet
        if law.windward in ("impact", "modified"):
            peak = laws.coefficient(kind)
            cp = np.where(sel, peak * s * s, cp)
        elif np.any(sel):
            cp[sel] = windward_cp(law.windward, s[sel], laws)
        sel = here & lee
        if law.leeward != "zero" and np.any(sel):
            cp[sel] = leeward_cp(law.leeward, s[sel], laws)
        sel = here & hidden
        if law.wake != "zero" and np.any(sel):
            cp[sel] = wake_cp(law.wake, int(np.count_nonzero(sel)), laws)
    return cp


def surface_cp_fraction(sin_delta, kinds, visible_fraction, laws: LawSet):
    """:func:`surface_cp` for faces that are partly visible (sub-sampled shadowing).

    A face that faces the flow with a fraction ``f`` of its area visible carries
    ``f windward(s) + (1 - f) wake`` (the area-weighted mean of its lit and hidden parts);
    faces with ``s <= 0`` carry their leeward law whatever ``f``. ``f`` = 1 or 0 everywhere
    gives :func:`surface_cp` with ``wetted = s > 0`` or ``wetted = False``.

    Parameters
    ----------
    sin_delta : array_like, shape (k, m) or (m,)
        ``-V_hat . n`` per face (and angle).
    kinds : array_like of str, shape (m,)
    visible_fraction : array_like, same shape as ``sin_delta``
        Visible area fraction of each face, in [0, 1].
    laws : LawSet
    """
    s = np.asarray(sin_delta, dtype=float)
    f = np.asarray(check_range("visible_fraction", visible_fraction, 0.0, 1.0), dtype=float)
    if f.shape != s.shape:
        raise ValueError(f"visible_fraction must have the shape of sin_delta {s.shape}, "
                         f"got {f.shape}")
    lit = surface_cp(s, kinds, s > 0.0, laws)
    hidden = surface_cp(s, kinds, np.zeros(s.shape, dtype=bool), laws)
    return np.where(s > 0.0, f * lit + (1.0 - f) * hidden, lit)


def panel_kinds(law_labels, component, normal):
    """Surface kinds of panel faces from the mesh labels (``trailblazer.geometry.mesh``).

    Faces of the body's components (:data:`BODY_COMPONENTS`: ``"nose"``, ``"cone"``,
    ``"base"`` as :func:`trailblazer.geometry.mesh.revolve` labels them, or ``"body"``) are
    ``"frustum"`` where the mesh law is ``"impact"``,
    ``"nose"`` where it is ``"modified"`` and the normal points forward (``n_x < 0``), and
    ``"flat"`` otherwise (the base); faces of any other component are
    ``"afterbody_frustum"`` (law ``"impact"``) or ``"afterbody_flat"`` (``"modified"``).

    Parameters
    ----------
    law_labels, component : array_like of str, shape (m,)
        ``FaceGeometry.law`` and ``FaceGeometry.component`` of the panel method.
    normal : array_like, shape (m, 3)
        Outward unit normals (body axes, x aft).
    """
    law_labels = np.asarray(law_labels).astype(str)
    component = np.asarray(component).astype(str)
    normal = np.asarray(normal, dtype=float)
    if law_labels.shape != component.shape or normal.shape != law_labels.shape + (3,):
        raise ValueError(f"law_labels {law_labels.shape}, component {component.shape} and "
                         f"normal {normal.shape} must be (m,), (m,) and (m, 3)")
    bad = ~np.isin(law_labels, ("impact", "modified"))
    if np.any(bad):
        raise ValueError(f"law_labels must be 'impact' or 'modified', got {law_labels[bad][0]!r}")
    body = np.isin(component, BODY_COMPONENTS)
    impact = law_labels == "impact"
    return np.where(body, np.where(impact, "frustum",
                                   np.where(normal[:, 0] < 0.0, "nose", "flat")),
                    np.where(impact, "afterbody_frustum", "afterbody_flat"))
