"""The note's aerodynamic statements of Figs. 5-8 (pp. 6-8) computed by our theory.

Two sources, both Newtonian:

- the exact body-alone theory (:func:`trailblazer.aero.newtonian.sphere_cone_coefficients`)
  in air and helium: slopes at alpha = 0, centre of pressure, maximum CN, trims, pitch-up;
- the panel method (:mod:`trailblazer.aero.panel`) of the three tested configurations in
  air: maxima, trims, where the afterbodies begin to matter, the ``|CA|`` orderings near
  180 deg and the antenna onset.

:func:`body_alone_summary` and :func:`panel_summary` return the dicts that notebook 07 saves
as its results (the keys the claims register points at), :func:`model_results` puts them
together for one model and :func:`prose_values` picks the numbers its text quotes;
:class:`PanelSweep` caches the panel coefficients so that the searches and the plotted curves
share their points.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from trailblazer.aero import panel
from trailblazer.aero.newtonian import PressureLaw, sphere_cone_coefficients
from trailblazer.aero.stability import (
    center_of_pressure_over_diameter,
    cn_max,
    local_maxima_deg,
    order_by_magnitude,
    search_first_exceedance_deg,
    search_maximum,
    search_trims,
    slope_per_rad,
    trim_points,
)
from trailblazer.note import bodies, conditions

__all__ = ["CONFIGURATIONS", "SCAN_STEP_DEG", "CA_TIE_RTOL", "EFFECT_THRESHOLD", "PanelSweep",
           "ca_order_angles_deg",
           "body_alone_summary", "air_extras", "panel_summary", "model_results",
           "ORDER_WORDS", "ordering_in_words", "prose_values"]

CONFIGURATIONS = bodies.CONFIGURATIONS
#: Bracket of the maximum-CN searches, deg (the maxima lie near 75-90 deg, p. 7).
CN_MAX_BRACKET_DEG = (30.0, 130.0)
#: Scan step of the maximum, onset and trim searches, deg: each search then refines its
#: bracket by Brent's method, so the step only has to separate neighbouring features.
SCAN_STEP_DEG = 2.0
#: ``|CA|`` values closer than this (relative) are tied in the orderings at 180 / 174 deg
#: (claims C45, C46): the old centroid shadow rule moved the nozzle's ``|CA|`` at 180 deg by up
#: to about 7 % between meshes (24 x 12 to 144 x 72); the converged rule ties body and nozzle
#: to 1e-6, where the exact Newtonian values are equal, and the tolerance is kept as a margin.
CA_TIE_RTOL = 0.05


def ca_order_angles_deg() -> tuple[float, ...]:
    """The angles of the note's ``|CA|`` orderings, model 1's then model 2's, deg (p. 7)."""
    return tuple(conditions.ca_order_alpha_deg(m) for m in ("model1", "model2"))
#: A coefficient difference below this is taken as "not measurable" when locating where the
#: afterbodies begin to matter in the panel method (our choice, stated in the results).
EFFECT_THRESHOLD = 0.02


@dataclass
class PanelSweep:
    """Panel coefficients of one model's three configurations in one medium, cached.

    Parameters
    ----------
    model : {"model1", "model2"}
    faces : dict
        ``{configuration: FaceGeometry}`` (:func:`trailblazer.aero.faces.face_geometry`).
    cp_max : float
        Modified-Newtonian stagnation coefficient of the medium.
    """

    model: str
    faces: dict
    cp_max: float
    _cache: dict = field(default_factory=dict, repr=False)

    def at(self, configuration: str, alpha_deg: float) -> tuple[float, float, float]:
        """(CN, CA, Cm) of one configuration at one angle, about the Table I c.g."""
        key = (configuration, alpha_deg)
        if key not in self._cache:
            body = bodies.body(self.model)
            r = panel.coefficients(self.faces[configuration], alpha_deg, self.cp_max,
                                   bodies.moment_center_x(self.model), body.base_area,
                                   body.base_diameter)
            self._cache[key] = (r["CN"], r["CA"], r["Cm"])
        return self._cache[key]

    def curve(self, configuration: str, quantity: str):
        """``alpha_deg -> array`` of ``quantity`` (``"CN"``, ``"CA"`` or ``"Cm"``)."""
        k = ("CN", "CA", "Cm").index(quantity)
        return lambda alpha: np.array([self.at(configuration, float(a))[k]
                                       for a in np.atleast_1d(alpha)])


