"""The note's motion and afterbody statements the study tests, tied to the claims register.

The statements are the rows of ``data/study_statements.csv``: :func:`statements` reads and
validates the file once and returns them in file order; the module attribute ``STATEMENTS``
is the same tuple, read when first asked for (importing the module reads no file). Each
:class:`Statement` names the claim of ``data/claims.csv`` whose note value and tolerance
judge it, and how its value is made from the study's outputs of one point: a run output
(``run``: model, damped, output of :mod:`~trailblazer.note.study.outputs`), a difference of
two outputs, an afterbody output (:func:`trailblazer.note.study.afterbody.afterbody_outputs`)
or an input of the point (:func:`trailblazer.note.study.trajectories.point_outputs`). One
statement has no row in the register: the antenna is never exposed (p. 9), judged as the
largest total angle of the damped model 1 run minus the antenna onset of the point's
reading, <= 0.

Columns of the file:

``key``
    the statement's name in the study's results (lower-case snake_case, unique).
``claim_id``
    the id of its claim in ``data/claims.csv``; empty for a statement the register lacks.
``description``
    what is computed, in words; the field ``{note}`` is replaced by the claim's note value
    and unit (:meth:`~trailblazer.note.claims.register.Claim.note_display`), so that the
    note's numbers are written once, in the register.
``unit``
    a unit of :data:`trailblazer.units.UNITS`, the claim's own or a spelling of it.
``term``, ``minus_term``
    the statement's value is ``term`` minus ``minus_term`` (empty: ``term`` alone). A term
    is ``run:<model>:damped:<output>`` or ``run:<model>:undamped:<output>`` for an output of
    a reentry run (:data:`~trailblazer.note.study.outputs.RUN_OUTPUTS`), and
    ``afterbody:<model>:<output>`` or ``point:<model>:<output>`` for an afterbody output or
    an input of the point.
``group``
    ``motion``, ``afterbody`` or ``point`` (how the study's tables and tornado plots
    group the statements).
``page``, ``confidence``
    provenance: the claim's page and confidence, written again and checked against the
    register so that the file names its sources; the row without a claim gives its own.
``note``
    anything a reader should know; required for a statement without a claim.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

from trailblazer.note.bodies import MODELS
from trailblazer.note.claims import evaluate_claim, load_claims, parse_tolerance
from trailblazer.note.data import CONFIDENCE_LEVELS, DATA_DIR, DataFileError, read_csv_rows
from trailblazer.note.study.outputs import RUN_OUTPUTS
from trailblazer.units import UNITS

__all__ = ["Statement", "STATEMENTS_FILE", "STATEMENT_COLUMNS", "GROUPS",
           "TERM_SOURCES", "statements", "load_statements", "claim", "judge",
           "statement_value"]

#: The file of the study's statements, in ``data/``.
STATEMENTS_FILE = "study_statements.csv"
#: Its columns (any order in the file; more columns are allowed).
STATEMENT_COLUMNS = ("key", "claim_id", "description", "unit", "term", "minus_term", "group",
                     "page", "confidence", "note")
#: The allowed ``group`` of a statement.
GROUPS = ("motion", "afterbody", "point")
#: The allowed source of a term: a reentry run, the afterbody outputs, the point's inputs.
TERM_SOURCES = ("run", "afterbody", "point")
_DAMPING = {"damped": True, "undamped": False}
_NOTE_FIELD = "{note}"
_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")


@dataclass(frozen=True)
class Statement:
    """One stated output: ``key``, its claim id, a description and how to compute it.

    ``terms`` is a tuple of ``(source, model, damped, output)`` with source ``"run"``,
    ``"afterbody"`` or ``"point"`` (inputs of the point itself, :func:`.trajectories.point_outputs`;
    then ``damped`` is ignored); two terms mean first minus second. ``group`` is
    ``"motion"``, ``"afterbody"`` or ``"point"``. ``page`` and ``confidence`` are the
    statement's provenance (its claim's, or its own for a statement without a claim).
    """

    key: str
    claim_id: str | None
    description: str
    unit: str
    terms: tuple
    group: str
    page: str = ""
    confidence: str = ""


@functools.cache
def _claims() -> dict:
    return {c.id: c for c in load_claims()}


def _term(text: str, where: str, column: str) -> tuple:
    """Parse one term cell (see the module docstring) into ``(source, model, damped, output)``.

    Afterbody and point terms get ``damped = True``, which :func:`statement_value` ignores.
    """
    parts = text.split(":")
    source = parts[0]
    if source not in TERM_SOURCES:
        raise DataFileError(f"{where}, column {column!r}: source {source!r} of {text!r} is not "
                            f"one of {TERM_SOURCES}")
    form = ("run:<model>:damped|undamped:<output>" if source == "run"
            else f"{source}:<model>:<output>")
    if len(parts) != (4 if source == "run" else 3):
        raise DataFileError(f"{where}, column {column!r}: {text!r} is not of the form {form}")
    model, output = parts[1], parts[-1]
    if model not in MODELS:
        raise DataFileError(f"{where}, column {column!r}: model {model!r} of {text!r} is not "
                            f"one of {MODELS}")
    damped = True
    if source == "run":
        if parts[2] not in _DAMPING:
            raise DataFileError(f"{where}, column {column!r}: {parts[2]!r} of {text!r} is not "
                                f"one of {tuple(_DAMPING)}")
        damped = _DAMPING[parts[2]]
        if output not in RUN_OUTPUTS:
            raise DataFileError(f"{where}, column {column!r}: {output!r} is not an output of "
                                f"a run; outputs: {', '.join(RUN_OUTPUTS)}")
    elif not _NAME.match(output):
        raise DataFileError(f"{where}, column {column!r}: output {output!r} of {text!r} is not "
                            f"a snake_case name")
    return (source, model, damped, output)


def _note_words(c) -> str:
    """The claim's note value with its unit, as a description quotes it."""
    unit = "" if c.unit == "1" else (f" per {c.unit[2:]}" if c.unit.startswith("1/")
                                      else f" {c.unit}")
    return f"{c.note_display()}{unit}"


