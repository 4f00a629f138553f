"""Is a build fit to be scored? Refuse a build that failed or is older than the register.

``python -m trailblazer claims`` scores the results a build wrote. Before it does, it asks
:func:`build_problems` whether those results can be trusted:

1. The build-info file, ``<build>/.build-info.json``, which the pipeline writes when a
   build starts (``status: "running"``, ``finished: null``) and rewrites when it ends
   (format: :mod:`trailblazer.publish.buildinfo`). The build is refused when it did not
   finish (:func:`trailblazer.publish.buildinfo.unfinished`: status running, failed or
   interrupted, ``success`` not ``true``, no ``finished`` time), or when the register was
   modified after ``finished``.
2. Without that file, the modification times: the build is refused when ``results/`` holds
   no results, or when any results file is older than the register (the register was
   re-judged after the build; rebuild, then score).

Only the results files are compared, not the package sources: whether the results are
older than the code that makes them is the pipeline's staleness check, not this one.
"""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path

from trailblazer.note.claims.register import OWN_RESULTS
from trailblazer.publish.buildinfo import BUILD_INFO, BUILD_INFO_FORMAT, unfinished

__all__ = ["BUILD_INFO", "BUILD_INFO_FORMAT", "build_problems"]


def _utc(timestamp: float) -> str:
    return datetime.fromtimestamp(timestamp, tz=UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def _parse_time(text) -> float | None:
    if not isinstance(text, str):
        return None
    try:
        moment = datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        return None
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=UTC)
    return moment.timestamp()


def _info_problems(path: Path, register_mtime: float, register_name: str) -> list[str]:
    problems = unfinished(path.parent)
    if problems:
        return [p.replace("rebuild first", "rebuild before scoring") for p in problems]
    info = json.loads(path.read_text(encoding="utf-8"))
    problems = []
    finished = _parse_time(info.get("finished"))
    if finished is None:
        problems.append(f"{path.name} gives no valid 'finished' time "
                        f"({info.get('finished')!r}); rebuild before scoring")
    elif register_mtime > finished:
        problems.append(f"the build is older than the register: {register_name} was changed "
                        f"at {_utc(register_mtime)}, after the build finished at "
                        f"{_utc(finished)} (commit {info.get('commit', 'unknown')}); rebuild "
                        f"before scoring")
    return problems


def build_problems(build_dir: Path | str, register: Path | str) -> list[str]:
    """Reasons not to score the build in ``build_dir`` against ``register``; empty if none.

    Parameters
    ----------
    build_dir : path
        The build directory (with ``results/`` and possibly ``.build-info.json``).
    register : path
        The claims register the build would be scored against.

    Returns
    -------
    list of str
        One sentence per problem: no build, a failed or unfinished build, a build older than
        the register (see the module docstring for the rules).
    """
    build = Path(build_dir)
    register = Path(register)
    results = build / "results"
    files = [p for p in sorted(results.glob("*.json")) if p.stem not in OWN_RESULTS] \
        if results.is_dir() else []
    if not files:
        return [f"no build to score: {results} holds no results (run `python -m trailblazer "
                f"build` first)"]
    register_mtime = register.stat().st_mtime
    info = build / BUILD_INFO
    if info.is_file():
        return _info_problems(info, register_mtime, register.name)
    oldest = min(files, key=lambda p: p.stat().st_mtime)
    if oldest.stat().st_mtime < register_mtime:
        older = sum(p.stat().st_mtime < register_mtime for p in files)
        return [f"the build is older than the register: {register.name} was changed at "
                f"{_utc(register_mtime)}, after {older} of {len(files)} results files were "
                f"written (oldest: {oldest.name}, {_utc(oldest.stat().st_mtime)}); rebuild "
                f"before scoring"]
    return []
