"""Tables and numbers as a technical note prints them (trailblazer.publish.export, book/_ext).

The expected texts are the note's own printings (Table I: "31.60", "20 285.0", "250 000",
"-1.90") and the rules NASA reports follow (groups of three digits from five digits on).
"""

from __future__ import annotations

import importlib.util

import pandas as pd
import pytest
from conftest import ROOT

from trailblazer.publish.export import Table, format_number

NBSP = "\u00a0"


@pytest.mark.parametrize(("value", "decimals", "text"), [
    (31.6, 2, "31.60"),                    # Table I, model 1 gravity
    (20285.0, 1, f"20{NBSP}285.0"),        # longitudinal velocity
    (250000.0, 0, f"250{NBSP}000"),        # altitude
    (5435.0, 1, "5435.0"),                 # four digits: not grouped
    (-1.9, 2, "-1.90"),                    # yawing velocity, model 1
    (2.0, 1, "2.0"),                       # reference area
    (1.68e6, None, f"1{NBSP}680{NBSP}000"),  # no e-notation
    (14.999079, 3, "14.999"),
    (0.0004, None, "0.0004"),
])
def test_format_number_prints_like_the_note(value, decimals, text):
    assert format_number(value, decimals) == text


def test_format_number_passes_text_and_blanks_missing_values():
    assert format_number("* 30.38") == "* 30.38"
    assert format_number(None) == ""
    assert format_number(float("nan")) == ""
    with pytest.raises(ValueError, match="decimals -1"):
        format_number(1.0, -1)


def test_table_html_is_a_real_table():
    frame = pd.DataFrame({"Quantity": ["Gravity, ft/sec²", "a < b"],
                          "Model 1": [format_number(31.6, 2), format_number(20285.0, 1)],
                          "Key": ["antenna.lip_radius", "x"]})
    html = Table(frame, "Table I. Computer input data", breakable=["Key"]).to_html()
    assert html.count("<tr>") == 3 and html.count("<td") == 6
    assert "<caption>Table I. Computer input data</caption>" in html
    assert '<td class="num">31.60</td>' in html          # numbers detected and right-aligned
    assert "a &lt; b" in html                             # text is escaped, never markup
    assert "antenna.<wbr>lip_<wbr>radius" in html
    assert "|" not in html


def test_table_rejects_unknown_columns():
    frame = pd.DataFrame({"a": ["1"]})
    with pytest.raises(ValueError, match="numeric columns"):
        Table(frame, numeric=["b"])
    with pytest.raises(ValueError, match="breakable columns"):
        Table(frame, breakable=["b"])


def _ext(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "book" / "_ext" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(("pasted", "shown"), [
    ("84,350", f"84{NBSP}350"), ("5,435", "5435"), ("-70,700", f"-70{NBSP}700"),
    ("1.68e+06", f"1.68{NBSP}×{NBSP}10⁶"), ("2.5e-03", f"2.5{NBSP}×{NBSP}10⁻³"),
    ("12.5", "12.5"), ("body alone > with nozzle", "body alone > with nozzle"),
])
def test_pasted_numbers_in_the_note_style(pasted, shown):
    assert _ext("glue_numbers").note_style(pasted) == shown


def test_figure_labels_of_the_captions():
    label = _ext("figure_captions").figure_label
    assert label("fig05") == "Fig. 5"
    assert label("fig04a") == "Fig. 4(a)"
    assert label("cpmax") == "cpmax"
    assert label("table1") == "Table I"