def _statement(row: dict, where: str, claims: dict) -> Statement:
    """One validated row of the statements file as a :class:`Statement`."""
    key = row["key"]
    if not _NAME.match(key):
        raise DataFileError(f"{where}, column 'key': {key!r} is not a lower-case snake_case "
                            f"name")
    where = f"{where} (key {key!r})"
    claim_id = row["claim_id"] or None
    c = None
    if claim_id is not None:
        if claim_id not in claims:
            raise DataFileError(f"{where}, column 'claim_id': {claim_id!r} is not an id of "
                                f"claims.csv")
        c = claims[claim_id]
    unit = row["unit"]
    if unit not in UNITS:
        raise DataFileError(f"{where}, column 'unit': {unit!r} is not a known unit; known "
                            f"units: {', '.join(sorted(UNITS))}")
    if c is not None and UNITS.get(c.unit) != UNITS[unit]:
        raise DataFileError(f"{where}, column 'unit': {unit!r} is not the unit of claim "
                            f"{claim_id}, {c.unit!r}")
    description = row["description"]
    if not description:
        raise DataFileError(f"{where}, column 'description': empty")
    if _NOTE_FIELD in description:
        if c is None:
            raise DataFileError(f"{where}, column 'description': {_NOTE_FIELD} needs a claim "
                                f"to take the note's value from")
        description = description.replace(_NOTE_FIELD, _note_words(c))
    if "{" in description or "}" in description:
        raise DataFileError(f"{where}, column 'description': a brace other than the field "
                            f"{_NOTE_FIELD}")
    if not row["term"]:
        raise DataFileError(f"{where}, column 'term': empty")
    terms = (_term(row["term"], where, "term"),)
    if row["minus_term"]:
        terms += (_term(row["minus_term"], where, "minus_term"),)
    group = row["group"]
    if group not in GROUPS:
        raise DataFileError(f"{where}, column 'group': {group!r} is not one of {GROUPS}")
    if row["confidence"] not in CONFIDENCE_LEVELS:
        raise DataFileError(f"{where}, column 'confidence': {row['confidence']!r} is not one "
                            f"of {CONFIDENCE_LEVELS}")
    if not row["page"]:
        raise DataFileError(f"{where}, column 'page': empty provenance")
    if c is not None:
        for column in ("page", "confidence"):
            if row[column] != getattr(c, column):
                raise DataFileError(f"{where}, column {column!r}: {row[column]!r} differs from "
                                    f"the {column} of claim {claim_id} in claims.csv, "
                                    f"{getattr(c, column)!r}")
    elif not row["note"]:
        raise DataFileError(f"{where}, column 'note': a statement without a claim needs a "
                            f"note saying where it comes from and how it is judged")
    return Statement(key, claim_id, description, unit, terms, group, row["page"],
                     row["confidence"])


