"""Evaluation of the claims register against the results of a build: the scorecard.

See :mod:`trailblazer.note.claims.register` for the register columns, the verdict taxonomy
and the tolerance rules.

Invalid results
---------------
A result key absent from the build, a ``null`` (what :func:`trailblazer.publish.export.save_results`
writes for NaN and infinity), a NaN or infinity, or a value of the wrong type (a list where
a number is needed) makes the claim **invalid**: never a verdict, always a failure.

Sensitivity entries
-------------------
A claim's ``sensitivity`` column names a key, e.g. ``11_reconstruction:sensitivity.C55``,
where the reconstruction study may describe how the claim's value moves over the admissible
readings of what the note left unreadable. The entry is a JSON object::

    {
      "readings": {"<reading label>": <our value under that reading>, ...},   # required
      "low": <number>, "high": <number>,           # optional: range of our value
      "note_inside": true,                         # optional: the note's value in [low, high]
      "reproducing_readings": ["<label>", ...],    # optional: the study's own judgement
      "undefined_readings": ["<label>", ...],      # optional: readings that give no value
      "comment": "<text>"                          # optional
    }

Each reading's value has the same type as the claim's result (a number, a ``[low, high]``
band for ``brackets``, a list for ``any:``/``all:``/``none:``, a string or bool for
``equal``). A reading listed in ``undefined_readings`` gives no value at all (e.g. a
motion run whose envelope never narrows has no neck): it counts as not reproducing the
claim, as the study's own judge counts it, and ``readings`` may then be empty. The
scorecard applies the claim's own tolerance to every value, so the study
need not know the tolerances; ``reproducing_readings`` is shown beside our judgement when
given. Together with the register's own ``readings`` column this gives the verdict's
sensitivity: ``robust`` (every reading gives the same outcome), ``not robust`` (with the
readings under which the claim is reproduced or consistent) or ``not studied`` (no
readings, no entry). A missing entry is not a failure; a malformed one is reported in
``sensitivity_problems``.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from trailblazer.note.claims.register import (
    ALLOWED,
    GROUPS,
    KIND_TITLES,
    KINDS,
    OWN_RESULTS,
    REGISTER,
    VERDICTS,
    Claim,
    ClaimResult,
    format_number,
    load_claims,
)
from trailblazer.note.study.register import label_is_calibrated, label_words

__all__ = [
    "load_results",
    "lookup",
    "evaluate_claim",
    "page_link",
    "scorecard",
    "headline",
    "headline_from_groups",
    "expected_headline",
]

_POSITIVE = {"checked": "reproduced", "consistency": "consistent"}
_NEGATIVE = {"checked": "not_reproduced", "consistency": "inconsistent"}
_RANK = {
    "checked": {"reproduced": 2, "reading_dependent": 1, "not_reproduced": 0},
    "consistency": {"consistent": 2, "reading_dependent": 1, "inconsistent": 0},
}


# ---------------------------------------------------------------------------------------
# Results of a build
# ---------------------------------------------------------------------------------------

class _DuplicateKey(ValueError):
    """A JSON object gives one key twice (json keeps the last value without a word)."""


def _refuse_duplicate_keys(pairs):
    seen = {}
    for key, value in pairs:
        if key in seen:
            raise _DuplicateKey(f"key {key!r} appears twice in one object (values "
                                f"{seen[key]!r:.40} and {value!r:.40}); which one to score "
                                "is ambiguous")
        seen[key] = value
    return seen


def load_results(results_dir: Path | str) -> tuple[dict[str, dict], list[str]]:
    """Read every ``<stem>.json`` of a build's ``results/`` folder.

    Returns
    -------
    results : dict
        ``{stem: parsed JSON}``, without the scorecard's own files (``OWN_RESULTS``).
    unreadable : list of str
        ``"<file>: <why>"`` for files that are not valid JSON objects.
    """
    results: dict[str, dict] = {}
    unreadable: list[str] = []
    folder = Path(results_dir)
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        if path.stem in OWN_RESULTS:
            continue
        try:
            content = json.loads(path.read_text(encoding="utf-8"),
                                 object_pairs_hook=_refuse_duplicate_keys)
        except _DuplicateKey as exc:
            unreadable.append(f"{path.name}: {exc}")
            continue
        except RecursionError:
            unreadable.append(f"{path.name}: nested too deeply to read (more levels than "
                              f"Python's recursion limit, {sys.getrecursionlimit()})")
            continue
        except (OSError, ValueError) as exc:
            unreadable.append(f"{path.name}: not valid JSON ({exc})")
            continue
        if not isinstance(content, dict):
            unreadable.append(f"{path.name}: top level is not an object")
            continue
        results[path.stem] = content
    return results, unreadable


_MISSING = object()


def _resolve(node, parts):
    """Follow dotted ``parts`` into nested dicts; a key may itself contain dots."""
    if not parts:
        return node
    if not isinstance(node, dict):
        return _MISSING
    for cut in range(len(parts), 0, -1):
        name = ".".join(parts[:cut])
        if name in node:
            found = _resolve(node[name], parts[cut:])
            if found is not _MISSING:
                return found
    return _MISSING


def lookup(results: dict[str, dict], key: str):
    """Return the value of ``<stem>:<dotted.key>`` in ``results``; KeyError naming it if absent."""
    stem, _, dotted = key.partition(":")
    if stem not in results:
        raise KeyError(f"{key} (no results/{stem}.json)")
    value = _resolve(results[stem], dotted.split("."))
    if value is _MISSING:
        raise KeyError(f"{key} (not in results/{stem}.json)")
    return value


# ---------------------------------------------------------------------------------------
# One value against one claim's rule
# ---------------------------------------------------------------------------------------

class _Invalid(Exception):
    """A result that cannot be scored: null, NaN, infinite or of the wrong type."""


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _as_number(value) -> float:
    if value is None:
        raise _Invalid("result is null (NaN, infinite or not computed)")
    if not _is_number(value):
        raise _Invalid(f"expected a number, got {type(value).__name__} {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise _Invalid(f"result is {number} (not a finite number)")
    return number


def _check_one(claim: Claim, rule: str, amount: float, value):
    """Return ``(passes, difference)`` for one value; _Invalid for null, NaN or a wrong type."""
    if value is None:
        raise _Invalid("result is null (NaN, infinite or not computed)")
    if rule == "equal":
        if isinstance(value, bool):
            ours = "true" if value else "false"
            return ours == claim.note_text.strip().lower(), None
        if isinstance(value, str):
            return value.strip() == claim.note_text.strip(), None
        raise _Invalid(f"expected a string or bool, got {type(value).__name__} {value!r}")
    ours = _as_number(value)
    if rule == "range":
        low, high = claim.note_low, claim.note_high
        difference = 0.0 if low <= ours <= high else (ours - high if ours > high else ours - low)
        return low - amount <= ours <= high + amount, difference
    note = claim.note_value
    difference = ours - note
    if rule == "rel":
        return abs(difference) <= amount * abs(note), difference
    if rule == "abs":
        return abs(difference) <= amount, difference
    if rule == "le":
        return ours <= note + amount, difference
    if rule == "ge":
        return ours >= note - amount, difference
    raise AssertionError(rule)  # parse_tolerance admits nothing else


def _check(claim: Claim, value):
    """Return ``(passes, difference)`` of a value under the claim's tolerance."""
    tol = claim.tolerance
    if value is None:
        raise _Invalid("result is null (NaN, infinite or not computed)")
    if tol.rule == "brackets":
        if not isinstance(value, list) or len(value) < 2:
            raise _Invalid(f"'brackets' needs a list [low, high], got {value!r}")
        band = [_as_number(v) for v in value]
        low, high = min(band), max(band)
        note = claim.note_value
        difference = 0.0 if low <= note <= high else (high - note if note > high else low - note)
        return low <= note <= high, difference
    if tol.quantifier is None:
        if isinstance(value, list):
            raise _Invalid(f"expected a single value, got a list {value!r}; use any:/all:/"
                           f"none: in the tolerance")
        return _check_one(claim, tol.rule, tol.amount, value)
    if not isinstance(value, list):
        raise _Invalid(f"'{tol.quantifier}:' needs a list, got {value!r}")
    checks = [_check_one(claim, tol.rule, tol.amount, v) for v in value]
    differences = [d for _, d in checks if d is not None]
    nearest = min(differences, key=abs) if differences else None
    if tol.quantifier == "any":
        return any(ok for ok, _ in checks), nearest
    if tol.quantifier == "all":
        worst = max(differences, key=abs) if differences else None
        return bool(checks) and all(ok for ok, _ in checks), worst
    return not any(ok for ok, _ in checks), nearest  # none


