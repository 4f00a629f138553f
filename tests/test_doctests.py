"""The numpydoc "Examples" sections of the main public functions run, and give what they say.

Each example's value is checked against something stated beside it (a closed form, a
published table, a limit), so the docstrings stay true as the code changes.
"""

from __future__ import annotations

import doctest
import importlib

import pytest

#: Modules whose docstrings carry Examples sections.
MODULES = ("trailblazer.flow.gasdynamics", "trailblazer.aero.newtonian",
           "trailblazer.atmosphere.layered", "trailblazer.bisection", "trailblazer.validate")


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             verbose=False)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"
