"""The register of reconstruction parameters, ``data/reconstruction.csv``, as a parameter space.

Each row of the register is one admissible reading of a lost or ambiguous input of the
motion study or the afterbodies, with its page, OCR tokens and the argument for it. A
*parameter* collects its rows: a ``choice`` parameter takes one of its readings, a ``range``
parameter any value between ``low`` and ``high``; ``fact`` rows are fixed numbers the
readings use (the Fig. 10 Mach label). A *point* of the space is a dict ``{parameter:
reading name (choice) or number (range)}``; :func:`primary_point` is the project's reading.

For the global sensitivity analysis every parameter is mapped from the unit interval
(:func:`point_from_unit`): a range linearly, a choice by equal slices in register order.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from trailblazer.note.data import DataFileError, cell_number, load_value_rows

__all__ = ["Parameter", "parameters", "fact", "primary_point", "point_from_unit", "geometry_label",
           "point_label", "reading_value", "reading_words", "is_calibrated", "primary_readings",
           "label_words", "label_is_calibrated",
           "register_rows", "validate_point"]

_KINDS = ("choice", "range", "fact")
_REGISTER = "reconstruction"


@dataclass(frozen=True)
class Parameter:
    """One reconstruction parameter.

    Attributes
    ----------
    name : str
    kind : {"choice", "range"}
    readings : tuple of str
        Reading names in register order (a range's rows name argued values in it).
    primary : str or float
        The project's reading (a name for a choice, a number for a range).
    low, high : float or None
        Bounds of a range.
    applies_to : str
        ``model1``, ``model2`` or ``both``.
    unit : str
    """

    name: str
    kind: str
    readings: tuple
    primary: object
    low: float | None
    high: float | None
    applies_to: str
    unit: str

    def from_unit(self, u: float):
        """The reading at ``u`` in [0, 1]: equal slices for a choice, linear for a range."""
        u = min(max(float(u), 0.0), 1.0)
        if self.kind == "range":
            return self.low + u * (self.high - self.low)
        return self.readings[min(int(u * len(self.readings)), len(self.readings) - 1)]

    def alternatives(self) -> list:
        """Every reading but the primary one (a range: its two ends)."""
        if self.kind == "range":
            return [v for v in (self.low, self.high) if v != self.primary]
        return [r for r in self.readings if r != self.primary]


@functools.cache
def register_rows() -> tuple:
    """The validated rows of ``data/reconstruction.csv`` (value-file checks plus its own)."""
    rows = load_value_rows(_REGISTER)
    for row in rows:
        where = f"reconstruction.csv: row {row['_row']}"
        for column in ("parameter", "reading", "kind", "primary", "applies_to"):
            if not (row.get(column) or "").strip():
                raise DataFileError(f"{where}, column {column!r}: empty")
        if row["kind"] not in _KINDS:
            raise DataFileError(f"{where}, column 'kind': {row['kind']!r} is not one of {_KINDS}")
        if row["primary"] not in ("yes", "no"):
            raise DataFileError(f"{where}, column 'primary': {row['primary']!r} is not yes or no")
        if row["applies_to"] not in ("model1", "model2", "both"):
            raise DataFileError(f"{where}, column 'applies_to': {row['applies_to']!r} is not "
                                "model1, model2 or both")
        for column in ("low", "high"):
            row[column] = cell_number(row[column], where, column,
                                      allow_empty=row["kind"] != "range")
        if row["kind"] == "range" and not row["low"] < row["high"]:
            raise DataFileError(f"{where}, columns 'low', 'high': {row['low']} is not below "
                                f"{row['high']}")
    return tuple(rows)


@functools.cache
def parameters() -> tuple:
    """The parameters of the register (choices and ranges), in register order."""
    groups: dict[str, list] = {}
    for row in register_rows():
        if row["kind"] != "fact":
            groups.setdefault(row["parameter"], []).append(row)
    out = []
    for name, rows in groups.items():
        kinds = {r["kind"] for r in rows}
        if len(kinds) != 1:
            raise DataFileError(f"reconstruction.csv: parameter {name!r} mixes kinds {kinds}")
        kind = kinds.pop()
        readings = tuple(dict.fromkeys(r["reading"] for r in rows))
        primaries = {r["reading"] for r in rows if r["primary"] == "yes"}
        if len(primaries) != 1:
            raise DataFileError(f"reconstruction.csv: parameter {name!r} needs exactly one "
                                f"primary reading, has {sorted(primaries)}")
        primary_reading = primaries.pop()
        applies = {r["applies_to"] for r in rows}
        applies_to = applies.pop() if len(applies) == 1 else "both"
        if kind == "range":
            primary = next(r["value"] for r in rows if r["reading"] == primary_reading)
            out.append(Parameter(name, kind, readings, primary, rows[0]["low"], rows[0]["high"],
                                 applies_to, rows[0]["unit"]))
        else:
            out.append(Parameter(name, kind, readings, primary_reading, None, None, applies_to,
                                 rows[0]["unit"]))
    return tuple(out)


def fact(parameter: str) -> float:
    """The value of a ``fact`` row of the register by its parameter name."""
    for row in register_rows():
        if row["kind"] == "fact" and row["parameter"] == parameter:
            return row["value"]
    raise DataFileError(f"reconstruction.csv: no fact row for parameter {parameter!r}")


def reading_value(parameter: str, reading: str, model: str | None = None) -> float:
    """The ``value`` of one reading row (for a model when the reading has one row per model)."""
    rows = [r for r in register_rows() if r["parameter"] == parameter and r["reading"] == reading]
    if model is not None and len(rows) > 1:
        rows = [r for r in rows if r["applies_to"] in (model, "both")]
    if len(rows) != 1:
        raise DataFileError(f"reconstruction.csv: {len(rows)} rows for {parameter}={reading}"
                            + (f" ({model})" if model else ""))
    return rows[0]["value"]


def _reading_rows(parameter: str, reading) -> list:
    rows = [r for r in register_rows() if r["parameter"] == parameter]
    if not rows:
        raise KeyError(f"reconstruction.csv has no parameter {parameter!r}")
    if rows[0]["kind"] == "range":
        return rows[:1]
    return [r for r in rows if r["reading"] == reading]


def reading_words(parameter: str, reading) -> str:
    """The register's words for one reading (a range: the words of its argued row, with the
    value when it is not the primary one), ``"calibrated"`` appended where it applies."""
    rows = _reading_rows(parameter, reading)
    if not rows:
        raise KeyError(f"reconstruction.csv: {parameter} has no reading {reading!r}")
    words = rows[0]["words"] or f"{parameter} = {reading}"
    if rows[0]["kind"] == "range" and float(reading) != rows[0]["value"]:
        argued = [r for r in register_rows() if r["parameter"] == parameter
                  and r["value"] == float(reading) and r["words"]]
        words = argued[0]["words"] if argued else (
            f"{_parameter_words(parameter)} {float(reading):+g} {rows[0]['unit']}")
    return words


def _parameter_words(parameter: str) -> str:
    """``cn_deficit_offset.model1`` as ``cn deficit offset (model 1)``."""
    name, _, model = parameter.partition(".")
    model = f" (model {model.removeprefix('model')})" if model else ""
    return name.replace("_", " ") + model


def is_calibrated(parameter: str, reading) -> bool:
    """True when the register marks the reading as motivated by a fit (column calibrated)."""
    return any(r["calibrated"] == "yes" for r in _reading_rows(parameter, reading))


def primary_readings(model: str | None = None) -> list[tuple[str, str, str]]:
    """``(parameter, primary reading, words)`` of every parameter (of ``model`` when given)."""
    out = []
    for p in parameters():
        if model is not None and p.applies_to not in (model, "both"):
            continue
        reading = f"{p.primary:g}" if p.kind == "range" else p.primary
        out.append((p.name, reading, reading_words(p.name, p.primary)))
    return out


def _label_parts(label: str) -> list[tuple[str, str]] | None:
    """``[(parameter, reading), ...]`` of a study point's label (``"primary"``: none), or
    None when ``label`` is not a study label (a claim's reading already in words)."""
    if label == "primary":
        return []
    parts = []
    for part in label.split(", "):
        name, sep, reading = part.partition("=")
        if not sep or " " in name:
            return None
        parts.append((name, reading))
    return parts


def label_words(label: str) -> str:
    """A study point's label in the register's words, ``(calibrated)`` where it applies.

    ``"primary"`` becomes "the primary readings"; ``"cn_reading=ratio, lip_radius=r0p9"``
    the words of both readings joined by " and ". A label that is not a study label (a
    claim's own reading, already in words) or names an unknown parameter is kept.
    """
    parts = _label_parts(label)
    if parts is None:
        return label
    if not parts:
        return "the primary readings"
    out = []
    for name, reading in parts:
        try:
            words = reading_words(name, reading)
            if is_calibrated(name, reading) and "calibrated" not in words:
                words += " (calibrated)"
        except (KeyError, ValueError):
            words = f"{name}={reading}"
        out.append(words)
    return " and ".join(out)


def label_is_calibrated(label: str) -> bool:
    """True when any reading of a study label is marked calibrated in the register."""
    try:
        return any(is_calibrated(n, r) for n, r in _label_parts(label) or [])
    except (KeyError, ValueError):
        return False


def primary_point() -> dict:
    """The project's reading of every parameter."""
    return {p.name: p.primary for p in parameters()}


def validate_point(point: dict) -> dict:
    """Check a point names every parameter with an admissible reading; return a copy."""
    out = {}
    for p in parameters():
        if p.name not in point:
            raise ValueError(f"point has no value for parameter {p.name!r}")
        value = point[p.name]
        if p.kind == "range":
            value = float(value)
            if not p.low <= value <= p.high:
                raise ValueError(f"{p.name} = {value} is outside its range [{p.low}, {p.high}]")
        elif value not in p.readings:
            raise ValueError(f"{p.name} = {value!r} is not one of {p.readings}")
        out[p.name] = value
    extra = set(point) - set(out)
    if extra:
        raise ValueError(f"unknown parameters {sorted(extra)}; known: "
                         f"{[p.name for p in parameters()]}")
    return out


def point_from_unit(u) -> dict:
    """A point from unit coordinates, one per parameter in register order."""
    params = parameters()
    if len(u) != len(params):
        raise ValueError(f"expected {len(params)} unit coordinates, got {len(u)}")
    return {p.name: p.from_unit(x) for p, x in zip(params, u, strict=True)}


def point_label(point: dict) -> str:
    """How ``point`` differs from the primary reading (``"primary"`` if it does not)."""
    primary = primary_point()
    parts = []
    for p in parameters():
        value = point[p.name]
        if value != primary[p.name]:
            parts.append(f"{p.name}={value:g}" if p.kind == "range" else f"{p.name}={value}")
    return ", ".join(parts) or "primary"


def geometry_label(reading: str, lip: str) -> str:
    """Label of an antenna geometry in the study's style (``"primary"`` for the primary)."""
    primary = primary_point()
    parts = [f"{name}={value}" for name, value, main in (
        ("boundary_reading", reading, primary["boundary_reading"]),
        ("lip_radius", lip, primary["lip_radius"])) if value != main]
    return ", ".join(parts) or "primary"
