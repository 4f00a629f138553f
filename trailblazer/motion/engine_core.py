"""The compiled engine: built ahead of time when it can be, else compiled by Numba on use.

The engine's compiled functions (:func:`~trailblazer.motion.dop853.start`,
:func:`~trailblazer.motion.dop853.advance`, :func:`~trailblazer.motion.dop853.interpolate_many`
and :func:`~trailblazer.motion.kernels.table`) have one source, the Python of
:mod:`~trailblazer.motion.dop853` and :mod:`~trailblazer.motion.kernels`. :func:`load` gives
them from one of two builds of that source:

- **ahead of time** (:func:`build`, run by ``tasks.py`` after installing, or
  ``python -m trailblazer build-engine``): Numba's ``pycc`` compiles them into an extension
  module in this folder whose name carries :func:`source_hash` of the sources and of the
  Python, NumPy and Numba versions. Importing it needs neither Numba nor SciPy, so a
  ``simulate`` process starts in a fraction of a second; a changed source has another hash,
  so a stale module is never loaded;
- **just in time** otherwise (no C compiler, a changed source): Numba compiles the same
  functions on first use and caches them (``cache=True``).

Both builds compile the same LLVM code without fast-math, and a test holds their results
equal to 1e-13 relative.
"""

from __future__ import annotations

import hashlib
import importlib
import os
import platform
import sys
import tempfile
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from types import SimpleNamespace

import numpy as np

__all__ = ["COEFFICIENTS", "coefficients", "save_coefficients", "source_hash", "load",
           "build", "module_name", "is_built", "main"]

HERE = Path(__file__).resolve().parent
#: Hairer's DOP853 coefficients, as written by :func:`save_coefficients`
#: (``dop853_coefficients.npz`` beside this module).
#:
#: :meta hide-value:
COEFFICIENTS = HERE / "dop853_coefficients.npz"
#: The files the compiled functions are made of.
SOURCES = ("kernel_data.py", "kernels.py", "dop853_slots.py", "dop853.py")
COEFFICIENT_NAMES = ("A", "B", "C", "E3", "E5", "D")

_LOADED: dict = {}


def coefficients() -> dict:
    """The DOP853 tableau: ``A`` (16, 16), ``B`` (12), ``C`` (16), ``E3``, ``E5`` (13), ``D``
    (4, 16), C-contiguous float arrays (stages 13-15 are the dense output's)."""
    with np.load(COEFFICIENTS) as stored:
        return {name: np.ascontiguousarray(stored[name], dtype=float)
                for name in COEFFICIENT_NAMES}


def save_coefficients(path=COEFFICIENTS) -> Path:
    """Write the DOP853 tableau from SciPy's copy of Hairer's coefficients (a developer step).

    Source: E. Hairer's DOP853 (``dop853.f``, 1993), as
    ``scipy.integrate._ivp.dop853_coefficients`` holds them (SciPy 1.17.1); a test holds
    :data:`COEFFICIENTS` equal to them.
    """
    from scipy.integrate._ivp import dop853_coefficients as hairer

    tableau = {"A": hairer.A, "B": hairer.B, "C": hairer.C, "E3": hairer.E3,
               "E5": hairer.E5, "D": hairer.D}
    np.savez(path, **{k: np.asarray(v, dtype=float) for k, v in tableau.items()})
    return Path(path)


