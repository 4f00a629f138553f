"""Where notebooks put what they make: figures, the data behind them, and key numbers.

The notebook contract (README, "Notebook contract"): each notebook exports every figure
with :func:`save_figure` (``build/figures/<id>.png`` and ``.svg`` plus the tidy data
behind it as ``<id>.csv``) and its key numbers with :func:`save_results`
(``build/results/<notebook>.json``). Nothing else reads these files except the book and
the claims scorecard.

The build directory is ``$TRAILBLAZER_BUILD_DIR`` when set (the build command sets it),
otherwise ``build/`` at the repository root found from the working directory.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
from collections.abc import Mapping
from pathlib import Path

import numpy as np

__all__ = [
    "FORMULA_STARTS",
    "formula_safe",
    "formula_safe_text",
    "build_dir",
    "repo_root",
    "git_commit",
    "save_figure",
    "save_results",
    "figure_caption",
    "glue",
    "record_outputs",
    "SVG_HASH_SALT",
    "format_number",
    "Table",
    "show_table",
]


def repo_root(start: Path | None = None) -> Path:
    """Return the repository root: the first parent of ``start`` holding ``pyproject.toml``.

    Falls back to the package's own parent directory (an editable install), then to the
    working directory.
    """
    here = Path(start or Path.cwd()).resolve()
    for candidate in (here, *here.parents):
        if (candidate / "pyproject.toml").is_file() and (candidate / "trailblazer").is_dir():
            return candidate
    package_parent = Path(__file__).resolve().parents[2]   # trailblazer/publish/export.py
    if (package_parent / "pyproject.toml").is_file():
        return package_parent
    return here


def build_dir() -> Path:
    """Return the build directory (created if missing)."""
    env = os.environ.get("TRAILBLAZER_BUILD_DIR")
    path = Path(env) if env else repo_root() / "build"
    path.mkdir(parents=True, exist_ok=True)
    return path


def git_commit() -> str:
    """Return the short git commit of the repository, with ``-dirty`` for local changes.

    ``TRAILBLAZER_COMMIT`` overrides (the build command sets it once so every notebook of
    one build names the same commit); ``"unknown"`` outside a git checkout.
    """
    env = os.environ.get("TRAILBLAZER_COMMIT")
    if env:
        return env
    root = repo_root()
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "--short=10", "HEAD"],
            cwd=root, capture_output=True, text=True, check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root, capture_output=True, text=True, check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return sha + ("-dirty" if dirty else "")


#: Salt of the ids matplotlib writes into SVG files (``svg.hashsalt``); fixed for stable bytes.
SVG_HASH_SALT = "trailblazer"
#: Resolution of the exported PNG figures, dots per inch.
PNG_DPI = 150


def record_outputs(paths) -> None:
    """Append ``paths`` to the output log of the running notebook, if the build keeps one.

    The build sets ``TRAILBLAZER_OUTPUT_LOG`` for each notebook it runs; the paths are
    written relative to the build directory *before* the files are, so that the build can
    remove everything a failed or interrupted run wrote, and knows what a good run made.
    """
    log = os.environ.get("TRAILBLAZER_OUTPUT_LOG")
    if not log:
        return
    root = build_dir().resolve()
    with open(log, "a", encoding="utf-8") as handle:
        for path in paths:
            path = Path(path).resolve()
            handle.write(f"{path.relative_to(root) if path.is_relative_to(root) else path}\n")


def figure_caption(figure_id: str, caption: str, notebook: str) -> str:
    """Return a Markdown caption that names the notebook and the commit it was built from."""
    return (
        f"**{figure_id}.** {caption}  \n"
        f"*Made by `notebooks/{notebook}` at commit `{git_commit()}`. Data: "
        f'<a href="../figures/{figure_id}.csv">{figure_id}.csv</a>, '
        f'<a href="../figures/{figure_id}.svg">SVG</a>.*'
    )


def save_figure(fig, figure_id: str, data, *, notebook: str, caption: str,
                columns: Mapping[str, str] | None = None, show: bool = True) -> None:
    """Save a figure as PNG and SVG with the data behind it as CSV, and show its caption.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    figure_id : str
        File stem, e.g. ``"fig05"`` or ``"fig05a"``; lower case letters, digits, ``_``.
    data : pandas.DataFrame
        Tidy data behind the figure (one row per plotted point), written as CSV.
    notebook : str
        File name of the notebook that makes the figure (for the caption).
    caption : str
        Caption text in Markdown.
    columns : mapping, optional
        Column name -> description with unit. Every column of ``data`` must be described;
        written beside the CSV as ``<id>.columns.json``.
    show : bool
        Display the figure, then its caption as Markdown (rendered in the book), and close
        the figure so it is not shown twice.

    Returns nothing, so a notebook cell ending with this call shows no machine path; the
    files are ``build_dir() / "figures" / f"{figure_id}.png"`` and siblings.
    """
    import re

    if not re.fullmatch(r"[a-z0-9_]+", figure_id):
        raise ValueError(f"figure_id {figure_id!r} must match [a-z0-9_]+")
    missing = [c for c in data.columns if columns is not None and c not in columns]
    if missing:
        raise ValueError(f"columns of {figure_id} lack a description: {missing}")
    import matplotlib

    out = build_dir() / "figures"
    out.mkdir(parents=True, exist_ok=True)
    png = out / f"{figure_id}.png"
    files = [png, out / f"{figure_id}.svg", out / f"{figure_id}.csv"]
    if columns is not None:
        files.append(out / f"{figure_id}.columns.json")
    record_outputs(files)
    # Fixed metadata and a fixed salt for the SVG's clip-path and marker ids (random by
    # default) keep the files byte-stable between builds.
    with matplotlib.rc_context({"svg.hashsalt": SVG_HASH_SALT}):
        fig.savefig(png, dpi=PNG_DPI, bbox_inches="tight", metadata={"Software": None})
        fig.savefig(files[1], bbox_inches="tight", metadata={"Date": None, "Creator": None})
    formula_safe(data).to_csv(files[2], index=False, float_format="%.10g")
    if columns is not None:
        files[3].write_text(json.dumps(dict(columns), indent=2, sort_keys=True) + "\n")
    if show:
        import matplotlib.pyplot as plt
        from IPython.display import Image, Markdown, display

        # the PNG just written, not a third rendering of the figure by the inline backend
        # (as long as the PNG takes): shown at the width the inline backend would give it
        data_png = png.read_bytes()
        width_px = int.from_bytes(data_png[16:20], "big")   # IHDR width
        display(Image(data=data_png, format="png",
                      width=round(width_px * fig.get_dpi() / PNG_DPI)))
        plt.close(fig)
        display(Markdown(figure_caption(figure_id, caption, notebook)))


#: First characters that make a spreadsheet read a text cell as a formula (OWASP, "CSV
#: Injection"): = + - @, and tab and carriage return.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def formula_safe_text(value):
    """``value`` with a single quote in front when it is text a spreadsheet would run.

    A text cell that starts with one of :data:`FORMULA_STARTS` and is not a number (``-0.5``
    stays as it is) gets a leading ``'``, which spreadsheets show as text. Anything that is
    not a string is returned unchanged.
    """
    if not isinstance(value, str) or not value.startswith(FORMULA_STARTS):
        return value
    try:
        float(value)
    except ValueError:
        return "'" + value
    return value


def formula_safe(frame):
    """A copy of the DataFrame ``frame`` with :func:`formula_safe_text` on its text cells.

    Numeric columns are untouched (a negative number stays a number); so is ``frame`` itself.
    """
    text = [c for c in frame.columns if frame[c].dtype == object
            or str(frame[c].dtype) in ("string", "str")]
    if not text:
        return frame
    out = frame.copy()
    for column in text:
        out[column] = out[column].map(formula_safe_text)
    return out


def _plain(value):
    """Convert NumPy scalars and arrays to JSON-ready Python values; reject NaN keys silently."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, (np.floating, float)):
        value = float(value)
        if not math.isfinite(value):
            return None
        return float(f"{value:.12g}")
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.bool_,)):
        return bool(value)
    return value


