"""The claims register of TN D-2786: its columns, its verdict taxonomy and its loader.

``data/claims.csv`` holds one row per quantitative statement of the note (TN D-2786): what
the note says, where (page), what kind of check our number is (``basis``), how close it must
come and why that is fair, which result of the build (``build/results/<stem>.json``) is our
number, the same number under the other admissible readings of what the note left
unreadable, and the verdict the register expects. This module loads and validates the
register; :mod:`~trailblazer.note.claims.evaluate` scores a build against it.

Verdict taxonomy
----------------
The verdicts fall into three groups that are never added together:

*Checks of the note by our own computation* (``basis`` ``computed``):

``reproduced``
    our independent computation agrees with the note within a tolerance argued from the
    note's printed precision and the stated test accuracy (never from our result).
``reading_dependent``
    the outcome is fixed by an assumption we had to make: the admissible readings (column
    ``readings``) give different outcomes; every reading's value is shown.
``not_reproduced``
    computed, and it disagrees; the ``reason`` gives the quantified cause where known.
``not_attempted``
    checkable in principle, not computed (no result key; the reason says what is missing).

*Consistency checks of our inputs* (``basis`` ``input``, ``decode``, ``circular`` or ``bound``):

``consistent``
    a restated or decoded input, a value set from the statement itself (circular) or a
    bound that holds by construction agrees with the note; kept and shown as a guard, never
    counted as reproduced.
``inconsistent``
    such a check fails (a decode or input disagrees with another statement of the note).
``reading_dependent``
    as above: consistent under some admissible readings only.

*Statements that cannot be checked* (``basis`` ``lost``):

``not_reproducible``
    rests on the measured points of Figs. 5-8 or the curves of Figs. 10-11 (lost with the
    scan) or on a property of the measurement; no result key.

Evaluation adds ``invalid``: a result that is null, NaN or infinite, of the wrong type, or
absent from the build. It is never a verdict the register may expect, and it fails
``python -m trailblazer claims``.

Register columns
----------------
``id``
    ``C01``, ``C02``, ... unique.
``page``
    where the note says it (``4``, ``1, 5, 10``, ``Table I``, ``Fig. 11(a)``).
``section``
    the book chapter that follows that part of the note: one of :data:`SECTIONS`.
``statement``
    the claim in our own words.
``quantity``, ``unit``
    short name of the compared quantity and its unit (``1`` dimensionless, ``bool``, ``text``).
``note_value`` | ``note_low`` and ``note_high`` | ``note_text``
    the note's number, range or text (``true``/``false`` for yes/no statements).
``tolerance``
    the rule (grammar below); empty only without a result key.
``tolerance_reason``
    the tolerance argument: the note's printed precision, "about", the stated test accuracy.
``result_key``
    an expression of result keys ``<stem>:<dotted.key>`` into ``build/results/<stem>.json``:
    one key, or keys joined by `` - `` and `` + `` (``A - B``, ``A - B - C + D``); empty for
    ``lost`` and ``not_attempted`` rows.
``readings``
    ``label = expression; label = expression; ...`` (a label holds no ``;``; the expression
    follows its last ``=``): our value under each admissible
    reading of an assumption (helium stagnation temperature, viscosity law, which angle
    19.8 deg measures from, ...). The first reading is the one this build uses and its
    expression equals ``result_key``. Required (two or more) for ``reading_dependent``.
``sensitivity``
    a key ``<stem>:<dotted.key>`` where the reconstruction study may put this claim's
    sensitivity (:mod:`~trailblazer.note.claims.evaluate` documents the entry's format);
    absent from the build means "not studied".
``kind``
    what sort of check a row with a result is (:data:`KINDS`): ``numeric`` (a number agrees
    within a tolerance), ``bound`` (a bound or inequality holds), ``sign_or_existence`` (a
    sign, an ordering or the existence of a feature such as a trim) or ``absence`` ("the
    theory does not predict X": a feature is absent). Empty for ``lost`` and
    ``not_attempted`` rows. The headline counts reproduced claims by kind, numeric first.
``basis``
    what our number is: ``computed``, ``input``, ``decode``, ``circular``, ``bound`` or
    ``lost`` (:data:`BASES`); it fixes the verdicts the row may expect (:data:`ALLOWED`).
``expected_verdict``
    the verdict the register expects: the regression lock (see below).
``reason``
    why the expected verdict is what it is (required unless ``reproduced``).
``ocr_tokens``, ``method``, ``confidence``
    provenance of the note's value, as in :mod:`trailblazer.note.data`.

Tolerance grammar
-----------------
``rel:X``
    ``|ours - note| <= X |note|``.
``abs:X``
    ``|ours - note| <= X`` (in ``unit``).
``range`` or ``range:X``
    ``note_low - X <= ours <= note_high + X``.
``le:X`` / ``ge:X``
    bounds: ``ours <= note + X`` ("never exceeds") / ``ours >= note - X``.
``equal``
    ``ours == note_text`` for strings (an ordering such as ``body>nozzle_antenna>nozzle``)
    and booleans (``true``/``false``).
``brackets``
    ``ours`` is a list ``[a, b]`` (a band, e.g. Re/ft at M -/+ its accuracy) that must
    contain ``note_value``.
``any:RULE``, ``all:RULE``, ``none:RULE``
    ``ours`` is a list (e.g. stable trim angles); some / every / no element satisfies RULE.

The regression lock
-------------------
The expected verdicts were written from this project's own builds. Agreement with them
("as expected") shows only that nothing changed since the register was last judged; it is
not evidence that anything is right. A verdict worse than expected is a **regression** and
an ``invalid`` result is a failure; a better one is an **improvement**, reported so the
register can be re-judged.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from trailblazer.note.data import (
    CONFIDENCE_LEVELS,
    DATA_DIR,
    DataFileError,
    cell_number,
    read_csv_rows,
)

__all__ = [
    "REGISTER",
    "REGISTER_COLUMNS",
    "OWN_RESULTS",
    "SECTIONS",
    "BASES",
    "KINDS",
    "KIND_TITLES",
    "ALLOWED",
    "VERDICTS",
    "GROUPS",
    "group_of",
    "format_number",
    "Tolerance",
    "Reading",
    "Claim",
    "ClaimResult",
    "parse_tolerance",
    "parse_expression",
    "parse_readings",
    "load_claims",
]

REGISTER = DATA_DIR / "claims.csv"
REGISTER_COLUMNS = (
    "id", "page", "section", "statement", "quantity", "unit",
    "note_value", "note_low", "note_high", "note_text",
    "tolerance", "tolerance_reason", "result_key", "readings", "sensitivity", "basis",
    "expected_verdict", "reason", "ocr_tokens", "method", "confidence", "kind",
)
SECTIONS = ("summary", "introduction", "symbols", "apparatus", "theory", "results",
            "dynamics", "concluding")

KINDS = ("numeric", "bound", "sign_or_existence", "absence")
"""What sort of check a claim is, strongest first (column ``kind``)."""
KIND_TITLES = {"numeric": "numeric agreements", "bound": "bounds",
               "sign_or_existence": "signs or existence", "absence": "absences"}
"""The kinds in words, plural (the headline: "4 of 30 numeric agreements")."""

CONSISTENCY_BASES = ("input", "decode", "circular", "bound")
BASES = ("computed", *CONSISTENCY_BASES, "lost")
"""What our number is: our own computation, a restated input, a check of our decode of the
note, a value set from the statement itself, a bound that holds by construction, or nothing
(the statement rests on lost data)."""

ALLOWED = {
    "computed": ("reproduced", "reading_dependent", "not_reproduced", "not_attempted"),
    **{basis: ("consistent", "reading_dependent", "inconsistent")
       for basis in CONSISTENCY_BASES},
    "lost": ("not_reproducible",),
}
"""The verdicts a row of each basis may expect: only ``computed`` rows can be reproduced."""

VERDICTS = ("reproduced", "reading_dependent", "not_reproduced", "not_attempted",
            "consistent", "inconsistent", "not_reproducible")
GROUPS = {
    "checked": ("reproduced", "reading_dependent", "not_reproduced", "not_attempted"),
    "consistency": ("consistent", "reading_dependent", "inconsistent"),
    "unreproducible": ("not_reproducible",),
}
"""Verdict groups, by basis: ``checked`` (computed), ``consistency``, ``unreproducible``."""

RULES = ("rel", "abs", "range", "le", "ge", "equal", "brackets")
QUANTIFIERS = ("any", "all", "none")
# Files in results/ that the scorecard itself writes: never read back as results.
OWN_RESULTS = ("scorecard", "99_scorecard")

_ID = re.compile(r"C\d{2,3}")
_KEY = re.compile(r"[A-Za-z0-9_]+:[A-Za-z0-9_]+(\.[A-Za-z0-9_]+)*")


def group_of(basis: str) -> str:
    """The verdict group of a basis: ``checked``, ``consistency`` or ``unreproducible``."""
    if basis == "computed":
        return "checked"
    if basis == "lost":
        return "unreproducible"
    return "consistency"


def format_number(value: float) -> str:
    """Four significant figures, without e-notation for the magnitudes of this note."""
    value = float(value)
    if not math.isfinite(value):
        return str(value)
    if value == 0.0:
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    if magnitude >= 6:
        return f"{value / 10 ** magnitude:.4g} × 10^{magnitude}"
    if magnitude >= 4:
        return f"{value:,.0f}".replace(",", " ")
    if magnitude < -3:
        return f"{value:.3e}"
    return f"{value:.4g}"


@dataclass(frozen=True)
class Tolerance:
    """A parsed tolerance rule: ``quantifier`` (``None``, any, all, none), ``rule``, ``amount``."""

    rule: str
    amount: float = 0.0
    quantifier: str | None = None

    def __str__(self) -> str:
        text = self.rule if self.rule in ("equal", "brackets") else f"{self.rule}:{self.amount:g}"
        if self.rule == "range" and self.amount == 0.0:
            text = "range"
        return f"{self.quantifier}:{text}" if self.quantifier else text


@dataclass(frozen=True)
class Reading:
    """One admissible reading of a claim: its label and the result expression it gives."""

    label: str
    expression: str
    terms: tuple[tuple[int, str], ...]


@dataclass(frozen=True)
class Claim:
    """One row of the register (see the module docstring for the columns).

    ``terms`` are the result keys of ``result_key`` and ``signs`` their signs (+1 or -1).
    """

    id: str
    page: str
    section: str
    statement: str
    quantity: str
    unit: str
    note_value: float | None
    note_low: float | None
    note_high: float | None
    note_text: str | None
    tolerance: Tolerance | None
    tolerance_reason: str
    result_key: str
    terms: tuple[str, ...]
    expected_verdict: str
    reason: str
    ocr_tokens: str
    method: str
    confidence: str
    row: int  #: line of the register file where the claim's row starts (1-based)
    signs: tuple[int, ...] = ()
    readings: tuple[Reading, ...] = ()
    sensitivity: str = ""
    basis: str = "computed"
    kind: str = ""

    @property
    def group(self) -> str:
        """``checked``, ``consistency`` or ``unreproducible`` (:func:`group_of`)."""
        return group_of(self.basis)

    def note_display(self) -> str:
        """The note's value as shown in the scorecard (``<= 19.8``, ``15 to 20``, ...)."""
        if self.note_low is not None and self.note_high is not None:
            return f"{format_number(self.note_low)} to {format_number(self.note_high)}"
        if self.note_text is not None:
            return self.note_text
        if self.note_value is None:
            return ""
        prefix = ""
        if self.tolerance is not None:
            prefix = {"le": "<= ", "ge": ">= "}.get(self.tolerance.rule, "")
            if self.tolerance.quantifier == "none":
                prefix = "none near " + prefix
            elif self.tolerance.quantifier == "any":
                prefix = "one near " + prefix
        return f"{prefix}{format_number(self.note_value)}"


