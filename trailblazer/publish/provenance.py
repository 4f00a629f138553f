"""What a computation depends on: package modules it imports, data files it reads.

Content-addressed caches (the reconstruction study's runs and afterbody tasks) and the
notebook-grain incremental build key their results by the hash of exactly the sources and
data a result came from, so that a change to any of them recomputes what depends on it and
nothing else. Two ways to find those, used together:

- **Static**: :func:`module_closure` follows the ``import`` statements of a module of the
  ``trailblazer`` package through the sources (``ast``, every import anywhere in a module,
  function-level ones included, plus dotted ``"trailblazer.x"`` strings, which lazy imports
  use), and :func:`data_references` finds the data files those modules name by a string
  literal other than a dictionary key: a file's stem (``load_values("afterbodies")``), its
  name (``"claims.csv"``) or a folder of ``data/`` (``"digitised"``, meaning every file under
  it). No module is imported.
- **Recorded**: :class:`FileRecorder` notes, through a Python audit hook (PEP 578), every
  file opened for reading under given folders while it is active, however it was opened
  (``open``, ``Path.read_bytes``, pandas, NumPy).

Hashes are SHA-256 of the bytes, hex.
"""

from __future__ import annotations

import ast
import hashlib
import sys
import threading
from pathlib import Path

__all__ = ["PACKAGE", "PACKAGE_DIR", "file_digest", "module_file", "imported_modules",
           "module_closure", "data_references", "digest_manifest", "manifest_digest",
           "changed_entries", "FileRecorder"]

PACKAGE = "trailblazer"
PACKAGE_DIR = Path(__file__).resolve().parents[1]


