"""The scorecard as the book shows it (trailblazer.note.claims.page): a summary table of at
most eight short columns, readings in words, and one closed block per claim.

Checked on a hand-made scorecard (the keys a real one has), so the numbers are known: the
table must keep every verdict and id of the card, never exceed the cell limit, name the
shorter list of readings, show a "kind" column only when the register gives kinds, and mark
a circular basis as circular.
"""

from __future__ import annotations

import re

import pytest

from trailblazer.note.claims import page


def row(cid, group="checked", verdict="reproduced", basis="computed", **extra):
    base = {
        "id": cid, "page": "7", "section": "results", "basis": basis, "group": group,
        "quantity": "angle of maximum normal force, model 1", "unit": "deg", "note": "75",
        "ours": 76.7, "ours_display": "76.7", "difference": 1.7, "difference_display": "+1.7",
        "tolerance": "abs:2.5", "tolerance_argument": "read off a 5-deg grid",
        "verdict": verdict, "expected_verdict": verdict, "status": "as_expected",
        "result_key": "07_aerodynamics_fig05_08:x", "statement": "CN peaks near 75 deg.",
        "readings": [{"label": "cone surface (used)", "value": 10.8, "outcome": verdict}],
        "readings_display": "", "link": "../notebooks/07_aerodynamics_fig05_08.ipynb",
        "reason": "", "detail": "",
        "sensitivity": {"status": "robust", "text": "robust (3 readings)",
                        "holds_under": ["a", "b", "c"], "fails_under": [],
                        "study_readings": []},
    }
    base.update(extra)
    return base


def card(*rows):
    return {"claims": list(rows)}


def test_long_text_is_cut_at_a_word_within_the_limit():
    text = "word " * 100
    short = page.shorten(text, 120)
    assert len(short) <= 120 and short.endswith("...")
    assert page.shorten("short text") == "short text"
    with pytest.raises(ValueError, match="limit 2"):
        page.shorten("abc", 2)


def test_readings_are_named_in_the_registers_words():
    assert page.reading_words("boundary_reading=cone, lip_radius=r0p9") == (
        "19.8 deg from the cone surface (lip reached at 10.8 deg) and antenna lip at 0.90 of "
        "the base radius")
    assert page.reading_words("cn_reading=ratio").endswith("(calibrated)")
    assert page.reading_words("19.8 deg from the cone surface (used)") == \
        "19.8 deg from the cone surface (used)"


def test_sensitivity_is_the_scorecards_own_text_within_the_limit():
    r = row("C01", sensitivity={"status": "not robust", "text": "reproduced except under: x",
                                "holds_under": ["primary"], "fails_under": ["x"]})
    assert page.sensitivity_summary(r) == "reproduced except under: x"
    long = row("C02", sensitivity={"status": "not robust", "text": "word " * 60})
    assert len(page.sensitivity_summary(long)) <= page.CELL_LIMIT
    assert page.sensitivity_summary(row("C03")) == "robust (3 readings)"
    assert page.sensitivity_summary(row("C04", result_key="")) == ""


def test_summary_has_at_most_eight_short_columns_and_every_claim():
    long_note = "the note says " + "very " * 60 + "much"
    rows = [row("C01"), row("C02", verdict="not_reproduced", note=long_note),
            row("C12", group="consistency", verdict="consistent", basis="circular")]
    frame = page.summary_frame(card(*rows), kinds={})
    assert len(frame.columns) <= 8
    assert list(frame["claim"].str.extract(r">(C\d+)<")[0]) == ["C01", "C02", "C12"]
    for column in frame.columns:
        for cell in frame[column]:
            text = re.sub(r"<[^>]+>", "", cell)
            assert len(text) <= page.CELL_LIMIT + 20, (column, text)
    assert "kind" in frame.columns                      # the circular row says so
    assert frame.loc[2, "kind"] == "circular"
    assert "not reproduced" in frame.loc[1, "verdict"]


def test_kind_column_appears_only_when_there_is_a_kind():
    assert "kind" not in page.summary_frame(card(row("C01")), kinds={}).columns
    frame = page.summary_frame(card(row("C01", kind="quantitative")), kinds={})
    assert frame.loc[0, "kind"] == "quantitative"
    frame = page.summary_frame(card(row("C01"), row("C02")), kinds={"C02": "sign_only"})
    assert list(frame["kind"]) == ["", "sign only"]


def test_register_kinds_read_the_register():
    kinds = page.register_kinds()       # empty until the register has a kind column
    assert all(isinstance(k, str) and k for k in kinds.values())


def test_table_is_html_with_links_to_closed_detail_blocks():
    c = card(row("C01"), row("C40", group="unreproducible", verdict="not_reproducible",
                             result_key=""))
    html = page.summary_table(c, "checked", kinds={}).to_html()
    assert 'href="#claim-c01"' in html and "C40" not in html
    details = page.details_html(c)
    assert details.count("<details") == 4               # two groups, two claims
    assert " open" not in details                       # every block closed
    assert 'id="claim-c01"' in details and 'id="claim-c40"' in details
    assert "read off a 5-deg grid" in details           # the tolerance argument
    assert "cone surface (used): 10.8" in details


def test_detail_text_is_escaped():
    details = page.details_html(card(row("C01", statement="CN < 1 & Cm > 0")))
    assert "CN &lt; 1 &amp; Cm &gt; 0" in details