@dataclass(frozen=True)
class ClaimResult:
    """A claim evaluated against one build.

    ``value`` is ours (``None`` when invalid), ``difference`` ours minus the note's value (or
    the distance outside the range) in the claim's unit, ``verdict`` one of :data:`VERDICTS`
    or ``invalid``, ``status`` one of ``as_expected``, ``regression``, ``improvement``,
    ``invalid``. ``readings`` holds one dict per admissible reading (label, value, outcome,
    difference, detail) and ``sensitivity`` the verdict's sensitivity (``status`` robust,
    not robust or not studied, ``text``, ``source``).
    """

    claim: Claim
    value: object
    verdict: str
    difference: float | None
    status: str
    detail: str = ""
    readings: tuple[dict, ...] = ()
    sensitivity: dict | None = None


# ---------------------------------------------------------------------------------------
# Parsing of cells
# ---------------------------------------------------------------------------------------

def parse_tolerance(text: str) -> Tolerance:
    """Parse a tolerance rule (grammar in the module docstring); ValueError if malformed."""
    text = (text or "").strip()
    parts = text.split(":")
    quantifier = None
    if parts and parts[0] in QUANTIFIERS:
        quantifier = parts.pop(0)
    if not parts or parts[0] not in RULES:
        raise ValueError(f"tolerance {text!r}: rule must be one of {RULES}, optionally "
                         f"prefixed by one of {QUANTIFIERS}")
    rule = parts[0]
    if rule == "brackets" and quantifier:
        raise ValueError(f"tolerance {text!r}: 'brackets' takes no quantifier")
    if rule in ("equal", "brackets"):
        if len(parts) != 1:
            raise ValueError(f"tolerance {text!r}: {rule!r} takes no amount")
        return Tolerance(rule, 0.0, quantifier)
    if len(parts) == 1 and rule == "range":
        return Tolerance(rule, 0.0, quantifier)
    if len(parts) != 2:
        raise ValueError(f"tolerance {text!r}: expected '{rule}:<amount>'")
    try:
        amount = float(parts[1])
    except ValueError:
        raise ValueError(f"tolerance {text!r}: amount {parts[1]!r} is not a number") from None
    if not math.isfinite(amount) or amount < 0:
        raise ValueError(f"tolerance {text!r}: amount must be finite and >= 0, got {amount}")
    return Tolerance(rule, amount, quantifier)