def _expression_value(terms, results):
    """The value of a result expression: one key's value, or the signed sum of numbers."""
    if len(terms) == 1:
        return lookup(results, terms[0][1])
    total = 0.0
    for sign, key in terms:
        total += sign * _as_number(lookup(results, key))
    return total


def _score(claim: Claim, terms, results):
    """``(value, passes, difference)``; KeyError if a key is missing, _Invalid if unscorable."""
    value = _expression_value(terms, results)
    passes, difference = _check(claim, value)
    return value, passes, difference


# ---------------------------------------------------------------------------------------
# Readings and sensitivity
# ---------------------------------------------------------------------------------------

def _reading_rows(claim: Claim, results) -> list[dict]:
    rows = []
    for reading in claim.readings:
        try:
            value, passes, difference = _score(claim, reading.terms, results)
        except KeyError as exc:
            rows.append({"label": reading.label, "expression": reading.expression,
                         "value": None, "outcome": "invalid", "difference": None,
                         "detail": f"result key missing: {exc.args[0]}"})
            continue
        except _Invalid as exc:
            rows.append({"label": reading.label, "expression": reading.expression,
                         "value": None, "outcome": "invalid", "difference": None,
                         "detail": str(exc)})
            continue
        outcome = _POSITIVE[claim.group] if passes else _NEGATIVE[claim.group]
        rows.append({"label": reading.label, "expression": reading.expression, "value": value,
                     "outcome": outcome, "difference": difference, "detail": ""})
    return rows


