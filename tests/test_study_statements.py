"""The study's statements file, ``data/study_statements.csv``, and its loader.

- the loaded statements agree with what the rest of the project says independently: every
  claim id is a row of ``data/claims.csv`` (read here with the csv module), the unit is the
  claim's, every term names an output that the study's output functions produce, and the
  group matches the terms;
- the descriptions quote the note's value of their claim, filled in on load;
- a malformed file is refused with an error naming the file, the line, the column and, for
  a closed set, the allowed values.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import pytest

from trailblazer.note.data import DATA_DIR, DataFileError
from trailblazer.note.study import statements as module
from trailblazer.note.study.afterbody import afterbody_outputs
from trailblazer.note.study.outputs import RUN_OUTPUTS
from trailblazer.note.study.register import primary_point, reading_value
from trailblazer.note.study.statements import (
    GROUPS,
    STATEMENT_COLUMNS,
    claim,
    load_statements,
    statements,
)
from trailblazer.note.study.trajectories import point_outputs

FILE = DATA_DIR / "study_statements.csv"
TEXT = FILE.read_text(encoding="utf-8")
#: Units written differently from the claim's that name the same unit.
SAME_UNIT = {("lbf/ft^2", "lb/ft^2")}


def _register() -> dict:
    """``{id: row}`` of data/claims.csv, read with the csv module (not the package's loader)."""
    lines = [line for line in (DATA_DIR / "claims.csv").read_text(encoding="utf-8")
             .splitlines(keepends=True) if not line.startswith("#")]
    return {row["id"]: row for row in csv.DictReader(io.StringIO("".join(lines)))}


def _line_of(key: str) -> int:
    """The line (1-based, comments counted) of the row of ``key`` in the shipped file."""
    return next(i for i, line in enumerate(TEXT.splitlines(), start=1)
                if line.startswith(f"{key},"))


@pytest.fixture(scope="module")
def produced() -> dict:
    """The output names the study's functions give for each source, at the primary point.

    The afterbody outputs come from a coarse mesh and scan: only their names are used.
    """
    point = primary_point()
    lip = reading_value("lip_radius", point["lip_radius"])
    afterbody = afterbody_outputs("model1", point["boundary_reading"], lip, mesh=(12, 6),
                                  scan_step_deg=15.0)
    return {"run": set(RUN_OUTPUTS), "afterbody": set(afterbody),
            "point": set(point_outputs(point)["model1"])}


def test_the_attribute_and_the_function_give_one_tuple():
    assert module.STATEMENTS is statements()
    assert load_statements() == statements()
    assert len({s.key for s in statements()}) == len(statements())
    with pytest.raises(AttributeError, match="no attribute 'STATEMENT'"):
        module.STATEMENT  # noqa: B018


def test_every_claim_id_is_a_register_row_with_the_same_unit():
    register = _register()
    without = [s.key for s in statements() if s.claim_id is None]
    assert without == ["m1_antenna_never_exposed"]
    for s in statements():
        if s.claim_id is None:
            continue
        assert s.claim_id in register, s.key
        unit = register[s.claim_id]["unit"]
        assert s.unit == unit or (s.unit, unit) in SAME_UNIT, (s.key, s.unit, unit)


def test_the_file_gives_the_claims_page_and_confidence():
    register = _register()
    rows = [r for r in csv.DictReader(io.StringIO("".join(
        line for line in TEXT.splitlines(keepends=True) if not line.startswith("#"))))]
    assert [r["key"] for r in rows] == [s.key for s in statements()]
    for row in rows:
        if row["claim_id"]:
            claim_row = register[row["claim_id"]]
            assert (row["page"], row["confidence"]) == (claim_row["page"],
                                                         claim_row["confidence"])
        else:
            assert row["page"] and row["confidence"] and row["note"]


def test_the_statement_without_a_claim_keeps_its_own_page_and_confidence():
    # the antenna is 'not exposed' on p. 9 (read); its made-up claim must say so, not carry
    # the page and confidence of the template row it is built from
    (free,) = [s for s in statements() if s.claim_id is None]
    assert (free.page, free.confidence) == ("9", "read")
    made = claim(free)
    assert (made.id, made.page, made.confidence) == (free.key, "9", "read")


def test_every_term_names_an_output_the_study_produces(produced):
    for s in statements():
        assert 1 <= len(s.terms) <= 2, s.key
        for source, model, damped, output in s.terms:
            assert model in ("model1", "model2"), s.key
            assert isinstance(damped, bool), s.key
            assert output in produced[source], (s.key, source, output)


def test_the_group_matches_the_terms():
    for s in statements():
        assert s.group in GROUPS
        sources = {t[0] for t in s.terms}
        if s.group == "motion":
            assert s.terms[0][0] == "run", s.key
        else:
            assert sources == {s.group}, s.key


def test_descriptions_quote_the_claims_note_value():
    by_key = {s.key: s for s in statements()}
    assert by_key["m1_damped_envelope_80kft"].description.endswith(
        f"(note {claim(by_key['m1_damped_envelope_80kft']).note_display()} deg)")
    band = claim(by_key["m1_antenna_onset_air"])
    assert f"{band.note_display()} deg" in by_key["m1_antenna_onset_air"].description
    for s in statements():
        assert "{" not in s.description and "}" not in s.description, s.key


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    assert old in TEXT, old
    path = tmp_path / "study_statements.csv"
    path.write_text(TEXT.replace(old, new, 1), encoding="utf-8")
    return path


FIRST = "m1_damped_envelope_80kft"
HEADER_LINE = next(i for i, line in enumerate(TEXT.splitlines(), start=1)
                   if not line.startswith("#"))
_CLAIMLESS = TEXT.splitlines()[_line_of("m1_antenna_never_exposed") - 1]
_CLAIMLESS_NOTE = _CLAIMLESS[_CLAIMLESS.index(",read,") :]

#: case -> (key of the edited row, None for the header; text replaced (its first occurrence);
#: replacement; words the message must hold)
CASES = {
    "bad group": (FIRST, "motion,9,decoded", "motions,9,decoded",
                  ["column 'group'", "'motions' is not one of ('motion', 'afterbody', 'point')"]),
    "unknown term source": (FIRST, "run:model1:damped:envelope_max_deg_80kft,,motion",
                            "flight:model1:damped:envelope_max_deg_80kft,,motion",
                            ["column 'term'", "source 'flight'",
                             "not one of ('run', 'afterbody', 'point')"]),
    "unknown run output": (FIRST, "run:model1:damped:envelope_max_deg_80kft,,",
                           "run:model1:damped:envelope_deg,,",
                           ["column 'term'", "'envelope_deg' is not an output of a run"]),
    "bad damping": ("m1_min_side_difference_80kft", "run:model1:undamped:envelope_min_deg_80kft",
                    "run:model1:off:envelope_min_deg_80kft",
                    ["column 'minus_term'", "'off'", "one of ('damped', 'undamped')"]),
    "term of the wrong form": ("m1_base_area", "point:model1:base_area_ft2",
                               "point:model1:damped:base_area_ft2",
                               ["column 'term'", "not of the form point:<model>:<output>"]),
    "unknown model": ("m1_base_area", "point:model1:base_area_ft2", "point:model3:base_area_ft2",
                      ["column 'term'", "model 'model3'", "one of ('model1', 'model2')"]),
    "unknown claim": (FIRST, f"{FIRST},C66,", f"{FIRST},C99,",
                      ["column 'claim_id'", "'C99' is not an id of claims.csv"]),
    "page not the claim's": (FIRST, "motion,9,decoded", "motion,10,decoded",
                             ["column 'page'", "'10' differs", "claim C66", "'9'"]),
    "confidence not the claim's": (FIRST, "motion,9,decoded", "motion,9,read",
                                   ["column 'confidence'", "'read' differs", "'decoded'"]),
    "unknown confidence": (FIRST, "motion,9,decoded", "motion,9,guessed",
                           ["column 'confidence'", "'guessed' is not one of"]),
    "unit not the claim's": (FIRST, "(note {note}),deg,", "(note {note}),ft,",
                             ["column 'unit'", "'ft' is not the unit of claim C66, 'deg'"]),
    "unknown unit": (FIRST, "(note {note}),deg,", "(note {note}),degrees,",
                     ["column 'unit'", "'degrees' is not a known unit"]),
    "note field without claim": ("m1_antenna_never_exposed", "(note: never exposed, p. 9)",
                                 "(note {note})", ["column 'description'", "{note} needs a claim"]),
    "claimless row without note": ("m1_antenna_never_exposed", _CLAIMLESS_NOTE, ",read,",
                                   ["column 'note'", "without a claim needs a note"]),
    "missing column": (None, ",group,", ",groups,",
                       [f"line {HEADER_LINE} (header)", "missing column 'group'"]),
    "duplicate key": ("m1_undamped_envelope_80kft", "m1_undamped_envelope_80kft,C67",
                      f"{FIRST},C67", ["column 'key'", f"duplicate of line {_line_of(FIRST)}"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_malformed_file_is_refused_naming_file_line_and_column(tmp_path, case):
    key, old, new, words = CASES[case]
    with pytest.raises(DataFileError) as info:
        load_statements(_edited(tmp_path, old, new))
    message = str(info.value)
    assert message.startswith("study_statements.csv: line "), message
    if key is not None:
        assert message.startswith(f"study_statements.csv: line {_line_of(key)}"), message
    for word in words:
        assert word in message, (word, message)


def test_the_shipped_columns_are_the_documented_ones():
    header = TEXT.splitlines()[HEADER_LINE - 1].split(",")
    assert tuple(header) == STATEMENT_COLUMNS
