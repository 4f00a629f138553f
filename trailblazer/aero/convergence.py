"""Convergence of a discretised result: largest relative error, observed order, extrapolation."""

from __future__ import annotations

import numpy as np

from trailblazer.validate import check_finite, check_greater

__all__ = ["max_relative_error", "observed_order", "richardson_extrapolate"]


def max_relative_error(result, reference, keys=("CN", "CA", "Cm")):
    """Largest error of each coefficient over alpha, relative to the reference's peak.

    Parameters
    ----------
    result, reference : mapping
        Coefficient arrays on the same alpha grid (``result["CN"]`` etc.; a
        :class:`trailblazer.aero.newtonian.Coefficients` works as ``reference``).
    keys : sequence of str
        Coefficients to compare.

    Returns
    -------
    dict
        key -> ``max |result - reference| / max |reference|``. Dividing by the peak rather than
        point by point keeps the measure finite where a coefficient crosses zero
        (CN at 0 and 180 deg, Cm at trim).
    """
    errors = {}
    for key in keys:
        value = np.asarray(result[key], dtype=float)
        ref = np.asarray(reference[key], dtype=float)
        if value.shape != ref.shape:
            raise ValueError(f"{key}: result shape {value.shape} differs from {ref.shape}")
        peak = float(np.abs(ref).max())
        if peak == 0.0:
            raise ValueError(f"{key}: the reference is zero everywhere; relative error undefined")
        errors[key] = float(np.abs(value - ref).max() / peak)
    return errors


def observed_order(resolution, error) -> float:
    """Observed order of convergence p of ``error ~ C resolution**-p``, from two or more meshes.

    p is minus the least-squares slope of log(error) against log(resolution); for two meshes
    it is ``log(e_coarse / e_fine) / log(n_fine / n_coarse)``.

    Parameters
    ----------
    resolution : array_like
        Cells per unit length of each mesh, or any number proportional to it (the vertices per
        ring ``n_around`` of a body of revolution, or the square root of the number of facets
        of a surface mesh): the inverse of the facet size h. Positive, at least two distinct
        values.
    error : array_like
        The error on each mesh, positive (a largest difference from an exact value, or from
        the finest mesh).

    Returns
    -------
    float
        p: 1 for an error proportional to h, 2 for h squared.

    Examples
    --------
    >>> round(observed_order([10, 20, 40], [0.4, 0.1, 0.025]), 12)
    2.0
    """
    n = np.asarray(resolution, dtype=float)
    e = np.asarray(error, dtype=float)
    if n.shape != e.shape or n.ndim != 1:
        raise ValueError(f"resolution {n.shape} and error {e.shape} must be 1-D and alike")
    if np.unique(n).size < 2:
        raise ValueError("observed_order needs at least two different resolutions")
    if not (np.all(np.isfinite(n)) and np.all(n > 0) and np.all(np.isfinite(e))
            and np.all(e > 0)):
        raise ValueError("resolution and error must be finite and positive")
    return -float(np.polyfit(np.log(n), np.log(e), 1)[0])

def richardson_extrapolate(coarse, fine, refinement=2.0, order=1.0):
    """Richardson extrapolation of a quantity computed on two meshes to zero facet size.

    value(h) = value(0) + c h^p gives value(0) = fine + (fine - coarse) / (r^p - 1) for the
    mesh sizes h_coarse = r h_fine (L. F. Richardson, Phil. Trans. R. Soc. A 226, 1927).

    Parameters
    ----------
    coarse, fine : float
        The quantity on the coarse and on the fine mesh.
    refinement : float
        Ratio of the facet sizes, r > 1.
    order : float
        Order of convergence p > 0 (1 for the onset angle, whose error is about half a
        facet; 2 for the integrated coefficients).

    Returns
    -------
    float
    """
    coarse = check_finite("coarse", coarse)
    fine = check_finite("fine", fine)
    r = check_greater("refinement", refinement, 1.0)
    p = check_greater("order", order, 0.0)
    return float(fine + (fine - coarse) / (r**p - 1.0))
