"""Points digitised from a scan of the note's Figs. 5-8, loaded with validation.

The project ships no measured points: the note's figures are lost from the only copy we have
(its OCR text), and measured data must never be invented or reconstructed. A user who has a
scan of NASA TN D-2786 can digitise the symbols (e.g. with WebPlotDigitizer) into
``data/digitised/*.csv`` in the format documented in ``data/digitised/README.md``; the
aerodynamics notebook then overlays them on the theory.

Columns (one digitised symbol per row)
--------------------------------------
``figure``
    5, 6, 7 or 8 (CN, CA, Cm against alpha; Cm against CN).
``panel``
    ``a`` (model 1) or ``b`` (model 2), as in the captions.
``series``
    ``body``, ``nozzle`` or ``nozzle_antenna`` (the legend's three symbols).
``medium``
    ``air`` (plain symbols) or ``helium`` (flagged symbols).
``alpha_deg``
    angle of attack, deg, in [0, 180]; required for Figs. 5-7, empty for Fig. 8.
``abscissa``
    Fig. 8 only: the CN of the point (empty for Figs. 5-7).
``value``
    the ordinate: CN (Fig. 5), CA (Fig. 6) or Cm (Figs. 7 and 8).
``scan``, ``method``, ``digitised_by``
    provenance: which scan and page, which tool and axis calibration, who digitised.
``uncertainty``
    optional, estimated reading uncertainty of ``value`` in its unit.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from trailblazer.note.data import DATA_DIR, DataFileError, cell_number, read_csv_rows

__all__ = [
    "DIGITISED_DIR",
    "DIGITISED_COLUMNS",
    "FIGURE_QUANTITY",
    "PANEL_MODEL",
    "load_digitised",
    "load_all_digitised",
    "as_coefficient_table",
]

DIGITISED_DIR = DATA_DIR / "digitised"
#: The columns of a digitised curve file, in order.
DIGITISED_COLUMNS = ("figure", "panel", "series", "medium", "alpha_deg", "abscissa", "value",
                     "scan", "method", "digitised_by", "uncertainty")
REQUIRED_PROVENANCE = ("scan", "method", "digitised_by")
FIGURE_QUANTITY = {5: "CN", 6: "CA", 7: "Cm", 8: "Cm"}
PANEL_MODEL = {"a": "model1", "b": "model2"}
SERIES = ("body", "nozzle", "nozzle_antenna")
MEDIA = ("air", "helium")


def _number(text, where, column, allow_empty):
    value = cell_number(text, where, column, allow_empty=allow_empty)
    return math.nan if value is None else value


def load_digitised(path) -> pd.DataFrame:
    """Load and validate one digitised-points CSV (format in the module docstring).

    Lines starting with ``#`` are comments. Returns a DataFrame with the columns of
    :data:`DIGITISED_COLUMNS` plus ``model`` and ``quantity``, and ``file`` (the file name).

    Raises
    ------
    DataFileError
        (a ValueError) naming the file, the line (as an editor shows it) and the column.
    """
    path = Path(path)
    records = []
    for row in read_csv_rows(path, DIGITISED_COLUMNS):
        where = f"{path.name}: line {row['_line']}"
        figure_text = (row["figure"] or "").strip()
        if figure_text not in {str(k) for k in FIGURE_QUANTITY}:
            raise DataFileError(f"{where}, column 'figure': {figure_text!r} is not one of "
                                f"5, 6, 7, 8")
        figure = int(figure_text)
        panel = (row["panel"] or "").strip()
        if panel not in PANEL_MODEL:
            raise DataFileError(f"{where}, column 'panel': {panel!r} is not 'a' or 'b'")
        series = (row["series"] or "").strip()
        if series not in SERIES:
            raise DataFileError(f"{where}, column 'series': {series!r} is not one of {SERIES}")
        medium = (row["medium"] or "").strip()
        if medium not in MEDIA:
            raise DataFileError(f"{where}, column 'medium': {medium!r} is not one of {MEDIA}")
        alpha = _number(row["alpha_deg"], where, "alpha_deg", allow_empty=figure == 8)
        if not math.isnan(alpha) and not 0.0 <= alpha <= 180.0:
            raise DataFileError(f"{where}, column 'alpha_deg': must be in [0, 180] deg, "
                                f"got {alpha}")
        abscissa = _number(row["abscissa"], where, "abscissa", allow_empty=figure != 8)
        value = _number(row["value"], where, "value", allow_empty=False)
        uncertainty = _number(row["uncertainty"], where, "uncertainty", allow_empty=True)
        for column in REQUIRED_PROVENANCE:
            if not (row[column] or "").strip():
                raise DataFileError(f"{where}, column {column!r}: empty provenance")
        records.append({
            "figure": figure, "panel": panel, "series": series, "medium": medium,
            "alpha_deg": alpha, "abscissa": abscissa, "value": value,
            "scan": row["scan"].strip(), "method": row["method"].strip(),
            "digitised_by": row["digitised_by"].strip(), "uncertainty": uncertainty,
            "model": PANEL_MODEL[panel], "quantity": FIGURE_QUANTITY[figure],
            "file": path.name,
        })
    return pd.DataFrame.from_records(
        records, columns=[*DIGITISED_COLUMNS, "model", "quantity", "file"])


def load_all_digitised(directory=None) -> pd.DataFrame:
    """Concatenate every ``*.csv`` in ``directory`` (default ``data/digitised``).

    Returns an empty DataFrame with the same columns when there are none (the shipped
    state: the project holds no digitised points).
    """
    directory = Path(directory) if directory is not None else DIGITISED_DIR
    frames = [load_digitised(p) for p in sorted(directory.glob("*.csv"))]
    if not frames:
        return pd.DataFrame(columns=[*DIGITISED_COLUMNS, "model", "quantity", "file"])
    return pd.concat(frames, ignore_index=True)


def as_coefficient_table(points: pd.DataFrame) -> pd.DataFrame:
    """Digitised Figs. 5-8 points in the figure-CSV layout of the aerodynamics notebook.

    Columns ``model, configuration, medium, source, alpha_deg, CN, CA, Cm``; each point
    fills the coefficient its figure shows (Fig. 8 fills CN from ``abscissa`` and Cm) and
    leaves the others NaN; ``source`` is ``"digitised: <scan>"``.
    """
    rows = []
    for rec in points.itertuples(index=False):
        row = {"model": rec.model, "configuration": rec.series, "medium": rec.medium,
               "source": f"digitised: {rec.scan}", "alpha_deg": rec.alpha_deg,
               "CN": math.nan, "CA": math.nan, "Cm": math.nan, "figure": rec.figure}
        row[rec.quantity] = rec.value
        if rec.figure == 8:
            row["CN"] = rec.abscissa
        rows.append(row)
    return pd.DataFrame.from_records(
        rows, columns=["model", "configuration", "medium", "source", "alpha_deg",
                       "CN", "CA", "Cm", "figure"])
