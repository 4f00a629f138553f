"""Input checks shared by the package: fail early, naming the value and the allowed range."""

from __future__ import annotations

import numpy as np

__all__ = ["check_finite", "check_greater", "check_range", "check_open_interval", "check_choice",
           "check_integer", "check_broadcast", "check_ndim", "store"]


def _as_float(name, value):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a number, got {value!r}") from exc
    return arr


def _scalar_or_array(arr):
    return float(arr) if arr.ndim == 0 else arr


def check_finite(name, value):
    """Return ``value`` as float or float array; raise ValueError naming it if any is NaN/inf."""
    arr = _as_float(name, value)
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0] if arr.ndim else float(arr)
        raise ValueError(f"{name} must be finite, got {bad}")
    return _scalar_or_array(arr)


def check_greater(name, value, lower):
    """Return ``value`` as float(s); raise ValueError unless every element is > ``lower``."""
    arr = np.asarray(check_finite(name, value), dtype=float)
    if np.any(arr <= lower):
        bad = arr[arr <= lower].ravel()[0] if arr.ndim else float(arr)
        raise ValueError(f"{name} must be > {lower}, got {bad}")
    return _scalar_or_array(arr)


def check_range(name, value, lower, upper, *, unit=""):
    """Return ``value`` as float(s); raise ValueError unless lower <= value <= upper.

    Examples
    --------
    >>> check_range("mach", 6.8, 1.0, 30.0)
    6.8
    >>> check_range("mach", 0.5, 1.0, 30.0)
    Traceback (most recent call last):
    ...
    ValueError: mach must be in [1.0, 30.0], got 0.5
    """
    arr = np.asarray(check_finite(name, value), dtype=float)
    bad_mask = (arr < lower) | (arr > upper)
    if np.any(bad_mask):
        bad = arr[bad_mask].ravel()[0] if arr.ndim else float(arr)
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in [{lower}, {upper}]{u}, got {bad}{u}")
    return _scalar_or_array(arr)


def check_open_interval(name, value, lower, upper, *, unit=""):
    """Return ``value`` as float(s); raise ValueError unless lower < value < upper."""
    arr = np.asarray(check_finite(name, value), dtype=float)
    bad = (arr <= lower) | (arr >= upper)
    if np.any(bad):
        u = f" {unit}" if unit else ""
        got = float(arr[bad].ravel()[0]) if arr.ndim else float(arr)
        raise ValueError(f"{name} must be in ({lower}, {upper}){u} (open), got {got}{u}")
    return _scalar_or_array(arr)


def check_choice(name, value, allowed):
    """Return ``value``; raise ValueError naming it and the allowed values unless it is one."""
    if value not in allowed:
        raise ValueError(f"{name} must be one of {tuple(allowed)}, got {value!r}")
    return value


def check_integer(name, value, lower=None):
    """Return ``value`` as int; raise ValueError unless it is a whole number (>= ``lower``).

    Booleans and non-integral floats are refused (``2.0`` is accepted as 2).
    """
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an integer, got {value!r}") from None
    if not np.isfinite(number) or number != int(number):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if lower is not None and number < lower:
        raise ValueError(f"{name} must be an integer >= {lower}, got {int(number)}")
    return int(number)


def check_broadcast(**arrays):
    """Raise ValueError naming the arguments and their shapes unless they broadcast together."""
    shapes = {name: np.shape(value) for name, value in arrays.items()}
    try:
        np.broadcast_shapes(*shapes.values())
    except ValueError:
        listed = ", ".join(f"{name} {shape}" for name, shape in shapes.items())
        raise ValueError(f"shapes do not broadcast together: {listed}; give scalars or "
                         f"arrays of one shape") from None


def check_ndim(name, value, max_ndim):
    """Return ``value`` as a float array; raise ValueError if it has more than ``max_ndim`` axes."""
    arr = _as_float(name, value)
    if arr.ndim > max_ndim:
        kind = "a scalar" if max_ndim == 0 else f"a scalar or {max_ndim}-D array"
        raise ValueError(f"{name} must be {kind}, got shape {arr.shape}")
    return arr


def store(instance, name, value):
    """Set field ``name`` of a frozen dataclass ``instance`` to its checked ``value``.

    ``__post_init__`` methods call this so that what the instance holds is the value that
    was checked (a float, not the string ``'0.5'`` that the check accepted).
    """
    object.__setattr__(instance, name, value)
    return value
