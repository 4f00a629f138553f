"""The note's facts in ``data/``: loading with validation and provenance.

Value files (``data/<name>.csv``) hold one fact per row with these columns:

``key``
    snake_case identifier, dots allowed for grouping (``air.mach``).
``value``
    the number, in ``unit``.
``unit``
    unit as printed (``ft``, ``lb``, ``deg``, ``1`` for dimensionless).
``source``
    where in the note (``p. 4``, ``Table I``, ``Fig. 1(c)``) or another reference.
``ocr_tokens``
    the exact OCR tokens the value came from (empty only for ``derived``/``assumed``).
``method``
    how the value was read, decoded or chosen.
``confidence``
    ``read`` (printed legibly), ``decoded`` (recovered from garbled or scrambled tokens),
    ``assumed`` (chosen by us, with reasons), ``derived`` (computed from other rows).
``note``
    anything a reader should know.

Every file is validated on load; an error names the file, the line (1-based, as an editor
shows it: comment lines count) and the column. A UTF-8 byte-order mark and CRLF line ends are
accepted; bytes that are not UTF-8 are refused with their line. Cells are stripped of
surrounding spaces once, here. The ``unit`` column must name a unit of
:data:`trailblazer.units.UNITS`; the value is converted to the unit the package reads the
key in, or refused when the units differ in dimension or the value is outside its range
(:mod:`trailblazer.note.schema`). Asking for a key the file does not hold raises
:class:`MissingKeyError`, naming the file and the key.
"""

from __future__ import annotations

import csv
import difflib
import io
import math
from pathlib import Path

from trailblazer.note.schema import expectation
from trailblazer.units import UNITS, convert

__all__ = [
    "DATA_DIR",
    "VALUE_COLUMNS",
    "CONFIDENCE_LEVELS",
    "DataFileError",
    "MissingKeyError",
    "Values",
    "load_values",
    "load_value_rows",
    "read_csv_rows",
    "cell_number",
    "value_files",
    "assumption_rows",
]

DATA_DIR = Path(__file__).resolve().parents[2] / "data"
#: The columns of a value file, in order.
VALUE_COLUMNS = ("key", "value", "unit", "source", "ocr_tokens", "method", "confidence", "note")
#: The allowed ``confidence`` of a value-file row.
CONFIDENCE_LEVELS = ("read", "decoded", "assumed", "derived")
_BOM = "\ufeff"


class DataFileError(ValueError):
    """A data file failed validation; the message names file, line and column."""


class MissingKeyError(DataFileError, KeyError):
    """A key asked of a data file that holds no row for it; names the file and the key.

    Also a :class:`KeyError`, so ``dict``-style code that expects one keeps working.
    """

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


def _path(name_or_path) -> Path:
    path = Path(name_or_path)
    if path.suffix != ".csv":
        path = DATA_DIR / f"{name_or_path}.csv"
    return path


def _read_text(path: Path) -> str:
    """The file as text: UTF-8, a leading byte-order mark dropped; errors name the line."""
    if not path.is_file():
        where = "is a directory" if path.is_dir() else "file not found"
        raise DataFileError(f"{path.name}: {where} in {path.parent}")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise DataFileError(f"{path.name}: cannot read: {exc.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        column = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise DataFileError(
            f"{path.name}: line {line}, byte {column}: not valid UTF-8 (byte "
            f"0x{raw[exc.start]:02x}); save the file as UTF-8") from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise DataFileError(f"{path.name}: line {line}: contains a NUL character")
    return text[1:] if text.startswith(_BOM) else text


def _records(text: str):
    """Yield ``(line, cells)`` per CSV record, skipping ``#`` comment lines and blank records.

    ``line`` is the 1-based line (as an editor counts, comments included) where the record
    starts; a quoted cell may span lines, and a ``#`` inside one is not a comment.
    """
    starts: list[int] = []

    def physical_lines():
        in_quotes = False
        for number, line in enumerate(io.StringIO(text, newline=""), start=1):
            if not in_quotes and line.startswith("#"):
                continue
            starts.append(number)
            in_quotes ^= line.count('"') % 2 == 1
            yield line

    reader = csv.reader(physical_lines(), strict=True)
    while True:
        consumed = len(starts)
        try:
            cells = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            line = starts[consumed] if consumed < len(starts) else (starts[-1] if starts else 1)
            raise _CsvError(line, str(exc)) from None
        if cells and any(c.strip() for c in cells):
            yield starts[consumed], [c.strip() for c in cells]


class _CsvError(Exception):
    def __init__(self, line, message):
        super().__init__(line, message)
        self.line, self.message = line, message


