"""Designs over the register: one at a time, Morris screening, factorial readings, Sobol.

Every design returns a list of :class:`DesignPoint`: a point of the register
(:mod:`.register`) with a label and the stage it belongs to. The global designs come from
SALib (Morris elementary-effect trajectories, Saltelli/Sobol sequences) on the unit cube, one
coordinate per parameter (:meth:`Parameter.from_unit`), with a fixed seed.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from trailblazer.note.study.register import parameters, point_label, primary_point
from trailblazer.validate import check_greater

__all__ = ["DesignPoint", "problem", "oat_points", "morris_points", "factorial_points",
           "two_level_points", "two_level_signs", "GENERATORS", "sobol_points", "allocate"]

#: Generators of the two-level fractional factorials, by number of factors: each generated
#: factor is the product of the listed base factors (0-based). 2^(7-1) with G = ABCDEF has
#: resolution VII, 2^(8-2) with G = ABCD, H = ABEF resolution V (defining relation I = ABCDG
#: = ABEFH = CDEFGH): every main effect and every two-factor interaction is estimable apart
#: from every other (Box, Hunter and Hunter, Statistics for Experimenters, 2nd ed., table 6.22).
GENERATORS = {7: ((0, 1, 2, 3, 4, 5),), 8: ((0, 1, 2, 3), (0, 1, 4, 5))}


@dataclass(frozen=True)
class DesignPoint:
    """A point of a design: ``stage`` (primary, oat, morris, factorial, sobol), ``label``,
    the ``point`` and, for the global designs, its ``unit`` coordinates."""

    stage: str
    label: str
    point: dict
    unit: tuple | None = None


def problem(names=None) -> dict:
    """SALib problem on the unit cube for the parameters ``names`` (default all)."""
    names = [p.name for p in parameters()] if names is None else list(names)
    return {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}


def _with(base: dict, changes: dict) -> dict:
    point = dict(base)
    point.update(changes)
    return point


def oat_points() -> list[DesignPoint]:
    """The primary reading, then each alternative of each parameter alone (the tornado)."""
    base = primary_point()
    out = [DesignPoint("primary", "primary", base)]
    for p in parameters():
        for alt in p.alternatives():
            point = _with(base, {p.name: alt})
            out.append(DesignPoint("oat", point_label(point), point))
    return out


def _points_from_unit(stage, names, x) -> list[DesignPoint]:
    base = primary_point()
    by_name = {p.name: p for p in parameters()}
    out = []
    for row in np.asarray(x, dtype=float):
        point = _with(base, {n: by_name[n].from_unit(u) for n, u in zip(names, row,
                                                                         strict=True)})
        out.append(DesignPoint(stage, point_label(point), point, tuple(float(u) for u in row)))
    return out


def morris_points(trajectories: int, seed: int, num_levels: int = 4) -> list[DesignPoint]:
    """Morris elementary-effect design over every parameter (SALib), ``trajectories`` paths."""
    from SALib.sample import morris

    check_greater("trajectories", trajectories, 1)
    prob = problem()
    x = morris.sample(prob, int(trajectories), num_levels=num_levels, seed=int(seed))
    return _points_from_unit("morris", prob["names"], x)


def factorial_points(names) -> list[DesignPoint]:
    """Every combination of the readings of ``names`` (a range: its two ends), others primary."""
    by_name = {p.name: p for p in parameters()}
    base = primary_point()
    levels = []
    for n in names:
        p = by_name[n]
        levels.append([p.low, p.high] if p.kind == "range" else list(p.readings))
    out = []
    for combo in itertools.product(*levels):
        point = _with(base, dict(zip(names, combo, strict=True)))
        out.append(DesignPoint("factorial", point_label(point), point))
    return out


def two_level_signs(k: int) -> np.ndarray:
    """The +/-1 design matrix of ``k`` two-level factors: full factorial for k <= 6, the
    fractional factorials of :data:`GENERATORS` for 7 and 8 (64 runs each)."""
    k = int(k)
    if not 1 <= k <= max(GENERATORS):
        raise ValueError(f"two-level design: k must be in [1, {max(GENERATORS)}], got {k}")
    generators = GENERATORS.get(k, ())
    base = k - len(generators)
    full = np.array(list(itertools.product((-1, 1), repeat=base)), dtype=int)
    columns = [full[:, i] for i in range(base)]
    columns += [np.prod(full[:, list(g)], axis=1) for g in generators]
    return np.column_stack(columns)


def two_level_points(levels: dict) -> list[DesignPoint]:
    """A two-level design over ``levels = {name: (low reading, high reading)}``, others
    primary (:func:`two_level_signs`; stage ``factorial``, duplicates removed)."""
    names = list(levels)
    base = primary_point()
    out, seen = [], set()
    for row in two_level_signs(len(names)):
        changes = {n: levels[n][0 if sign < 0 else 1] for n, sign in zip(names, row,
                                                                        strict=True)}
        point = _with(base, changes)
        label = point_label(point)
        if label not in seen:
            seen.add(label)
            out.append(DesignPoint("factorial", label, point))
    return out


def sobol_points(names, n_base: int, seed: int) -> list[DesignPoint]:
    """Saltelli sample (SALib, first and total order) over ``names``; others primary.

    ``n_base`` is rounded down to a power of two; the design has ``n_base (k + 2)`` points.
    """
    from SALib.sample import sobol

    n = 2 ** int(math.floor(math.log2(max(2, int(n_base)))))
    prob = problem(names)
    x = sobol.sample(prob, n, calc_second_order=False, scramble=True, seed=int(seed))
    return _points_from_unit("sobol", prob["names"], x)


def allocate(n_runs: int, runs_per_point: int, n_oat: int, n_parameters: int,
             n_factorial: int, n_sobol_parameters: int) -> dict:
    """Split a budget of motion runs between the stages.

    One-at-a-time and the factorial designs are always run; Morris gets about 60 % of the
    budget (at least 2 trajectories; its points are nearly all distinct runs); ``sobol_base``
    is what is left in requested runs (the study then takes the largest base sample whose
    *new* points fit, since over two-reading parameters most Sobol points repeat).

    Returns
    -------
    dict
        ``morris_trajectories`` and ``sobol_base``.
    """
    n_runs = int(check_greater("n_runs", n_runs, 0))
    per_trajectory = runs_per_point * (n_parameters + 1)
    morris = max(2, int(0.6 * n_runs // per_trajectory))
    used = runs_per_point * (n_oat + n_factorial) + morris * per_trajectory
    left = (n_runs - used) // (runs_per_point * (n_sobol_parameters + 2))
    sobol = 2 ** int(math.floor(math.log2(left))) if left >= 2 else 0
    return {"morris_trajectories": morris, "sobol_base": sobol}
