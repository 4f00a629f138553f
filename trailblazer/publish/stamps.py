"""Incremental builds at notebook grain: what a notebook's run depended on, what it wrote.

A notebook is re-executed only when something it depends on changed. Two parts:

- the **input key**, known before the run: the notebook file, the parameters it runs
  with, the pinned requirements and installed versions (and the Python), and for a notebook
  of a later stage (the scorecard) the outputs of the earlier stages;
- the **recorded dependencies**, known after the run: the worker
  (:mod:`trailblazer.publish.worker`) records in the kernel which ``trailblazer`` modules
  were imported (``sys.modules`` at the end of the run), which files under ``data/`` and
  the build directory were opened for reading, and which folders of ``data/`` were listed.
  Their SHA-256 hashes are stored.

Both go to ``<build>/notebooks/<name>.inputs.json`` beside the executed notebook, with the
hash of the executed notebook and of every file the run wrote (the outputs
:mod:`trailblazer.publish.export` records). A notebook is fresh when the key matches, every
recorded module and file still has its recorded hash, every listed folder still shows the
same entries (those with the suffixes the run opened there, or all of them when it opened
none), and every recorded output is unchanged; a missing or unreadable record means a
rerun. So a comment in ``trailblazer/motion/wind.py`` reruns only the notebooks that
imported it, and a new file in ``data/`` that no notebook lists or opens reruns none. The
caption's commit is not an input: a notebook whose inputs did not change keeps the commit
of the run that made it.

jupyter-cache is not used: it keys on the notebook's code cells only, so a change in the
package or in ``data/`` would not re-execute anything.
"""

from __future__ import annotations

import hashlib
import json
import re
import sys
from importlib import metadata
from pathlib import Path

__all__ = ["input_key", "stamp_path", "write_stamp", "read_stamp", "is_fresh",
           "stale_reasons", "recorded_outputs", "hash_file", "dependencies", "InputHasher"]

_STAMP_VERSION = 2


