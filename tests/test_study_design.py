"""The two-level designs of the reconstruction study: their resolution, checked by algebra."""

import itertools

import numpy as np
import pytest

from trailblazer.note.study import design
from trailblazer.note.study.register import parameters, primary_point


@pytest.mark.parametrize("k", range(1, 9))
def test_two_level_design_keeps_main_effects_and_two_factor_interactions_apart(k):
    # resolution V or better: every main-effect column and every two-factor-interaction
    # column is orthogonal to every other one (X^T X = n I), so none is aliased
    signs = design.two_level_signs(k)
    n = signs.shape[0]
    assert n == (2 ** k if k <= 6 else 64)
    columns = [signs[:, i] for i in range(k)]
    columns += [signs[:, i] * signs[:, j] for i, j in itertools.combinations(range(k), 2)]
    x = np.column_stack(columns)
    assert np.array_equal(x.T @ x, n * np.eye(x.shape[1], dtype=int))


def test_two_level_design_is_refused_beyond_eight_factors():
    with pytest.raises(ValueError, match=r"k must be in \[1, 8\], got 9"):
        design.two_level_signs(9)


def test_two_level_points_put_each_parameter_at_both_levels_half_the_time():
    choices = [p for p in parameters() if p.kind == "choice"][:8]
    levels = {p.name: (p.primary, p.alternatives()[0]) for p in choices}
    points = design.two_level_points(levels)
    assert len(points) == 64
    primary = primary_point()
    for p in choices:
        at_alternative = sum(d.point[p.name] != primary[p.name] for d in points)
        assert at_alternative == 32
    others = set(primary) - set(levels)
    assert all(d.point[n] == primary[n] for d in points for n in others)