def read_csv_rows(path: Path, required: tuple[str, ...]) -> list[dict]:
    """Read a CSV of ``data/`` style: ``#`` lines are comments, the first other line the header.

    Returns the rows as dicts of stripped cells (a missing trailing cell is ``""``), with the
    1-based line where the row starts in ``_line`` (comment lines counted, as an editor shows
    it) and the row number counting the header as 1 and skipping comments in ``_row``.

    Raises
    ------
    DataFileError
        File missing or not UTF-8, no header, a required column missing (naming it), a
        column named twice, a row with more cells than the header, or malformed quoting.
    """
    path = Path(path)
    text = _read_text(path)
    try:
        records = list(_records(text))
    except _CsvError as exc:
        raise DataFileError(f"{path.name}: line {exc.line}: malformed CSV ({exc.message})"
                            ) from None
    if not records:
        raise DataFileError(f"{path.name}: no header line (the file is empty or holds only "
                            f"comments); expected columns {list(required)}")
    header_line, header = records[0]
    for column in required:
        if column not in header:
            raise DataFileError(f"{path.name}: line {header_line} (header): missing column "
                                f"{column!r} (columns found: {header})")
    for index, column in enumerate(header):
        if column in header[:index]:
            raise DataFileError(f"{path.name}: line {header_line} (header): column "
                                f"{column!r} named twice")
    rows = []
    for row_number, (line, cells) in enumerate(records[1:], start=2):
        if len(cells) > len(header):
            raise DataFileError(f"{path.name}: line {line}: more cells ({len(cells)}) than "
                                f"header columns ({len(header)})")
        row = dict(zip(header, cells + [""] * (len(header) - len(cells)), strict=True))
        row["_line"] = line
        row["_row"] = row_number
        rows.append(row)
    return rows


