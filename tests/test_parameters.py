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
