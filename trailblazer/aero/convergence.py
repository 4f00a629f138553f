"""Convergence of a discretised result: largest relative error and Richardson extrapolation."""

from __future__ import annotations

import numpy as np

from trailblazer.validate import check_finite, check_greater

__all__ = ["max_relative_error", "richardson_extrapolate"]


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
