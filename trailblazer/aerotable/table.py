"""The coefficient table of a body file: exact shadow and panel values, or a mesh's six.

Body of revolution: for each angle of attack, the exact-shadow integral
(:func:`trailblazer.aero.exact_shadow.coefficients`, when every surface kind's law is a
``K sin^2`` law with the Newtonian shadow; otherwise its columns are empty) and the panel
method on the revolved mesh (:func:`trailblazer.aero.panel.coefficients` with the body
file's :class:`~trailblazer.aero.pressure_laws.LawSet`), with the panel's estimated
discretisation error: the panel's facet error falls as the square of the facet size
(:mod:`trailblazer.aero.shadow`), so the error of the fine mesh is estimated as
|fine - coarse| / (2^2 - 1) from the mesh of half the counts (Richardson,
:func:`trailblazer.aero.convergence.richardson_extrapolate`).

Mesh: the six panel coefficients at every (alpha, beta) (:mod:`trailblazer.aero.attitude`).

The centre of pressure is the point on the axis where the normal force gives the pitching
moment, x_cp = x_m - Cm l / CN (empty where |CN| < 1e-9, at 0 and 180 deg).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from trailblazer.aero import attitude, exact_shadow, panel
from trailblazer.aero.pressure_laws import BODY_COMPONENTS, KINDS
from trailblazer.executors import run_tasks
from trailblazer.geometry.mesh import revolve
from trailblazer.geometry.shapes import Segment

__all__ = ["coefficient_table", "header_lines", "write_table", "exact_available",
           "segment_kind", "nearest_finite"]

_KEYS = ("CN", "CA", "Cm")
_CN_ZERO = 1e-9


def segment_kind(segment: Segment) -> str:
    """Surface kind of an outline segment, as :func:`~trailblazer.aero.pressure_laws.panel_kinds`
    gives its faces (the chord's outward normal decides nose against flat)."""
    dr = segment.end[1] - segment.start[1]
    forward = -dr < 0.0          # outward normal (solid on the right) is (-dr, dx)
    if segment.component in BODY_COMPONENTS:
        if segment.law == "impact":
            return "frustum"
        return "nose" if forward else "flat"
    return "afterbody_frustum" if segment.law == "impact" else "afterbody_flat"


def exact_available(laws, segments) -> bool:
    """True if every segment's kind has a ``K sin^2`` law with the Newtonian shadow."""
    return all(laws.is_newtonian(segment_kind(s)) for s in segments)


def _exact_segments(laws, segments):
    """The outline with each segment's law replaced by its kind's windward law."""
    return [Segment(s.kind, s.start, s.end, laws.law(segment_kind(s)).windward, s.component,
                    s.center) for s in segments]


def _xcp(spec, cn, cm):
    cn = np.asarray(cn, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = spec.moment_center[0] - np.asarray(cm) * spec.ref_length / cn
    return np.where(np.abs(cn) < _CN_ZERO, np.nan, x)


def _chunks(values, workers):
    """``values`` in about 2 ``workers`` contiguous pieces (one piece for one worker)."""
    values = np.asarray(values, dtype=float)
    pieces = 1 if workers == 1 else min(len(values), 2 * workers)
    return [c for c in np.array_split(values, pieces) if len(c)]


def _revolution_task(kind, spec, alpha):
    """One piece of a body of revolution's sweep: ``"exact"``, ``"fine"`` or ``"coarse"``."""
    reference = (spec.moment_center[0], spec.ref_area, spec.ref_length)
    if kind == "exact":
        r = exact_shadow.coefficients(_exact_segments(spec.laws, spec.body.segments()), alpha,
                                      spec.laws.cp_max, *reference)
        return {k: np.atleast_1d(r[k]) for k in (*_KEYS, "error_estimate")}
    counts = (spec.n_around, spec.n_along) if kind == "fine" else \
        (spec.n_around // 2, spec.n_along // 2)
    r = panel.coefficients(revolve(spec.body, *counts), alpha, None, *reference,
                           laws=spec.laws)
    return {k: np.atleast_1d(r[k]) for k in _KEYS}


def _joined(parts):
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def _revolution_table(spec, workers, scheduler):
    alpha = np.asarray(spec.alpha_deg, dtype=float)
    segments = spec.body.segments()
    kinds = ["fine", "coarse"]
    exact_ok = exact_available(spec.laws, segments)
    if exact_ok:
        kinds.insert(0, "exact")
    chunks = _chunks(alpha, workers)
    tasks = [(kind, spec, chunk) for kind in kinds for chunk in chunks]
    results = run_tasks(_revolution_task, tasks, workers=workers, scheduler=scheduler)
    by_kind = {kind: _joined(results[i * len(chunks):(i + 1) * len(chunks)])
               for i, kind in enumerate(kinds)}
    columns = {"alpha_deg": alpha}
    info = {}
    if exact_ok:
        exact = by_kind["exact"]
        for key in _KEYS:
            columns[f"{key}_exact"] = exact[key]
        columns[f"xcp_exact_{spec.unit}"] = _xcp(spec, exact["CN"], exact["Cm"])
        columns["exact_error_estimate"] = exact["error_estimate"]
    else:
        for key in (*_KEYS, f"xcp_exact_{spec.unit}", "exact_error_estimate"):
            columns[key] = np.full(len(alpha), np.nan)
        info["exact"] = (f"not available: law set {spec.laws.name!r} is not a K sin^2 law "
                         "with the Newtonian shadow on every surface")
    fine, coarse = by_kind["fine"], by_kind["coarse"]
    for key in _KEYS:
        columns[f"{key}_panel"] = fine[key]
    columns[f"xcp_panel_{spec.unit}"] = _xcp(spec, fine["CN"], fine["Cm"])
    for key in _KEYS:
        columns[f"{key}_panel_error"] = np.abs(fine[key] - coarse[key]) / 3.0
    n_fine = len(revolve(spec.body, spec.n_around, spec.n_along).faces)
    n_coarse = len(revolve(spec.body, spec.n_around // 2, spec.n_along // 2).faces)
    info["mesh"] = (f"revolved outline, {spec.n_around} around x {spec.n_along} along, "
                    f"{n_fine} faces; error estimate from {spec.n_around // 2} x "
                    f"{spec.n_along // 2} ({n_coarse} faces)")
    return pd.DataFrame(columns), info


def _mesh_task(spec, alpha, beta):
    """One piece of a mesh's sweep: the attitude panel method at (alpha, beta) pairs."""
    return attitude.coefficients(spec.mesh, alpha, beta, spec.laws, spec.moment_center,
                                 spec.ref_area, spec.ref_length)


def _mesh_table(spec, workers, scheduler):
    alpha, beta = np.meshgrid(np.asarray(spec.alpha_deg, dtype=float),
                              np.asarray(spec.beta_deg, dtype=float), indexing="ij")
    index = _chunks(np.arange(alpha.size), workers)
    tasks = [(spec, alpha.ravel()[i.astype(int)], beta.ravel()[i.astype(int)]) for i in index]
    result = _joined(run_tasks(_mesh_task, tasks, workers=workers, scheduler=scheduler))
    columns = {"alpha_deg": result["alpha_deg"], "beta_deg": result["beta_deg"]}
    for key in ("CN", "CA", "Cm", "CY", "Cn", "Cl"):
        columns[key] = result[key]
    columns[f"xcp_{spec.unit}"] = _xcp(spec, result["CN"], result["Cm"])
    columns["wetted_fraction"] = result["wetted_fraction"]
    info = {"mesh": f"{spec.mesh_path.name}, {len(spec.mesh.faces)} faces, "
                    f"{len(spec.mesh.vertices)} vertices"}
    return pd.DataFrame(columns), info


def coefficient_table(spec, *, workers=1, scheduler=None):
    """The table of a :class:`~trailblazer.aerotable.bodyfile.BodySpec` and notes on it.

    Parameters
    ----------
    spec : trailblazer.aerotable.bodyfile.BodySpec
    workers : int
        Local processes for the sweep (>= 1; 1: in this process). The angles are split in
        contiguous pieces, each computed independently (:func:`trailblazer.executors.run_tasks`).
    scheduler : str, optional
        Dask scheduler address: the pieces run on that cluster instead.

    Returns
    -------
    table : pandas.DataFrame
        Body of revolution: ``alpha_deg``; ``CN_exact``, ``CA_exact``, ``Cm_exact``,
        ``xcp_exact_<unit>``, ``exact_error_estimate``; ``CN_panel``, ``CA_panel``,
        ``Cm_panel``, ``xcp_panel_<unit>``; ``CN_panel_error``, ``CA_panel_error``,
        ``Cm_panel_error``. Mesh: ``alpha_deg``, ``beta_deg``, ``CN``, ``CA``, ``Cm``,
        ``CY``, ``Cn``, ``Cl``, ``xcp_<unit>``, ``wetted_fraction``. Coefficients are
        dimensionless, referred to the body file's area and length; signs as in
        :mod:`trailblazer.aero` (and :mod:`trailblazer.aero.attitude` for the lateral ones).
    info : dict
        ``"mesh"`` (and ``"exact"`` when the exact shadow does not apply): text for the
        file's header.
    """
    if spec.is_mesh:
        return _mesh_table(spec, workers, scheduler)
    return _revolution_table(spec, workers, scheduler)


def header_lines(spec, info) -> list[str]:
    """The ``# key: value`` lines that say how the table was made."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        package = version("trailblazer")
    except PackageNotFoundError:
        package = "unknown"
    laws = spec.laws
    u = spec.unit
    flow = f"M = {laws.mach:g}, " + (f"gas {spec.gas} (gamma = {laws.gamma:.6g})"
                                     if spec.gas != "gamma" else f"gamma = {laws.gamma:.6g}")
    centre = ", ".join(f"{c:.6g}" for c in spec.moment_center)
    lines = [
        "trailblazer aero table (python -m trailblazer aero)",
        f"body: {spec.name} ({spec.source}), sha256 {spec.digest}",
        f"flow: {flow}, Cp,max = {laws.cp_max:.6f}",
        f"law set: {laws.name} (detached: {laws.detached}); "
        + "; ".join(f"{k} {v}" for k, v in laws.describe().items() if k in KINDS),
        f"mesh: {info['mesh']}",
    ]
    if "exact" in info:
        lines.append(f"exact shadow: {info['exact']}")
    lines += [
        f"reference: area {spec.ref_area:.6g} {u}^2, length {spec.ref_length:.6g} {u}, "
        f"moment centre ({centre}) {u}",
        "axes: x aft from the nose tip, z up; CA positive aft, CN positive up, Cm positive "
        "nose up; CY along y = z x x, Cl and Cn in flight-mechanics signs",
        "columns: angles in deg, coefficients dimensionless, lengths in " + u,
        f"package: trailblazer {package}",
    ]
    return [f"# {line}" for line in lines]


def write_table(table, lines, output_path) -> None:
    """Write the header lines and the CSV atomically (a temporary file, then os.replace)."""
    out = Path(output_path)
    if out.exists() and not out.is_file():
        with open(out, "w", newline="") as stream:
            stream.write("\n".join(lines) + "\n")
            table.to_csv(stream, index=False, float_format="%.10g", na_rep="")
        return
    handle, name = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    try:
        with os.fdopen(handle, "w", newline="") as stream:
            stream.write("\n".join(lines) + "\n")
            table.to_csv(stream, index=False, float_format="%.10g", na_rep="")
        os.chmod(name, 0o666 & ~_umask())
        os.replace(name, out)
    except BaseException:
        Path(name).unlink(missing_ok=True)
        raise


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def nearest_finite(values):
    """``values`` with each NaN replaced by the nearest finite value (ties: the earlier)."""
    values = np.asarray(values, dtype=float)
    good = np.nonzero(np.isfinite(values))[0]
    if len(good) == 0:
        raise ValueError("no finite value to fill from")
    out = values.copy()
    for i in np.nonzero(~np.isfinite(values))[0]:
        out[i] = values[good[np.argmin(np.abs(good - i))]]
    return out

