"""Any pandas Series or DataFrame shown through the project's table formatter.

A notebook that ends a cell with a bare DataFrame or Series gets pandas' own rendering: an
index column of row numbers, snake_case headers and, for a Series, a ``dtype: object`` line.
:func:`show_frame` shows the same data as a :class:`~trailblazer.publish.export.Table`
instead: headers in words, a meaningful index kept as the first column (a plain 0, 1, 2 ...
index dropped), numbers to a stated number of significant digits in the note's style
(:func:`~trailblazer.publish.export.format_number`), and lists, tuples and mappings written
out as text rather than as Python literals.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Mapping

import numpy as np
import pandas as pd

from trailblazer.publish.export import Table, format_number

__all__ = ["words", "cell_text", "frame_table", "show_frame"]

#: Unit suffixes of column names written in words (``alpha_deg`` -> ``alpha, deg``).
_UNITS = {"deg": "deg", "rad": "rad", "ft": "ft", "ft2": "ft²", "ft3": "ft³", "s": "s",
          "percent": "%", "pct": "%", "pa": "Pa", "lbf": "lbf", "slug": "slug",
          "slug_ft2": "slug ft²", "ft_s": "ft/s", "rad_s": "rad/s", "deg_s": "deg/s",
          "per_rad": "per rad", "per_deg": "per deg",
          "per_ft": "per ft", "lb_ft2": "lb/ft²", "km": "km"}


_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076"
                             "\u2077\u2078\u2079")
_IDENTIFIER = re.compile(r"^[a-z][a-z0-9]*(?:_[a-z0-9]+)+$")


def _power_of_ten(value: float, digits: int) -> str:
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa
    return f"{mantissa}\u00a0\u00d7\u00a010{str(int(exponent)).translate(_SUPERSCRIPT)}"


def words(name) -> str:
    """A column or index name in words: ``cn_slope_change_percent`` -> ``cn slope change, %``.

    A trailing unit token (``_deg``, ``_ft``, ``_percent``, ``_slug_ft2`` ...) is set off by a
    comma; names that are not identifiers (``"note (p. 4)"``) are returned unchanged.
    """
    if isinstance(name, tuple):
        return " ".join(words(part) for part in name if str(part))
    text = str(name)
    if " " in text or not text.replace("_", "").replace(".", "").isalnum():
        return text
    lower = text.lower()
    for suffix in sorted(_UNITS, key=len, reverse=True):
        if lower.endswith("_" + suffix) and len(lower) > len(suffix) + 1:
            head = text[: -len(suffix) - 1].replace("_", " ").replace(".", " ")
            return f"{head}, {_UNITS[suffix]}"
    return text.replace("_", " ").replace(".", " ")


def cell_text(value, digits: int = 4) -> str:
    """One value as table text: numbers to ``digits`` significant digits (below 1e-4 or from
    1e12 on as a power of ten, ``2.687 × 10⁻¹²``), ``yes``/``no`` for booleans, empty for
    None or NaN, a list or tuple joined by commas, a mapping as ``key: value; ...``, a
    snake_case identifier in words."""
    if digits < 1:
        raise ValueError(f"digits {digits} must be 1 or more")
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, numbers.Integral):
        return format_number(int(value))
    if isinstance(value, numbers.Real):
        value = float(value)
        if not math.isfinite(value):
            return "" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        if value != 0.0 and not 1e-4 <= abs(value) < 1e12:
            return _power_of_ten(value, digits)      # 2.687 x 10^-12, not 0.000000000002687
        return format_number(float(f"{value:.{digits}g}"))
    if isinstance(value, Mapping):
        return "; ".join(f"{words(k)}: {cell_text(v, digits)}" for k, v in value.items())
    if isinstance(value, (list, tuple, np.ndarray)):
        return ", ".join(cell_text(v, digits) for v in value)
    text = str(value)
    return words(text) if _IDENTIFIER.match(text) else text   # tangent_wedge -> tangent wedge


def frame_table(data, caption: str | None = None, *, digits: int = 4,
                index: bool | None = None, notes: str | None = None) -> Table:
    """``data`` (a DataFrame or Series) as a :class:`Table` of text cells.

    Parameters
    ----------
    data : pandas.DataFrame or pandas.Series
        The values. A Series becomes two columns: its index and its values.
    caption, notes : str, optional
        Passed to :class:`Table`.
    digits : int
        Significant digits of every number (the note prints three or four).
    index : bool, optional
        Show the index as the first column; by default only when it is not 0, 1, 2 ...

    Raises
    ------
    ValueError
        When ``data`` is neither a DataFrame nor a Series, or ``digits`` is below 1.
    """
    if isinstance(data, pd.Series):
        name = words(data.name) if data.name is not None else "value"
        data = data.to_frame(name=name)
    if not isinstance(data, pd.DataFrame):
        raise ValueError(f"data must be a pandas DataFrame or Series, got {type(data).__name__}")
    if index is None:
        index = not (isinstance(data.index, pd.RangeIndex) and data.index.start == 0
                     and data.index.step == 1)
    frame = data.reset_index() if index else data.reset_index(drop=True)
    if index and frame.columns[0] == "index":
        frame = frame.rename(columns={"index": ""})
    labels = list(frame.columns[: data.index.nlevels]) if index else []
    # row labels that are identifiers read as words too (``n_runs`` -> ``n runs``)
    text = pd.DataFrame({words(c): [words(v) if c in labels and isinstance(v, str)
                                    else cell_text(v, digits) for v in frame[c]]
                         for c in frame.columns})
    return Table(text, caption, notes=notes)


def show_frame(data, caption: str | None = None, *, digits: int = 4,
               index: bool | None = None, notes: str | None = None) -> None:
    """Display :func:`frame_table` of ``data`` (returns nothing, so the cell shows only it)."""
    from IPython.display import display

    display(frame_table(data, caption, digits=digits, index=index, notes=notes))
