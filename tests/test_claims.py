"""The claims register (data/claims.csv) and the scorecard machinery (trailblazer.note.claims).

The scorecard is run on fake build directories written to tmp_path: a results set built
from the register's own result keys and readings, with values chosen to give each claim its
expected verdict, then perturbed beyond a tolerance, set to NaN or null, removed, or made
older than the register.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import os
import time
from collections import defaultdict
from pathlib import Path

import pytest

from trailblazer.cli import claims_command
from trailblazer.note import claims
from trailblazer.note.data import DataFileError

REGISTER = claims.REGISTER
ROOT = Path(__file__).resolve().parent.parent


# ---------------------------------------------------------------------------------------
# Fake results: values that pass or fail a claim's rule
# ---------------------------------------------------------------------------------------

def _scalars(claim, passing: bool, rule: str, amount: float) -> list:
    """Candidate values that pass (or fail) one rule, nearest first."""
    v, low, high = claim.note_value, claim.note_low, claim.note_high
    if rule == "equal":
        if claim.note_text.lower() in ("true", "false"):
            truth = claim.note_text.lower() == "true"
            return [truth if passing else not truth]
        return [claim.note_text if passing else claim.note_text + "_changed"]
    if rule == "range":
        if passing:
            return [0.5 * (low + high), low, high]
        return [high + amount + 1.0, low - amount - 1.0]
    if rule == "rel":
        if passing:
            return [v, v * (1 + 0.5 * amount)]
        return [v + 2.0 * amount * abs(v) + 1.0, v - 2.0 * amount * abs(v) - 1.0]
    if rule == "abs":
        if passing:
            return [v, v + 0.5 * amount]
        return [v + 2.0 * amount + 1.0, v - 2.0 * amount - 1.0, v + 100.0 * (amount + 1.0)]
    if rule == "le":
        return [v - 1.0, v - 100.0] if passing else [v + amount + 1.0, v + 100.0]
    if rule == "ge":
        return [v + 1.0, v + 100.0] if passing else [v - amount - 1.0, v - 100.0]
    raise AssertionError(rule)


def make_values(claim, passing: bool) -> list:
    """Result values that give ``claim`` a passing (or failing) outcome."""
    tol = claim.tolerance
    if tol.rule == "brackets":
        v = claim.note_value
        return [[0.99 * v, 1.01 * v]] if passing else [[1.1 * v, 1.2 * v], [0.8 * v, 0.9 * v]]
    if tol.quantifier is None:
        return _scalars(claim, passing, tol.rule, tol.amount)
    good = _scalars(claim, True, tol.rule, tol.amount)[0]
    bad = _scalars(claim, False, tol.rule, tol.amount)[0]
    if tol.quantifier == "any":
        return [[bad, good]] if passing else [[bad]]
    if tol.quantifier == "all":
        return [[good, good]] if passing else [[good, bad]]
    return [[bad]] if passing else [[bad, good]]  # none


def make_value(claim, passing: bool):
    return make_values(claim, passing)[0]


def nest(values: dict[str, object]) -> dict[str, dict]:
    """``{"stem:a.b": 1}`` -> ``{"stem": {"a": {"b": 1}}}``."""
    results: dict[str, dict] = {}
    for key, value in values.items():
        stem, _, dotted = key.partition(":")
        node = results.setdefault(stem, {})
        *parents, leaf = dotted.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return results


def _requirements(register_claims):
    """``(claim, ((sign, key), ...), passing)`` for every scored expression of the register.

    Readings follow the main key, except for reading-dependent rows: there the reading the
    build uses fails and every other reading passes (the pattern of the antenna onset).
    """
    out = []
    for c in register_claims:
        if not c.result_key:
            continue
        main = tuple(zip(c.signs, c.terms, strict=True))
        expected = c.expected_verdict
        dependent = expected == "reading_dependent"
        main_passes = expected in ("reproduced", "consistent")
        out.append((c, main, main_passes and not dependent))
        for reading in c.readings[1:]:
            out.append((c, reading.terms, dependent or main_passes))
    return out


def _passes(claim, terms, values) -> bool | None:
    keys = [k for _, k in terms]
    if any(k not in values for k in keys):
        return None
    if len(terms) == 1:
        value = values[keys[0]]
    else:
        value = sum(sign * values[k] for sign, k in terms)
    return claims.evaluate._check(claim, value)[0]


def fake_values(register_claims) -> dict[str, object]:
    """Values for every result key such that each claim gets its expected verdict."""
    requirements = _requirements(register_claims)
    singles = defaultdict(list)
    multi = []
    for claim, terms, passing in requirements:
        (singles[terms[0][1]] if len(terms) == 1 else multi).append((claim, terms, passing))
    feasible: dict[str, list] = {}
    for key, reqs in singles.items():
        candidates = [v for claim, _, passing in reqs for v in make_values(claim, passing)]
        feasible[key] = [v for v in candidates
                         if all(_passes(c, t, {key: v}) == p for c, t, p in reqs)]
        assert feasible[key], f"no fake value satisfies every claim on {key}"
    constrained = sorted({k for _, terms, _ in multi for _, k in terms if k in feasible})
    free = sorted({k for _, terms, _ in multi for _, k in terms if k not in feasible})
    base = {key: options[0] for key, options in feasible.items()}
    for choice in itertools.product(*(feasible[k] for k in constrained)):
        values = dict(base) | dict(zip(constrained, choice, strict=True))
        for key in free:
            values[key] = 0.0
        ok = True
        for claim, terms, passing in multi:
            unknown = [(s, k) for s, k in terms if k in free]
            if unknown:
                sign, key = unknown[0]
                target = make_value(claim, passing)
                rest = sum(s * values[k] for s, k in terms if k != key)
                values[key] = (target - rest) / sign
            if _passes(claim, terms, values) != passing:
                ok = False
                break
        if ok and all(_passes(c, t, values) == p for c, t, p in requirements):
            return values
    raise AssertionError("no fake value set gives every claim its expected verdict")


def write_build(build: Path, values: dict[str, object]) -> Path:
    results = build / "results"
    results.mkdir(parents=True, exist_ok=True)
    for stem, content in nest(values).items():
        (results / f"{stem}.json").write_text(json.dumps(content, indent=2, sort_keys=True))
    return build


def verdict_of(claim, values):
    return claims.evaluate_claim(claim, nest(values)).verdict


@pytest.fixture(scope="module")
def register_claims():
    return claims.load_claims()


@pytest.fixture(scope="module")
def fake_set(register_claims):
    return fake_values(register_claims)


@pytest.fixture
def fake_build(tmp_path, fake_set):
    return write_build(tmp_path / "build", fake_set), dict(fake_set)


def only_claim_on(register_claims, key):
    return [c for c in register_claims if key in c.terms
            or any(key in [k for _, k in r.terms] for r in c.readings)]


# ---------------------------------------------------------------------------------------
# The register itself
# ---------------------------------------------------------------------------------------

def test_register_loads_with_at_least_30_claims(register_claims):
    assert len(register_claims) >= 30
    ids = [c.id for c in register_claims]
    assert len(set(ids)) == len(ids)


def test_register_covers_every_section_of_the_note(register_claims):
    sections = {c.section for c in register_claims}
    for needed in ("summary", "apparatus", "theory", "results", "dynamics"):
        assert needed in sections


def test_register_quotes_the_notes_stated_numbers(register_claims):
    # The note's printed values (pp. 1-10), independent of our code: each appears in the register.
    stated = {1.68e6: "air Re/ft", 8.64e6: "helium Re/ft", 4.75e6: "flight Re at M 6.8",
              1.79e4: "flight Re at M 21.2", 8.6e6: "Re 8.6e6 at M 17.4", 0.660: "bluntness 1",
              0.324: "bluntness 2", 19.8: "boundary angle", 9.0: "frozen turn",
              13.5: "equilibrium turn", 15900: "speed at 100 kft", 16.0: "M at 100 kft",
              0.8: "damped yaw at 80 kft", 2.75: "undamped yaw at 80 kft", 40: "CN onset",
              75: "CN max body", 90: "CN max antenna", 80: "CN max body 2", 85: "CN max 2",
              70: "CA onset"}
    values = {c.note_value for c in register_claims if c.note_value is not None}
    for number, what in stated.items():
        assert any(v == pytest.approx(number) for v in values), what
    bands = {(c.note_low, c.note_high) for c in register_claims}
    assert (15.0, 20.0) in bands and (17.0, 22.0) in bands


def test_the_summary_sentence_on_the_afterbody_onset_is_a_claim(register_claims):
    # p. 1: "...afterbody effects begin to become measurable corresponds to that predicted by
    # Newtonian theory": present, and, since the skirt is sized from the 19.8 deg of the
    # primary reading, a circular consistency check that is never counted as reproduced
    summary = [c for c in register_claims if c.section == "summary"]
    assert any("corresponds to that predicted by Newtonian theory" in c.ocr_tokens
               and c.basis == "circular" and c.expected_verdict == "consistent"
               for c in summary)


def test_rows_without_a_key_are_lost_or_not_attempted(register_claims):
    for c in register_claims:
        if not c.result_key:
            assert c.expected_verdict in ("not_reproducible", "not_attempted") and c.reason, c.id
        else:
            assert c.tolerance is not None and c.tolerance_reason, c.id
        assert (c.basis == "lost") == (c.expected_verdict == "not_reproducible"), c.id


def test_no_input_decode_circular_or_bound_row_can_be_reproduced(register_claims):
    # The review's table (book_review.md): restated inputs, decode checks, the circular C59 and
    # the trivial axis bounds C72/C73 are consistency checks, never reproductions.
    by_id = {c.id: c for c in register_claims}
    for cid, basis in (("C12", "input"), ("C13", "input"), ("C16", "input"), ("C17", "input"),
                       ("C18", "decode"), ("C19", "decode"), ("C20", "decode"),
                       ("C21", "decode"), ("C59", "circular"), ("C72", "bound"),
                       ("C73", "bound")):
        assert by_id[cid].basis == basis, cid
        assert by_id[cid].expected_verdict == "consistent", cid
    for c in register_claims:
        if c.expected_verdict == "reproduced":
            assert c.basis == "computed", c.id


def test_reading_dependent_rows_show_every_reading(register_claims):
    for c in register_claims:
        if c.expected_verdict == "reading_dependent":
            assert len(c.readings) >= 2, c.id
        if c.readings:
            assert c.readings[0].terms == tuple(zip(c.signs, c.terms, strict=True)), c.id


def test_one_reading_of_the_helium_stagnation_temperature(register_claims):
    # "YO0 F" is read as 90 F everywhere: the data file, the register (note value of C04 and
    # the statement of C03), the notebook's figure, and the Assumptions page argues it once.
    from trailblazer.note.data import load_values

    assert load_values("test_conditions")["helium.stagnation_temperature"] == 90.0
    by_id = {c.id: c for c in register_claims}
    assert by_id["C04"].note_value == 90.0 and "90 F" in by_id["C03"].statement
    notebook = (ROOT / "notebooks" / "05_test_conditions.ipynb").read_text()
    assert "80, 90, 100" not in notebook and "other glyph reading" in notebook
    assumptions = (ROOT / "book" / "assumptions.md").read_text()
    start = assumptions.index("<!-- begin: helium stagnation temperature -->")
    end = assumptions.index("<!-- end: helium stagnation temperature -->")
    assert "90 °F" in assumptions[start:end] and "70 °F" in assumptions[start:end]


def test_every_keyed_row_names_its_sensitivity_entry(register_claims):
    for c in register_claims:
        if c.result_key:
            assert c.sensitivity == f"11_reconstruction:sensitivity.{c.id}", c.id


# ---------------------------------------------------------------------------------------
# Tolerance rules against hand arithmetic
# ---------------------------------------------------------------------------------------

def _claim(tolerance, value=None, low=None, high=None, text=None, key="nb:x",
           basis="computed", readings="", sensitivity=""):
    tol = claims.parse_tolerance(tolerance)
    terms = claims.parse_expression(key)
    return claims.Claim(
        id="C99", page="1", section="results", statement="s", quantity="q", unit="1",
        note_value=value, note_low=low, note_high=high, note_text=text, tolerance=tol,
        tolerance_reason="r", result_key=key, terms=tuple(k for _, k in terms),
        signs=tuple(s for s, _ in terms), expected_verdict="reproduced"
        if basis == "computed" else "consistent", reason="", ocr_tokens="t", method="",
        confidence="read", row=2, readings=claims.parse_readings(readings),
        sensitivity=sensitivity, basis=basis)


@pytest.mark.parametrize(("tolerance", "kwargs", "ours", "verdict", "difference"), [
    ("rel:0.02", {"value": 100.0}, 101.9, "reproduced", 1.9),
    ("rel:0.02", {"value": 100.0}, 102.1, "not_reproduced", 2.1),
    ("abs:0.5", {"value": 9.0}, 8.6, "reproduced", -0.4),
    ("abs:0.5", {"value": 9.0}, 9.6, "not_reproduced", 0.6),
    ("range", {"low": 15.0, "high": 20.0}, 19.8, "reproduced", 0.0),
    ("range", {"low": 15.0, "high": 20.0}, 20.1, "not_reproduced", 0.1),
    ("range:0.2", {"low": 15.0, "high": 20.0}, 20.1, "reproduced", 0.1),
    ("range:0.2", {"low": 15.0, "high": 20.0}, 14.7, "not_reproduced", -0.3),
    ("le:0", {"value": 19.8}, 15.0, "reproduced", -4.8),
    ("le:0", {"value": 19.8}, 19.9, "not_reproduced", 0.1),
    ("ge:1", {"value": 10.0}, 9.5, "reproduced", -0.5),
    ("brackets", {"value": 1.68e6}, [1.6e6, 1.7e6], "reproduced", 0.0),
    ("brackets", {"value": 1.68e6}, [1.58e6, 1.64e6], "not_reproduced", -0.04e6),
    ("any:abs:5", {"value": 180.0}, [0.0, 177.0], "reproduced", -3.0),
    ("none:abs:10", {"value": 180.0}, [0.0], "reproduced", -180.0),
    ("none:abs:10", {"value": 180.0}, [0.0, 172.0], "not_reproduced", -8.0),
    ("all:le:0", {"value": 19.8}, [3.0, 19.9], "not_reproduced", -16.8),
    ("equal", {"text": "body>nozzle_antenna>nozzle"}, "body>nozzle_antenna>nozzle",
     "reproduced", None),
    ("equal", {"text": "body>nozzle_antenna>nozzle"}, "body>nozzle>nozzle_antenna",
     "not_reproduced", None),
    ("equal", {"text": "false"}, False, "reproduced", None),
    ("equal", {"text": "false"}, True, "not_reproduced", None),
])
def test_tolerance_rules(tolerance, kwargs, ours, verdict, difference):
    result = claims.evaluate_claim(_claim(tolerance, **kwargs), {"nb": {"x": ours}})
    assert result.verdict == verdict
    if difference is None:
        assert result.difference is None
    else:
        assert result.difference == pytest.approx(difference, abs=1e-9 * max(1, abs(difference)))


def test_a_passing_consistency_check_is_consistent_not_reproduced():
    claim = _claim("abs:0.0005", value=0.66, basis="input")
    assert claims.evaluate_claim(claim, {"nb": {"x": 0.66}}).verdict == "consistent"
    assert claims.evaluate_claim(claim, {"nb": {"x": 0.70}}).verdict == "inconsistent"


def test_signed_sum_of_keys():
    claim = _claim("abs:5000", value=0.0, key="m:neck_ft - m:max_q_ft")
    assert claims.evaluate_claim(claim, {"m": {"neck_ft": 95e3, "max_q_ft": 92e3}}).difference \
        == pytest.approx(3000.0)
    far = claims.evaluate_claim(claim, {"m": {"neck_ft": 95e3, "max_q_ft": 80e3}})
    assert far.verdict == "not_reproduced" and far.difference == pytest.approx(15e3)
    # (0.781 - 0.662) - (1.387 - 1.252) = -0.016: four terms, as C77
    four = _claim("le:0", value=0.0, key="a:x1 - b:g1 - a:x2 + b:g2")
    result = claims.evaluate_claim(four, {"a": {"x1": 0.781, "x2": 1.387},
                                          "b": {"g1": 0.662, "g2": 1.252}})
    assert result.value == pytest.approx(-0.016) and result.verdict == "reproduced"


@pytest.mark.parametrize("bad", [None, math.nan, math.inf, -math.inf, [13.5], True])
def test_null_nan_infinite_or_wrong_type_is_invalid(bad):
    claim = _claim("abs:1", value=13.5)
    result = claims.evaluate_claim(claim, {"nb": {"x": bad}})
    assert result.verdict == "invalid" and result.status == "invalid", bad
    assert result.detail


def test_nan_inside_a_band_or_list_is_invalid():
    band = _claim("brackets", value=1.68e6)
    assert claims.evaluate_claim(band, {"nb": {"x": [1.6e6, math.nan]}}).verdict == "invalid"
    trims = _claim("none:abs:10", value=180.0)
    assert claims.evaluate_claim(trims, {"nb": {"x": [0.0, None]}}).verdict == "invalid"


def test_lookup_nested_and_flat_dotted_keys():
    results = {"nb": {"model1": {"air": {"cn_max": 1.7}}, "air.cp_max": 1.82}}
    assert claims.lookup(results, "nb:model1.air.cn_max") == 1.7
    assert claims.lookup(results, "nb:air.cp_max") == 1.82
    with pytest.raises(KeyError, match="nb:model1.air.cm"):
        claims.lookup(results, "nb:model1.air.cm")
    with pytest.raises(KeyError, match="no results/other.json"):
        claims.lookup(results, "other:x")


@pytest.mark.parametrize("bad", ["", "rel", "rel:x", "rel:-1", "abs:1:2", "any:brackets",
                                 "equal:1", "close:1", "any:"])
def test_parse_tolerance_rejects_malformed(bad):
    with pytest.raises(ValueError, match="tolerance"):
        claims.parse_tolerance(bad)


@pytest.mark.parametrize("bad", ["", "nb", "nb:x -", "nb:x * nb:y", "nb:x nb:y", "- nb:x"])
def test_parse_expression_rejects_malformed(bad):
    with pytest.raises(ValueError):
        claims.parse_expression(bad)


# ---------------------------------------------------------------------------------------
# Readings and sensitivity
# ---------------------------------------------------------------------------------------

READINGS = "from the surface = nb:onset; from the axis (by construction) = nb:boundary"


def test_readings_that_disagree_make_the_claim_reading_dependent():
    claim = _claim("range:0.2", low=15.0, high=20.0, key="nb:onset", readings=READINGS)
    result = claims.evaluate_claim(claim, {"nb": {"onset": 10.8, "boundary": 19.8}})
    assert result.verdict == "reading_dependent"
    assert [(r["label"], r["outcome"]) for r in result.readings] == [
        ("from the surface", "not_reproduced"), ("from the axis (by construction)",
                                                 "reproduced")]
    agree = claims.evaluate_claim(claim, {"nb": {"onset": 16.0, "boundary": 19.8}})
    assert agree.verdict == "reproduced"


def test_a_missing_reading_is_invalid():
    claim = _claim("range:0.2", low=15.0, high=20.0, key="nb:onset", readings=READINGS)
    result = claims.evaluate_claim(claim, {"nb": {"onset": 16.0}})
    assert result.verdict == "invalid" and "nb:boundary" in result.detail


def _card_row(tmp_path, claim_row: dict, results: dict) -> dict:
    """Score one register row (dict of cells) against ``results`` through the real loader."""
    rows = [dict({c: "" for c in claims.REGISTER_COLUMNS}, **claim_row)]
    register = _write(tmp_path / "one_claim.csv", rows, claims.REGISTER_COLUMNS)
    folder = tmp_path / "results"
    folder.mkdir(exist_ok=True)
    for stem, content in results.items():
        (folder / f"{stem}.json").write_text(json.dumps(content))
    return claims.scorecard(folder, register)["claims"][0]


ONSET_ROW = {"id": "C01", "page": "8", "section": "results", "statement": "onset",
             "quantity": "onset", "unit": "deg", "note_low": "15", "note_high": "20",
             "tolerance": "range:0.2", "tolerance_reason": "the band and +/-0.2 deg",
             "result_key": "nb:onset", "basis": "computed",
             "sensitivity": "11_reconstruction:sensitivity.C01",
             "expected_verdict": "not_reproduced", "reason": "r", "ocr_tokens": "t",
             "confidence": "read", "kind": "numeric"}


def test_sensitivity_not_studied_without_readings_or_study_entry(tmp_path):
    row = _card_row(tmp_path, ONSET_ROW, {"nb": {"onset": 10.8}})
    assert row["verdict"] == "not_reproduced" and row["sensitivity"]["status"] == "not studied"
    assert row["sensitivity"]["text"] == "not studied"


def test_sensitivity_from_the_reconstruction_study(tmp_path):
    # The study gives our value under each reading; the claim's own tolerance judges them.
    study = {"sensitivity": {"C01": {"readings": {"surface": 10.8, "axis": 19.8},
                                     "low": 10.8, "high": 19.8, "note_inside": True}}}
    row = _card_row(tmp_path, ONSET_ROW, {"nb": {"onset": 10.8}, "11_reconstruction": study})
    sensitivity = row["sensitivity"]
    assert sensitivity["status"] == "not robust"
    assert sensitivity["text"] == "reproduced only under: axis"
    # a study label names its readings in the register's words, "calibrated" where marked
    calibrated = {"sensitivity": {"C01": {"readings": {"primary": 10.8,
                                                       "cn_reading=ratio": 16.0}}}}
    row = _card_row(tmp_path, ONSET_ROW, {"nb": {"onset": 10.8},
                                          "11_reconstruction": calibrated})
    assert row["sensitivity"]["text"] == (
        "reproduced only under calibrated readings: CN slope read as theory = 1.50 (1.60) x "
        "measured (calibrated)")
    assert row["sensitivity"]["calibrated_holds_under"] == ["cn_reading=ratio"]
    assert sensitivity["holds_under"] == ["axis"] and sensitivity["fails_under"] == ["surface"]
    assert sensitivity["note_inside"] is True
    robust = {"sensitivity": {"C01": {"readings": {"surface": 10.8, "short lip": 12.0}}}}
    row = _card_row(tmp_path, ONSET_ROW, {"nb": {"onset": 10.8}, "11_reconstruction": robust})
    assert row["sensitivity"]["status"] == "robust"


def test_a_malformed_study_entry_is_reported_not_scored(tmp_path):
    study = {"sensitivity": {"C01": {"range": [10.8, 19.8]}}}
    rows = [dict({c: "" for c in claims.REGISTER_COLUMNS}, **ONSET_ROW)]
    register = _write(tmp_path / "one_claim.csv", rows, claims.REGISTER_COLUMNS)
    folder = tmp_path / "results"
    folder.mkdir()
    (folder / "nb.json").write_text(json.dumps({"onset": 10.8}))
    (folder / "11_reconstruction.json").write_text(json.dumps(study))
    card = claims.scorecard(folder, register)
    assert card["sensitivity_problems"] and "C01" in card["sensitivity_problems"][0]
    assert card["claims"][0]["sensitivity"]["status"] == "not studied"


# ---------------------------------------------------------------------------------------
# Scorecard on fake builds
# ---------------------------------------------------------------------------------------

def test_every_result_key_of_the_register_is_in_the_fake_set(fake_build, register_claims):
    build, _ = fake_build
    card = claims.scorecard(build / "results")
    assert card["invalid"] == [] and card["regressions"] == [] and card["improvements"] == []
    expected = defaultdict(int)
    for c in register_claims:
        expected[(c.group, c.expected_verdict)] += 1
    for group, counts in card["groups"].items():
        for verdict, count in counts.items():
            assert count == expected[(group, verdict)], (group, verdict)


def test_headline_counts_never_mix_groups(fake_build, register_claims):
    build, _ = fake_build
    card = claims.scorecard(build / "results")
    head = card["headline"]
    assert head["reproduced"] == sum(c.expected_verdict == "reproduced" for c in register_claims)
    assert head["checkable"] == sum(c.basis == "computed" for c in register_claims)
    first = head["text"].partition("; ")[0]
    assert first.endswith(f"reproduced ({head['reproduced']} of {head['checkable']} "
                          f"checkable claims)")
    assert first.startswith(f"{head['by_kind']['numeric']['reproduced']} of "
                            f"{head['by_kind']['numeric']['checkable']} numeric agreements")
    assert sum(k["checkable"] for k in head["by_kind"].values()) == sum(
        c.basis == "computed" and bool(c.result_key) for c in register_claims)
    assert sum(k["reproduced"] for k in head["by_kind"].values()) == head["reproduced"]
    assert head["text"] == claims.expected_headline()


def test_readme_headline_matches_the_register():
    readme = (ROOT / "README.md").read_text()
    first, _, rest = claims.expected_headline().partition("; ")
    assert f"**Scorecard: {first}**; {rest}" in readme


def test_scorecard_as_expected_exits_zero_and_writes_json(fake_build, capsys):
    build, _ = fake_build
    assert claims_command(build_dir=build) == 0
    out = capsys.readouterr().out
    assert "C01" in out and "verdict" in out and "checkable claims)" in out
    card = json.loads((build / "results" / "scorecard.json").read_text())
    assert card["status_counts"]["as_expected"] == card["total"]
    assert [row["id"] for row in card["claims"]] == [c.id for c in claims.load_claims()]
    assert str(build) not in (build / "results" / "scorecard.json").read_text()
    for row in card["claims"]:
        assert {"verdict", "tolerance_argument", "sensitivity", "basis"} <= set(row)
        if row["result_key"]:
            assert row["tolerance_argument"] and row["sensitivity"]["text"], row["id"]


def test_scorecard_json_is_deterministic(fake_build):
    build, _ = fake_build
    claims_command(build_dir=build)
    first = (build / "results" / "scorecard.json").read_bytes()
    claims_command(build_dir=build)
    assert (build / "results" / "scorecard.json").read_bytes() == first


def _single_claim_key(register_claims, expected):
    """A key used by exactly one claim, as its only term and in no reading, with a rel rule."""
    uses = defaultdict(list)
    for c in register_claims:
        for key in {*c.terms, *(k for r in c.readings for _, k in r.terms)}:
            uses[key].append(c)
    for key, users in uses.items():
        (c,) = users if len(users) == 1 else (None,)
        if c is not None and c.terms == (key,) and not c.readings \
                and c.expected_verdict == expected and c.tolerance.rule in ("rel", "abs"):
            return c, key
    raise AssertionError(f"no single-use key with expected verdict {expected}")


def test_result_beyond_tolerance_is_a_regression(tmp_path, register_claims, fake_set, capsys):
    claim, key = _single_claim_key(register_claims, "reproduced")
    values = dict(fake_set)
    values[key] = make_values(claim, False)[0]
    build = write_build(tmp_path / "build", values)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert f"regression: {claim.id} (expected reproduced, got not_reproduced)" in err
    card = json.loads((build / "results" / "scorecard.json").read_text())
    row = next(r for r in card["claims"] if r["id"] == claim.id)
    assert row["verdict"] == "not_reproduced" and row["status"] == "regression"


def test_improvement_is_reported_but_not_a_failure(tmp_path, register_claims, fake_set, capsys):
    claim, key = _single_claim_key(register_claims, "not_reproduced")
    values = dict(fake_set)
    values[key] = make_value(claim, True)
    build = write_build(tmp_path / "build", values)
    assert claims_command(build_dir=build) == 0
    assert f"improvement: {claim.id}" in capsys.readouterr().out


# --- the three failures the issue names: NaN, a missing key, a stale build --------------

def test_nan_result_fails_claims_naming_it(tmp_path, register_claims, fake_set, capsys):
    # A claim the register expects not reproduced: NaN used to pass as 'not reproduced'.
    claim, key = _single_claim_key(register_claims, "not_reproduced")
    values = dict(fake_set)
    values[key] = math.nan
    build = write_build(tmp_path / "build", values)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert f"invalid result: {claim.id}: result is nan (not a finite number)" in err


def test_null_result_fails_claims(tmp_path, register_claims, fake_set, capsys):
    # save_results writes NaN and infinity as null.
    claim, key = _single_claim_key(register_claims, "not_reproduced")
    values = dict(fake_set)
    values[key] = None
    build = write_build(tmp_path / "build", values)
    assert claims_command(build_dir=build) == 1
    assert f"invalid result: {claim.id}: result is null" in capsys.readouterr().err


def test_missing_key_fails_claims_naming_it(tmp_path, fake_set, capsys):
    values = dict(fake_set)
    key = "08_motion_fig09_11:model1.damped.max_total_alpha_deg"
    del values[key]
    build = write_build(tmp_path / "build", values)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert f"result key missing: {key} (not in results/08_motion_fig09_11.json)" in err


def test_missing_results_file_names_the_keys(tmp_path, fake_set, capsys):
    values = {k: v for k, v in fake_set.items() if not k.startswith("04_table1:")}
    build = write_build(tmp_path / "build", values)
    assert claims_command(build_dir=build) == 1
    err = capsys.readouterr().err
    assert "04_table1:initial_total_alpha_deg (no results/04_table1.json)" in err


def _copy_register(tmp_path) -> Path:
    copy = tmp_path / "claims.csv"
    copy.write_bytes(REGISTER.read_bytes())
    return copy


def test_build_older_than_the_register_is_not_scored(tmp_path, fake_set, capsys):
    build = write_build(tmp_path / "build", fake_set)
    register = _copy_register(tmp_path)
    later = time.time() + 60.0
    os.utime(register, (later, later))
    assert claims_command(build_dir=build, register=register) == 1
    err = capsys.readouterr().err
    assert "not scored: the build is older than the register" in err
    assert not (build / "results" / "scorecard.json").exists()


def _build_info(build: Path, **fields) -> None:
    info = {"format": 1, "commit": "abc1234", "started": "2026-01-01T00:00:00Z",
            "finished": "2026-01-01T00:01:00Z", "success": True} | fields
    (build / claims.BUILD_INFO).write_text(json.dumps(info))


def test_failed_build_is_not_scored(tmp_path, fake_set, capsys):
    build = write_build(tmp_path / "build", fake_set)
    register = _copy_register(tmp_path)
    os.utime(register, (0.0, 0.0))
    _build_info(build, success=False, finished=None, failed=["03_configurations_fig03.ipynb"])
    assert claims_command(build_dir=build, register=register) == 1
    err = capsys.readouterr().err
    assert "the build did not succeed (03_configurations_fig03.ipynb failed)" in err


def test_build_info_older_than_the_register_is_not_scored(tmp_path, fake_set, capsys):
    build = write_build(tmp_path / "build", fake_set)
    register = _copy_register(tmp_path)  # modified now, after 2026-01-01
    os.utime(register, (time.time(), time.time()))
    _build_info(build, finished="2000-01-01T00:00:00Z")
    assert claims_command(build_dir=build, register=register) == 1
    assert "the build is older than the register" in capsys.readouterr().err


def test_successful_build_info_newer_than_the_register_is_scored(tmp_path, fake_set):
    build = write_build(tmp_path / "build", fake_set)
    register = _copy_register(tmp_path)
    os.utime(register, (0.0, 0.0))  # results written now are also newer
    _build_info(build, finished="2099-01-01T00:00:00Z")
    assert claims_command(build_dir=build, register=register) == 0


def test_no_build_is_not_scored(tmp_path, capsys):
    assert claims_command(build_dir=tmp_path / "nothing") == 1
    assert "no build to score" in capsys.readouterr().err
    assert not (tmp_path / "nothing").exists()


def test_build_dir_that_is_a_file_is_refused(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert claims_command(build_dir=afile) == 2
    assert "is not a directory" in capsys.readouterr().err


def test_scorecard_csv_has_documented_columns(fake_build):
    build, _ = fake_build
    card = claims.scorecard(build / "results")
    path = claims.write_scorecard_csv(card, build / "figures" / "scorecard.csv")
    with path.open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == card["total"]
    documented = json.loads(path.with_suffix(".columns.json").read_text())
    assert set(rows[0]) == set(documented)


def test_page_links(register_claims):
    keyed = next(c for c in register_claims if c.result_key.startswith("07_"))
    assert claims.page_link(keyed) == "07_aerodynamics_fig05_08.ipynb"
    unkeyed = next(c for c in register_claims if not c.result_key)
    assert claims.page_link(unkeyed) == f"../{unkeyed.section}.md"


# ---------------------------------------------------------------------------------------
# A bad register is rejected, naming file, row and column
# ---------------------------------------------------------------------------------------

def _rows():
    with REGISTER.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(line for line in handle if not line.startswith("#")))


def _write(path, rows, columns):
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    return path


def test_register_missing_column_rejected(tmp_path):
    columns = [c for c in claims.REGISTER_COLUMNS if c != "tolerance"]
    path = _write(tmp_path / "bad_claims.csv", _rows(), columns)
    with pytest.raises(DataFileError, match=r"bad_claims\.csv: line 1 \(header\): missing "
                                            r"column 'tolerance'"):
        claims.load_claims(path)


def test_register_non_numeric_value_rejected(tmp_path):
    rows = _rows()
    rows[2]["note_value"] = "about 1.68e6"
    path = _write(tmp_path / "bad_claims.csv", rows, claims.REGISTER_COLUMNS)
    with pytest.raises(DataFileError, match=r"bad_claims\.csv: line 4, column 'note_value': "
                                            r"'about 1.68e6' is not a number"):
        claims.load_claims(path)


@pytest.mark.parametrize(("column", "value", "message"), [
    ("tolerance", "roughly:2", "column 'tolerance'"),
    ("expected_verdict", "maybe", "column 'expected_verdict'"),
    ("result_key", "no_colon_key", "column 'result_key'"),
    ("section", "appendix", "column 'section'"),
    ("confidence", "sure", "column 'confidence'"),
    ("ocr_tokens", "", "column 'ocr_tokens'"),
    ("basis", "guess", "column 'basis'"),
    ("readings", "no equals sign", "column 'readings'"),
    ("sensitivity", "not a key", "column 'sensitivity'"),
])
def test_register_bad_cells_rejected(tmp_path, column, value, message):
    rows = _rows()
    rows[0][column] = value
    path = _write(tmp_path / "bad_claims.csv", rows, claims.REGISTER_COLUMNS)
    with pytest.raises(DataFileError, match=rf"bad_claims\.csv: line 2, {message}"):
        claims.load_claims(path)


def _reject(tmp_path, cid, match, **cells):
    rows = _rows()
    index = next(i for i, r in enumerate(rows) if r["id"] == cid)
    rows[index].update(cells)
    path = _write(tmp_path / "bad_claims.csv", rows, claims.REGISTER_COLUMNS)
    with pytest.raises(DataFileError, match=rf"line {index + 2}, {match}"):
        claims.load_claims(path)


def test_register_refuses_a_restated_input_scored_as_reproduced(tmp_path):
    _reject(tmp_path, "C12", "column 'expected_verdict': a row of basis 'input' may expect "
            "only", expected_verdict="reproduced")


def test_register_refuses_a_lost_row_with_a_result(tmp_path):
    _reject(tmp_path, "C07", "column 'expected_verdict'", expected_verdict="reproduced")
    _reject(tmp_path, "C07", "column 'result_key'", result_key="05_test_conditions:air.x",
            tolerance="abs:1")


def test_register_refuses_a_reading_dependent_row_with_one_reading(tmp_path):
    rows = _rows()
    cid = next(r["id"] for r in rows if r["expected_verdict"] == "reading_dependent")
    row = next(r for r in rows if r["id"] == cid)
    first = row["readings"].split(";")[0]
    _reject(tmp_path, cid, "column 'readings': a 'reading_dependent' row needs two",
            readings=first)


def test_register_refuses_readings_that_do_not_start_with_the_result_key(tmp_path):
    _reject(tmp_path, "C55", "column 'readings': the first reading is the one this build uses",
            readings="a = 02_models_fig01_02:physical_boundary_angle_deg; "
                     "b = 07_aerodynamics_fig05_08:model1.panel.antenna_onset_alpha_deg")


def test_register_key_required_unless_lost_or_not_attempted(tmp_path):
    rows = _rows()
    row = next(i for i, r in enumerate(rows) if r["expected_verdict"] == "reproduced"
               and not r["readings"])
    rows[row]["result_key"] = ""
    rows[row]["sensitivity"] = ""
    path = _write(tmp_path / "bad_claims.csv", rows, claims.REGISTER_COLUMNS)
    with pytest.raises(DataFileError, match=rf"line {row + 2}, column 'result_key'"):
        claims.load_claims(path)


def test_invalid_register_makes_claims_command_fail(tmp_path, capsys):
    path = _write(tmp_path / "bad_claims.csv", _rows(),
                  [c for c in claims.REGISTER_COLUMNS if c != "reason"])
    assert claims_command(build_dir=tmp_path, register=path) == 2
    assert "missing column 'reason'" in capsys.readouterr().err


# ---------------------------------------------------------------------------------------
# Against the session's real fast build
# ---------------------------------------------------------------------------------------

def test_register_keys_match_notebooks(register_claims, fast_build):
    results, unreadable = claims.load_results(fast_build / "results")
    assert not unreadable, unreadable
    missing = []
    for c in register_claims:
        for key in {*c.terms, *(k for r in c.readings for _, k in r.terms)}:
            try:
                claims.lookup(results, key)
            except KeyError as exc:
                missing.append(f"{c.id}: {exc.args[0]}")
    assert not missing, "result keys absent from the build:\n" + "\n".join(missing)


def test_fast_build_scores_as_the_register_expects(fast_build, capsys):
    """The register's expected verdicts hold for the fast build (they are set on full builds,
    and every claim-relevant number is computed the same way in both)."""
    status = claims_command(build_dir=fast_build)
    err = capsys.readouterr().err
    assert status == 0, err


def test_fast_build_reynolds_numbers_both_ways(fast_build):
    # The convention of 1965 reproduces the note; the reference viscosity does not (fidelity
    # audit, section 3: -11 % in air, +50 % in helium).
    results, _ = claims.load_results(fast_build / "results")
    air, helium = results["05_test_conditions"]["air"], results["05_test_conditions"]["helium"]
    assert air["reynolds_per_ft_reference_viscosity"] / 1.68e6 - 1 == pytest.approx(-0.11,
                                                                                     abs=0.01)
    assert helium["reynolds_per_ft_reference_viscosity"] / 8.64e6 - 1 == pytest.approx(
        0.50, abs=0.02)
    assert helium["reynolds_per_ft"] / 8.64e6 - 1 == pytest.approx(0.01, abs=0.005)


def test_markdown_scorecard_links_and_badges(fake_build):
    build, _ = fake_build
    card = claims.scorecard(build / "results")
    table = claims.markdown_table(card)
    lines = table.splitlines()
    assert len(lines) == 2 + card["total"]
    # Every row has the same number of cells as the header (pipes in text are escaped).
    header_cells = lines[0].count(" | ")
    assert all(line.replace("\\|", "").count(" | ") == header_cells for line in lines[2:])
    assert "[07](07_aerodynamics_fig05_08.ipynb)" in table
    assert "[results](../results.md)" in table
    assert table.count(claims.BADGE_COLOURS["not_reproducible"]) == card["counts"][
        "not_reproducible"]
    for group in claims.GROUPS:
        part = claims.markdown_table(card, group).splitlines()
        assert len(part) == 2 + sum(card["groups"][group].values())
    counts = claims.markdown_counts(card)
    assert "regression lock" in counts
    details = claims.markdown_details(card)
    assert len(details.splitlines()) == card["total"]
    assert claims.markdown_headline(card).startswith(
        f"**{card['headline']['by_kind']['numeric']['reproduced']} of "
        f"{card['headline']['by_kind']['numeric']['checkable']} numeric agreements")
