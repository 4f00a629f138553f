"""What a study's runs say: stated values per point, sensitivities, the feasible set.

From the design points and their outputs (:func:`.runner.evaluate_points`):

- :func:`statement_values`: every statement's value at every point, and whether it
  reproduces the note (:func:`.statements.judge`);
- :func:`tornado`: the one-at-a-time changes of each statement, per parameter;
- :func:`morris_indices`, :func:`sobol_indices`: SALib's Morris mu* / sigma and Sobol first
  and total indices (a statement with runs that give no value, NaN, is analysed through its
  0/1 "reproduced" indicator instead, and says so);
- :func:`importance`: parameters ranked by their largest relative Morris mu*;
- :func:`feasible_set`: which points reproduce which statements, the best points, and the
  statements no point reproduces;
- :func:`claim_summary`: per claim, the range of our value over the admissible readings and
  whether the note's value lies inside it.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from trailblazer.note.study.design import problem
from trailblazer.note.study.register import parameters
from trailblazer.note.study.statements import claim, judge, statement_value, statements
from trailblazer.note.study.trajectories import point_outputs

__all__ = ["statement_values", "tornado", "morris_indices", "sobol_indices", "importance",
           "tolerance_scale",
           "feasible_set", "claim_summary"]


def statement_values(points, evaluation) -> dict:
    """``{statement key: {"values": array, "passes": bool array}}`` over ``points``."""
    out = {}
    inputs = [point_outputs(d.point) for d in points]
    for s in statements():
        values = np.array([statement_value(s, runs, after, given) for runs, after, given in
                           zip(evaluation["runs"], evaluation["afterbody"], inputs,
                               strict=True)])
        out[s.key] = {"values": values, "passes": np.array([judge(s, v) for v in values])}
    return out


def _response(table):
    """Numbers for SALib: the values, or the 0/1 indicator when any value is NaN."""
    values = table["values"]
    if np.all(np.isfinite(values)):
        return values, "value"
    return table["passes"].astype(float), "reproduced indicator"


def tornado(design, table) -> dict:
    """One-at-a-time changes: ``{statement: {"primary": v, "parameters": {name: [(reading,
    value), ...]}}}`` from the ``primary`` and ``oat`` points of ``design``."""
    index = {d.label: i for i, d in enumerate(design) if d.stage in ("primary", "oat")}
    primary = index["primary"]
    out = {}
    for key, t in table.items():
        per = {}
        for p in parameters():
            entries = []
            for alt in p.alternatives():
                label = f"{p.name}={alt:g}" if p.kind == "range" else f"{p.name}={alt}"
                if label in index:
                    entries.append((alt, float(t["values"][index[label]])))
            per[p.name] = entries
        out[key] = {"primary": float(t["values"][primary]), "parameters": per}
    return out


def morris_indices(design, table, num_levels: int = 4, seed: int | None = None) -> dict:
    """Morris mu*, mu* confidence and sigma per statement and parameter (SALib).

    ``seed`` seeds SALib's bootstrap of the mu* confidence intervals (None: unseeded, the
    intervals change from call to call).
    """
    from SALib.analyze import morris

    rows = [i for i, d in enumerate(design) if d.stage == "morris"]
    if not rows:
        return {}
    prob = problem()
    x = np.array([design[i].unit for i in rows])
    out = {}
    for key, t in table.items():
        sub = {"values": t["values"][rows], "passes": t["passes"][rows]}
        y, basis = _response(sub)
        with warnings.catch_warnings():     # a constant response: mu* = 0, said by SALib
            warnings.simplefilter("ignore", UserWarning)
            res = morris.analyze(prob, x, y, num_levels=num_levels, print_to_console=False,
                                 seed=None if seed is None else int(seed))
        out[key] = {"basis": basis,
                    "mu_star": dict(zip(prob["names"], map(float, res["mu_star"]), strict=True)),
                    "mu_star_conf": dict(zip(prob["names"], map(float, res["mu_star_conf"]),
                                             strict=True)),
                    "sigma": dict(zip(prob["names"], map(float, res["sigma"]), strict=True))}
    return out


def tolerance_scale(key: str, reference: float) -> float:
    """The size of a change that matters for statement ``key``: its tolerance.

    ``abs``: the amount; ``rel``: the amount times the note's value; ``range``: half the range
    plus the amount; a bound (``le``/``ge``) without slack: a tenth of the note's value, or
    1 (the statement's unit) when that is 0. ``reference`` is unused for these rules and kept
    for bounds a future rule may measure from our value.
    """
    c = claim(next(s for s in statements() if s.key == key))
    tol = c.tolerance
    if tol.rule == "range":
        scale = 0.5 * (c.note_high - c.note_low) + tol.amount
    elif tol.rule == "rel":
        scale = tol.amount * abs(c.note_value)
    elif tol.amount > 0.0:
        scale = tol.amount
    else:
        scale = 0.1 * abs(c.note_value)
    return scale if scale > 0.0 else 1.0


def importance(morris: dict, keys=None) -> dict:
    """Parameters ranked by Morris mu* measured in tolerances, summed over statements.

    mu* of a value response is divided by :func:`tolerance_scale` and capped at 1; mu* of a
    0/1 indicator response is used as it is (a probability of changing the verdict).
    ``keys`` limits the sum to some statements (default all).
    """
    scores = {p.name: 0.0 for p in parameters()}
    for key, entry in morris.items():
        if keys is not None and key not in keys:
            continue
        scale = 1.0 if entry["basis"] != "value" else tolerance_scale(key, math.nan)
        for name, value in entry["mu_star"].items():
            scores[name] += min(1.0, value / scale)
    return dict(sorted(scores.items(), key=lambda kv: -kv[1]))


def sobol_indices(design, table, names, seed: int) -> dict:
    """First-order and total Sobol indices (SALib) per statement over ``names``."""
    from SALib.analyze import sobol

    rows = [i for i, d in enumerate(design) if d.stage == "sobol"]
    if not rows:
        return {}
    prob = problem(names)
    out = {}
    for key, t in table.items():
        sub = {"values": t["values"][rows], "passes": t["passes"][rows]}
        y, basis = _response(sub)
        if not np.var(y) > 0.0:
            out[key] = {"basis": basis, "constant": True}
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            res = sobol.analyze(prob, y, calc_second_order=False, seed=int(seed),
                                print_to_console=False)
        out[key] = {"basis": basis, "constant": False,
                    **{k: dict(zip(names, map(float, res[k]), strict=True))
                       for k in ("S1", "S1_conf", "ST", "ST_conf")}}
    return out


def feasible_set(design, table, keys=None) -> dict:
    """Which points reproduce which statements.

    Returns
    -------
    dict
        ``statements`` (the keys judged); ``by_point``: per point its label, stage and the
        statements it reproduces; ``best``: the points reproducing the most; ``best_count``;
        ``all_reproduced_by``: labels of points reproducing every statement (may be empty);
        ``never_reproduced``: statements no point reproduces; ``reproduced_somewhere``.
    """
    keys = list(table) if keys is None else list(keys)
    by_point = []
    for i, d in enumerate(design):
        ok = [k for k in keys if table[k]["passes"][i]]
        by_point.append({"label": d.label, "stage": d.stage, "reproduced": ok,
                         "count": len(ok)})
    best_count = max(p["count"] for p in by_point)
    return {"statements": keys, "by_point": by_point, "best_count": best_count,
            "best": sorted({p["label"] for p in by_point if p["count"] == best_count}),
            "all_reproduced_by": sorted({p["label"] for p in by_point
                                         if p["count"] == len(keys)}),
            "never_reproduced": [k for k in keys if not table[k]["passes"].any()],
            "reproduced_somewhere": [k for k in keys if table[k]["passes"].any()]}


def _finite(values):
    v = np.asarray(values, dtype=float)
    return v[np.isfinite(v)]


def claim_summary(design, table) -> dict:
    """Per statement: our range over the admissible readings against the note's value.

    Returns
    -------
    dict
        ``{statement key: {claim_id, description, unit, primary_value, min, max, n_points,
        n_undefined, note_value, note_low, note_high, tolerance, note_inside,
        reproduced_at_primary, fraction_reproducing, readings_reproducing}}``;
        ``note_inside`` is true when the interval the note's value and tolerance allow
        overlaps our [min, max]; ``readings_reproducing`` lists the one-at-a-time and
        factorial points that reproduce the statement.
    """
    primary = next(i for i, d in enumerate(design) if d.stage == "primary")
    out = {}
    for s in statements():
        t = table[s.key]
        c = claim(s)
        finite = _finite(t["values"])
        low, high = (float(finite.min()), float(finite.max())) if finite.size else (None, None)
        accept = _acceptance(c)
        inside = (low is not None and accept[0] <= high and low <= accept[1])
        readings = [d.label for i, d in enumerate(design)
                    if d.stage in ("primary", "oat", "factorial") and t["passes"][i]]
        value = float(t["values"][primary])
        out[s.key] = {
            "claim_id": s.claim_id, "description": s.description, "unit": s.unit,
            "group": s.group,
            "primary_value": value if math.isfinite(value) else None,
            "min": low, "max": high, "n_points": int(t["values"].size),
            "n_undefined": int(t["values"].size - finite.size),
            "note_value": c.note_value, "note_low": c.note_low, "note_high": c.note_high,
            "tolerance": str(c.tolerance), "accepted_interval": list(accept),
            "note_inside": bool(inside),
            "reproduced_at_primary": bool(t["passes"][primary]),
            "fraction_reproducing": float(t["passes"].mean()),
            "readings_reproducing": sorted(set(readings)),
        }
    return out


def _acceptance(c) -> tuple:
    """The interval of our value the claim's tolerance accepts."""
    tol = c.tolerance
    if tol.rule == "range":
        return (c.note_low - tol.amount, c.note_high + tol.amount)
    note = c.note_value
    if tol.rule == "abs":
        return (note - tol.amount, note + tol.amount)
    if tol.rule == "rel":
        return (note - tol.amount * abs(note), note + tol.amount * abs(note))
    if tol.rule == "le":
        return (-math.inf, note + tol.amount)
    if tol.rule == "ge":
        return (note - tol.amount, math.inf)
    raise ValueError(f"claim {c.id}: tolerance {tol} is not a numeric interval")
