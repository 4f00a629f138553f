"""How far standard pressure laws move the body-alone theory toward the trends the note states.

The note compares its lost measurements with one law (p. 5) and states in words where they
leave it (p. 7-8): the CN slope at alpha = 0 is about 50 % (model 1) and 60 % (model 2) below
theory (:func:`trailblazer.note.conditions.cn_slope_below_theory`); the theory overestimates
the negative Cm slope near alpha = 0 for model 1; the pitch-up of the basic body between 60
and 90 deg is not predicted. This module evaluates the exact body-alone theory under each
law combination of :data:`trailblazer.aero.pressure_laws.PRESETS`
(:func:`trailblazer.aero.body_laws.sphere_cone_laws`) and measures each statement:

- the CN and Cm slopes at alpha = 0 (quadratic through 0, 0.01, 0.02 deg, as notebook 07),
  their change from the note's theory in percent, and the part of the stated CN deficit that
  the change explains, ``(1 - slope_law / slope_note) / below`` (1 = all of it; negative =
  the law moves away from the measurement);
- the pitch-up: interior local maxima of Cm between 60 and 90 deg on a 0.25-deg table (the
  definition of notebook 07), the angle of the Cm minimum (bounded search), and Cm at 60,
  75 and 90 deg.

The afterbody configurations have no closed form: :func:`panel_by_law` runs the panel method
of :mod:`trailblazer.aero.panel` under every law (one ray casting for all of them,
:func:`trailblazer.aero.panel.coefficients_by_law`), and :func:`panel_spread` gives the
smallest and largest coefficient over the laws at each angle, the theory-spread band of
Figs. 5-7 (notebook 07).

Air only (M 6.8, gamma 1.4, p. 4): the note's statements concern its figures, whose full
angle range was tested in air.
"""

from __future__ import annotations

import numpy as np

from trailblazer.aero import panel
from trailblazer.aero.body_laws import sphere_cone_laws
from trailblazer.aero.newtonian import impact_cp
from trailblazer.aero.pressure_laws import PRESETS, LawSet, wake_cp
from trailblazer.aero.stability import local_maxima_deg, search_maximum, slope_per_rad
from trailblazer.flow import local_inclination
from trailblazer.geometry.mesh import PANEL_MESH
from trailblazer.note import bodies, conditions
from trailblazer.validate import check_choice

__all__ = ["LAW_NAMES", "LAW_LABELS", "laws", "coefficients", "slopes", "pitch_up",
           "law_effects", "effect_sentence", "flow_limits", "panel_by_law", "panel_spread",
           "afterbody_effects"]

#: Law combinations compared, the note's first.
LAW_NAMES = tuple(PRESETS)

#: Short labels for figures and tables.
LAW_LABELS = {
    "note": "note's law (impact on cone, modified on nose and base, 0 in shadow)",
    "modified": "modified Newtonian everywhere",
    "tangent_cone": "tangent cone on the frustum",
    "tangent_wedge": "tangent wedge on the frustum",
    "prandtl_meyer": "note's + Prandtl-Meyer expansion on leeward surfaces",
    "base_pressure": "note's + base pressure Cp = -1/M^2",
    "modified_pm_base": "modified + Prandtl-Meyer + base pressure",
}

_FINE = np.array([0.0, 0.01, 0.02])


def laws(name: str, medium: str = "air") -> LawSet:
    """The law combination ``name`` for the note's test medium (p. 4)."""
    check_choice("law", name, LAW_NAMES)
    m = conditions.medium(medium)
    return LawSet.preset(name, m.mach, m.gamma)


def coefficients(model: str, name: str, alpha_deg, medium: str = "air"):
    """Body-alone coefficients of ``model`` under law ``name`` about the Table I c.g."""
    check_choice("model", model, bodies.MODELS)
    return sphere_cone_laws(bodies.body(model), alpha_deg, laws=laws(name, medium),
                            moment_center_x=bodies.moment_center_x(model))


def slopes(model: str, name: str, medium: str = "air") -> tuple[float, float]:
    """``(dCN/dalpha, dCm/dalpha)`` at alpha = 0, per radian."""
    r = coefficients(model, name, _FINE, medium)
    return slope_per_rad(r.alpha_deg, r.CN), slope_per_rad(r.alpha_deg, r.Cm)


