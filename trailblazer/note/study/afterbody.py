"""Antenna geometry under each reading of the 19.8-deg boundary angle, and what it implies.

The afterbodies' dimensions are lost (Fig. 3 was a set of photographs); the only fact is the
physical boundary angle of about 19.8 deg (pp. 1, 5, 6, 8, 10). The register
(``data/reconstruction.csv``) holds two readings of it and four admissible lip radii:

- ``axis``: 19.8 deg is the angle of attack at which a free-stream line grazing the windward
  base shoulder first reaches the antenna lip (pp. 6, 8: "the allowable angle of attack");
- ``cone``: 19.8 deg is a turn of the shoulder flow measured from the cone surface (p. 5), so
  the free stream first reaches the lip at 19.8 - 9.0 = 10.8 deg.

Either way the skirt length follows from the lip radius (closed form,
:func:`trailblazer.note.bodies.antenna`); the skirt root, wall thickness and the nozzle are
those of ``data/afterbodies.csv``. The register's primary reading and lip radius give the
antenna of Figs. 5-8 and of every other figure; the others are its sensitivities. For each
geometry this module gives the 0-30 deg table of the motion study and the afterbody numbers
the note states: the antenna onset, the angle where the moment changes measurably, and the
rise and angle of the largest normal force (p. 7).
"""

from __future__ import annotations

import functools

import numpy as np

from trailblazer.aero import panel
from trailblazer.aero.stability import (
    order_by_magnitude,
    search_first_exceedance_deg,
    search_maximum,
    search_trims,
)
from trailblazer.flow.gasdynamics import cp_max
from trailblazer.geometry.mesh import PANEL_MESH, revolve
from trailblazer.geometry.shapes import Configuration, FlaredSkirt
from trailblazer.note import bodies, reentry
from trailblazer.note.aerodynamics import (
    CA_TIE_RTOL,
    EFFECT_THRESHOLD,
    SCAN_STEP_DEG,
    ca_order_angles_deg,
)
from trailblazer.note.conditions import medium
from trailblazer.validate import check_choice

__all__ = ["BOUNDARY_READINGS", "MEASURABLE_DIFFERENCE", "AFTERBODY_MESH", "CA_TIE_RTOL",
           "NEAR_BASE_DEG", "antenna", "configuration", "motion_table", "afterbody_outputs",
           "near_base_outputs"]

BOUNDARY_READINGS = bodies.BOUNDARY_READINGS
#: A coefficient difference below this is "not measurable" (the threshold of notebook 07).
MEASURABLE_DIFFERENCE = EFFECT_THRESHOLD
#: Mesh of the afterbody numbers: that of Figs. 5-8 (notebook 07), so that the cone reading
#: with the 0.80 R lip repeats the numbers of the claims register.
AFTERBODY_MESH = PANEL_MESH
#: Where the largest normal force is sought, deg: Newtonian maxima of these bodies lie at
#: 75-85 deg with or without afterbodies (notebook 07), the note's measured ones at 75-90.
CN_MAX_SEARCH_DEG = (50.0, 110.0)
#: Where the trims near 180 deg are sought, deg: the claims ask whether a stable trim lies
#: within 10 deg of 180 deg (C74, C75, C80, C81), so the search starts well below that.
NEAR_BASE_DEG = (150.0, 180.0)


def antenna(reading: str, lip_radius_over_base_radius: float) -> FlaredSkirt:
    """The flared skirt of ``reading`` ("axis" or "cone") with the given lip radius / R
    (:func:`trailblazer.note.bodies.antenna`, which also gives the primary one)."""
    return bodies.antenna(reading, lip_radius_over_base_radius)


def configuration(model: str, reading: str | None = None,
                  lip_radius_over_base_radius: float | None = None) -> Configuration:
    """Body of ``model`` with the nozzle and, when ``reading`` is given, the reading's antenna."""
    check_choice("model", model, reentry.MODELS)
    base = bodies.configuration(model, "nozzle")
    if reading is None:
        return base
    with bodies.afterbody_rows():   # name data/afterbodies.csv when no shape results
        return Configuration(base.body, base.nozzle,
                             antenna(reading, lip_radius_over_base_radius))


@functools.cache
def motion_table(model: str, reading: str | None = None,
                 lip_radius_over_base_radius: float | None = None, n_around: int = 96,
                 n_along: int = 48) -> dict:
    """0-30 deg panel table (:func:`trailblazer.note.reentry.theory_aero_table`) of a geometry.

    Model 1 flies with nozzle and antenna (``reading`` and lip radius required), model 2 with
    the nozzle only (p. 9, Fig. 10; ``reading`` ignored).
    """
    if model == "model2":
        return reentry.theory_aero_table(model, n_around=n_around, n_along=n_along)
    geometry = configuration(model, reading, lip_radius_over_base_radius)
    return reentry.theory_aero_table(model, geometry=geometry, n_around=n_around,
                                     n_along=n_along)


@functools.cache
def _faces(model, reading, lip, n_around, n_along):
    geometry = configuration(model, reading, lip) if reading != "body" else \
        bodies.configuration(model, "body")
    return panel.face_geometry(revolve(geometry, n_around, n_along))


@functools.cache
def _coefficients(model, which, lip, alpha, n_around, n_along):
    """(CN, CA, Cm) of one configuration at one angle, air; cached for the whole process, so
    the body alone and the nozzle, the same for every antenna, are computed once per worker."""
    body = bodies.body(model)
    air = medium("air")
    faces = _faces(model, which, lip, n_around, n_along)
    r = panel.coefficients(faces, alpha, float(cp_max(air.mach, air.gamma)),
                           bodies.moment_center_x(model), body.base_area, body.base_diameter)
    return float(r["CN"]), float(r["CA"]), float(r["Cm"])


