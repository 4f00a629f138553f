"""The note's Fig. 4 programme: the schlieren panels, their computed shocks and tables.

Fig. 4 (pp. 6, 21-22) shows schlieren photographs of both models with and without the
afterbodies at angles of attack from 0 to 175 deg in the Mach 6.8 air tunnel. This module
holds what is specific to that figure: which angles each panel row shows (read from the OCR
of the figure labels, :func:`fig4_panels`), the tidy table of one computed panel for
plotting (:func:`panel_table`) and the base-first bluntness comparison of pp. 7-8
(:func:`base_shock_bluntness`). The physics lives in :mod:`trailblazer.aero.bowshock` and
:mod:`trailblazer.geometry.outline`.
"""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd

from trailblazer.aero.bowshock import bow_shock, shock_line
from trailblazer.geometry.outline import (
    cyclic_runs,
    pitch_plane_outline,
    surface_regions,
)
from trailblazer.note.bodies import CONFIGURATIONS, MODELS, configuration
from trailblazer.note.conditions import medium
from trailblazer.note.data import (
    CONFIDENCE_LEVELS,
    DATA_DIR,
    DataFileError,
    cell_number,
    read_csv_rows,
)
from trailblazer.validate import check_range

__all__ = ["fig4_panels", "base_shock_bluntness", "panel_table", "CLEARANCE_D",
           "shock_meets_body"]

FIG4_FILE = "fig4_panels.csv"
FIG4_COLUMNS = ("model", "row", "configuration", "alpha_deg", "source", "ocr_tokens", "method",
                "confidence")


@functools.cache
def fig4_panels() -> dict:
    """Angles of attack of the schlieren panels of Fig. 4 (pp. 21-22), per model and row.

    Read from ``data/fig4_panels.csv`` (one row per panel, with the OCR tokens of the figure
    labels). Which configuration each row of photographs shows is not legible in the scan;
    the file records the assumed assignment.

    Returns
    -------
    dict
        ``{model: ((configuration, (alpha_deg, ...)), ...)}``, rows in the figure's order.

    Raises
    ------
    DataFileError
        Naming file, row and column for a bad cell (unknown model, configuration or
        confidence, a non-number, a decoded value without its OCR tokens).
    """
    path = DATA_DIR / FIG4_FILE
    rows: dict = {}
    for row in read_csv_rows(path, FIG4_COLUMNS):
        where = f"{path.name}: line {row['_line']}"
        model = row["model"].strip()
        if model not in MODELS:
            raise DataFileError(f"{where}, column 'model': {model!r} is not one of {MODELS}")
        name = row["configuration"].strip()
        if name not in CONFIGURATIONS:
            raise DataFileError(f"{where}, column 'configuration': {name!r} is not one of "
                                f"{CONFIGURATIONS}")
        confidence = row["confidence"].strip()
        if confidence not in CONFIDENCE_LEVELS:
            raise DataFileError(f"{where}, column 'confidence': {confidence!r} is not one of "
                                f"{CONFIDENCE_LEVELS}")
        if confidence in ("read", "decoded") and not row["ocr_tokens"].strip():
            raise DataFileError(f"{where}, column 'ocr_tokens': a {confidence} value needs "
                                f"its OCR tokens")
        number = int(cell_number(row["row"], where, "row"))
        alpha = check_range("alpha_deg", cell_number(row["alpha_deg"], where, "alpha_deg"),
                            0.0, 180.0, unit="deg")
        rows.setdefault(model, {}).setdefault(number, (name, []))[1].append(float(alpha))
    return {model: tuple((name, tuple(alphas)) for _, (name, alphas) in sorted(by_row.items()))
            for model, by_row in rows.items()}


def _air_default(mach, gamma):
    air = medium("air")
    return (air.mach if mach is None else mach), (air.gamma if gamma is None else gamma)


def base_shock_bluntness(model, alpha_deg=180.0, mach=None, gamma=None):
    """Bow-shock bluntness of the three configurations in base-first flow (note pp. 7-8).

    The note explains the axial force near 180 deg by the shock shapes at the base: least
    blunt with the nozzle, bluntest for the body alone, nozzle and antenna in between. The
    estimate's measure of bluntness is the effective nose radius R_eff of the subsonic
    region (:func:`~trailblazer.aero.bowshock.bow_shock`), given with the standoff, over the base
    radius.

    Parameters
    ----------
    model : {"model1", "model2"}
    alpha_deg : float
        Angle of attack, deg, in [0, 180] (the note compares 180 deg for model 1 and
        174 deg for model 2).
    mach, gamma : float, optional
        Free-stream condition; default the note's air tunnel
        (:func:`~trailblazer.note.conditions.medium`).

    Returns
    -------
    dict
        ``order``: configuration names joined by ``">"`` from bluntest to least blunt;
        per configuration ``effective_nose_radius_over_base_radius``,
        ``standoff_over_base_radius``, ``regime`` and ``raised`` (a side blunted to clear
        the body).
    """
    mach, gamma = _air_default(mach, gamma)
    out = {}
    for name in ("body", "nozzle", "nozzle_antenna"):
        shock = bow_shock(configuration(model, name), alpha_deg, mach, gamma)
        out[name] = {
            "effective_nose_radius_over_base_radius": 2.0 * shock.effective_nose_radius,
            "standoff_over_base_radius": 2.0 * shock.standoff,
            "regime": shock.regime,
            "raised": bool(shock.raised_upper or shock.raised_lower),
        }
    order = sorted(out, key=lambda k: -out[k]["effective_nose_radius_over_base_radius"])
    out["order"] = ">".join(order)
    return out