def pitch_up(model: str, name: str, medium: str = "air") -> dict:
    """Measures of a pitch-up between 60 and 90 deg (p. 8) under law ``name``.

    Returns ``{"local_maxima_60_90_deg": [...], "pitch_up_60_90_deg": bool,
    "alpha_cm_min_deg", "cm_min", "cm_at_60", "cm_at_75", "cm_at_90"}``.
    """
    grid = np.arange(50.0, 100.0 + 1e-9, 0.25)
    r = coefficients(model, name, grid, medium)
    humps = local_maxima_deg(grid, r.Cm, 60.0, 90.0)
    a_min, neg_min = search_maximum(lambda a: -coefficients(model, name, a, medium).Cm,
                                    60.0, 100.0, 1.0, xatol_deg=1e-3)
    at = {a: float(r.Cm[np.isclose(grid, a)][0]) for a in (60.0, 75.0, 90.0)}
    return {"local_maxima_60_90_deg": humps, "pitch_up_60_90_deg": bool(humps),
            "alpha_cm_min_deg": a_min, "cm_min": -neg_min,
            "cm_at_60": at[60.0], "cm_at_75": at[75.0], "cm_at_90": at[90.0]}


def law_effects(model: str, name: str, medium: str = "air") -> dict:
    """What law ``name`` changes in the three stated trends, against the note's law.

    Returns
    -------
    dict
        ``cn_slope_per_rad``, ``cm_slope_per_rad``; ``cn_slope_change_percent`` and
        ``cm_slope_change_percent`` (100 (law / note - 1), so a negative CN change lowers the
        slope toward the measurement); ``stated_cn_slope_below_theory`` (0.50 / 0.60);
        ``cn_deficit_explained_fraction`` = ``-cn_slope_change_percent / 100 / below``;
        ``cm_slope_magnitude_change_percent`` (negative = less negative slope, toward the
        note's remark for model 1); the :func:`pitch_up` measures and their changes from the
        note's law (``alpha_cm_min_shift_deg``, ``cm_at_75_change``).
    """
    cn, cm = slopes(model, name, medium)
    cn0, cm0 = slopes(model, "note", medium)
    below = conditions.cn_slope_below_theory(model)
    change = 100.0 * (cn / cn0 - 1.0)
    up = pitch_up(model, name, medium)
    up0 = up if name == "note" else pitch_up(model, "note", medium)
    return {
        "law": name, "label": LAW_LABELS[name], "medium": medium,
        "cn_slope_per_rad": cn, "cm_slope_per_rad": cm,
        "cn_slope_change_percent": change,
        "stated_cn_slope_below_theory": below,
        "cn_deficit_explained_fraction": -change / 100.0 / below + 0.0,  # no -0.0
        "cm_slope_change_percent": 100.0 * (cm / cm0 - 1.0),
        "cm_slope_magnitude_change_percent": 100.0 * (abs(cm) / abs(cm0) - 1.0),
        **up,
        "alpha_cm_min_shift_deg": up["alpha_cm_min_deg"] - up0["alpha_cm_min_deg"],
        "cm_at_75_change": up["cm_at_75"] - up0["cm_at_75"],
    }


def effect_sentence(effect: dict) -> str:
    """One sentence on what a law does to the CN slope at alpha = 0, against the note's words.

    Parameters
    ----------
    effect : dict
        One :func:`law_effects` result (its ``law``, ``cn_slope_per_rad``,
        ``cn_slope_change_percent``, ``cn_deficit_explained_fraction`` and
        ``stated_cn_slope_below_theory``).

    Returns
    -------
    str
        For the note's law the reference slope, per rad, and the stated deficit (p. 7);
        for another law how far, in per cent, it lowers or raises the slope and which part
        of the stated deficit that explains (or moves away from the measurement by).
    """
    n, below = effect["law"], effect["stated_cn_slope_below_theory"]
    change, part = effect["cn_slope_change_percent"], effect["cn_deficit_explained_fraction"]
    if n == "note":
        return (f"note: the reference, CN slope {effect['cn_slope_per_rad']:.4f} per rad at "
                f"alpha = 0; measured about {below:.0%} below it (p. 7)")
    if abs(change) < 1e-6:
        return (f"{n}: CN slope at alpha = 0 unchanged (near alpha = 0 the law acts on the "
                f"base alone, whose force is axial), none of the stated {below:.0%}")
    verb = "lowers" if change < 0 else "raises"
    toward = "explaining" if change < 0 else "moving away from the measurement by"
    return (f"{n}: {verb} the CN slope at alpha = 0 by {abs(change):.1f} %, {toward} "
            f"{abs(part):.0%} of the stated {below:.0%}")