def afterbody_outputs(model: str, reading: str, lip_radius_over_base_radius: float, *,
                      mesh: tuple[int, int] = AFTERBODY_MESH,
                      scan_step_deg: float = SCAN_STEP_DEG) -> dict:
    """The note's afterbody numbers (p. 7-8) for one geometry, from our panel theory (air).

    Returns
    -------
    dict
        ``antenna_onset_alpha_deg``: angle of attack at which the free stream first reaches
        the lip (the zero-facet-size limit of the panel onset, exact);
        ``cm_measurable_onset_alpha_deg``: first angle where
        ``|Cm(nozzle and antenna) - Cm(nozzle)|`` exceeds :data:`MEASURABLE_DIFFERENCE`
        (searched from 1 deg below the onset to 60 deg);
        ``cn_effect_onset_alpha_deg``, ``ca_effect_onset_alpha_deg``: first angle where the
        nozzle or nozzle and antenna change CN (CA) by more than :data:`MEASURABLE_DIFFERENCE`
        against the body alone (0-180 deg, the definition of notebook 07);
        ``alpha_cn_max_deg`` and ``cn_max`` with nozzle and antenna
        (:data:`CN_MAX_SEARCH_DEG`);
        ``cn_max_body``; ``cn_max_increase_percent`` (over the body alone, both panel);
        ``skirt_length_over_base_diameter``.
    """
    lip = float(lip_radius_over_base_radius)
    geometry = configuration(model, reading, lip)
    n_around, n_along = mesh

    def at(which, alpha):
        return _coefficients(model, which, lip if which not in ("body", None) else None,
                             alpha, n_around, n_along)

    def curve(which, k):
        return lambda a: np.array([at(which, float(x))[k] for x in np.atleast_1d(a)])

    def difference(which, other, k):
        return lambda a: np.array([abs(at(which, float(x))[k] - at(other, float(x))[k])
                                   for x in np.atleast_1d(a)])

    lo, hi = CN_MAX_SEARCH_DEG
    a_max, cn_na = search_maximum(curve(reading, 0), lo, hi, scan_step_deg)
    _, cn_body = search_maximum(curve("body", 0), lo, hi, scan_step_deg)
    onset = geometry.physical_boundary_angle_deg("axis")
    # no load reaches the antenna below its geometric onset: search from there
    onset_cm = search_first_exceedance_deg(difference(reading, None, 2), MEASURABLE_DIFFERENCE,
                                           max(0.0, onset - 1.0), 60.0, 1.0)
    # as notebook 07: the first angle where either afterbody changes CN (CA) measurably
    effect = {}
    for k, label in ((0, "cn"), (1, "ca")):
        effect[label] = float(np.nanmin([search_first_exceedance_deg(
            difference(which, "body", k), MEASURABLE_DIFFERENCE, 0.0, 180.0, scan_step_deg)
            for which in (None, reading)]))
    return {"antenna_onset_alpha_deg": onset,
            "cm_measurable_onset_alpha_deg": float(onset_cm),
            "cn_effect_onset_alpha_deg": effect["cn"],
            "ca_effect_onset_alpha_deg": effect["ca"],
            "alpha_cn_max_deg": float(a_max), "cn_max": float(cn_na),
            "cn_max_body": float(cn_body),
            "cn_max_increase_percent": 100.0 * (cn_na / cn_body - 1.0),
            "skirt_length_over_base_diameter": geometry.antenna.length_over_base_diameter}


def near_base_outputs(model: str, reading: str, lip_radius_over_base_radius: float, *,
                      mesh: tuple[int, int] = AFTERBODY_MESH,
                      scan_step_deg: float = SCAN_STEP_DEG) -> dict:
    """The note's statements near 180 deg (pp. 7-8) for one antenna geometry, panel theory, air.

    Returns
    -------
    dict
        ``ca_at_180`` and ``ca_at_174``: CA of ``body``, ``nozzle`` and ``nozzle_antenna``;
        ``abs_ca_order_at_180`` / ``_174``: their order by ``|CA|`` (ties within
        :data:`~trailblazer.note.aerodynamics.CA_TIE_RTOL`, as notebook 07);
        ``ca_body_minus_antenna_at_180`` / ``_174``;
        ``stable_trim_angles_deg`` of the nozzle (``nozzle``) and of the nozzle and antenna
        (``nozzle_antenna``) in :data:`NEAR_BASE_DEG`, deg.
    """
    lip = float(lip_radius_over_base_radius)
    configuration(model, reading, lip)          # checks the model, reading and lip radius
    n_around, n_along = mesh
    which = {"body": "body", "nozzle": None, "nozzle_antenna": reading}

    def at(name, alpha):
        return _coefficients(model, which[name], lip if name == "nozzle_antenna" else None,
                             float(alpha), n_around, n_along)

    out = {}
    for a_end in ca_order_angles_deg():     # the note's angles of its |CA| orderings (p. 7)
        ca = {name: at(name, a_end)[1] for name in which}
        out[f"ca_at_{a_end:g}"] = ca
        out[f"abs_ca_order_at_{a_end:g}"] = order_by_magnitude(ca, rtol=CA_TIE_RTOL)
        out[f"ca_body_minus_antenna_at_{a_end:g}"] = ca["body"] - ca["nozzle_antenna"]
    for name in ("nozzle", "nozzle_antenna"):
        trims = search_trims(lambda a, n=name: np.array([at(n, x)[2] for x in np.atleast_1d(a)]),
                             *NEAR_BASE_DEG, scan_step_deg, atol=1e-6)
        out[f"{name}_stable_trim_angles_deg"] = [t.alpha_deg for t in trims if t.stable]
    return out
