"""Differences between two builds: every number beyond a tolerance, every changed verdict.

A build keeps its key numbers in ``<build>/results/*.json`` (:func:`~trailblazer.publish.
export.save_results`), the data behind its figures in ``<build>/figures/*.csv`` and the
claims' verdicts in ``<build>/results/scorecard.json``. :func:`compare_builds` reads the
same files of two builds and lists

- every number whose two values differ by more than ``rtol`` times the larger magnitude
  (plus ``atol``), with both values and the relative difference;
- every text, shape or missing-file difference;
- every claim whose verdict changed.

It is how a refactor proves itself (``python -m trailblazer compare before/ after/
--rtol 1e-9``) and how a user sees what a changed parameter did.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from trailblazer.validate import check_range

__all__ = ["Difference", "Comparison", "compare_builds", "compare_values"]

#: The scorecard file: its verdicts are compared claim by claim, not its numbers.
SCORECARD = "scorecard.json"


@dataclass(frozen=True)
class Difference:
    """One difference between the builds.

    Attributes
    ----------
    where : str
        File (relative to the build) and location in it (JSON key path or CSV row/column).
    before, after : object
        The two values (None where one side lacks it).
    relative : float or None
        |after - before| / max(|before|, |after|) for two numbers, else None.
    """

    where: str
    before: object
    after: object
    relative: float | None = None

    def describe(self) -> str:
        """One line: location, both values and the relative difference."""
        rel = "" if self.relative is None else f"  (relative {self.relative:.3g})"
        return f"{self.where}: {self.before!r} -> {self.after!r}{rel}"


@dataclass
class Comparison:
    """The result of :func:`compare_builds`.

    Attributes
    ----------
    numbers : list of Difference
        Numbers beyond the tolerance, texts, shapes and missing files.
    verdicts : list of Difference
        Claims whose verdict changed (``where`` is the claim id).
    compared : int
        How many numbers were compared.
    files : int
        How many files were compared.
    """

    numbers: list = field(default_factory=list)
    verdicts: list = field(default_factory=list)
    compared: int = 0
    files: int = 0

    @property
    def same(self) -> bool:
        """True when nothing differs beyond the tolerance and no verdict changed."""
        return not self.numbers and not self.verdicts


def _number(value):
    """``value`` as a float when it is a JSON number or a numeric CSV cell, else None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return None
    return None


def _relative(a: float, b: float) -> float:
    """|a - b| / max(|a|, |b|); 0 for equal values (also two equal infinities or NaNs)."""
    if a == b or (math.isnan(a) and math.isnan(b)):
        return 0.0
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.inf
    return abs(a - b) / max(abs(a), abs(b))


def compare_values(where, before, after, rtol, atol, out: Comparison) -> None:
    """Compare two JSON values (nested dicts and lists) and add the differences to ``out``."""
    if isinstance(before, dict) and isinstance(after, dict):
        for key in sorted(set(before) | set(after)):
            if key not in before or key not in after:
                out.numbers.append(Difference(f"{where}.{key}", before.get(key),
                                              after.get(key)))
            else:
                compare_values(f"{where}.{key}", before[key], after[key], rtol, atol, out)
        return
    if isinstance(before, list) and isinstance(after, list):
        if len(before) != len(after):
            out.numbers.append(Difference(f"{where} (length)", len(before), len(after)))
            return
        for i, (a, b) in enumerate(zip(before, after, strict=True)):
            compare_values(f"{where}[{i}]", a, b, rtol, atol, out)
        return
    a, b = _number(before), _number(after)
    if a is not None and b is not None:
        out.compared += 1
        if a == b or (math.isnan(a) and math.isnan(b)):
            return
        if abs(a - b) > atol + rtol * max(abs(a), abs(b)) or not math.isfinite(a - b):
            out.numbers.append(Difference(where, before, after, _relative(a, b)))
        return
    if before != after:
        out.numbers.append(Difference(where, before, after))


def _read_csv(path: Path) -> list:
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.reader(handle))