def parse_expression(text: str) -> tuple[tuple[int, str], ...]:
    """Parse a result expression ``A``, ``A - B``, ``A - B + C`` into ``((sign, key), ...)``.

    Raises
    ------
    ValueError
        When a term is not ``<stem>:<dotted.key>`` or an operator is not `` - ``/`` + ``.
    """
    tokens = (text or "").strip().split()
    if not tokens:
        raise ValueError("empty result expression")
    terms = []
    sign = 1
    expect_key = True
    for token in tokens:
        if expect_key:
            if not _KEY.fullmatch(token):
                raise ValueError(f"{text!r}: {token!r} is not '<stem>:<dotted.key>' (terms are "
                                 f"joined by ' - ' or ' + ')")
            terms.append((sign, token))
        elif token in ("-", "+"):
            sign = -1 if token == "-" else 1
        else:
            raise ValueError(f"{text!r}: expected ' - ' or ' + ' between keys, got {token!r}")
        expect_key = not expect_key
    if expect_key:
        raise ValueError(f"{text!r}: ends with an operator")
    return tuple(terms)


def parse_readings(text: str) -> tuple[Reading, ...]:
    """Parse ``label = expression; label = expression`` (see the ``readings`` column)."""
    readings = []
    for part in (text or "").split(";"):
        if not part.strip():
            continue
        label, sep, expression = part.rpartition("=")
        label, expression = label.strip(), expression.strip()
        if not sep or not label or not expression:
            raise ValueError(f"reading {part.strip()!r} is not 'label = <stem>:<key>'")
        readings.append(Reading(label, expression, parse_expression(expression)))
    labels = [r.label for r in readings]
    if len(set(labels)) != len(labels):
        raise ValueError(f"reading labels repeat: {labels}")
    return tuple(readings)