def _trim_lists(trims) -> dict:
    return {"trim_angles_deg": [t.alpha_deg for t in trims if not t.neutral],
            "stable_trim_angles_deg": [t.alpha_deg for t in trims if t.stable],
            "neutral_trim_ranges_deg": [[t.alpha_deg, t.alpha_end_deg]
                                        for t in trims if t.neutral]}


def body_alone_summary(model: str, law: PressureLaw, table, near_zero, *, search: bool,
                       scan_step_deg: float) -> dict:
    """The body-alone statements of one model in one medium, exact Newtonian theory.

    Parameters
    ----------
    model : {"model1", "model2"}
    law : PressureLaw
        The medium's law (:meth:`~trailblazer.aero.newtonian.PressureLaw.note`).
    table : Coefficients
        The theory on the medium's angle grid (air 0-180 deg, helium 0-56 deg).
    near_zero : Coefficients
        The theory at 0, 0.01 and 0.02 deg (slopes at alpha = 0).
    search : bool
        Locate the maximum of CN by a scan-and-refine search on the exact theory (air);
        otherwise take it from ``table`` (helium, whose grid stops at 56 deg).
    scan_step_deg : float
        Scan step of that search, deg.

    Returns
    -------
    dict
        ``cp_max``, ``cn_slope_per_rad``, ``cm_slope_per_rad``, ``xcp_over_diameter_alpha0``,
        ``alpha_cn_max_deg`` / ``cn_max`` (None without an interior maximum), ``ca_alpha0``
        and the trim lists.
    """
    body, xm = bodies.body(model), bodies.moment_center_x(model)
    cn_a = slope_per_rad(near_zero.alpha_deg, near_zero.CN)
    cm_a = slope_per_rad(near_zero.alpha_deg, near_zero.Cm)
    if search:
        a_max, v_max = search_maximum(
            lambda a: sphere_cone_coefficients(body, a, law=law, moment_center_x=xm).CN,
            *CN_MAX_BRACKET_DEG, scan_step_deg, xatol_deg=1e-4)
    else:
        a_max, v_max = cn_max(table.alpha_deg, table.CN)
    interior = a_max < table.alpha_deg[-1]
    return {
        "cp_max": law.nose, "cn_slope_per_rad": cn_a, "cm_slope_per_rad": cm_a,
        "xcp_over_diameter_alpha0": bodies.moment_center_body_diameters(model) - cm_a / cn_a,
        # the helium theory stops at 56 deg (test range, p. 4): no interior maximum there
        "alpha_cn_max_deg": a_max if interior else None,
        "cn_max": v_max if interior else None,
        "ca_alpha0": float(table.CA[0]),
        **_trim_lists(trim_points(table.alpha_deg, table.Cm)),
    }


def air_extras(model: str, table) -> dict:
    """Air-only body-alone numbers: CA at 180 deg, the 60-90 deg pitch-up (p. 8), x_cp at 30."""
    humps = local_maxima_deg(table.alpha_deg, table.Cm, 60.0, 90.0)
    xcp = center_of_pressure_over_diameter(table.alpha_deg, table.CN, table.Cm,
                                           bodies.moment_center_body_diameters(model))
    return {
        "ca_alpha180": float(table.CA[-1]),
        "pitch_up_60_90_deg": bool(humps),
        "pitch_up_definition": "Cm has a local maximum between 60 and 90 deg",
        "alpha_cm_min_deg": float(table.alpha_deg[np.argmin(table.Cm)]),
        "xcp_over_diameter_alpha30": float(xcp[table.alpha_deg == 30.0][0]),
    }


