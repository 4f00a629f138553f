"""Notebook parameters for the build: ``-p NAME VALUE`` typed by the notebook's parameters cell.

Papermill passes ``-p fast no`` on as the string ``"no"``, which is truthy, so a notebook
would run in fast mode when asked not to. The build instead types every value by the
notebook's ``parameters`` cell: by the annotation (``fast: bool = False``) when there is
one, else by the literal default (``fast = False`` is a bool, ``mach = 6.8`` a float). A
value that does not parse as that type is refused, naming the parameter, the notebook, the
type and the value.

A notebook run by plain papermill, outside the build, gets the text instead; each notebook
therefore passes its parameters through :func:`typed` first, which parses text by the same
rules and refuses any other type.

After execution, :func:`show_effective_parameters` writes the values the notebook ran with
into its visible parameters cell, so a fast book does not read ``fast = False``.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

__all__ = ["ParameterError", "declared_parameters", "parse_value", "resolve_parameters",
           "show_effective_parameters", "typed", "BUILD_SET", "AT_LEAST_ONE"]

#: Parameters the build sets itself: name -> why a user cannot set them with ``-p``.
BUILD_SET = {"interactive": "the build runs notebooks headless (interactive = False)"}

#: Integer parameters that count something and must be at least 1 (a process count of 0
#: would be accepted by the type and fail only inside the notebook).
AT_LEAST_ONE = ("workers", "jobs")

_TRUE = ("true", "yes", "on", "1")
_FALSE = ("false", "no", "off", "0")


class ParameterError(ValueError):
    """A ``-p`` parameter is unknown, set twice, or its value is not of the declared type."""


def _parameters_cell(nb):
    cells = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    return cells[0] if cells else None


def declared_parameters(notebook: Path) -> dict[str, type | None]:
    """``{name: type}`` of the assignments in the notebook's ``parameters`` cell.

    The type is the annotation's (``bool``, ``int``, ``float``, ``str``) or the literal
    default's; ``None`` when neither tells it (a default that is an expression).
    """
    import nbformat

    nb = nbformat.read(notebook, as_version=4)
    cell = _parameters_cell(nb)
    if cell is None:
        return {}
    declared: dict[str, type | None] = {}
    for node in ast.parse(cell.source).body:
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            annotation = ast.unparse(node.annotation)
            declared[node.target.id] = {"bool": bool, "int": int, "float": float,
                                        "str": str}.get(annotation)
        elif isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(
                node.targets[0], ast.Name):
            try:
                default = ast.literal_eval(node.value)
            except ValueError:
                declared[node.targets[0].id] = None
            else:
                declared[node.targets[0].id] = type(default) if isinstance(
                    default, (bool, int, float, str)) else None
    return declared


def parse_value(name: str, text: str, kind: type | None, notebook: str):
    """Parse ``text`` as a value of ``kind`` for parameter ``name`` of ``notebook``.

    Raises
    ------
    ParameterError
        Naming the parameter, the notebook, the declared type and the value.
    """
    where = f"parameter {name!r} of {notebook}"
    if kind is None:
        raise ParameterError(f"{where}: its default is not a literal, so its type is unknown; "
                             f"declare it in the parameters cell as `{name}: float = ...`")
    if kind is bool:
        word = text.strip().lower()
        if word in _TRUE:
            return True
        if word in _FALSE:
            return False
        raise ParameterError(f"{where} is a bool; got {text!r}, expected one of "
                             f"{', '.join(_TRUE + _FALSE)}")
    if kind is int:
        try:
            value = int(text)
        except ValueError:
            raise ParameterError(f"{where} is an int; got {text!r}") from None
        if name in AT_LEAST_ONE and value < 1:
            raise ParameterError(f"{where} counts processes and must be >= 1; got {text!r}")
        return value
    if kind is float:
        try:
            value = float(text)
        except ValueError:
            raise ParameterError(f"{where} is a float; got {text!r}") from None
        if not math.isfinite(value):
            raise ParameterError(f"{where} must be finite; got {text!r}")
        return value
    return text


def typed(name: str, value, kind: type, notebook: str = "this notebook"):
    """Return parameter ``name`` as a ``kind``: text parsed as by ``-p``, anything else checked.

    For a notebook run by plain ``papermill ... -p fast no``, which injects the string
    ``"no"``; the build already passes typed values, which go through unchanged. A bool
    parameter also takes the ints 0 and 1 (papermill parses ``-p fast 0`` as an int).

    Raises
    ------
    ParameterError
        Naming the parameter, the notebook, the declared type and the value.
    """
    if isinstance(value, str) and kind is not str:
        return parse_value(name, value, kind, notebook)
    if kind is bool and not isinstance(value, bool) and value in (0, 1):
        return bool(value)
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise ParameterError(f"parameter {name!r} of {notebook} is a {kind.__name__}; got "
                             f"{value!r} (a {type(value).__name__})")
    if kind is float and not math.isfinite(value):
        raise ParameterError(f"parameter {name!r} of {notebook} must be finite; got {value!r}")
    if kind is int and name in AT_LEAST_ONE and value < 1:
        raise ParameterError(f"parameter {name!r} of {notebook} counts processes and must be "
                             f">= 1; got {value!r}")
    return value


def resolve_parameters(notebooks: list[Path], pairs: list[tuple[str, str]], *,
                       fast: bool) -> dict[str, dict]:
    """The parameters each notebook runs with: ``{notebook name: {name: value}}``.

    ``fast`` goes to every notebook; each ``(name, text)`` of ``pairs`` to the notebooks that
    declare ``name``, parsed by the type each declares. Notebooks that declare
    ``interactive`` get ``False``.

    Raises
    ------
    ParameterError
        A name set twice, declared by none of ``notebooks`` or set by the build, or a value
        not of the declared type.
    """
    names = [name for name, _ in pairs]
    for name in names:
        if names.count(name) > 1:
            raise ParameterError(f"parameter {name!r} given more than once")
        if name in BUILD_SET:
            raise ParameterError(f"parameter {name!r} cannot be set: {BUILD_SET[name]}")
    declared = {nb.name: declared_parameters(nb) for nb in notebooks}
    for name in names:
        if not any(name in params for params in declared.values()):
            known = sorted({p for params in declared.values() for p in params} - set(BUILD_SET))
            raise ParameterError(f"no notebook to run declares parameter {name!r}; the "
                                 f"parameters cells declare: {', '.join(known)}")
    resolved = {}
    for nb in notebooks:
        params = declared[nb.name]
        values: dict = {"fast": fast} if "fast" in params else {}
        if "interactive" in params:
            values["interactive"] = False
        for name, text in pairs:
            if name in params:
                values[name] = parse_value(name, text, params[name], nb.name)
        resolved[nb.name] = values
    return resolved


def show_effective_parameters(path: Path, values: dict) -> None:
    """In the executed notebook at ``path``, show the values it ran with in its parameters cell.

    Each assignment whose value differs from the committed default is rewritten to the
    value used, with the default in a trailing comment; papermill's injected cell is
    tagged ``remove-cell`` so the book shows one parameters cell.
    """
    import nbformat

    nb = nbformat.read(path, as_version=4)
    cell = _parameters_cell(nb)
    if cell is not None:
        cell.source = _rewrite(cell.source, values)
    for other in nb.cells:
        tags = other.metadata.get("tags", [])
        if "injected-parameters" in tags and "remove-cell" not in tags:
            other.metadata["tags"] = [*tags, "remove-cell"]
    nbformat.write(nb, path)


def _rewrite(source: str, values: dict) -> str:
    lines = source.split("\n")
    edits = []
    for node in ast.parse(source).body:
        target = node.target if isinstance(node, ast.AnnAssign) else (
            node.targets[0] if isinstance(node, ast.Assign) and len(node.targets) == 1 else None)
        if not isinstance(target, ast.Name) or target.id not in values or node.value is None:
            continue
        try:
            default = ast.literal_eval(node.value)
        except ValueError:
            default = object()
        value = values[target.id]
        if type(default) is type(value) and default == value:
            continue
        edits.append((node.value, value, ast.get_source_segment(source, node.value)))
    # apply from the end so that earlier positions stay valid
    for expr, value, default_text in sorted(edits, key=lambda e: (e[0].lineno, e[0].col_offset),
                                            reverse=True):
        first, last = expr.lineno - 1, expr.end_lineno - 1
        head = lines[first][: _char(lines[first], expr.col_offset)]
        tail = lines[last][_char(lines[last], expr.end_col_offset):]
        note = f"  # set by the build (notebook default: {default_text})"
        tail = tail.strip()
        if tail.startswith("#"):
            note += "; " + tail.lstrip("#").strip()
            tail = ""
        lines[first:last + 1] = [f"{head}{value!r}{tail}{note}"]
    return "\n".join(lines)


def _char(line: str, byte_offset: int) -> int:
    """Character index of a UTF-8 byte offset (ast offsets count bytes)."""
    return len(line.encode("utf-8")[:byte_offset].decode("utf-8", errors="ignore"))