def flow_limits(medium: str = "air") -> dict:
    """The flow limits behind the laws, at the test medium's Mach number and gamma.

    Parameters
    ----------
    medium : {"air", "helium"}
        Test medium of :func:`trailblazer.note.conditions.medium` (its Mach number, gamma).

    Returns
    -------
    dict
        ``cp_max`` (stagnation Cp behind a normal shock, the note's law); the largest
        attached cone and wedge angles and the largest Prandtl-Meyer turn to vacuum,
        ``max_cone_angle_deg``, ``max_wedge_angle_deg``, ``max_expansion_turn_deg`` (deg);
        ``vacuum_cp`` and ``base_cp`` = -1/M^2; the surface inclination above which the
        impact law 2 sin^2 exceeds ``cp_max`` (``impact_exceeds_stagnation_above_deg``)
        and the angle of attack at which the 9-deg cone's windward generator reaches it
        (``impact_exceeds_stagnation_alpha_deg``), deg; Cp of that cone at alpha = 0 by
        Taylor-Maccoll, tangent wedge, impact and modified Newtonian (``cone_cp_*``).
    """
    fluid = conditions.medium(medium)
    mach, gamma = fluid.mach, fluid.gamma
    half_angle = bodies.body("model1").half_angle_deg
    note_laws = laws("note", medium)
    cp_max = note_laws.cp_max
    sin_half = np.sin(np.radians(half_angle))
    return {
        "cp_max": cp_max,
        "max_cone_angle_deg": np.degrees(local_inclination.max_cone_angle(mach, gamma)),
        "max_wedge_angle_deg": np.degrees(local_inclination.max_wedge_angle(mach, gamma)),
        "max_expansion_turn_deg": np.degrees(local_inclination.max_expansion_turn(mach, gamma)),
        "vacuum_cp": local_inclination.vacuum_cp(mach, gamma),
        "base_cp": float(wake_cp("base_pressure", (), note_laws)),   # -1/M^2 (1 - g/2 rule)
        "impact_exceeds_stagnation_above_deg": np.degrees(np.arcsin(np.sqrt(cp_max / 2.0))),
        "impact_exceeds_stagnation_alpha_deg": (np.degrees(np.arcsin(np.sqrt(cp_max / 2.0)))
                                                - half_angle),
        "cone_cp_taylor_maccoll": local_inclination.tangent_cone_cp(np.radians(half_angle),
                                                                   mach, gamma),
        "cone_cp_wedge": local_inclination.tangent_wedge_cp(np.radians(half_angle), mach,
                                                           gamma),
        "cone_cp_impact": float(impact_cp(sin_half, 2.0)),
        "cone_cp_modified": float(impact_cp(sin_half, cp_max)),
    }


def panel_by_law(model: str, configuration: str, alpha_deg, *, mesh=PANEL_MESH,
                 geometry=None, medium: str = "air") -> dict:
    """Panel coefficients of a configuration under every law of :data:`LAW_NAMES`.

    Parameters
    ----------
    model : {"model1", "model2"}
    configuration : {"body", "nozzle", "nozzle_antenna"}
    alpha_deg : float or array_like
        Angles of attack, deg, in [0, 180].
    mesh : (int, int)
        ``(n_around, n_along)`` of :func:`trailblazer.note.bodies.configuration_mesh`
        (default the figure mesh, :data:`trailblazer.geometry.mesh.PANEL_MESH`).
    geometry : trailblazer.aero.panel.FaceGeometry, optional
        The configuration's faces, if already built (then ``mesh`` is not used).
    medium : str
        Test medium (p. 4).

    Returns
    -------
    dict
        law name -> :func:`trailblazer.aero.panel.coefficients` result, about the Table I
        c.g., base area and diameter.
    """
    check_choice("model", model, bodies.MODELS)
    if geometry is None:
        geometry = panel.face_geometry(bodies.configuration_mesh(model, configuration, *mesh))
    body = bodies.body(model)
    return panel.coefficients_by_law(geometry, alpha_deg,
                                     {n: laws(n, medium) for n in LAW_NAMES},
                                     bodies.moment_center_x(model), body.base_area,
                                     body.base_diameter)


