"""The panel method's convergence study (notebook 07b): its error tables reduced to results.

Notebook 07b compares the panel method of the note's six configurations with exact
references (:mod:`trailblazer.aero.newtonian` for the body alone,
:mod:`trailblazer.aero.exact_shadow` otherwise) on a series of meshes, and collects its
findings in tables:

- ``conv``: the body alone, one row per model, mesh and coefficient, ``max_rel_error`` (the
  largest error relative to the coefficient's peak) and ``n_faces``;
- ``study``: every configuration, shadow rule, mesh and coefficient, ``max_abs_error``,
  ``target_ratio`` and ``n_faces``;
- ``orders``: per model and configuration (index), ``order_fraction``, ``order_centroid``,
  ``richardson_max_abs_error`` and ``finest_max_abs_error``;
- ``onset``: per model and mesh, the antenna onset of both rules.

The functions here reduce them to the results the notebook saves (the keys the claims
register and the book's text read): :func:`convergence_results`,
:func:`exact_shadow_results`, :func:`onset_results`; :func:`afterbody_statements` computes
the afterbody statements of notebook 07 from any coefficient curves (the exact reference or
the figure mesh).
"""

from __future__ import annotations

import numpy as np

from trailblazer.aero.convergence import observed_order
from trailblazer.aero.stability import order_by_magnitude, search_maximum, search_trims
from trailblazer.note.aerodynamics import ca_order_angles_deg

__all__ = ["COEFFICIENTS", "afterbody_statements", "convergence_results",
           "exact_shadow_results", "onset_results", "trim_lists"]

#: The three coefficients of every table.
COEFFICIENTS = ("CN", "CA", "Cm")


def trim_lists(trims) -> dict:
    """Trims of :func:`trailblazer.aero.stability.search_trims` as lists of angles, deg.

    ``trim_angles_deg`` and ``stable_trim_angles_deg`` hold the isolated trims (all, and the
    stable ones), ``neutral_trim_ranges_deg`` the ``[start, end]`` of each neutral range.
    """
    return {"trim_angles_deg": [t.alpha_deg for t in trims if not t.neutral],
            "stable_trim_angles_deg": [t.alpha_deg for t in trims if t.stable and not t.neutral],
            "neutral_trim_ranges_deg": [[t.alpha_deg, t.alpha_end_deg] for t in trims
                                        if t.neutral]}


def afterbody_statements(curve, configurations, *, max_step_deg: float, trim_step_deg: float,
                         tol_deg: float, ca_tie_rtol: float = 1e-3) -> dict:
    """The afterbody statements of one model from one source of coefficients.

    Parameters
    ----------
    curve : callable
        ``curve(configuration, key)`` -> ``alpha_deg -> array`` of coefficient ``key``
        (``"CN"``, ``"CA"``, ``"Cm"``) of that configuration, at a 1-D array of angles.
    configurations : sequence of str
        ``"body"``, ``"nozzle"`` and ``"nozzle_antenna"``: the ``|CA|`` orderings run over
        them in this order.
    max_step_deg, trim_step_deg : float
        Scan steps of the CN-maximum search (60-100 deg) and of the trim searches
        (160-180 deg with nozzle and antenna, 170-180 deg with nozzle), deg.
    tol_deg : float
        Angle tolerance of both refinements, deg.
    ca_tie_rtol : float
        ``|CA|`` values closer than this (relative) are tied in the orderings.

    Returns
    -------
    dict
        ``nozzle_antenna``: angle (deg) and value of the largest CN, and its trims near
        180 deg (:func:`trim_lists`); ``nozzle``: its trims in 170-180 deg; ``body``: its
        largest CN; ``cn_max_increase_percent_nozzle_antenna`` (%); CA of each configuration
        at the angles of the note's orderings (``ca_at_<angle>``) and the orderings
        (``abs_ca_order_at_<angle>``, :func:`trailblazer.aero.stability.order_by_magnitude`).
    """
    a_na, v_na = search_maximum(curve("nozzle_antenna", "CN"), 60.0, 100.0, max_step_deg,
                                xatol_deg=tol_deg)
    a_body, v_body = search_maximum(curve("body", "CN"), 60.0, 100.0, max_step_deg,
                                    xatol_deg=tol_deg)

    def trims(configuration, lo):
        return trim_lists(search_trims(curve(configuration, "Cm"), lo, 180.0, trim_step_deg,
                                       atol=1e-6, xtol_deg=tol_deg))

    ca = {f"{a:g}": {c: float(curve(c, "CA")(a)[0]) for c in configurations}
          for a in ca_order_angles_deg()}
    return {
        "nozzle_antenna": {"alpha_cn_max_deg": a_na, "cn_max": v_na,
                           **trims("nozzle_antenna", 160.0)},
        "nozzle": trims("nozzle", 170.0),
        "body": {"alpha_cn_max_deg": a_body, "cn_max": v_body},
        "cn_max_increase_percent_nozzle_antenna": 100.0 * (v_na / v_body - 1.0),
        **{f"ca_at_{a}": values for a, values in ca.items()},
        **{f"abs_ca_order_at_{a}": order_by_magnitude(values, rtol=ca_tie_rtol)
           for a, values in ca.items()},
    }