def _version(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return "none"


def source_hash() -> str:
    """SHA-256 (16 hex digits) of the compiled sources and the Python, NumPy, Numba versions."""
    digest = hashlib.sha256()
    for name in SOURCES:
        digest.update((HERE / name).read_bytes())
    for part in (sys.version, platform.machine(), np.__version__, _version("numba")):
        digest.update(part.encode())
    return digest.hexdigest()[:16]


def module_name() -> str:
    """The ahead-of-time module's name for the present sources."""
    return f"_engine_{source_hash()}"


def _jit() -> SimpleNamespace:
    from trailblazer.motion import dop853, kernels

    return SimpleNamespace(start=dop853.start, advance=dop853.advance,
                           interpolate_many=dop853.interpolate_many, table=kernels.table,
                           ahead_of_time=False)


def load(ahead_of_time: bool | None = None) -> SimpleNamespace:
    """The compiled functions: ``start``, ``advance``, ``interpolate_many``, ``table``.

    Parameters
    ----------
    ahead_of_time : bool, optional
        None (default): the ahead-of-time module when it is built for the present sources,
        else Numba's; True: that module or ImportError; False: Numba's. The environment
        variable ``TRAILBLAZER_JIT=1`` makes the default False (and ``NUMBA_DISABLE_JIT=1``
        too, so that the kernel's Python runs).
    """
    if ahead_of_time is None:
        ahead_of_time = not (os.environ.get("TRAILBLAZER_JIT") == "1"
                             or os.environ.get("NUMBA_DISABLE_JIT") == "1")
        if ahead_of_time:
            try:
                return load(True)
            except ImportError:
                return load(False)
    key = bool(ahead_of_time)
    if key not in _LOADED:
        if ahead_of_time:
            module = importlib.import_module(f"trailblazer.motion.{module_name()}")
            _LOADED[key] = SimpleNamespace(
                start=module.start, advance=module.advance,
                interpolate_many=module.interpolate_many, table=module.table,
                ahead_of_time=True)
        else:
            _LOADED[key] = _jit()
    return _LOADED[key]


def _signatures() -> dict:
    v, m, c3 = "f8[:]", "f8[:,:]", "f8[:,:,:]"
    return {
        "start": f"i8({', '.join([v] * 8)}, i8[:], {v})",
        "advance": (f"i8({v}, {v}, {v}, {m}, {v}, {v}, {v}, {m}, {v}, {v}, {v}, {v}, {m}, "
                    f"{v}, {v}, {v}, {v}, {v}, {v}, {v}, {m}, {v}, {v}, {m}, {c3}, {v}, i8[:])"),
        "interpolate_many": f"i8({v}, {v}, {m}, {c3}, i8, {v}, {m})",
        "table": f"i8({v}, {m}, {v}, {m})",
    }


def build(directory: Path = HERE, quiet: bool = False) -> Path:
    """Compile the engine ahead of time into ``directory``; return the module's path.

    Needs Numba and a C compiler (the machine's ``cc``). The module is compiled in a
    temporary folder and moved into place in one rename, so a concurrent build or load
    never sees half a file; modules of other sources in ``directory`` are removed.

    Raises
    ------
    RuntimeError
        When the compiler fails (its message attached).
    """
    import warnings

    with warnings.catch_warnings():       # pycc is "pending deprecation" since Numba 0.57
        warnings.simplefilter("ignore")
        from numba.pycc import CC

    from trailblazer.motion import dop853, kernels

    name = module_name()
    functions = {"start": dop853.start, "advance": dop853.advance,
                 "interpolate_many": dop853.interpolate_many, "table": kernels.table}
    with tempfile.TemporaryDirectory(dir=directory) as scratch:
        cc = CC(name)
        cc.output_dir = scratch
        cc.verbose = not quiet
        for export, signature in _signatures().items():
            cc.export(export, signature)(functions[export].py_func)
        try:
            cc.compile()
        except Exception as exc:        # the compiler's own error, whatever its class
            raise RuntimeError(f"ahead-of-time build of the engine failed: {exc}") from exc
        built = next(Path(scratch).glob(f"{name}*"))
        target = Path(directory) / built.name
        os.replace(built, target)
    for old in Path(directory).glob("_engine_*"):
        if old.name != target.name:
            old.unlink(missing_ok=True)
    _LOADED.pop(True, None)
    return target


def is_built(directory: Path = HERE) -> bool:
    """Whether the ahead-of-time module for the present sources is in ``directory``."""
    return any(Path(directory).glob(f"{module_name()}.*"))


def main() -> int:
    """``python -m trailblazer.motion.engine_core``: build the engine ahead of time unless it
    is built for the present sources (about 20 s); 1 when the build fails (the engine then
    compiles on use)."""
    if is_built():
        return 0
    print("compiling the engine ahead of time (once per change of its sources, ~20 s) ...",
          flush=True)
    try:
        path = build(quiet=True)
    except (ImportError, RuntimeError) as exc:
        print(f"note: {exc}; the engine will be compiled by Numba on first use instead",
              file=sys.stderr)
        return 1
    print(f"built {path.name}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
