"""Notebook parameters typed inside the notebook (review P01, by plain papermill)."""

import re

import pytest

from trailblazer.publish.parameters import ParameterError, typed


@pytest.mark.parametrize("value, kind, expected", [
    ("no", bool, False), ("True", bool, True), (0, bool, False), (True, bool, True),
    (3, float, 3.0), ("2.5", float, 2.5), (4, int, 4), ("text", str, "text"),
])
def test_typed_parameter_values(value, kind, expected):
    got = typed("p", value, kind)
    assert got == expected and type(got) is kind


@pytest.mark.parametrize("value, kind, words", [
    ("maybe", bool, "is a bool; got 'maybe'"), (2, bool, "is a bool; got 2 (a int)"),
    (True, int, "is a int; got True (a bool)"), (float("nan"), float, "must be finite"),
    ([1], float, "is a float; got [1] (a list)"),
])
def test_typed_parameter_refusals(value, kind, words):
    with pytest.raises(ParameterError, match=re.escape(words)):
        typed("p", value, kind)


@pytest.mark.parametrize("names, expected", [
    (["07"], ["07_aerodynamics_fig05_08"]),          # not 07b or 07c (the README's example)
    (["07b"], ["07b_panel_convergence"]),
    (["07", "07c"], ["07_aerodynamics_fig05_08", "07c_pressure_laws"]),
    (["07_aero"], ["07_aerodynamics_fig05_08"]),
    (["11_reconstruction.ipynb"], ["11_reconstruction"]),
    (["0"], []),
])
def test_only_selects_the_named_notebooks(names, expected):
    from pathlib import Path

    from trailblazer.publish.pipeline import select_notebooks

    stems = ["01_cpmax", "07_aerodynamics_fig05_08", "07b_panel_convergence",
             "07c_pressure_laws", "11_reconstruction"]
    notebooks = [Path(f"notebooks/{s}.ipynb") for s in stems]
    assert [p.stem for p in select_notebooks(notebooks, names)] == expected