def _of(table, **where):
    """Rows of ``table`` whose columns equal the given values."""
    mask = np.ones(len(table), dtype=bool)
    for column, value in where.items():
        mask &= (table[column] == value).to_numpy()
    return table[mask]


def convergence_results(conv, meshes, figure_mesh, models) -> dict:
    """The body alone against the exact theory: errors and the observed order of CA.

    Parameters
    ----------
    conv : pandas.DataFrame
        The body-alone table (module docstring), meshes in increasing order.
    meshes : sequence of (int, int)
        ``(n_around, n_along)`` of the meshes.
    figure_mesh : (int, int)
        The mesh of Figs. 5-8.
    models : sequence of str

    Returns
    -------
    dict
        ``meshes`` and ``n_faces`` (model 1's), the largest relative error on the finest
        mesh (each model's) and on the figure mesh, ``figure_mesh``, ``observed_order_ca``
        (model -> order in the facet size h ~ N^-1/2 of CA's error between the two finest
        meshes) and per model its facet counts and errors of each coefficient.
    """
    finest = conv[conv.n_faces == conv.groupby("model").n_faces.transform("max")]
    at_figure = _of(conv, n_around=figure_mesh[0], n_along=figure_mesh[1])
    last_two = {}
    for m in models:
        s = _of(conv, model=m, coefficient="CA")
        e, n = s.max_rel_error.to_numpy(), s.n_faces.to_numpy(dtype=float)
        last_two[m] = observed_order(np.sqrt(n[-2:]), e[-2:])  # facets along a length: sqrt(N)
    out = {
        "meshes": [f"{a}x{b}" for a, b in meshes],
        "n_faces": _of(conv, model="model1", coefficient="CN").n_faces.tolist(),
        "max_rel_error_finest": float(finest.max_rel_error.max()),
        "max_rel_error_figure_mesh": float(at_figure.max_rel_error.max()),
        "figure_mesh": f"{figure_mesh[0]}x{figure_mesh[1]}",
        "observed_order_ca": last_two,
    }
    for m in models:
        out[m] = {"n_faces": _of(conv, model=m, coefficient="CN").n_faces.tolist(),
                  **{f"max_rel_error_{k}": _of(conv, model=m, coefficient=k)
                     .max_rel_error.tolist() for k in COEFFICIENTS}}
    return out