def _study_entry(claim: Claim, results) -> tuple[dict | None, str]:
    """The reconstruction study's entry for the claim: ``(entry, problem)``."""
    if not claim.sensitivity:
        return None, ""
    try:
        entry = lookup(results, claim.sensitivity)
    except KeyError:
        return None, ""
    undefined = entry.get("undefined_readings", []) if isinstance(entry, dict) else []
    if not isinstance(entry, dict) or not isinstance(entry.get("readings"), dict) \
            or not isinstance(undefined, list) or not (entry["readings"] or undefined):
        return None, (f"{claim.id}: {claim.sensitivity} is not an object with a non-empty "
                      f"'readings' mapping (or 'undefined_readings' list)")
    return entry, ""


def _sensitivity(claim: Claim, readings: list[dict], entry: dict | None,
                 main_passes: bool) -> dict:
    """Summarise how the verdict moves over every reading known for the claim."""
    outcomes: dict[str, str] = {r["label"]: r["outcome"] for r in readings}
    study = []
    if entry is not None:
        for label, value in entry["readings"].items():
            try:
                passes, difference = _check(claim, value)
                outcome = _POSITIVE[claim.group] if passes else _NEGATIVE[claim.group]
            except _Invalid as exc:
                outcome, difference = "invalid", None
                value = f"{value!r} ({exc})"
            study.append({"label": str(label), "value": value, "outcome": outcome,
                          "difference": difference})
            outcomes[str(label)] = outcome
        for label in entry.get("undefined_readings", []):
            study.append({"label": str(label), "value": None,
                          "outcome": _NEGATIVE[claim.group], "difference": None})
            outcomes[str(label)] = _NEGATIVE[claim.group]
    source = " and ".join(s for s, present in (("register readings", bool(readings)),
                                                ("reconstruction study", entry is not None))
                          if present)
    base = {"source": source or "", "study_readings": study,
            "study_entry": claim.sensitivity if entry is not None else ""}
    if entry is not None:
        for extra in ("low", "high", "note_inside", "reproducing_readings",
                      "undefined_readings", "comment"):
            if extra in entry:
                base[extra] = entry[extra]
    scored = {label: o for label, o in outcomes.items() if o != "invalid"}
    if not scored:
        return base | {"status": "not studied", "text": "not studied", "holds_under": [],
                       "fails_under": []}
    positive = _POSITIVE[claim.group]
    good = [label for label, o in scored.items() if o == positive]
    bad = [label for label, o in scored.items() if o != positive]
    if not good or not bad:
        text = f"robust ({len(scored)} reading{'s' if len(scored) > 1 else ''})"
        return base | {"status": "robust", "text": text, "holds_under": good,
                       "fails_under": bad}
    return base | {"status": "not robust", "text": _not_robust_text(positive, good, bad),
                   "holds_under": good, "fails_under": bad, "main_reading_passes": main_passes,
                   "calibrated_holds_under": [g for g in good if label_is_calibrated(g)]}


#: Longest sensitivity text of the scorecard, characters (the rest is in the JSON).
TEXT_LIMIT = 120