def panel_table(model, configuration_name, alpha_deg, mach=None, gamma=None, *,
                lateral_extent=2.5, n_nose=240):
    """Tidy data of one computed Fig. 4 panel: shock, body, impact and shadow lines.

    Parameters
    ----------
    model : {"model1", "model2"}
    configuration_name : {"body", "nozzle", "nozzle_antenna"}
    alpha_deg : float
        Angle of attack, deg, in [0, 180].
    mach, gamma : float, optional
        Free-stream condition; default the note's air tunnel, where Fig. 4 was taken (p. 6).
    lateral_extent : float
        How far from the shock axis the shock is drawn, body diameters (> 0).
    n_nose : int
        Edges on each half of the nose arc.

    Returns
    -------
    rows : pandas.DataFrame
        Columns ``model``, ``configuration``, ``alpha_deg``, ``element`` (``shock``,
        ``body``, ``impact``, ``shadow``), ``piece`` (polyline number within the element),
        ``x``, ``y`` (wind axes, body diameters, free stream along +x, nose tip at the
        origin).
    shock : BowShock
    """
    mach, gamma = _air_default(mach, gamma)
    config = configuration(model, configuration_name)
    out = pitch_plane_outline(config, n_nose=n_nose)
    shock = bow_shock(config, alpha_deg, mach, gamma, n_nose=n_nose)
    regions = surface_regions(out, alpha_deg)
    X, Z = regions["X"], regions["Z"]
    n = len(X)
    frames = []

    def add(element, piece, x, y):
        frames.append(pd.DataFrame({"element": element, "piece": piece, "x": x, "y": y}))

    for piece, side in enumerate(("upper", "lower")):
        add("shock", piece, *shock_line(shock, side, lateral_extent))
    add("body", 0, np.append(X, X[0]), np.append(Z, Z[0]))
    for element, mask in (("impact", regions["impact"]), ("shadow", ~regions["impact"])):
        for piece, (start, count) in enumerate(cyclic_runs(mask)):
            idx = (start + np.arange(count + 1)) % n
            add(element, piece, X[idx], Z[idx])
    table = pd.concat(frames, ignore_index=True)
    table.insert(0, "alpha_deg", float(alpha_deg))
    table.insert(0, "configuration", configuration_name)
    table.insert(0, "model", model)
    return table, shock


#: Closest approach, body diameters, of an estimated shock to the drawn outline of the body
#: or an afterbody below which the estimate is taken to fail (:func:`shock_meets_body`).
CLEARANCE_D = 0.02


def _segments(frame):
    """Line segments (n, 2, 2) of every polyline of the elements in ``frame``."""
    segs = [np.stack([xy[:-1], xy[1:]], axis=1)
            for _, piece in frame.groupby(["element", "piece"])
            for xy in [piece[["x", "y"]].to_numpy()] if len(xy) > 1]
    return np.concatenate(segs) if segs else np.empty((0, 2, 2))


def shock_meets_body(data, clearance=CLEARANCE_D) -> bool:
    """True when a panel's estimated shock crosses or nearly touches the drawn body.

    Every segment of the ``shock`` polylines is tested against every segment of the other
    elements (body outline, impact and shadow lines) for an intersection (the two segment
    parameters of the crossing point both in [0, 1]); the shock also "meets" the body when
    one of its vertices comes within ``clearance`` of a vertex of the body's lines.

    Parameters
    ----------
    data : pandas.DataFrame
        One panel of :func:`panel_table`: columns ``element``, ``piece``, ``x``, ``y``
        (body diameters).
    clearance : float
        Smallest allowed vertex-to-vertex distance, body diameters.

    Returns
    -------
    bool
        False also when the panel has no shock or no body line.
    """
    shock = _segments(data[data.element == "shock"])
    body = _segments(data[data.element != "shock"])
    if not len(shock) or not len(body):
        return False
    p, r = shock[:, None, 0], shock[:, None, 1] - shock[:, None, 0]
    q, s = body[None, :, 0], body[None, :, 1] - body[None, :, 0]
    cross = r[..., 0] * s[..., 1] - r[..., 1] * s[..., 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * s[..., 1] - qp[..., 1] * s[..., 0]) / cross
        u = (qp[..., 0] * r[..., 1] - qp[..., 1] * r[..., 0]) / cross
    crosses = np.any((t >= 0) & (t <= 1) & (u >= 0) & (u <= 1))
    gap = np.min(np.hypot(*(shock[:, None, 0] - body[None, :, 0]).T))
    return bool(crosses or gap < clearance)
