"""Two rules that keep the code easy to change, each checked together with its checker.

- no notebook code cell is longer than :data:`MAX_CELL_LINES` lines: what a longer cell
  would do (assembling results, drawing a figure twice) belongs in a tested function of the
  package, or in several cells, each saying what it does;
- no module imports another module's private name (``from a import _b``): a name used
  across modules is public, with a docstring, or the code moves.
"""

from __future__ import annotations

import ast
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "trailblazer"
NOTEBOOKS = ROOT / "notebooks"
#: The longest notebook code cell allowed, in lines of its source.
MAX_CELL_LINES = 45


def long_cells(notebook: dict, limit: int = MAX_CELL_LINES) -> list[tuple[int, int]]:
    """``(cell index, lines)`` of every code cell of ``notebook`` longer than ``limit``."""
    out = []
    for index, cell in enumerate(notebook["cells"]):
        if cell["cell_type"] != "code":
            continue
        source = cell["source"]
        lines = len(("".join(source) if isinstance(source, list) else source).splitlines())
        if lines > limit:
            out.append((index, lines))
    return out


def private_imports(source: str, package: str = "trailblazer") -> list[tuple[int, str]]:
    """``(line, "module.name")`` of each private name ``source`` imports from ``package``.

    A private name starts with one underscore (not a dunder); ``import a._b`` and
    ``from a import _b`` both count, relative imports too.
    """
    def private(name):
        return name.startswith("_") and not name.startswith("__")

    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level == 0 and not (module == package or module.startswith(package + ".")):
                continue
            parts = module.split(".")
            found += [(node.lineno, f"{module}.{a.name}") for a in node.names
                      if private(a.name) or any(private(p) for p in parts)]
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names
                      if a.name.startswith(package + ".")
                      and any(private(p) for p in a.name.split("."))]
    return found


def test_no_notebook_code_cell_is_over_45_lines():
    too_long = {path.name: cells for path in sorted(NOTEBOOKS.glob("*.ipynb"))
                if (cells := long_cells(json.loads(path.read_text())))}
    assert not too_long, f"code cells over {MAX_CELL_LINES} lines (cell index, lines): " \
                         f"{too_long}"


def test_the_cell_check_finds_a_long_cell_and_ignores_markdown():
    code = {"cell_type": "code", "source": ["x = 1\n"] * 46}
    text = {"cell_type": "markdown", "source": "words\n" * 100}
    short = {"cell_type": "code", "source": "y = 2\n" * 45}
    assert long_cells({"cells": [text, short, code]}) == [(2, 46)]


def test_no_module_imports_a_private_name_of_another():
    found = {str(path.relative_to(ROOT)): hits for path in sorted(PACKAGE.rglob("*.py"))
             if (hits := private_imports(path.read_text()))}
    assert not found, f"private names imported across modules: {found}"


def test_the_import_check_finds_private_names_and_passes_public_ones():
    source = ("from trailblazer.aero.panel import _law_loads, face_geometry\n"
              "from trailblazer.aero import _hidden\n"
              "import trailblazer._private.x\n"
              "from . import _sibling\n"
              "from trailblazer.flow.gasdynamics import cp_max as _cp_max\n"
              "from numpy import _core\n"
              "from trailblazer import __version__\n")
    assert private_imports(source) == [
        (1, "trailblazer.aero.panel._law_loads"), (2, "trailblazer.aero._hidden"),
        (3, "trailblazer._private.x"), (4, "._sibling")]