def panel_summary(sweep: PanelSweep, law: PressureLaw, *, onset_limit_deg: float,
                  onset_mesh_deg: float, mesh_label: str, n_alpha_plotted: int,
                  scan_step_deg: float, effect_threshold: float, ca_tie_rtol: float) -> dict:
    """The afterbody statements of one model from the panel method (air).

    Parameters
    ----------
    sweep : PanelSweep
        The model's cached panel coefficients.
    law : PressureLaw
        The air law (for the exact body-alone comparison).
    onset_limit_deg, onset_mesh_deg : float
        Antenna onset: zero-facet-size limit and first loaded facet on this mesh, deg.
    mesh_label : str
        ``"n_around x n_along"`` of the mesh, recorded with the results.
    n_alpha_plotted : int
        Angles of the plotted sweep (recorded).
    scan_step_deg : float
        Scan step of the maximum, trim and onset searches, deg.
    effect_threshold : float
        Coefficient difference taken as "not measurable" when locating where the
        afterbodies begin to matter (our choice).
    ca_tie_rtol : float
        ``|CA|`` values closer than this (relative) are tied in the orderings at 180 / 174 deg.

    Returns
    -------
    dict
        Per configuration ``alpha_cn_max_deg``, ``cn_max`` and trims; the CN-max increase of
        the nozzle and antenna; the antenna onset; the CN and CA effect onsets; CA and its
        ordering at 180 and 174 deg; the body's largest difference from the exact theory.
    """
    m = sweep.model
    pan = {"mesh": mesh_label, "n_alpha_plotted": int(n_alpha_plotted),
           "scan_step_deg": scan_step_deg}
    for c in CONFIGURATIONS:
        a_max, v_max = search_maximum(sweep.curve(c, "CN"), *CN_MAX_BRACKET_DEG, scan_step_deg)
        trims = search_trims(sweep.curve(c, "Cm"), 0.0, 180.0, scan_step_deg, atol=1e-6)
        pan[c] = {"alpha_cn_max_deg": a_max, "cn_max": v_max, **_trim_lists(trims),
                  "stable_neutral_trim_ranges_deg": [[t.alpha_deg, t.alpha_end_deg]
                                                     for t in trims if t.neutral and t.stable]}
    pan["cn_max_increase_percent_nozzle_antenna"] = 100 * (
        pan["nozzle_antenna"]["cn_max"] / pan["body"]["cn_max"] - 1)
    pan["antenna_onset_alpha_deg"] = onset_limit_deg
    pan["antenna_onset_alpha_deg_mesh"] = onset_mesh_deg
    pan["antenna_onset_definition"] = (
        "zero-facet-size limit of the panel onset: the free-stream line grazing the base "
        "shoulder reaches the antenna lip (Configuration.physical_boundary_angle_deg('axis')); "
        "antenna_onset_alpha_deg_mesh is the first loaded facet on this mesh")
    pan["effect_threshold"] = effect_threshold
    for q, key in (("CN", "cn_afterbody_effect_onset_alpha_deg"),
                   ("CA", "ca_afterbody_effect_onset_alpha_deg")):
        pan[key] = float(np.nanmin([search_first_exceedance_deg(
            lambda a, c=c, q=q: np.abs(sweep.curve(c, q)(a) - sweep.curve("body", q)(a)),
            effect_threshold, 0.0, 180.0, scan_step_deg) for c in ("nozzle", "nozzle_antenna")]))
    pan["ca_order_tie_rtol"] = ca_tie_rtol
    for a_end in ca_order_angles_deg():
        ca_end = {c: sweep.at(c, a_end)[1] for c in CONFIGURATIONS}
        pan[f"ca_at_{a_end:g}"] = ca_end
        pan[f"abs_ca_order_at_{a_end:g}"] = order_by_magnitude(ca_end, rtol=ca_tie_rtol)
        pan[f"abs_ca_order_at_{a_end:g}_untied"] = order_by_magnitude(ca_end)
    alpha_scan = np.linspace(0.0, 180.0, 181)
    exact = sphere_cone_coefficients(bodies.body(m), alpha_scan, law=law,
                                     moment_center_x=bodies.moment_center_x(m))
    pan["body_minus_exact_max_abs"] = {
        q: float(np.max(np.abs(sweep.curve("body", q)(alpha_scan) - exact[q])))
        for q in ("CN", "CA", "Cm")}
    return pan