def hash_file(path: Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _environment(root: Path) -> str:
    """Python version and the installed versions of the pinned requirements."""
    parts = [sys.version]
    requirements = root / "requirements.txt"
    if requirements.is_file():
        for line in requirements.read_text().splitlines():
            match = re.match(r"\s*([A-Za-z0-9_.\-]+)\s*==", line)
            if match:
                try:
                    parts.append(f"{match[1]}=={metadata.version(match[1])}")
                except metadata.PackageNotFoundError:
                    parts.append(f"{match[1]} missing")
    return "\n".join(parts)


class InputHasher:
    """Hashes the inputs shared by every notebook once per build: the requirements files
    and the installed versions. The package and ``data/`` are recorded per notebook
    (:func:`dependencies`)."""

    def __init__(self, root: Path):
        digest = hashlib.sha256()
        for name in ("requirements.txt", "pyproject.toml"):
            if (root / name).is_file():
                digest.update(f"{name}\0{hash_file(root / name)}\0".encode())
        digest.update(_environment(root).encode())
        self.shared = digest.hexdigest()

    def key(self, notebook: Path, parameters: dict, upstream: dict[str, str]) -> str:
        """The input key of ``notebook`` run with ``parameters`` after ``upstream`` outputs."""
        digest = hashlib.sha256()
        digest.update(f"v{_STAMP_VERSION}\0{self.shared}\0{hash_file(notebook)}\0".encode())
        digest.update(json.dumps(parameters, sort_keys=True).encode())
        digest.update(json.dumps(upstream, sort_keys=True).encode())
        return digest.hexdigest()


def input_key(hasher: InputHasher, notebook: Path, parameters: dict,
              upstream: dict[str, str] | None = None) -> str:
    """See :meth:`InputHasher.key`."""
    return hasher.key(notebook, parameters, upstream or {})


def stamp_path(executed: Path) -> Path:
    """``<build>/notebooks/NN_name.inputs.json`` beside the executed ``NN_name.ipynb``."""
    return executed.with_suffix(".inputs.json")


def _listing(folder: Path, suffixes) -> list[str]:
    if not folder.is_dir():
        return []
    names = sorted(p.name for p in folder.iterdir())
    return [n for n in names if Path(n).suffix in suffixes] if suffixes else names


def dependencies(record: dict | None, root: Path, build_dir: Path,
                 outputs=()) -> dict | None:
    """Hashes of what a run recorded it used (see the module docstring); None without a record.

    Parameters
    ----------
    record : dict or None
        The worker's record: ``modules`` (``{name: file}``), ``opened`` (files opened for
        reading) and ``listed`` (folders listed), absolute paths.
    root, build_dir : pathlib.Path
        The repository (modules and ``data/`` are kept relative to it) and the build
        directory (files read there are kept relative to it).
    outputs : iterable of str
        Files the run wrote (relative to ``build_dir``): not inputs, even when read back.
    """
    if not isinstance(record, dict):
        return None
    root, build_dir = Path(root).resolve(), Path(build_dir).resolve()
    data_dir = root / "data"
    files: dict[str, str] = {}
    built: dict[str, str] = {}
    skip = {build_dir / rel for rel in outputs} | {build_dir / "work"}
    for file in (record.get("modules") or {}).values():
        path = Path(file).resolve() if file else None
        if path is not None and path.is_relative_to(root) and path.suffix == ".py":
            files[path.relative_to(root).as_posix()] = hash_file(path) if path.is_file() \
                else "missing"
    opened = [Path(p).resolve() for p in record.get("opened") or []]
    for path in opened:
        if not path.is_file():
            continue
        if path.is_relative_to(data_dir):
            files[path.relative_to(root).as_posix()] = hash_file(path)
        elif path.is_relative_to(build_dir) and path not in skip and \
                not any(path.is_relative_to(s) for s in skip if s.is_dir()):
            built[path.relative_to(build_dir).as_posix()] = hash_file(path)
    listings = {}
    for folder in (Path(p).resolve() for p in record.get("listed") or []):
        if folder.is_relative_to(data_dir) and folder.is_dir():
            suffixes = sorted({p.suffix for p in opened if p.parent == folder})
            listings[folder.relative_to(root).as_posix()] = {
                "suffixes": suffixes, "names": _listing(folder, suffixes)}
    return {"files": dict(sorted(files.items())), "build_files": dict(sorted(built.items())),
            "listings": dict(sorted(listings.items()))}


def write_stamp(executed: Path, key: str, parameters: dict, build_dir: Path,
                outputs: list[str], depends: dict | None = None) -> None:
    """Record the input key, the parameters, the recorded dependencies (:func:`dependencies`;
    None: unknown, so the notebook is stale next time) and the hashes of what it wrote."""
    record = {
        "version": _STAMP_VERSION,
        "inputs": key,
        "parameters": parameters,
        "depends": depends,
        "executed": hash_file(executed),
        "outputs": {rel: hash_file(build_dir / rel) for rel in sorted(set(outputs))
                    if (build_dir / rel).is_file()},
    }
    tmp = stamp_path(executed).with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")
    tmp.replace(stamp_path(executed))


def read_stamp(executed: Path) -> dict | None:
    """The stamp beside ``executed``, or None if missing or unreadable."""
    try:
        record = json.loads(stamp_path(executed).read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and record.get("version") == _STAMP_VERSION \
        else None


def recorded_outputs(executed: Path) -> dict[str, str]:
    """``{relative path: hash}`` of the outputs recorded for ``executed`` (empty if none)."""
    record = read_stamp(executed)
    outputs = record.get("outputs") if record else None
    return outputs if isinstance(outputs, dict) else {}


def stale_reasons(executed: Path, key: str, build_dir: Path, root: Path) -> list[str]:
    """Why ``executed`` is not fresh (empty when it is): what changed since its run.

    Parameters
    ----------
    executed : pathlib.Path
        The executed notebook in ``<build>/notebooks``.
    key : str
        Its input key now (:func:`input_key`).
    build_dir, root : pathlib.Path
        The build directory and the repository the recorded paths are relative to.
    """
    record = read_stamp(executed)
    if record is None or not executed.is_file():
        return ["never run (no executed copy or inputs record)"]
    if record.get("inputs") != key:
        return ["the notebook, its parameters, the requirements or earlier results changed"]
    if hash_file(executed) != record.get("executed"):
        return ["the executed copy was changed"]
    reasons = []
    for rel, digest in recorded_outputs(executed).items():
        path = build_dir / rel
        if not path.is_file() or hash_file(path) != digest:
            reasons.append(f"output {rel} changed or is gone")
    depends = record.get("depends")
    if not isinstance(depends, dict):
        return reasons + ["no record of what it imported and read"]
    root = Path(root)
    for base, group in ((root, "files"), (Path(build_dir), "build_files")):
        for rel, digest in (depends.get(group) or {}).items():
            path = base / rel
            if not path.is_file() or hash_file(path) != digest:
                reasons.append(f"{rel} changed")
    for rel, listing in (depends.get("listings") or {}).items():
        if _listing(root / rel, listing.get("suffixes") or []) != listing.get("names"):
            reasons.append(f"the files in {rel}/ changed")
    return reasons


def is_fresh(executed: Path, key: str, build_dir: Path, root: Path | None = None) -> bool:
    """True when ``executed`` was made from inputs ``key``, nothing it recorded using has
    changed and nothing it wrote has changed (:func:`stale_reasons` is empty)."""
    if root is None:
        root = Path(__file__).resolve().parents[2]
    return not stale_reasons(executed, key, build_dir, root)
