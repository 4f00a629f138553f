"""Input files in TOML: reading the text and typed, range-checked access to its tables.

Shared by the 6-DOF scenario files (:mod:`trailblazer.motion.scenario`) and the body files
of the ``aero`` command (:mod:`trailblazer.aerotable.bodyfile`). Every problem is raised as
the reader's error class (a ``ValueError``) with a message naming the file, the dotted key
and what is wrong, so a typo or a value out of range never passes silently.
"""

from __future__ import annotations

import math
import os
import stat
import sys
import tomllib
from pathlib import Path

__all__ = ["TableReader", "read_toml", "MAX_TOML_BYTES"]

_NUMBER = (int, float)
_BOM = b"\xef\xbb\xbf"
#: Largest TOML file read, bytes (a scenario or body file is a few kB; 64 MiB allows long
#: comments).
MAX_TOML_BYTES = 64 * 2**20


class TableReader:
    """Typed, range-checked access to a TOML table that remembers which keys were used.

    Parameters
    ----------
    source : str
        The file's name, at the start of every message.
    data : dict
        The parsed table.
    prefix : str
        Dotted path of the table (``"aero."``), before every key in messages.

    Subclasses set :attr:`error` to their own ``ValueError`` subclass.
    """

    #: Exception class raised by :meth:`fail`.
    error = ValueError

    def __init__(self, source, data, prefix=""):
        self.source, self.data, self.prefix, self.used = source, data, prefix, set()

    def fail(self, key, problem):
        """Raise :attr:`error`: ``"<source>: key '<prefix><key>': <problem>"``."""
        raise self.error(f"{self.source}: key '{self.prefix}{key}': {problem}")

    def has(self, key):
        """True if the table holds ``key``."""
        return key in self.data

    def table(self, key, required=True):
        """The sub-table ``key`` as a reader of the same class (empty if optional and absent)."""
        if key not in self.data:
            if required:
                self.fail(key, "missing table")
            return type(self)(self.source, {}, f"{self.prefix}{key}.")
        self.used.add(key)
        value = self.data[key]
        if not isinstance(value, dict):
            self.fail(key, f"must be a table, got {type(value).__name__}")
        return type(self)(self.source, value, f"{self.prefix}{key}.")

    def get(self, key, kind, default=None, required=False):
        """The value of ``key`` as ``kind`` (float: finite number; str), or ``default``."""
        if key not in self.data:
            if required:
                self.fail(key, "missing (required)")
            return default
        self.used.add(key)
        value = self.data[key]
        if kind is float:
            if isinstance(value, bool) or not isinstance(value, _NUMBER):
                self.fail(key, f"must be a number, got {type(value).__name__} {value!r}")
            value = float(value)
            if not math.isfinite(value):
                self.fail(key, f"must be finite, got {value}")
        elif kind is str:
            if not isinstance(value, str):
                self.fail(key, f"must be a string, got {type(value).__name__} {value!r}")
        return value

    def number(self, key, lower=-math.inf, upper=math.inf, default=None, required=False,
               strict_lower=False):
        """A finite number in [lower, upper] (``(lower, upper]`` with ``strict_lower``)."""
        if key not in self.data and not required:
            return default
        value = self.get(key, float, default, required)
        if value < lower or value > upper or (strict_lower and value == lower):
            low = "(" if strict_lower else "["
            self.fail(key, f"must be in {low}{lower}, {upper}], got {value}")
        return value

    def vector(self, key, length=3, required=False, default=None):
        """A list of ``length`` finite numbers (any length > 0 with ``length=0``) as a tuple."""
        if key not in self.data:
            if required:
                self.fail(key, "missing (required)")
            return default
        self.used.add(key)
        value = self.data[key]
        if not isinstance(value, list) or (length and len(value) != length):
            self.fail(key, f"must be a list of {length or 'some'} numbers, got {value!r}")
        out = []
        for item in value:
            if isinstance(item, bool) or not isinstance(item, _NUMBER):
                self.fail(key, f"must hold numbers only, got {item!r}")
            out.append(float(item))
        if not all(math.isfinite(v) for v in out):
            self.fail(key, f"must hold finite numbers, got {value!r}")
        return tuple(out)

    def choice(self, key, choices, default=None, required=False):
        """A string among ``choices``."""
        value = self.get(key, str, default, required)
        if value not in choices:
            self.fail(key, f"must be one of {sorted(choices)}, got {value!r}")
        return value

    def finish(self):
        """Fail on the first key of the table that was never read (an unknown key)."""
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            self.fail(unknown[0], f"unknown key (allowed keys used here: {sorted(self.used)})")


def read_toml(path, error=ValueError, what="TOML file") -> dict:
    """Read and parse a TOML file; every failure is ``error`` naming the file.

    Parameters
    ----------
    path : str or pathlib.Path
    error : type
        ``ValueError`` subclass to raise.
    what : str
        What the file is, for messages (``"scenario file"``).

    Raises
    ------
    error
        For a file that is missing, a directory, unreadable, starts with a byte-order mark,
        is not UTF-8 text or not valid TOML.
    """
    path = Path(path)
    try:
        raw = _read_capped(path, error, what)
    except FileNotFoundError:
        raise error(f"{path}: file not found") from None
    except IsADirectoryError:
        raise error(f"{path}: is a directory, not a {what}") from None
    except OSError as exc:
        raise error(f"{path}: cannot be read: {exc.strerror or exc}") from None
    if raw.startswith(_BOM):
        raise error(f"{path}: starts with a UTF-8 byte-order mark (BOM), which TOML "
                    "does not allow; save the file as UTF-8 without BOM")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise error(f"{path}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at line "
                    f"{line}); a {what} is a TOML text file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:   # a TOML bomb: thousands of nested arrays or inline tables
        raise error(f"{path}: arrays or tables nested too deeply to read (more levels than "
                    f"Python's recursion limit, {sys.getrecursionlimit()})") from None


def _read_capped(path: Path, error, what: str) -> bytes:
    """The bytes of the regular file ``path``, refusing devices, FIFOs and huge files.

    ``/dev/zero`` would be read forever and a FIFO nobody writes to blocks in ``open``, so
    the file's type is checked first (``stat`` follows links and does not block), the file
    is opened without blocking, and at most :data:`MAX_TOML_BYTES` + 1 bytes are read.
    """
    mode = path.stat().st_mode
    if stat.S_ISDIR(mode):
        raise IsADirectoryError(str(path))
    if not stat.S_ISREG(mode):
        kind = ("a FIFO" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode)
                else "a device")
        raise error(f"{path}: is {kind}, not a regular file; a {what} is a TOML text file")
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    with os.fdopen(fd, "rb") as handle:
        raw = handle.read(MAX_TOML_BYTES + 1)
    if len(raw) > MAX_TOML_BYTES:
        raise error(f"{path}: larger than {MAX_TOML_BYTES} bytes "
                    f"({MAX_TOML_BYTES // 2**20} MiB), the largest {what} read")
    return raw
