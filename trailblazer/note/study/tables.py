"""Tables of the reconstruction chapter: the register, the antenna readings, the results.

Plain pandas DataFrames built from ``data/reconstruction.csv`` and a study's result
(:func:`trailblazer.note.study.execute.run_study`), so the notebook only displays them.
"""

from __future__ import annotations

import hashlib
import statistics

import pandas as pd

from trailblazer.note.data import DATA_DIR
from trailblazer.note.study import afterbody
from trailblazer.note.study.register import parameters, reading_value, register_rows
from trailblazer.note.study.sensitivity import GEOMETRY_CLAIMS
from trailblazer.note.study.statements import statements

__all__ = ["register_table", "antenna_table", "summary_table", "feasible_table",
           "tornado_rows", "register_digest", "geometry_sensitivity_table", "chapter_results",
           "batch_gap_summary"]


def register_digest() -> str:
    """SHA-256 of ``data/reconstruction.csv``: a stored study is reused only if it matches."""
    return hashlib.sha256((DATA_DIR / "reconstruction.csv").read_bytes()).hexdigest()


def register_table() -> pd.DataFrame:
    """One row per reading: parameter, reading, value or range, primary, source, argument."""
    rows = []
    for r in register_rows():
        if r["kind"] == "range":
            value = f"{r['value']:g} (range {r['low']:g} to {r['high']:g})"
        else:
            value = f"{r['value']:g}"
        rows.append({"parameter": r["parameter"], "reading": r["reading"],
                     "applies to": r["applies_to"], "value": value, "unit": r["unit"],
                     "primary": r["primary"], "confidence": r["confidence"],
                     "source": r["source"], "argument": r["method"]})
    return pd.DataFrame(rows)


def antenna_table() -> pd.DataFrame:
    """Skirt length and antenna onset for each reading of 19.8 deg and each lip radius."""
    lips = next(p for p in parameters() if p.name == "lip_radius").readings
    rows = []
    for reading in afterbody.BOUNDARY_READINGS:
        for lip in lips:
            r = reading_value("lip_radius", lip)
            geometry = afterbody.configuration("model1", reading, r)
            rows.append({"reading of the boundary angle": reading, "lip radius / R": r,
                         "skirt length / D": geometry.antenna.length_over_base_diameter,
                         "antenna onset, deg": geometry.physical_boundary_angle_deg("axis"),
                         "flare angle, deg": geometry.antenna.flare_angle_deg})
    return pd.DataFrame(rows)


def summary_table(result: dict) -> pd.DataFrame:
    """Per stated output: claim, note, accepted interval, our range, primary value, verdicts."""
    rows = []
    for s in statements():
        e = result["summary"][s.key]
        lo, hi = e["accepted_interval"]
        rows.append({
            "statement (unit)": f"{s.description} ({s.unit})",
            "claim": e["claim_id"] or f"(p. {s.page})",
            "accepted": f"{_fmt(lo)} to {_fmt(hi)}",
            "ours, primary": _fmt(e["primary_value"]),
            "ours, min": _fmt(e["min"]), "ours, max": _fmt(e["max"]),
            "note inside": "yes" if e["note_inside"] else "no",
            "at primary": "yes" if e["reproduced_at_primary"] else "no",
            "share": f"{100 * e['fraction_reproducing']:.0f} %"})
    return pd.DataFrame(rows)


def _fmt(value) -> str:
    if value is None:
        return "none"
    if abs(value) == float("inf"):
        return "-inf" if value < 0 else "inf"
    return f"{value:.4g}"


def feasible_table(result: dict, stage: str = "factorial", group: str = "all") -> pd.DataFrame:
    """Reading combination -> statements reproduced, for the points of ``stage``."""
    keys = result["feasible"][group]["statements"]
    rows = []
    for entry in result["feasible"][group]["by_point"]:
        if entry["stage"] not in (stage, "primary"):
            continue
        rows.append({"readings (differences from primary)": entry["label"],
                     "reproduced": f"{entry['count']} of {len(keys)}",
                     "statements reproduced": ", ".join(k for k in keys
                                                        if k in entry["reproduced"])})
    df = pd.DataFrame(rows).drop_duplicates()
    return df.sort_values("reproduced", key=lambda c: c.str.split().str[0].astype(int),
                          ascending=False, kind="stable").reset_index(drop=True)