def file_digest(path: Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def module_file(name: str, package_dir: Path = PACKAGE_DIR) -> Path | None:
    """Source file of module ``name`` of the package (``trailblazer.x.y``), or None."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = Path(package_dir).joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _parents(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


_PARSED: dict[tuple, frozenset] = {}


def imported_modules(name: str, package_dir: Path = PACKAGE_DIR) -> frozenset:
    """Package modules that module ``name`` imports anywhere in its source (not recursive)."""
    path = module_file(name, package_dir)
    if path is None:
        return frozenset()
    stat = path.stat()
    memo = (str(path), stat.st_mtime_ns, stat.st_size)
    if memo in _PARSED:
        return _PARSED[memo]
    is_package = path.name == "__init__.py"
    tree = ast.parse(path.read_bytes(), filename=str(path))
    found: set[str] = set()

    def add(target: str) -> None:
        if target.split(".")[0] != PACKAGE:
            return
        # the longest prefix that is a module ("from a.b import c": c may be a name)
        parts = target.split(".")
        for i in range(len(parts), 0, -1):
            candidate = ".".join(parts[:i])
            if module_file(candidate, package_dir) is not None:
                found.add(candidate)
                break

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = name.split(".") if is_package else name.split(".")[:-1]
                anchor = anchor[:len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            add(base)
            for alias in node.names:
                add(f"{base}.{alias.name}")
        elif (isinstance(node, ast.Constant) and isinstance(node.value, str)
              and node.value.startswith(PACKAGE + ".") and " " not in node.value):
            add(node.value)
    result = frozenset(found - {name})
    _PARSED[memo] = result
    return result


def module_closure(names, package_dir: Path = PACKAGE_DIR) -> list[str]:
    """Every package module that importing ``names`` runs (their imports, recursively, and
    the packages that contain them), sorted."""
    todo = [n for n in names if module_file(n, package_dir) is not None]
    seen: set[str] = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo += [m for m in imported_modules(name, package_dir) if m not in seen]
        todo += [p for p in _parents(name) if p not in seen]
    return sorted(seen)


_LITERALS: dict[tuple, frozenset] = {}


def _string_literals(path: Path) -> frozenset:
    """String constants of a source, except dictionary keys (``note/schema.py`` keys its
    rules by file stem without reading the files)."""
    stat = path.stat()
    memo = (str(path), stat.st_mtime_ns, stat.st_size)
    if memo not in _LITERALS:
        tree = ast.parse(path.read_bytes(), filename=str(path))
        keys = {id(k) for node in ast.walk(tree) if isinstance(node, ast.Dict)
                for k in node.keys}
        _LITERALS[memo] = frozenset(
            node.value for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str)
            and id(node) not in keys)
    return _LITERALS[memo]


def data_references(modules, data_dir: Path, package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """Files under ``data_dir`` that the sources of ``modules`` name by a string literal.

    A literal names a file when it equals the file's stem, its name, or its path relative
    to ``data_dir`` (with or without a leading ``data/``); it names every file of a folder
    of ``data_dir`` when it equals the folder's name or relative path. Sorted.
    """
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        return []
    literals: set[str] = set()
    for name in modules:
        path = module_file(name, package_dir)
        if path is not None:
            literals |= _string_literals(path)
    literals |= {lit.removeprefix("data/") for lit in literals}
    out = []
    for path in sorted(p for p in data_dir.rglob("*") if p.is_file()):
        rel = path.relative_to(data_dir)
        names = {path.stem, path.name, rel.as_posix(), rel.with_suffix("").as_posix()}
        folders = {parent.as_posix() for parent in rel.parents if parent != Path(".")}
        if literals & names or literals & folders:
            out.append(path)
    return out


def digest_manifest(paths, root: Path) -> dict[str, str]:
    """``{path relative to root: SHA-256}`` of the files ``paths`` (missing: ``"missing"``)."""
    root = Path(root)
    out = {}
    for path in paths:
        path = Path(path)
        rel = path.relative_to(root).as_posix() if path.is_relative_to(root) else str(path)
        out[rel] = file_digest(path) if path.is_file() else "missing"
    return dict(sorted(out.items()))


def manifest_digest(*parts) -> str:
    """One SHA-256 of JSON-able parts (manifests, keys, settings)."""
    import json

    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()


def changed_entries(manifest: dict, root: Path) -> list[str]:
    """Entries of a recorded ``manifest`` whose file now differs, is gone, or appeared."""
    current = digest_manifest([Path(root) / rel for rel in manifest], root)
    return [rel for rel, digest in manifest.items() if current.get(rel) != digest]


class FileRecorder:
    """Records the files opened for reading under ``roots`` while active (audit hook).

    Use as a context manager; ``files`` holds the resolved paths, ``folders`` the
    folders listed (``os.scandir``/``os.listdir``). Audit hooks cannot be removed: one hook
    per process forwards events to the recorders active at the time, and costs a list
    check when none is.
    """

    _active: list = []
    _installed = False
    _lock = threading.Lock()

    def __init__(self, roots):
        self.roots = [Path(r).resolve() for r in roots]
        self.files: set[Path] = set()
        self.folders: set[Path] = set()

    @classmethod
    def _hook(cls, event, args):
        if not cls._active or event not in ("open", "os.scandir", "os.listdir"):
            return
        if event == "open":
            path, mode = args[0], args[1]
            if not isinstance(path, (str, Path)) or (isinstance(mode, str) and any(
                    c in mode for c in "wax+")):
                return
            if mode is None and len(args) > 2 and isinstance(args[2], int) and args[2] & 3:
                return               # os.open for writing
        else:
            path = args[0] if args else None
            if not isinstance(path, (str, Path)):
                return
        try:
            resolved = Path(path).resolve()
        except (OSError, ValueError):
            return
        for recorder in list(cls._active):
            if any(resolved.is_relative_to(root) for root in recorder.roots):
                (recorder.files if event == "open" else recorder.folders).add(resolved)

    def __enter__(self) -> FileRecorder:
        with self._lock:
            if not FileRecorder._installed:
                sys.addaudithook(FileRecorder._hook)
                FileRecorder._installed = True
            FileRecorder._active.append(self)
        return self

    def __exit__(self, *exc) -> None:
        with self._lock:
            FileRecorder._active.remove(self)