def save_results(notebook: str, results: Mapping) -> None:
    """Write a notebook's key numbers to ``build/results/<notebook>.json``.

    Values are rounded to 12 significant digits and keys sorted, so two builds of the same
    code give byte-identical files. Each value should be a number, string, bool, list or a
    mapping of those; name keys with their unit (``cn_slope_per_rad``).
    """
    stem = Path(notebook).stem
    out = build_dir() / "results"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{stem}.json"
    record_outputs([path])
    path.write_text(json.dumps(_plain(results), indent=2, sort_keys=True) + "\n")


def glue(name: str, value) -> None:
    """Glue a number (or string) for the book's prose without displaying it.

    Wraps ``myst_nb.glue`` after converting NumPy scalars to Python values, whose
    ``repr`` the book's ``{glue:text}`key:.3f``` formatting can parse. Paste a string with
    the ``s`` format, also from another page: ``{glue:text}`notebooks/NB.ipynb::key:s```.
    """
    from myst_nb import glue as myst_glue

    myst_glue(name, _plain(value), display=False)



# --------------------------------------------------------------------------- tables


def format_number(value, decimals: int | None = None, *, group: bool = True) -> str:
    """Format a number as a technical note prints it.

    Parameters
    ----------
    value : float or int or str
        The number; a string is returned unchanged, ``None`` and NaN as an empty cell.
    decimals : int, optional
        Digits after the decimal point (the printed precision: ``31.60`` needs 2). By
        default the shortest text that reads back as the same float (``repr``), without
        e-notation.
    group : bool
        Separate groups of three digits by a no-break space when the integer part has five
        or more digits (``20 285.0``, ``250 000``; ``5435.0`` stays as it is), as NASA
        reports print them.

    Returns
    -------
    str
        The text; minus signs are ASCII hyphen-minus so the text stays searchable.
    """
    if isinstance(value, str):
        return value
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    value = float(value)
    if decimals is None:
        text = np.format_float_positional(value, trim="-")
    else:
        if decimals < 0:
            raise ValueError(f"decimals {decimals} must be 0 or more")
        text = f"{value:.{decimals}f}"
    sign, text = ("-", text[1:]) if text.startswith("-") else ("", text)
    whole, dot, frac = text.partition(".")
    if group and len(whole) >= 5:
        head = len(whole) % 3 or 3
        whole = " ".join([whole[:head]] + [whole[i:i + 3] for i in range(head, len(whole), 3)])
        whole = whole.replace(" ", "\u00a0")
    return sign + whole + dot + frac