# ---------------------------------------------------------------------------------------
# Rows
# ---------------------------------------------------------------------------------------

def _read_register_rows(path: Path) -> list[dict]:
    return read_csv_rows(path, REGISTER_COLUMNS)  # cells already stripped


def _number(row, column, where):
    return cell_number(row[column], where, column, allow_empty=True)


def _check_tolerance(row, fail, value, low, text) -> Tolerance:
    try:
        tolerance = parse_tolerance(row["tolerance"])
    except ValueError as exc:
        fail("tolerance", str(exc))
    if not row["tolerance_reason"]:
        fail("tolerance_reason", "a tolerance needs the argument why it is fair (the note's "
             "printed precision, the test accuracy)")
    rule = tolerance.rule
    if rule in ("rel", "abs", "le", "ge", "brackets") and value is None:
        fail("note_value", f"rule {rule!r} needs a numeric note_value")
    if rule == "rel" and value == 0.0:
        fail("note_value", "rule 'rel' needs a non-zero note_value")
    if rule == "range" and low is None:
        fail("note_low", "rule 'range' needs note_low and note_high")
    if rule == "equal" and text is None:
        fail("note_text", "rule 'equal' needs note_text")
    return tolerance


def _claim_from_row(row: dict, name: str) -> Claim:
    where = f"{name}: line {row['_line']}"

    def fail(column, message):
        raise DataFileError(f"{where}, column {column!r}: {message} (claim {row['id']!r})")

    if not _ID.fullmatch(row["id"]):
        raise DataFileError(f"{where}, column 'id': {row['id']!r} is not like 'C01'")
    for column in ("page", "statement", "quantity", "unit"):
        if not row[column]:
            fail(column, "empty")
    if row["section"] not in SECTIONS:
        fail("section", f"{row['section']!r} is not one of {SECTIONS}")
    value = _number(row, "note_value", where)
    low = _number(row, "note_low", where)
    high = _number(row, "note_high", where)
    text = row["note_text"] or None
    if (low is None) != (high is None):
        fail("note_high" if high is None else "note_low", "a range needs both note_low and "
             "note_high")
    if low is not None and low > high:
        fail("note_high", f"note_high {high} is below note_low {low}")
    if value is None and low is None and text is None:
        fail("note_value", "the note's value is empty (give note_value, note_low/note_high "
             "or note_text)")
    confidence = row["confidence"]
    if confidence not in CONFIDENCE_LEVELS:
        fail("confidence", f"{confidence!r} is not one of {CONFIDENCE_LEVELS}")
    if confidence in ("read", "decoded") and not row["ocr_tokens"]:
        fail("ocr_tokens", f"a {confidence} value needs its OCR tokens")
    if confidence != "read" and not row["method"]:
        fail("method", f"a {confidence} value needs a method")

    # The taxonomy: basis decides which verdicts a row may expect.
    basis = row["basis"]
    if basis not in BASES:
        fail("basis", f"{basis!r} is not one of {BASES}")
    expected = row["expected_verdict"]
    if expected not in VERDICTS:
        fail("expected_verdict", f"{expected!r} is not one of {VERDICTS}")
    if expected not in ALLOWED[basis]:
        fail("expected_verdict", f"a row of basis {basis!r} may expect only "
             f"{ALLOWED[basis]}, not {expected!r}")
    if expected != "reproduced" and not row["reason"]:
        fail("reason", f"an expected verdict {expected!r} needs a reason")

    key = row["result_key"]
    terms: tuple[tuple[int, str], ...] = ()
    needs_key = expected not in ("not_reproducible", "not_attempted")
    if key:
        if not needs_key:
            fail("result_key", f"a {expected!r} row has no result to compare; leave the key "
                 f"empty")
        try:
            terms = parse_expression(key)
        except ValueError as exc:
            fail("result_key", str(exc))
    elif needs_key:
        fail("result_key", f"empty, so the claim cannot be checked: a row of basis "
             f"{basis!r} without a result is 'not_attempted' (computed) or "
             f"'not_reproducible' (lost), not {expected!r}")

    tolerance = None
    if row["tolerance"]:
        tolerance = _check_tolerance(row, fail, value, low, text)
    elif key:
        fail("tolerance", "a claim with a result key needs a tolerance rule")

    try:
        readings = parse_readings(row["readings"])
    except ValueError as exc:
        fail("readings", str(exc))
    if readings and not key:
        fail("readings", "readings need a result key and a tolerance to be scored")
    if readings and readings[0].terms != terms:
        fail("readings", f"the first reading is the one this build uses: its expression "
             f"{readings[0].expression!r} must equal result_key {key!r}")
    if expected == "reading_dependent" and len(readings) < 2:
        fail("readings", "a 'reading_dependent' row needs two or more readings "
             "('label = <stem>:<key>; label = <stem>:<key>')")
    kind = row["kind"]
    if key and kind not in KINDS:
        fail("kind", f"{kind!r} is not one of {KINDS} (a row with a result needs a kind)")
    if not key and kind:
        fail("kind", f"a row without a result has no kind, got {kind!r}")
    sensitivity = row["sensitivity"]
    if sensitivity and not _KEY.fullmatch(sensitivity):
        fail("sensitivity", f"{sensitivity!r} is not '<stem>:<dotted.key>'")
    if sensitivity and not key:
        fail("sensitivity", "only a row with a result key has a sensitivity")

    return Claim(
        id=row["id"], page=row["page"], section=row["section"], statement=row["statement"],
        quantity=row["quantity"], unit=row["unit"], note_value=value, note_low=low,
        note_high=high, note_text=text, tolerance=tolerance,
        tolerance_reason=row["tolerance_reason"], result_key=key,
        terms=tuple(k for _, k in terms), signs=tuple(s for s, _ in terms),
        expected_verdict=expected, reason=row["reason"], ocr_tokens=row["ocr_tokens"],
        method=row["method"], confidence=confidence, row=row["_line"], readings=readings,
        sensitivity=sensitivity, basis=basis, kind=kind)


def load_claims(register: Path | str | None = None) -> list[Claim]:
    """Load and validate the claims register.

    Parameters
    ----------
    register : path, optional
        The register CSV; default ``data/claims.csv``.

    Returns
    -------
    list of Claim
        In register order.

    Raises
    ------
    DataFileError
        Naming file, line (as an editor shows it) and column: missing column, non-numeric
        value, unknown section, basis, verdict or confidence, a verdict the basis does not
        allow (a restated input expected 'reproduced'), malformed tolerance, result key or
        readings, a
        reading-dependent row with fewer than two readings, missing reason or provenance,
        duplicate id.
    """
    path = Path(register) if register is not None else REGISTER
    claims = []
    seen: dict[str, int] = {}
    for row in _read_register_rows(path):
        claim = _claim_from_row(row, path.name)
        if claim.id in seen:
            raise DataFileError(f"{path.name}: line {claim.row}, column 'id': duplicate of line "
                                f"{seen[claim.id]} ({claim.id!r})")
        seen[claim.id] = claim.row
        claims.append(claim)
    if not claims:
        raise DataFileError(f"{path.name}: the register holds no claims (only a header)")
    return claims