def _not_robust_text(positive: str, good: list, bad: list) -> str:
    """"reproduced only under: <words>" or "reproduced except under: <words>", in the
    register's words: the readings that differ from the primary one's outcome (without a
    primary, the shorter side), simplest first; when they do not fit in :data:`TEXT_LIMIT`
    characters, their count and the first, shortened."""
    word = positive.replace("_", " ")
    # judged at the primary reading: name where it fails when the primary passes, where it
    # passes when the primary fails (else the shorter side)
    listing_good = ("primary" in bad if "primary" in good + bad else len(good) <= len(bad))
    if listing_good:
        head, labels = f"{word} only under", good
        if all(label_is_calibrated(g) for g in good):
            head += " calibrated readings"
    else:
        head, labels = f"{word} except under", bad
    labels = sorted(labels, key=lambda label: (label != "primary", label.count(","), label))
    words = [label_words(label) for label in labels]
    text = f"{head}: " + "; ".join(words)
    if len(text) <= TEXT_LIMIT:
        return text
    n = len(good) + len(bad)
    count = (f"{word} under {len(good)} of {n} readings" if listing_good
             else f"{word} except under {len(bad)} of {n} readings")
    prefix = f"{count}, e.g. "
    first = words[0]
    room = TEXT_LIMIT - len(prefix)
    return prefix + (first if len(first) <= room else first[:room - 1].rstrip() + "…")


# ---------------------------------------------------------------------------------------
# Evaluation
# ---------------------------------------------------------------------------------------

def _status(claim: Claim, verdict: str) -> str:
    if verdict == "invalid":
        return "invalid"
    if verdict == claim.expected_verdict:
        return "as_expected"
    rank = _RANK[claim.group]
    if rank[verdict] < rank[claim.expected_verdict]:
        return "regression"
    return "improvement"


def evaluate_claim(claim: Claim, results: dict[str, dict]) -> ClaimResult:
    """Evaluate one claim against a build's results (``{stem: json}``).

    The verdict follows the taxonomy of :mod:`~trailblazer.note.claims.register`: a
    ``lost`` row is ``not_reproducible`` and a computed row without a key ``not_attempted``;
    otherwise the result passes or fails the tolerance (``reproduced``/``not_reproduced``
    for computed rows, ``consistent``/``inconsistent`` for the others), and when the
    admissible readings disagree the verdict is ``reading_dependent``. A missing, null,
    NaN or wrongly typed result, in the main key or in any reading, is ``invalid``.
    """
    if claim.basis == "lost" or not claim.result_key:
        verdict = claim.expected_verdict
        return ClaimResult(claim, None, verdict, None, "as_expected",
                           "no result key: " + claim.reason,
                           sensitivity={"status": "not studied", "text": "",
                                        "source": "", "study_readings": [],
                                        "study_entry": "", "holds_under": [],
                                        "fails_under": []})
    terms = tuple(zip(claim.signs, claim.terms, strict=True))
    try:
        value, passes, difference = _score(claim, terms, results)
    except KeyError as exc:
        return ClaimResult(claim, None, "invalid", None, "invalid",
                           f"result key missing: {exc.args[0]}")
    except _Invalid as exc:
        return ClaimResult(claim, None, "invalid", None, "invalid", str(exc))
    readings = _reading_rows(claim, results)
    broken = [r for r in readings if r["outcome"] == "invalid"]
    if broken:
        detail = "; ".join(f"reading {r['label']!r}: {r['detail']}" for r in broken)
        return ClaimResult(claim, value, "invalid", difference, "invalid", detail,
                           readings=tuple(readings))
    verdict = _POSITIVE[claim.group] if passes else _NEGATIVE[claim.group]
    if len({r["outcome"] for r in readings}) > 1:
        verdict = "reading_dependent"
    return ClaimResult(claim, value, verdict, difference, _status(claim, verdict), "",
                       readings=tuple(readings))


# ---------------------------------------------------------------------------------------
# Scorecard
# ---------------------------------------------------------------------------------------

def page_link(claim: Claim) -> str:
    """Relative book link (from ``notebooks/``) to the page that shows the claim.

    The notebook of the (first) result key, ``<stem>.ipynb``; for claims without a result
    key, the chapter of the claim's section, ``../<section>.md``.
    """
    if claim.terms:
        return claim.terms[0].partition(":")[0] + ".ipynb"
    return f"../{claim.section}.md"