def panel_spread(model: str, configuration: str, alpha_deg, *, mesh=PANEL_MESH,
                 geometry=None, medium: str = "air") -> dict:
    """Smallest and largest panel coefficient over the laws at each angle (a theory spread).

    Arguments as :func:`panel_by_law`. Returns ``{"alpha_deg", "CN_min", "CN_max",
    "CA_min", "CA_max", "Cm_min", "Cm_max"}`` (arrays over alpha; each coefficient's
    extremes separately, so one row need not be one law) and ``"by_law"``, the
    :func:`panel_by_law` results.
    """
    alpha = np.atleast_1d(np.asarray(alpha_deg, dtype=float))
    by_law = panel_by_law(model, configuration, alpha, mesh=mesh, geometry=geometry,
                          medium=medium)
    out = {"alpha_deg": alpha}
    for q in ("CN", "CA", "Cm"):
        stack = np.array([by_law[n][q] for n in LAW_NAMES])
        out[f"{q}_min"], out[f"{q}_max"] = stack.min(axis=0), stack.max(axis=0)
    out["by_law"] = by_law
    return out


def afterbody_effects(model: str, ca_alpha_deg: float, *, mesh=PANEL_MESH,
                      peak_range_deg=(60.0, 100.0), step_deg: float = 1.0,
                      medium: str = "air") -> dict:
    """What each law does to the afterbody effects the note states (p. 7), panel method.

    The note's two statements on the configurations in air: the nozzle and antenna raise the
    maximum CN (by about 10 % for model 1 and 6 % for model 2,
    :func:`trailblazer.note.conditions.cn_peak_statement`), and near 180 deg ``|CA|`` is largest
    for the body alone, smallest with the nozzle and between with nozzle and antenna.

    Parameters
    ----------
    model : {"model1", "model2"}
    ca_alpha_deg : float
        Angle of the ``|CA|`` ordering, deg (the note's: 180 for model 1, 174 for model 2).
    mesh : (int, int)
        Panel mesh (default the figure mesh).
    peak_range_deg : (float, float)
        Range scanned for the maximum CN, deg.
    step_deg : float
        Scan step, deg: the maxima are the largest values on that grid (not refined).
    medium : str
        Test medium (p. 4).

    Returns
    -------
    dict
        law name -> ``{"cn_max_body", "alpha_cn_max_body_deg", "cn_max_nozzle_antenna",
        "alpha_cn_max_nozzle_antenna_deg", "cn_max_increase_percent",
        "abs_ca": {configuration: abs(CA) at ca_alpha_deg}}``.
    """
    lo, hi = peak_range_deg
    grid = np.arange(lo, hi + 0.5 * step_deg, step_deg)
    alpha = np.append(grid, float(ca_alpha_deg))
    runs = {c: panel_by_law(model, c, alpha, mesh=mesh, medium=medium)
            for c in ("body", "nozzle_antenna")}
    # the nozzle only enters the |CA| ordering: its last angle alone
    runs["nozzle"] = panel_by_law(model, "nozzle", alpha[-1:], mesh=mesh, medium=medium)
    runs = {c: runs[c] for c in ("body", "nozzle", "nozzle_antenna")}
    out = {}
    for name in LAW_NAMES:
        entry = {}
        for c in ("body", "nozzle_antenna"):
            cn = runs[c][name]["CN"][:-1]
            k = int(np.argmax(cn))
            entry[f"cn_max_{c}"] = float(cn[k])
            entry[f"alpha_cn_max_{c}_deg"] = float(grid[k])
        entry["cn_max_increase_percent"] = 100.0 * (entry["cn_max_nozzle_antenna"]
                                                    / entry["cn_max_body"] - 1.0)
        entry["abs_ca"] = {c: abs(float(runs[c][name]["CA"][-1])) for c in runs}
        out[name] = entry
    return out