def _compare_csv(name, path_a, path_b, rtol, atol, out) -> None:
    rows_a, rows_b = _read_csv(path_a), _read_csv(path_b)
    header = rows_a[0] if rows_a else []
    if len(rows_a) != len(rows_b):
        out.numbers.append(Difference(f"{name} (rows)", len(rows_a), len(rows_b)))
        return
    for i, (row_a, row_b) in enumerate(zip(rows_a, rows_b, strict=True)):
        if len(row_a) != len(row_b):
            out.numbers.append(Difference(f"{name} row {i} (columns)", len(row_a), len(row_b)))
            continue
        for j, (a, b) in enumerate(zip(row_a, row_b, strict=True)):
            column = header[j] if i > 0 and j < len(header) else str(j)
            compare_values(f"{name} row {i} [{column}]", a, b, rtol, atol, out)


def _verdicts(path: Path) -> dict:
    card = json.loads(path.read_text(encoding="utf-8"))
    return {row["id"]: row.get("verdict") for row in card.get("claims", [])}


def _files(build: Path) -> dict:
    """Relative path -> path of every file :func:`compare_builds` reads in ``build``."""
    found = {}
    for folder, pattern in (("results", "*.json"), ("figures", "*.csv")):
        for path in sorted((build / folder).glob(pattern)):
            found[f"{folder}/{path.name}"] = path
    return found


def compare_builds(build_a, build_b, rtol: float = 1e-9, atol: float = 0.0) -> Comparison:
    """Every difference between two build directories beyond ``rtol`` (and ``atol``).

    Parameters
    ----------
    build_a, build_b : path-like
        Build directories (each with ``results/`` and ``figures/``).
    rtol : float
        Relative tolerance, in [0, 1]: two numbers a, b differ when
        |a - b| > atol + rtol max(|a|, |b|).
    atol : float
        Absolute tolerance, >= 0 (in each number's own unit; default 0).

    Returns
    -------
    Comparison

    Raises
    ------
    ValueError
        For a tolerance out of range, or a build that is not a directory with a
        ``results/`` folder.
    """
    check_range("rtol", rtol, 0.0, 1.0)
    check_range("atol", atol, 0.0, math.inf)
    builds = [Path(build_a), Path(build_b)]
    for build in builds:
        if not (build / "results").is_dir():
            raise ValueError(f"build directory {build} has no results/ folder (is it a build?)")
    files_a, files_b = _files(builds[0]), _files(builds[1])
    out = Comparison()
    for name in sorted(set(files_a) | set(files_b)):
        if name not in files_a or name not in files_b:
            out.numbers.append(Difference(f"{name} (file)", "present" if name in files_a
                                          else "missing", "present" if name in files_b
                                          else "missing"))
            continue
        out.files += 1
        if name == f"results/{SCORECARD}":
            verdicts_a, verdicts_b = _verdicts(files_a[name]), _verdicts(files_b[name])
            for claim in sorted(set(verdicts_a) | set(verdicts_b)):
                if verdicts_a.get(claim) != verdicts_b.get(claim):
                    out.verdicts.append(Difference(claim, verdicts_a.get(claim),
                                                   verdicts_b.get(claim)))
        elif name.endswith(".json"):
            compare_values(name, json.loads(files_a[name].read_text(encoding="utf-8")),
                           json.loads(files_b[name].read_text(encoding="utf-8")),
                           rtol, atol, out)
        else:
            _compare_csv(name, files_a[name], files_b[name], rtol, atol, out)
    return out


def compare_command(build_a, build_b, rtol: float = 1e-9, atol: float = 0.0,
                    limit: int = 200) -> int:
    """``python -m trailblazer compare``: print the differences; 0 when there are none.

    Returns 1 when a number differs beyond the tolerance or a verdict changed, 2 for bad
    input (a tolerance out of range, a directory that is not a build, an unreadable file).
    At most ``limit`` number differences are printed one by one (all are counted).
    """
    try:
        result = compare_builds(build_a, build_b, rtol=rtol, atol=atol)
    except (ValueError, OSError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        print(f"compare: {exc}")
        return 2
    for item in result.numbers[:limit]:
        print(item.describe())
    if len(result.numbers) > limit:
        print(f"... and {len(result.numbers) - limit} more differences")
    for item in result.verdicts:
        print(f"verdict {item.where}: {item.before} -> {item.after}")
    largest = max((d.relative for d in result.numbers if d.relative is not None), default=0.0)
    print(f"compare: {result.files} files, {result.compared} numbers; "
          f"{len(result.numbers)} beyond rtol {rtol:g} (largest relative {largest:.3g}), "
          f"{len(result.verdicts)} verdicts changed")
    return 0 if result.same else 1