def model_results(model: str, laws: dict, tables: dict, near_zero: dict, sweep: PanelSweep, *,
                  onset_limit_deg: float, onset_mesh_deg: float, mesh_label: str,
                  n_alpha_plotted: int) -> dict:
    """Notebook 07's results of one model: body alone in air and helium, panel method in air.

    Parameters
    ----------
    model : {"model1", "model2"}
    laws : dict
        ``{"air": PressureLaw, "helium": PressureLaw}``, the note's laws of the two media.
    tables, near_zero : dict
        medium -> the exact theory on the medium's angle grid, and at 0, 0.01 and 0.02 deg
        (see :func:`body_alone_summary`).
    sweep : PanelSweep
        The model's panel coefficients in air.
    onset_limit_deg, onset_mesh_deg : float
        Antenna onset: zero-facet-size limit and first loaded facet on the mesh, deg.
    mesh_label : str
        ``"n_around x n_along"`` of the mesh.
    n_alpha_plotted : int
        Angles of the plotted panel sweep.

    Returns
    -------
    dict
        ``air`` (:func:`body_alone_summary` with the maximum searched, and
        :func:`air_extras`), ``helium`` (the summary on its grid, plus a ``panel`` entry: the
        helium onset is the air onset, since Newtonian shadowing is geometric and the gas
        enters only through Cp,max) and ``panel`` (:func:`panel_summary` with this module's
        scan step, effect threshold and tie tolerance).
    """
    entry = {
        "air": body_alone_summary(model, laws["air"], tables["air"], near_zero["air"],
                                  search=True, scan_step_deg=SCAN_STEP_DEG),
        "helium": body_alone_summary(model, laws["helium"], tables["helium"],
                                     near_zero["helium"], search=False,
                                     scan_step_deg=SCAN_STEP_DEG),
    }
    entry["air"].update(air_extras(model, tables["air"]))
    entry["panel"] = panel_summary(
        sweep, laws["air"], onset_limit_deg=onset_limit_deg, onset_mesh_deg=onset_mesh_deg,
        mesh_label=mesh_label, n_alpha_plotted=n_alpha_plotted, scan_step_deg=SCAN_STEP_DEG,
        effect_threshold=EFFECT_THRESHOLD, ca_tie_rtol=CA_TIE_RTOL)
    entry["helium"]["panel"] = {"antenna_onset_alpha_deg": onset_limit_deg,
                                "antenna_onset_alpha_deg_mesh": onset_mesh_deg,
                                "onset_equals_air": True}
    return entry


#: The configurations as the text of notebook 07 names them in the ``|CA|`` orderings.
ORDER_WORDS = bodies.CONFIGURATION_WORDS


def ordering_in_words(order: str) -> str:
    """An ordering such as ``"body=nozzle>nozzle_antenna"`` in words (:data:`ORDER_WORDS`).

    ``>`` and ``=`` (a tie) become ``" > "`` and ``" = "``:
    ``"body alone = with nozzle > with nozzle and antenna"``.
    """
    return " > ".join(" = ".join(ORDER_WORDS[n] for n in tie.split("="))
                      for tie in order.split(">"))


def prose_values(entry: dict) -> dict:
    """The numbers of one model's results that notebook 07's text quotes.

    Parameters
    ----------
    entry : dict
        :func:`model_results` of the model.

    Returns
    -------
    dict
        name -> value; the notebook glues each as ``<model>_<name>``: slopes at alpha = 0
        (per rad), centre of pressure (base diameters), maximum CN and its angle (deg), CA at
        0, the panel method's CN-max increase (%) and maxima, the antenna onsets (deg), the
        ``|CA|`` orderings in words (``ca_order_<angle>``), the afterbody effect onsets and
        the start of the neutral range near 180 deg (deg).
    """
    air, pan = entry["air"], entry["panel"]
    values = {
        "cn_slope": air["cn_slope_per_rad"], "cm_slope": air["cm_slope_per_rad"],
        "xcp0": air["xcp_over_diameter_alpha0"], "alpha_cn_max": air["alpha_cn_max_deg"],
        "cn_max": air["cn_max"], "ca0": air["ca_alpha0"],
        "panel_increase": pan["cn_max_increase_percent_nozzle_antenna"],
        "panel_alpha_max_na": pan["nozzle_antenna"]["alpha_cn_max_deg"],
        "panel_alpha_max_body": pan["body"]["alpha_cn_max_deg"],
        "antenna_onset": pan["antenna_onset_alpha_deg"],
        "antenna_onset_mesh": pan["antenna_onset_alpha_deg_mesh"],
    }
    for a_end in ca_order_angles_deg():
        values[f"ca_order_{a_end:g}"] = ordering_in_words(pan[f"abs_ca_order_at_{a_end:g}"])
    values["cn_effect_onset"] = pan["cn_afterbody_effect_onset_alpha_deg"]
    values["ca_effect_onset"] = pan["ca_afterbody_effect_onset_alpha_deg"]
    values["neutral_start"] = air["neutral_trim_ranges_deg"][0][0]
    return values
