"""The build-info file: when a build started and ended, how it ended, what it ran.

The build (:func:`trailblazer.publish.pipeline.build`) writes ``<build>/.build-info.json``
when it starts, with ``status: "running"`` and no ``finished`` time, and rewrites it when
it ends, however it ends short of SIGKILL::

    {
      "format": 1,
      "commit": "<git commit of the sources built, or 'unknown'>",
      "started": "2026-12-15T12:00:00Z",    # ISO 8601, UTC
      "finished": "2026-12-15T12:01:30Z",   # null while running
      "status": "ok",                       # running, ok, failed or interrupted
      "success": true,                      # status == "ok"
      "pid": 1234, "command": "python -m trailblazer build --fast",
      "fast": true, "only": null, "book": true,
      "failed": ["03_configurations_fig03.ipynb"],     # the notebooks that failed
      "notebooks": {"01_cpmax.ipynb": "<input key of its executed copy>", ...}
    }

A build killed outright leaves ``status: "running"``. ``python -m trailblazer claims``
(:mod:`trailblazer.note.claims.freshness`) and ``python3 tasks.py pdf`` (through
``python -m trailblazer.publish.buildinfo BUILD_DIR``) refuse a build that did not finish
(:func:`unfinished`), naming why. Only the standard library is used, so that the check
runs anywhere.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

__all__ = ["BUILD_INFO", "BUILD_INFO_FORMAT", "write_start", "write_end", "read_info",
           "unfinished", "main"]

BUILD_INFO = ".build-info.json"
BUILD_INFO_FORMAT = 1


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def _write(build_dir: Path, info: dict) -> None:
    path = Path(build_dir) / BUILD_INFO
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(info, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def write_start(build_dir: Path, *, commit: str, command: str, fast: bool, only, book: bool
                ) -> dict:
    """Write the build-info of a build that starts now; return it (for :func:`write_end`)."""
    info = {"format": BUILD_INFO_FORMAT, "commit": commit, "started": _now(),
            "finished": None, "status": "running", "success": False, "pid": os.getpid(),
            "command": command, "fast": bool(fast), "only": list(only) if only else None,
            "book": bool(book), "failed": [], "notebooks": {}}
    _write(build_dir, info)
    return info


def write_end(build_dir: Path, info: dict, status: str, *, failed=(), notebooks=None) -> dict:
    """Rewrite the build-info at the end: ``status`` ok, failed or interrupted."""
    if status not in ("ok", "failed", "interrupted"):
        raise ValueError(f"status must be one of ok, failed, interrupted, got {status!r}")
    info = dict(info, finished=_now(), status=status, success=status == "ok",
                failed=sorted(set(failed)), notebooks=dict(sorted((notebooks or {}).items())))
    _write(build_dir, info)
    return info


def read_info(build_dir: Path) -> dict | None:
    """The build-info of ``build_dir``; None when there is none. Raises ValueError naming the
    file when it is unreadable or not a JSON object."""
    path = Path(build_dir) / BUILD_INFO
    if not path.is_file():
        return None
    try:
        info = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"build info {path} is unreadable ({exc})") from None
    if not isinstance(info, dict):
        raise ValueError(f"build info {path} is not a JSON object")
    return info


def unfinished(build_dir: Path, *, missing_ok: bool = False) -> list[str]:
    """Why the build in ``build_dir`` cannot be used as finished; empty when it can.

    Parameters
    ----------
    build_dir : path
        The build directory.
    missing_ok : bool
        Accept a build directory without a build-info file (``claims`` then falls back to
        the results' modification times); ``tasks.py pdf`` does not.
    """
    path = Path(build_dir) / BUILD_INFO
    try:
        info = read_info(build_dir)
    except ValueError as exc:
        return [str(exc)]
    if info is None:
        return [] if missing_ok else [
            f"no build info {path}: the build that made {build_dir} did not record how it "
            f"ended; run `python -m trailblazer build` first"]
    status = info.get("status", "ok" if info.get("success") is True else None)
    who = f"PID {info.get('pid', 'unknown')}, {info.get('command') or 'unknown command'}"
    since = info.get("started") or "an unknown time"
    commit = info.get("commit", "unknown")
    if status == "running":
        return [f"the build did not finish: it started at {since} ({who}) and {path.name} "
                f"still says status 'running' (still running, or killed); rebuild first"]
    failed = info.get("failed")
    what = f" ({', '.join(map(str, failed))} failed)" if isinstance(failed, list) and \
        failed else ""
    if status in ("failed", "interrupted"):
        return [f"the build did not succeed{what}: {path.name} says status {status!r} "
                f"(started {since}, commit {commit}); rebuild first"]
    if status != "ok" or info.get("success") is not True:
        return [f"the build did not succeed{what}: {path.name} says success = "
                f"{info.get('success')!r} (commit {commit}); rebuild first"]
    if not isinstance(info.get("finished"), str) or not info["finished"]:
        return [f"{path.name} gives no end time ('finished' = {info.get('finished')!r}): the "
                f"build did not finish; rebuild first"]
    return []


def main(argv: list[str] | None = None) -> int:
    """``python -m trailblazer.publish.buildinfo BUILD_DIR``: 0 finished, 1 not (says why)."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m trailblazer.publish.buildinfo BUILD_DIR", file=sys.stderr)
        return 2
    problems = unfinished(Path(argv[0]))
    for problem in problems:
        print(f"not usable: {problem}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
