"""Bisection for the switch of a yes/no property of one real variable (an angle, a length).

Used where a property turns on at an unknown value, and only "yes" or "no" can be asked: the
first angle of attack at which a component is reached by the free stream
(:func:`trailblazer.aero.panel.onset_alpha_deg`,
:func:`trailblazer.geometry.outline.impact_onset_alpha_deg`).
"""

from __future__ import annotations

__all__ = ["bisect_switch"]


def bisect_switch(predicate, lo, hi, tol):
    """Narrow a bracket [lo, hi] with ``predicate(lo)`` false and ``predicate(hi)`` true.

    Parameters
    ----------
    predicate : callable
        float -> bool; assumed false below and true above one switch point in the bracket
        (if it switches more than once, one of the switches is found).
    lo, hi : float
        Bracket, any unit, ``lo < hi``; the caller guarantees the two end states.
    tol : float
        Stop when the bracket is narrower than this (> 0, unit of ``lo``).

    Returns
    -------
    float
        The upper end of the final bracket, where ``predicate`` is true.

    Examples
    --------
    >>> round(bisect_switch(lambda x: x * x > 2.0, 1.0, 2.0, 1e-9), 8)  # sqrt(2)
    1.41421356
    """
    lo, hi = float(lo), float(hi)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if predicate(mid):
            hi = mid
        else:
            lo = mid
    return hi