def _display(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if _is_number(value):
        return format_number(value)
    if isinstance(value, list):
        return "[" + ", ".join(_display(v) for v in value) + "]"
    return str(value)


def _band_display(value) -> str:
    """A ``[a, b]`` band printed low to high."""
    if isinstance(value, list) and len(value) == 2 and all(_is_number(v) for v in value):
        return "[" + ", ".join(_display(v) for v in sorted(value)) + "]"
    return _display(value)


def _difference_display(claim: Claim, difference: float | None) -> str:
    if difference is None:
        return ""
    tol = claim.tolerance
    if difference == 0.0 and tol is not None and tol.rule in ("range", "brackets"):
        return "inside"
    if tol is not None and tol.quantifier == "none":
        return ""  # the nearest element is not a difference from anything the note says
    text = f"{difference:+.3g}"
    if "e" in text:
        text = ("+" if difference >= 0 else "-") + format_number(abs(difference))
    if tol is not None and tol.rule == "rel" and claim.note_value:
        text += f" ({100.0 * difference / abs(claim.note_value):+.1f} %)"
    return text


def _readings_display(claim: Claim, readings) -> str:
    parts = []
    for r in readings:
        value = "invalid" if r["outcome"] == "invalid" else (
            _band_display(r["value"]) if claim.tolerance.rule == "brackets"
            else _display(r["value"]))
        parts.append(f"{r['label']}: {value} ({r['outcome'].replace('_', ' ')})")
    return "; ".join(parts)


def _row(result: ClaimResult, sensitivity: dict) -> dict:
    claim = result.claim
    ours_display = ""
    if claim.result_key:
        if result.status == "invalid" and result.value is None:
            ours_display = "invalid"
        elif claim.tolerance is not None and claim.tolerance.rule == "brackets":
            ours_display = _band_display(result.value)
        else:
            ours_display = _display(result.value)
    return {
        "id": claim.id,
        "page": claim.page,
        "section": claim.section,
        "basis": claim.basis,
        "kind": claim.kind,
        "group": claim.group,
        "quantity": claim.quantity,
        "unit": claim.unit,
        "note": claim.note_display(),
        "ours": result.value,
        "ours_display": ours_display,
        "difference": result.difference,
        "difference_display": _difference_display(claim, result.difference),
        "tolerance": str(claim.tolerance) if claim.tolerance else "",
        "tolerance_argument": claim.tolerance_reason,
        "verdict": result.verdict,
        "expected_verdict": claim.expected_verdict,
        "status": result.status,
        "result_key": claim.result_key,
        "readings": list(result.readings),
        "readings_display": _readings_display(claim, result.readings) if claim.readings
        else "",
        "sensitivity": sensitivity,
        "link": page_link(claim),
        "statement": claim.statement,
        "reason": claim.reason,
        "detail": result.detail,
    }


def headline(card: dict) -> str:
    """The headline: reproduced claims by kind (numeric agreements first), the rest apart."""
    return headline_from_groups(card["groups"], card["kinds"])


def _kind_counts(pairs) -> dict:
    """``{kind: {"reproduced": n, "checkable": n}}`` of checked claims from (claim, verdict)."""
    kinds = {kind: {"reproduced": 0, "checkable": 0} for kind in KINDS}
    for claim, verdict in pairs:
        if claim.group == "checked" and claim.kind:
            kinds[claim.kind]["checkable"] += 1
            kinds[claim.kind]["reproduced"] += verdict == "reproduced"
    return kinds


def headline_from_groups(groups: dict, kinds: dict) -> str:
    """The headline from verdict counts per group (``{"checked": {"reproduced": N, ...}}``)
    and reproduced / checkable counts per kind of the checked claims (:func:`_kind_counts`).
    """
    checked = groups["checked"]
    consistency = groups["consistency"]
    unreproducible = groups["unreproducible"]
    by_kind = ", ".join(f"{kinds[k]['reproduced']} of {kinds[k]['checkable']} {KIND_TITLES[k]}"
                        for k in KINDS if kinds[k]["checkable"])
    text = (f"{by_kind} reproduced ({checked.get('reproduced', 0)} of "
            f"{sum(checked.values())} checkable claims); "
            f"{checked.get('reading_dependent', 0)} reading-dependent, "
            f"{checked.get('not_reproduced', 0)} not reproduced, "
            f"{checked.get('not_attempted', 0)} not attempted")
    if checked.get("invalid"):
        text += f", {checked['invalid']} invalid"
    text += (f". Not counted: {sum(consistency.values())} consistency checks of our inputs "
             f"and decode ({consistency.get('consistent', 0)} consistent, "
             f"{consistency.get('reading_dependent', 0)} reading-dependent, "
             f"{consistency.get('inconsistent', 0)} inconsistent")
    if consistency.get("invalid"):
        text += f", {consistency['invalid']} invalid"
    text += (f") and {unreproducible.get('not_reproducible', 0)} statements not reproducible "
             f"(they rest on the lost measured points and curves).")
    return text


def expected_headline(register: Path | str | None = None) -> str:
    """The headline the register's expected verdicts give (the README quotes it)."""
    groups = {group: {verdict: 0 for verdict in verdicts} for group, verdicts in GROUPS.items()}
    claims = load_claims(register)
    for claim in claims:
        groups[claim.group][claim.expected_verdict] += 1
    return headline_from_groups(groups, _kind_counts((c, c.expected_verdict) for c in claims))


def scorecard(results_dir: Path | str, register: Path | str | None = None) -> dict:
    """Evaluate every claim of the register against the results in ``results_dir``.

    Returns
    -------
    dict
        ``headline`` (text and numbers), ``groups`` (verdict counts per group: checked,
        consistency, unreproducible), ``counts`` (per verdict), ``expected_counts`` (per
        group and verdict), ``status_counts``, the ids of ``regressions`` and
        ``improvements``, ``invalid`` (``"<id>: <why>"``; a missing key is invalid and also
        listed in ``missing``), ``unreadable`` results files, ``sensitivity_problems``,
        and ``claims``: one row per claim in register order with its verdict, tolerance
        argument, readings and sensitivity. Deterministic for a given register and results.
    """
    claims = load_claims(register)
    results, unreadable = load_results(results_dir)
    evaluated = []
    problems = []
    for claim in claims:
        result = evaluate_claim(claim, results)
        entry, problem = _study_entry(claim, results)
        if problem:
            problems.append(problem)
        if claim.result_key and result.verdict != "invalid":
            readings = [r for r in result.readings]
            sensitivity = _sensitivity(claim, readings, entry,
                                       result.verdict == _POSITIVE[claim.group])
        else:
            sensitivity = result.sensitivity or {"status": "not studied", "text": "",
                                                 "source": "", "study_readings": [],
                                                 "study_entry": "", "holds_under": [],
                                                 "fails_under": []}
        evaluated.append((result, sensitivity))
    counts = {verdict: 0 for verdict in (*VERDICTS, "invalid")}
    groups = {group: {verdict: 0 for verdict in (*verdicts, "invalid")}
              for group, verdicts in GROUPS.items()}
    expected = {group: {verdict: 0 for verdict in verdicts} for group, verdicts in
                GROUPS.items()}
    statuses = {s: 0 for s in ("as_expected", "regression", "improvement", "invalid")}
    for result, _ in evaluated:
        claim = result.claim
        counts[result.verdict] += 1
        groups[claim.group][result.verdict] += 1
        expected[claim.group][claim.expected_verdict] += 1
        statuses[result.status] += 1
    for group, verdicts in GROUPS.items():
        if not groups[group]["invalid"]:
            del groups[group]["invalid"]
        assert set(verdicts) >= {v for v in groups[group] if v != "invalid"}
    card = {
        "register": Path(register).name if register is not None else REGISTER.name,
        "total": len(evaluated),
        "counts": counts,
        "groups": groups,
        "expected_counts": expected,
        "allowed_verdicts_by_basis": {basis: list(v) for basis, v in ALLOWED.items()},
        "status_counts": statuses,
        "regressions": [r.claim.id for r, _ in evaluated if r.status == "regression"],
        "improvements": [r.claim.id for r, _ in evaluated if r.status == "improvement"],
        "missing": [f"{r.claim.id}: {r.detail.removeprefix('result key missing: ')}"
                    for r, _ in evaluated
                    if r.status == "invalid" and r.detail.startswith("result key missing")],
        "invalid": [f"{r.claim.id}: {r.detail}" for r, _ in evaluated if r.status == "invalid"],
        "unreadable": unreadable,
        "sensitivity_problems": problems,
        "claims": [_row(r, s) for r, s in evaluated],
        "kinds": _kind_counts((r.claim, r.verdict) for r, _ in evaluated),
    }
    checked = groups["checked"]
    card["headline"] = {
        "reproduced": checked["reproduced"],
        "checkable": sum(checked.values()),
        "by_kind": card["kinds"],
        "text": headline(card),
    }
    return card
