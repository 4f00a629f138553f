"""Pandas objects through the table formatter (trailblazer.publish.frames): no dtype line,
no row-number index, headers in words, numbers in the note's style, no Python literals."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from trailblazer.publish.frames import cell_text, frame_table, words


def test_names_become_words_with_their_unit():
    assert words("cn_slope_change_percent") == "cn slope change, %"
    assert words("roll_inertia_slug_ft2") == "roll inertia, slug ft²"
    assert words("alpha_deg") == "alpha, deg"
    assert words("roll_rate_rad_s") == "roll rate, rad/s"
    assert words("note (p. 4)") == "note (p. 4)"
    assert words(("model1", "damped")) == "model1 damped"


def test_cells_are_text_not_literals():
    assert cell_text(1.68e6) == "1\u00a0680\u00a0000"
    assert cell_text(np.float64(0.123456789)) == "0.1235"
    assert cell_text(np.float64(0.123456789), digits=2) == "0.12"
    assert cell_text((1.0, 2.5)) == "1, 2.5"
    assert cell_text({"max_q": 5227.0}) == "max q: 5227"
    assert cell_text(2.6871e-12) == "2.687\u00a0\u00d7\u00a010\u207b\u00b9\u00b2"
    assert cell_text(-5.0e-13, digits=3) == "-5\u00a0\u00d7\u00a010\u207b\u00b9\u00b3"
    assert cell_text(0.0) == "0"
    assert cell_text("tangent_wedge") == "tangent wedge"
    assert cell_text("data/table1.csv") == "data/table1.csv"
    assert cell_text(True) == "yes" and cell_text(None) == "" and cell_text(float("nan")) == ""
    with pytest.raises(ValueError, match="digits 0"):
        cell_text(1.0, digits=0)


def test_series_shows_its_index_and_no_dtype():
    html = frame_table(pd.Series({"n_runs": 20, "feasible": 3}, name="runs")).to_html()
    assert "dtype" not in html and "Name:" not in html
    assert "n runs" in html and ">20<" in html


def test_row_numbers_are_dropped_and_a_named_index_kept():
    plain = frame_table(pd.DataFrame({"alpha_deg": [0.0, 5.0]}))
    assert list(plain.frame.columns) == ["alpha, deg"]
    indexed = frame_table(pd.DataFrame({"x": [1.0]}, index=pd.Index(["model1"], name="model")))
    assert list(indexed.frame.columns) == ["model", "x"]
    with pytest.raises(ValueError, match="DataFrame or Series, got list"):
        frame_table([1, 2])