class Table:
    """A table shown as an HTML table in a notebook and in the book.

    The cells are shown exactly as given: format numbers first (:func:`format_number`), so
    the printed precision is the note's (``31.60``, not ``31.6``). Display it in a notebook
    (``display(table)``) or glue it for a chapter (``glue("table1", table)``, pasted with
    the ``{glue}`` directive and its ``:doc:`` option); both give the same HTML.

    Parameters
    ----------
    frame : pandas.DataFrame
        The rows; column names are the header. The index is not shown.
    caption : str, optional
        Plain-text caption above the table (``"Table I. Computer input data"``).
    numeric : iterable of str, optional
        Columns to align right (numbers); by default the columns whose cells all look like
        numbers.
    notes : str, optional
        Plain-text note printed under the table.
    breakable : iterable of str, optional
        Columns of long identifiers (``antenna.lip_radius_over_base_radius``) that may wrap
        after each ``.`` and ``_`` (an invisible ``<wbr>`` break, so the text stays
        searchable).
    html : iterable of str, optional
        Columns whose cells are HTML made by the caller (links, verdict labels): shown as
        given, not escaped. Only for text the project makes, never for text read from a file.
    """

    def __init__(self, frame, caption: str | None = None, *, numeric=None,
                 notes: str | None = None, breakable=(), html=()):
        self.frame = frame.reset_index(drop=True)
        self.caption = caption
        self.notes = notes
        cells = {c: [self._text(v) for v in self.frame[c]] for c in self.frame.columns}
        if numeric is None:
            numeric = [c for c, texts in cells.items()
                       if texts and all(_looks_numeric(t) for t in texts if t)]
        unknown = [c for c in numeric if c not in cells]
        if unknown:
            raise ValueError(f"numeric columns {unknown} are not columns of the table "
                             f"({list(cells)})")
        self.numeric = tuple(numeric)
        self.breakable = tuple(breakable)
        unknown = [c for c in self.breakable if c not in cells]
        if unknown:
            raise ValueError(f"breakable columns {unknown} are not columns of the table "
                             f"({list(cells)})")
        self.html = tuple(html)
        unknown = [c for c in self.html if c not in cells]
        if unknown:
            raise ValueError(f"html columns {unknown} are not columns of the table "
                             f"({list(cells)})")
        self._cells = cells

    @staticmethod
    def _text(value) -> str:
        return value if isinstance(value, str) else format_number(value)

    def to_html(self) -> str:
        """The table as one HTML ``<table>`` inside a scrolling ``<div>``."""
        from html import escape

        columns = list(self._cells)
        klass = {c: ' class="num"' if c in self.numeric else "" for c in columns}
        out = ['<div class="tb-table-wrap"><table class="tb-table">']
        if self.caption:
            out.append(f"<caption>{escape(self.caption)}</caption>")
        out.append("<thead><tr>" + "".join(f"<th{klass[c]}>{escape(str(c))}</th>"
                                           for c in columns) + "</tr></thead><tbody>")
        def cell(column, text):
            text = text if column in self.html else escape(text)
            if column in self.breakable:
                text = text.replace(".", ".<wbr>").replace("_", "_<wbr>")
            return f"<td{klass[column]}>{text}</td>"

        for i in range(len(self.frame)):
            out.append("<tr>" + "".join(cell(c, self._cells[c][i]) for c in columns) + "</tr>")
        out.append("</tbody></table>")
        if self.notes:
            out.append(f'<p class="tb-table-notes">{escape(self.notes)}</p>')
        out.append("</div>")
        return "".join(out)

    def _repr_html_(self) -> str:
        return self.to_html()

    def __repr__(self) -> str:
        head = f"{self.caption}\n" if self.caption else ""
        return head + self.frame.to_string(index=False)


def _looks_numeric(text: str) -> bool:
    try:
        float(text.replace("\u00a0", "").replace(" ", ""))
    except ValueError:
        return False
    return True


def show_table(frame, name: str | None = None, *, caption: str | None = None,
               numeric=None, notes: str | None = None, breakable=()) -> None:
    """Show a :class:`Table` in the notebook and, with ``name``, glue it for the chapters.

    Returns nothing, so the cell shows only the table.
    """
    from IPython.display import display

    table = Table(frame, caption, numeric=numeric, notes=notes, breakable=breakable)
    display(table)
    if name is not None:
        from myst_nb import glue as myst_glue

        myst_glue(name, table, display=False)