def cell_number(text, where: str, column: str, *, allow_empty: bool = False):
    """Parse one CSV cell as a finite float; ``None`` for an empty cell when allowed.

    Raises
    ------
    DataFileError
        Naming ``where`` (file and line), the column and the offending text.
    """
    text = (text or "").strip()
    if not text:
        if allow_empty:
            return None
        raise DataFileError(f"{where}, column {column!r}: empty")
    try:
        value = float(text)
    except ValueError:
        raise DataFileError(f"{where}, column {column!r}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise DataFileError(f"{where}, column {column!r}: {value} is not finite")
    return value


class Values(dict):
    """``{key: value}`` of one value file, values in the unit the package reads them in.

    A missing key raises :class:`MissingKeyError` naming the file, the key and close keys.
    :meth:`where` gives a key's file and line for messages.
    """

    def __init__(self, file_name: str, rows: list[dict]):
        super().__init__((row["key"], row["value"]) for row in rows)
        self.file_name = file_name
        self._lines = {row["key"]: row["_line"] for row in rows}

    def __missing__(self, key):
        close = difflib.get_close_matches(str(key), list(self), n=3, cutoff=0.6)
        folded = [k for k in self if k.casefold() == str(key).casefold()]
        hint = folded or close
        suffix = f"; close keys: {', '.join(repr(k) for k in hint)}" if hint else ""
        raise MissingKeyError(f"{self.file_name}: no row with key {key!r}{suffix}")

    def where(self, key: str) -> str:
        """``"<file>: line <n>, column 'value' (key '<key>')"`` for an error message."""
        self[key]  # noqa: B018 (raises MissingKeyError for an unknown key)
        return f"{self.file_name}: line {self._lines[key]}, column 'value' (key {key!r})"


def _check_unit(row: dict, where: str, stem: str, key: str) -> None:
    """Convert ``row['value']`` to the unit the package expects for ``key``; check its range."""
    unit = row["unit"]
    if not unit:
        raise DataFileError(f"{where}, column 'unit': empty (key {key!r}); write '1' for a "
                            f"pure number")
    if unit not in UNITS:
        raise DataFileError(f"{where}, column 'unit': {unit!r} is not a known unit (key "
                            f"{key!r}); known units: {', '.join(sorted(UNITS))}")
    expected = expectation(stem, key)
    if expected is None:
        return
    if unit != expected.unit:
        try:
            converted = convert(row["value"], unit, expected.unit)
        except ValueError:
            raise DataFileError(
                f"{where}, column 'unit': key {key!r} is read in {expected.unit!r}; "
                f"{unit!r} is not a unit of the same quantity") from None
        row["value_as_written"], row["unit_as_written"] = row["value"], unit
        row["value"], row["unit"] = converted, expected.unit
    if not expected.contains(row["value"]):
        written = (f" (written as {_quantity(row['value_as_written'], row['unit_as_written'])})"
                   if "unit_as_written" in row else "")
        raise DataFileError(
            f"{where}, column 'value': {_quantity(row['value'], expected.unit)}{written} is "
            f"outside the allowed range {expected.describe()}"
            f"{'' if expected.unit == '1' else ' ' + expected.unit} of key {key!r}")


def _quantity(value: float, unit: str) -> str:
    return f"{value:g}" if unit == "1" else f"{value:g} {unit}"


def load_value_rows(name_or_path) -> list[dict]:
    """Load and validate a value file; return its rows with ``value`` as float.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        A name in ``data/`` (``"test_conditions"``) or a path to a ``.csv`` file.

    Returns
    -------
    list of dict
        One dict per row: the stripped cells of :data:`VALUE_COLUMNS`, ``value`` as a float
        in the unit the package reads the key in (``unit`` then names it; a value written
        in another unit keeps it in ``value_as_written`` / ``unit_as_written``), ``_line``
        and ``_row`` as in :func:`read_csv_rows`.

    Raises
    ------
    DataFileError
        Naming file, line and column: missing column, non-numeric or non-finite value,
        unknown or incompatible unit, value out of its range, unknown confidence, empty
        provenance, duplicate key.
    """
    path = _path(name_or_path)
    rows = read_csv_rows(path, VALUE_COLUMNS)
    seen: dict[str, int] = {}
    for row in rows:
        where = f"{path.name}: line {row['_line']}"
        key = row["key"]
        if not key:
            raise DataFileError(f"{where}, column 'key': empty")
        if key in seen:
            raise DataFileError(f"{where}, column 'key': duplicate of line {seen[key]} "
                                f"({key!r})")
        seen[key] = row["_line"]
        try:
            row["value"] = cell_number(row["value"], where, "value")
        except DataFileError as exc:
            raise DataFileError(f"{exc} (key {key!r})") from None
        _check_unit(row, where, path.stem, key)
        confidence = row["confidence"]
        if confidence not in CONFIDENCE_LEVELS:
            raise DataFileError(
                f"{where}, column 'confidence': {confidence!r} is not one of {CONFIDENCE_LEVELS}"
                f" (key {key!r})")
        if not row["source"]:
            raise DataFileError(f"{where}, column 'source': empty provenance (key {key!r})")
        if confidence in ("read", "decoded") and not row["ocr_tokens"]:
            raise DataFileError(
                f"{where}, column 'ocr_tokens': a {confidence} value needs its OCR tokens"
                f" (key {key!r})")
        if confidence != "read" and not row["method"]:
            raise DataFileError(f"{where}, column 'method': a {confidence} value needs a method"
                                f" (key {key!r})")
    return rows


def load_values(name_or_path) -> Values:
    """Return ``{key: value}`` of a validated value file (see :func:`load_value_rows`).

    The result is a :class:`Values` mapping: asking for a key the file does not hold raises
    :class:`MissingKeyError` naming the file and the key.
    """
    return Values(_path(name_or_path).name, load_value_rows(name_or_path))


def value_files() -> list[Path]:
    """Return every value file in ``data/`` (files whose header is :data:`VALUE_COLUMNS`)."""
    files = []
    for path in sorted(DATA_DIR.glob("*.csv")):
        try:
            header = next(_records(_read_text(path)), (0, []))[1]
        except (DataFileError, _CsvError):
            header = []
        if header[: len(VALUE_COLUMNS)] == list(VALUE_COLUMNS):
            files.append(path)
    return files


def assumption_rows(confidences=("decoded", "assumed", "derived"), files=None) -> list[dict]:
    """Every value of the value files whose confidence is in ``confidences``, for the book.

    Parameters
    ----------
    confidences : tuple of str
        Which of :data:`CONFIDENCE_LEVELS` to list (default: all but ``read``).
    files : list of path, optional
        Value files to scan; default :func:`value_files` (every value file in ``data/``).

    Returns
    -------
    list of dict
        One dict per value, sorted by file then row: ``file`` (name), ``row`` (1-based, the
        header is row 1, comment lines not counted), ``line`` (the line an editor shows, as
        in loader errors), ``key``, ``value``, ``unit``, ``source``,
        ``ocr_tokens``, ``confidence``, ``method``, ``note``.
    """
    for level in confidences:
        if level not in CONFIDENCE_LEVELS:
            raise ValueError(f"confidence {level!r} is not one of {CONFIDENCE_LEVELS}")
    out = []
    for path in files if files is not None else value_files():
        path = Path(path)
        for row in load_value_rows(path):
            if row["confidence"] in confidences:
                entry = {"file": path.name, "row": row["_row"], "line": row["_line"]}
                entry.update({c: row[c] for c in VALUE_COLUMNS})
                out.append(entry)
    return out
