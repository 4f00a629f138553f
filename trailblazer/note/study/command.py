"""``python -m trailblazer study``: run the reconstruction study and write its results.

Writes ``<build>/study/study.json`` (everything :func:`.execute.run_study` returns; the
notebook ``11_reconstruction`` reads it when present) and keeps finished batches in
``<build>/study/cache`` so that an interrupted study resumes. Prints the counts, the time,
the throughput and the closing summary: which readings reproduce which statements, and which
statements no admissible reading reproduces.
"""

from __future__ import annotations

import errno
import json
import os
import sys
from pathlib import Path

from trailblazer.note.study.execute import run_study
from trailblazer.note.study.runner import SCHEDULER_ENV, StudySettings
from trailblazer.note.study.scheduler import SchedulerError, connect

__all__ = ["study_dir", "study_command", "closing_lines", "minimum_runs"]


def study_dir(build_dir: Path | None = None) -> Path:
    """``<build>/study`` (created): the study's results and cache."""
    from trailblazer.publish.export import build_dir as default_build_dir

    path = Path(build_dir) if build_dir is not None else default_build_dir()
    path = path / "study"
    path.mkdir(parents=True, exist_ok=True)
    return path


def closing_lines(result: dict) -> list[str]:
    """The closing summary of a study as text lines."""
    lines = []
    for group in ("motion", "all"):
        f = result["feasible"][group]
        lines.append(f"[{group}] {len(f['statements'])} statements; best points reproduce "
                     f"{f['best_count']}: {'; '.join(f['best'][:5])}")
        lines.append(f"[{group}] one point reproduces all: "
                     f"{'; '.join(f['all_reproduced_by'][:5]) or 'none'}")
        lines.append(f"[{group}] reproduced by no admissible reading: "
                     f"{', '.join(f['never_reproduced']) or 'none'}")
    for key, s in result["summary"].items():
        lo, hi = s["min"], s["max"]
        span = "no value" if lo is None else f"{lo:.4g} .. {hi:.4g}"
        lines.append(f"  {key} ({s['claim_id'] or 'p. 9'}): ours {span}, accepted "
                     f"{s['accepted_interval']}, note inside: {s['note_inside']}, "
                     f"reproduced at primary: {s['reproduced_at_primary']}")
    return lines


def minimum_runs() -> int:
    """Motion runs of the design's fixed part: one-at-a-time, both factorials, two Morris
    trajectories (:func:`.execute.run_study` always runs them, whatever the budget; runs
    shared by several points are integrated once, so fewer are computed)."""
    from trailblazer.note.study import design
    from trailblazer.note.study.execute import GEOMETRY, MAX_FACTORIAL_POINTS
    from trailblazer.note.study.register import parameters
    from trailblazer.note.study.trajectories import RUNS

    n_geometry = len(design.factorial_points(list(GEOMETRY)))
    points = len(design.oat_points()) + MAX_FACTORIAL_POINTS + n_geometry
    return len(RUNS) * (points + 2 * (len(parameters()) + 1))


def _argument_problems(runs, workers, seed) -> list[str]:
    problems = []
    for name, value, lower in (("--runs", runs, 1), ("--workers", workers, 1),
                               ("--seed", seed, 0)):
        if isinstance(value, bool) or not isinstance(value, int) or value < lower:
            problems.append(f"{name} must be an integer >= {lower}, got {value!r}")
    if isinstance(seed, int) and seed >= 2**32:
        problems.append(f"--seed must be below 2**32 = {2**32} (NumPy's seed range), "
                        f"got {seed}")
    return problems


def study_command(runs: int = 1000, workers: int = 2, scheduler: str | None = None,
                  seed: int = 13, build_dir: Path | None = None, progress: bool = True) -> int:
    """Run the study; return 0 (results written), 1 (it failed: one line on stderr naming
    why) or 130 (interrupted, Ctrl-C; finished batches stay in the cache)."""
    problems = _argument_problems(runs, workers, seed)
    if problems:
        for problem in problems:
            print(f"study failed: {problem}", file=sys.stderr)
        return 1
    try:
        return _study(runs, workers, scheduler, seed, build_dir, progress)
    except KeyboardInterrupt:
        print("study interrupted: finished batches are kept in the cache; the same command "
              "resumes", file=sys.stderr)
        return 130
    except SchedulerError as exc:
        print(f"study failed: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
        name = errno.errorcode.get(exc.errno, "") if exc.errno else ""
        print(f"study failed: {name + ' ' if name else ''}{exc.strerror or exc}{where}",
              file=sys.stderr)
        return 1
    except (ValueError, RuntimeError) as exc:
        print(f"study failed: {_one_line(exc)}", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - a command prints one line, never a traceback
        print(f"study failed: {type(exc).__name__}: {_one_line(exc)}", file=sys.stderr)
        return 1


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return " ".join(text.split("\n")) if text else type(exc).__name__


def _study(runs, workers, scheduler, seed, build_dir, progress) -> int:
    folder = study_dir(build_dir)
    settings = StudySettings(cache_dir=folder / "cache")
    if scheduler is None:
        scheduler = os.environ.get(SCHEDULER_ENV) or None
    if scheduler:
        # fail in seconds, before any work, on an address that is not a usable scheduler
        connect(scheduler).close()
    where = scheduler or f"{workers} local worker(s)"
    print(f"reconstruction study: budget {runs} runs on {where}", file=sys.stderr)
    floor = minimum_runs()
    if runs < floor:
        print(f"note: a budget of {runs} runs is below the design's fixed part, {floor} "
              "runs (one-at-a-time, the factorials and two Morris trajectories always run; "
              "runs shared by several points are integrated once): running that part",
              file=sys.stderr)
    result = run_study(runs, workers=workers, scheduler=scheduler, seed=seed,
                       settings=settings, progress=progress)
    path = folder / "study.json"
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(result, sort_keys=True))
    tmp.replace(path)
    counts, seconds = result["counts"], result["seconds"]
    rate = counts["runs_computed"] / seconds if seconds > 0 else float("nan")
    print(f"{counts['points']} points, {counts['runs_distinct']} distinct runs "
          f"({counts['runs_computed']} computed now) in {seconds:.1f} s "
          f"({rate:.2f} runs/s); results: {path}")
    for line in closing_lines(result):
        print(line)
    return 0