def exact_shadow_results(study, orders, *, alpha_deg, settings, figure_n_around, models,
                         configurations) -> dict:
    """Every configuration against the exact shadow: the figure mesh and the observed orders.

    Parameters
    ----------
    study, orders : pandas.DataFrame
        The tables of the module docstring.
    alpha_deg : array_like
        The angles of the study, deg.
    settings : dict
        The exact-shadow integrator's settings (recorded).
    figure_n_around : int
        ``n_around`` of the figure mesh.
    models, configurations : sequence of str

    Returns
    -------
    dict
        The largest target ratio and absolute error on the figure mesh (fraction rule; the
        ratio with the centroid rule too), the smallest and median observed order of the
        fraction rule and the median of the centroid rule over the afterbody configurations
        (the body alone casts no shadow), and per model and configuration the figure-mesh
        errors of each coefficient, the orders and the Richardson and finest-mesh errors.
    """
    fig_study = _of(study, n_around=figure_n_around, rule="fraction")
    fig_centroid = _of(study, n_around=figure_n_around, rule="centroid")
    out = {
        "alpha_deg": np.asarray(alpha_deg).tolist(),
        "settings": settings,
        "target": "max(0.5 % of |exact|, 0.005) at every angle",
        "figure_mesh_max_target_ratio": float(fig_study.target_ratio.max()),
        "figure_mesh_max_abs_error": float(fig_study.max_abs_error.max()),
        "figure_mesh_max_target_ratio_centroid_rule": float(fig_centroid.target_ratio.max()),
        "observed_order_fraction_min": float(orders.order_fraction.min()),
        "observed_order_fraction_median": float(orders.order_fraction.median()),
        "observed_order_centroid_median": float(orders.order_centroid.drop(
            "body", level="configuration").median()),
    }
    for m in models:
        out[m] = {}
        for c in configurations:
            sel = _of(fig_study, model=m, configuration=c)
            row = orders.loc[(m, c)]
            out[m][c] = {
                "figure_mesh_max_abs_error": {
                    k: float(_of(sel, coefficient=k).max_abs_error.iloc[0])
                    for k in COEFFICIENTS},
                "figure_mesh_max_target_ratio": float(sel.target_ratio.max()),
                "observed_order_fraction": float(row["order_fraction"]),
                "observed_order_centroid": float(row["order_centroid"]),
                "richardson_max_abs_error": float(row["richardson_max_abs_error"]),
                "finest_max_abs_error": float(row["finest_max_abs_error"]),
            }
    return out


def onset_results(onset, *, extrapolated_deg: float, free_stream_bound_deg: float,
                  physical_boundary_deg: float) -> dict:
    """One model's antenna onset: by mesh, on the finest mesh, extrapolated, and the bounds.

    Parameters
    ----------
    onset : pandas.DataFrame
        The model's rows of the onset table (module docstring), meshes in increasing order.
    extrapolated_deg : float
        The centroid rule's onset extrapolated to zero facet size, deg.
    free_stream_bound_deg : float
        The free-stream line past the base shoulder to the lip, deg.
    physical_boundary_deg : float
        The geometric angle at which the note's physical boundary (19.8 deg, measured from the
        axis) lies when it is read from the cone surface instead (the "cone" reading of
        ``physical_boundary_angle_deg``), deg; not a value the note prints.

    Returns
    -------
    dict
        The meshes, the onset of both rules by mesh, the fraction rule's onset on the finest
        mesh, the extrapolation and the two bounds, deg.
    """
    return {
        "onset_meshes": [f"{a}x{b}" for a, b in zip(onset.n_around, onset.n_along, strict=True)],
        "antenna_onset_alpha_deg_by_mesh": onset.antenna_onset_alpha_deg.tolist(),
        "antenna_onset_centroid_rule_alpha_deg_by_mesh":
            onset.antenna_onset_centroid_rule_alpha_deg.tolist(),
        "antenna_onset_alpha_deg_finest": float(onset.antenna_onset_alpha_deg.iloc[-1]),
        "antenna_onset_alpha_deg_extrapolated": extrapolated_deg,
        "free_stream_shadow_boundary_deg": free_stream_bound_deg,
        "physical_boundary_angle_deg": physical_boundary_deg,
    }