def tornado_rows(result: dict) -> pd.DataFrame:
    """Tidy one-at-a-time data: statement, parameter, reading, value, primary value."""
    rows = []
    for key, entry in result["tornado"].items():
        for name, alts in entry["parameters"].items():
            for reading, value in alts:
                rows.append({"statement": key, "parameter": name, "reading": str(reading),
                             "value": value, "primary_value": entry["primary"]})
    return pd.DataFrame(rows)


def _shown(value) -> str:
    """A reading's value as the table prints it: trims to 0.1 deg, numbers to 3 decimals."""
    if isinstance(value, list):
        return ", ".join(f"{v:.1f}" for v in value) or "none"
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def geometry_sensitivity_table(entries: dict) -> pd.DataFrame:
    """The geometry claims' values over the antenna geometries, one row per printed value.

    ``entries`` are the sensitivity entries (:func:`.sensitivity.geometry_entries`); each
    row gives the claim, model, quantity, the value as printed and the geometries giving it.
    """
    rows = []
    for cid, (model, key) in GEOMETRY_CLAIMS.items():
        if cid not in entries:
            continue
        groups: dict[str, list] = {}
        for label, value in entries[cid]["readings"].items():
            groups.setdefault(_shown(value), []).append(label)
        rows += [{"claim": cid, "model": model, "quantity": key.replace("_", " "),
                  "value": value, "antenna geometries": "; ".join(labels)}
                 for value, labels in groups.items()]
    return pd.DataFrame(rows)


#: The entries of a study's feasible set that the chapter's results keep, per group.
FEASIBLE_KEYS = ("statements", "best_count", "best", "all_reproduced_by", "never_reproduced",
                 "reproduced_somewhere")


def batch_gap_summary(engine_primary: dict) -> dict:
    """How far the batch integrator's primary values are from the engine's, in tolerances.

    Over the statements with a claim in the register (the one without a claim is left out):
    the ``median`` (the mean of the two middle values for an even count), the ``worst`` gap
    and the ``worst_key`` and ``worst_description`` of its statement.

    Parameters
    ----------
    engine_primary : dict
        A study result's ``engine_primary`` entry (its ``batch_gap_tolerances``: statement
        key -> gap in tolerances of that statement).
    """
    claimed = {s.key: s for s in statements() if s.claim_id is not None}
    gaps = {k: v for k, v in engine_primary["batch_gap_tolerances"].items() if k in claimed}
    worst = max(gaps, key=gaps.get)
    return {"median": statistics.median(gaps.values()), "worst": gaps[worst],
            "worst_key": worst, "worst_description": claimed[worst].description}


def chapter_results(result: dict, sensitivity_entries: dict, source: str, fast: bool) -> dict:
    """What notebook 11 saves of a study's result for the scorecard and the chapter.

    Parameters
    ----------
    result : dict
        A study's result (:func:`trailblazer.note.study.execute.run_study`, or the stored
        ``study.json`` of the command-line study).
    sensitivity_entries : dict
        The scorecard's sensitivity entries by claim id
        (:func:`.sensitivity.statement_entries` and :func:`.sensitivity.geometry_entries`).
    source : str
        Which study it is, in words.
    fast : bool
        Whether the notebook ran with fast parameters.

    Returns
    -------
    dict
        ``summary`` per statement (without its description), the same by claim id under
        ``claims`` (with its ``statement_key``), the ``feasible`` sets of the ``motion`` and
        ``all`` groups (:data:`FEASIBLE_KEYS`), the ``sensitivity`` entries, the Morris
        ``importance``, the factorial and Sobol parameters, the number of design points, the
        run ``counts`` without ``runs_computed`` (which the cache decides), the
        ``settings``, the engine's primary runs (``engine_primary``), ``source`` and ``fast``.
    """
    summary = {key: {k: v for k, v in e.items() if k != "description"}
               for key, e in result["summary"].items()}
    return {
        "summary": summary,
        "claims": {e["claim_id"]: {**summary[key], "statement_key": key}
                   for key, e in result["summary"].items() if e["claim_id"]},
        "feasible": {g: {k: result["feasible"][g][k] for k in FEASIBLE_KEYS}
                     for g in ("motion", "all")},
        "sensitivity": sensitivity_entries,
        "importance": result["importance"],
        "factorial_parameters": result["factorial_parameters"],
        "factorial_design": result.get("factorial_design", ""),
        "design_points": len(result["design"]),
        "sobol_parameters": result["sobol_parameters"],
        "counts": {k: v for k, v in result["counts"].items() if k != "runs_computed"},
        "settings": result["settings"],
        # the primary runs flown by the engine; the batch integrator's values there
        "engine_primary": result["engine_primary"],
        "source": source, "fast": bool(fast),
    }