def load_statements(path: Path | str | None = None) -> tuple[Statement, ...]:
    """Load and validate a statements file (default ``data/study_statements.csv``).

    Parameters
    ----------
    path : path, optional
        The CSV to read; its claim ids are looked up in the project's ``data/claims.csv``.

    Returns
    -------
    tuple of Statement
        In file order, descriptions with the claim's note value filled in.

    Raises
    ------
    DataFileError
        Naming the file, the line (as an editor shows it), the column and the allowed values:
        a missing column, an empty or duplicate key, an unknown claim id, unit, group,
        confidence, term source, model, damping or run output, a unit other than the claim's,
        a page or confidence that differs from the claim's, a statement without claim or
        note.
    """
    path = Path(path) if path is not None else DATA_DIR / STATEMENTS_FILE
    claims = _claims()
    out, seen = [], {}
    for row in read_csv_rows(path, STATEMENT_COLUMNS):
        where = f"{path.name}: line {row['_line']}"
        statement = _statement(row, where, claims)
        if statement.key in seen:
            raise DataFileError(f"{where}, column 'key': duplicate of line "
                                f"{seen[statement.key]} ({statement.key!r})")
        seen[statement.key] = row["_line"]
        out.append(statement)
    return tuple(out)


@functools.cache
def statements() -> tuple[Statement, ...]:
    """The study's statements of the note, one :class:`Statement` each (read once)."""
    return load_statements()


def __getattr__(name: str):
    # ``STATEMENTS`` is read from data/ when first asked for, not at import
    if name == "STATEMENTS":
        return statements()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def claim(statement: Statement):
    """The register claim that judges ``statement`` (a made-up one for the exposure test)."""
    if statement.claim_id is not None:
        claims = _claims()
        if statement.claim_id not in claims:
            raise KeyError(f"claims register has no {statement.claim_id} for {statement.key}")
        return claims[statement.claim_id]
    template = _claims()["C62"]
    return replace(template, id=statement.key, statement=statement.description,
                   page=statement.page, confidence=statement.confidence, note_value=0.0,
                   tolerance=parse_tolerance("le:0"),
                   tolerance_reason="'will not become exposed' (p. 9): a bound, no slack")


def statement_value(statement: Statement, runs: dict, afterbody: dict,
                    point: dict | None = None) -> float:
    """Value of ``statement`` from ``runs[(model, damped)][output]``,
    ``afterbody[model][output]`` and ``point[model][output]``; NaN when a term is missing or
    NaN."""
    values = []
    for source, model, damped, output in statement.terms:
        table = (runs.get((model, damped), {}) if source == "run" else
                 afterbody.get(model, {}) if source == "afterbody" else
                 (point or {}).get(model, {}))
        value = table.get(output, math.nan)
        values.append(math.nan if value is None else float(value))
    return values[0] if len(values) == 1 else values[0] - values[1]


def judge(statement: Statement, value: float) -> bool:
    """True when ``value`` reproduces the statement under its claim's tolerance (for a
    consistency check of the register: when it is consistent)."""
    if value is None or not math.isfinite(value):
        return False
    c = claim(statement)
    probe = replace(c, result_key="study:value", terms=("study:value",), signs=(1,),
                    readings=())
    # a consistency check (e.g. C72, C15) passes as "consistent", a checked claim as
    # "reproduced"
    verdict = evaluate_claim(probe, {"study": {"value": float(value)}}).verdict
    return verdict in ("reproduced", "consistent")
