"""Exact Newtonian shadow of a body of revolution: the reference for every afterbody number.

The outline of a configuration (:meth:`trailblazer.geometry.shapes.Configuration.segments`) is made
of straight segments and circular arcs centred on the axis. Revolved, they are cone
frustums (cylinders), flat annuli (disks) and spherical segments, and whether the ray from
a surface point upstream (along -V_hat) meets one of them is decided in closed form: a
quadratic for a cone or a sphere, a plane crossing for an annulus, each hit then checked
against the segment's extent (:mod:`trailblazer.aero.exact_rays`, compiled loops with the
arithmetic of NumPy). No triangles, no mesh: this module shares nothing with
:mod:`trailblazer.aero.panel` and :mod:`trailblazer.geometry.raycast` but the outline, the pressure
laws
and the axes, so it is an independent check of them.

Integration
-----------
On the ring at arc length s the Newtonian pressure is
Cp = K (A + B sin(phi))^2 with A = -n_x cos(alpha), B = -n_r sin(alpha) ((n_x, n_r) the
outward meridian normal, phi the azimuth, y = r cos(phi), z = r sin(phi)) wherever the point
faces the flow and is not hidden. The lit set in phi is found by sampling ``n_phi`` azimuths
and bisecting every change of state to 1e-12 rad; over each lit arc the integrals of
(A + B sin phi)^2 and (A + B sin phi)^2 sin(phi) are taken in closed form. Along s, each
segment is integrated by adaptive Gauss-Legendre quadrature (4 nodes on a cell against 4 on
each half; a cell is split until the two agree to ``tol`` times its share of the outline's
length, or it is shorter than 2^-24 of the segment; a cell whose Gauss nodes are all unloaded
while one of its ends or its middle is loaded, or whose end values miss the cubics through
its halves' Gauss values, is split as well), which resolves the kinks, jumps and square-root
onsets where shadow edges start or stop, also when they fall between the nodes. The result
is the Newtonian integral over the exact smooth surface (not a faceted one) to about
``tol``.

Axes, signs, laws and reference quantities are those of :mod:`trailblazer.aero.panel` and
:mod:`trailblazer.aero.newtonian` (x aft from the nose tip, V_hat = (cos alpha, 0, sin alpha),
CA positive for drag at alpha = 0, Cm positive nose up about (moment_center_x, 0, 0)).
Lengths in any unit shared by the configuration, ``moment_center_x`` and ``ref_length``.
"""

from __future__ import annotations

import numba
import numpy as np

from trailblazer.aero.exact_rays import (
    RevolvedSurface,
    SurfaceSet,
    lit_points,
    sample_ring_kernel,
    sphere_hits,
)
from trailblazer.validate import check_finite, check_greater, check_range

__all__ = ["coefficients", "Reference"]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)


def _lagrange_weights(nodes, at):
    """Weights of the polynomial through ``nodes`` evaluated at ``at`` (rows: points)."""
    w = np.ones((len(at), len(nodes)))
    for j, xj in enumerate(nodes):
        for k, xk in enumerate(nodes):
            if k != j:
                w[:, j] *= (at - xk) / (xj - xk)
    return w


# The cubic through a half-cell's four Gauss values, extrapolated to the half's two ends.
_TO_ENDS = _lagrange_weights(_GAUSS_X, np.array([-1.0, 1.0]))
# A jump that falls between a half's last Gauss node and its end is invisible to both Gauss
# estimates; it shows as a misfit of the end value, which weighs on the integral over at
# most this fraction of the cell (the node-free margin, (1 - 0.861) / 4).
_END_MARGIN = 0.5 * (1.0 - _GAUSS_X[-1]) / 2.0
_MAX_DEPTH = 24          # smallest cell: 2^-24 of a segment
_BISECTIONS = 24         # azimuth of a shadow edge to 2 pi / n_phi / 2^24
_RING_BATCH = 2**19      # azimuth samples per batch of rings (memory, not accuracy)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _cell_integrals(a, b, lit, grid, cos_grid, sin_2grid, cos3_grid, edge, cos_edge,
                    sin_2edge, cos3_edge):
    """Per ring and azimuth cell, the integrals of (a + b sin phi)^2 and of it times sin phi.

    Cell j spans grid[j] .. grid[j + 1]; it is integrated where either end is lit, from the
    shadow edge on where it rises in the cell, up to the edge where it falls. The edges
    (and their cos, sin 2 phi, cos^3, computed in NumPy) are listed in row-major order of
    the cells whose two ends differ. Arithmetic of :func:`_primitives`; 0 elsewhere.
    """
    k, n_phi = lit.shape[0], lit.shape[1] - 1
    d0 = np.zeros((k, n_phi))
    d1 = np.zeros((k, n_phi))
    e = 0
    for i in range(k):
        ai, bi = a[i], b[i]
        for j in range(n_phi):
            lo_lit, hi_lit = lit[i, j], lit[i, j + 1]
            if not (lo_lit or hi_lit):
                continue
            p0, c0, s0, q0 = grid[j], cos_grid[j], sin_2grid[j], cos3_grid[j]
            p1, c1, s1, q1 = grid[j + 1], cos_grid[j + 1], sin_2grid[j + 1], cos3_grid[j + 1]
            if lo_lit != hi_lit:
                if lo_lit:
                    p1, c1, s1, q1 = edge[e], cos_edge[e], sin_2edge[e], cos3_edge[e]
                else:
                    p0, c0, s0, q0 = edge[e], cos_edge[e], sin_2edge[e], cos3_edge[e]
                e += 1
            f0a, f1a = _primitives(ai, bi, p0, c0, s0, q0)
            f0b, f1b = _primitives(ai, bi, p1, c1, s1, q1)
            d0[i, j] = f0b - f0a
            d1[i, j] = f1b - f1a
    return d0, d1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _primitives(a, b, phi, cos_phi, sin_2phi, cos3_phi):
    """Antiderivatives in phi of (a + b sin phi)^2 and (a + b sin phi)^2 sin phi.

    ``cos_phi``, ``sin_2phi`` and ``cos3_phi`` are cos(phi), sin(2 phi) and cos(phi)**3.
    """
    c = cos_phi
    half = 0.5 * phi - 0.25 * sin_2phi  # integral of sin^2
    f0 = a * a * phi - 2.0 * a * b * c + b * b * half
    f1 = -a * a * c + 2.0 * a * b * half + b * b * (-c + cos3_phi / 3.0)
    return f0, f1


def _ring_integrals(surfaces, x, r, nx, nr, ca, sa, n_phi, eps):
    """Integrals over the lit azimuths of (A + B sin phi)^2 and of it times sin phi.

    The rings are taken in batches of about :data:`_RING_BATCH` azimuth samples (each ring
    is integrated on its own, so the batches do not change the numbers; they keep the
    work arrays small).
    """
    step = max(1, _RING_BATCH // n_phi)
    if len(x) <= step:
        return _ring_batch(surfaces, x, r, nx, nr, ca, sa, n_phi, eps)
    parts = [_ring_batch(surfaces, *(v[i:i + step] for v in (x, r, nx, nr, ca, sa)), n_phi,
                         eps) for i in range(0, len(x), step)]
    return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]))


def _ring_batch(surfaces, x, r, nx, nr, ca, sa, n_phi, eps):
    """:func:`_ring_integrals` of one batch of rings."""
    a = -nx * ca
    b = -nr * sa
    # Samples include the pitch plane (phi = -90 and +90 deg, with n_phi a multiple of 4),
    # where lit and shadowed arcs of this mirror-symmetric problem are born and die.
    grid = 2.0 * np.pi * np.arange(n_phi + 1) / n_phi - 0.5 * np.pi  # last = first + 2 pi
    sin_grid, cos_grid, sin_2grid = np.sin(grid), np.cos(grid), np.sin(2.0 * grid)
    cos3_grid = cos_grid**3
    # The facing test and the rays of every sample (ring i, azimuth j) at once.
    lit, ray, surf, hz, hx = sample_ring_kernel(x, r, nx, nr, ca, sa, sin_grid[:n_phi],
                                            cos_grid[:n_phi], eps, surfaces.table,
                                            surfaces.n_sphere)
    if len(ray):
        ri, rj = np.divmod(ray, n_phi)
        hit = sphere_hits(surfaces, r[ri] * cos_grid[rj], ray, surf, hz, hx)
        lit.reshape(-1)[hit] = False
    lit = np.concatenate([lit, lit[:, :1]], axis=1)
    lo_lit, hi_lit = lit[:, :-1], lit[:, 1:]
    # Edges of the lit set: bisect every cell whose two ends differ.
    ii, jj = np.nonzero(lo_lit != hi_lit)
    lo = grid[jj].copy()
    hi = grid[jj + 1].copy()
    state_lo = lo_lit[ii, jj]
    edge_rings = x[ii], r[ii], nx[ii], nr[ii]
    edge_flow = ca[ii], sa[ii]
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        now = lit_points(surfaces, *edge_rings, mid, *edge_flow, eps)
        same = now == state_lo
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    edge = 0.5 * (lo + hi)
    cos_edge = np.cos(edge)
    # Cells phi_j .. phi_j+1, shortened to the edge where the state changes; only the cells
    # that are lit over some part are integrated.
    d0, d1 = _cell_integrals(a, b, lit, grid, cos_grid, sin_2grid, cos3_grid, edge, cos_edge,
                             np.sin(2.0 * edge), cos_edge**3)
    return d0.sum(axis=1), d1.sum(axis=1)


def _densities(surfaces, seg_id, t, ca, sa, cp_max, xm, ref_area, ref_length, n_phi, eps):
    """d(CA, CN, Cm)/dt of segments ``seg_id`` at fractions ``t``, flow (ca, 0, sa): (k, 3)."""
    x, r, nx, nr = (np.zeros(len(t)) for _ in range(4))
    peak = np.zeros(len(t))
    length = np.zeros(len(t))
    for j, surf in enumerate(surfaces):
        sel = seg_id == j
        if np.any(sel):
            x[sel], r[sel], nx[sel], nr[sel] = surf.station(t[sel])
            peak[sel] = 2.0 if surf.law == "impact" else cp_max
            length[sel] = surf.length
    i0, i1 = _ring_integrals(surfaces, x, r, nx, nr, ca, sa, n_phi, eps)
    scale = peak * r * length / ref_area
    return np.column_stack([-scale * nx * i0, -scale * nr * i1,
                            scale * i1 * ((x - xm) * nr - r * nx) / ref_length])


def _inherited(nodes, f, w):
    """Nodes and values a split cell hands to its two halves (rows: left, right, ...).

    Columns as in :func:`_integrate`: whole-cell Gauss nodes, left-half and right-half Gauss
    nodes, then t0, mid, t1; a child's centre is new (NaN: never equal to a node).
    """
    n, per = nodes.shape
    t = np.full((n, 2, per), np.nan)
    v = np.zeros((n, 2, per, 3))
    for child, (gauss, ends) in enumerate(((slice(w, 2 * w), (3 * w, 3 * w + 1)),
                                          (slice(2 * w, 3 * w), (3 * w + 1, 3 * w + 2)))):
        t[:, child, :w] = nodes[:, gauss]
        v[:, child, :w] = f[:, gauss]
        for col, src in ((3 * w, ends[0]), (3 * w + 2, ends[1])):
            t[:, child, col] = nodes[:, src]
            v[:, child, col] = f[:, src]
    return t.reshape(2 * n, per), v.reshape(2 * n, per, 3)


def _integrate(surfaces, alpha_rad, cp_max, xm, ref_area, ref_length, n_phi, tol, n_cells,
               eps):
    """Per angle and segment (CA, CN, Cm), shape (k, n_seg, 3), and the error estimates (k,).

    All angles and segments share one adaptive loop, so each refinement level is one
    vectorised pass.
    """
    n_seg = len(surfaces)
    n_alpha = len(alpha_rad)
    share = np.array([s.length for s in surfaces]) / sum(s.length for s in surfaces)
    ang = np.repeat(np.arange(n_alpha), n_seg * n_cells)
    seg = np.tile(np.repeat(np.arange(n_seg), n_cells), n_alpha)
    t0 = np.tile(np.arange(n_cells) / n_cells, n_seg * n_alpha)
    t1 = t0 + 1.0 / n_cells
    result = np.zeros((n_alpha, n_seg, 3))
    error = np.zeros(n_alpha)
    w = len(_GAUSS_W)
    per = 3 * w + 3
    # A split cell's halves inherit what its parent already evaluated: the left child's
    # Gauss nodes are the parent's left-half nodes and its ends the parent's t0 and mid
    # (likewise on the right). They are reused only where the recomputed node is bitwise the
    # same (always with dyadic cells, n_cells a power of 2), so the result does not change.
    known_t = np.full((len(seg), per), np.nan)
    known_f = np.zeros((len(seg), per, 3))
    for depth in range(_MAX_DEPTH + 1):
        mid = 0.5 * (t0 + t1)
        half = 0.5 * (t1 - t0)
        quarter = 0.5 * half
        nodes = np.concatenate([
            mid[:, None] + half[:, None] * _GAUSS_X,
            (t0 + quarter)[:, None] + quarter[:, None] * _GAUSS_X,
            (mid + quarter)[:, None] + quarter[:, None] * _GAUSS_X,
            np.column_stack([t0, mid, t1])], axis=1)
        have = known_t == nodes
        f = np.empty((len(seg), per, 3))
        f[have] = known_f[have]
        todo = ~have
        a_rep = alpha_rad[np.broadcast_to(ang[:, None], todo.shape)[todo]]
        f[todo] = _densities(surfaces, np.broadcast_to(seg[:, None], todo.shape)[todo],
                             nodes[todo], np.cos(a_rep), np.sin(a_rep), cp_max, xm, ref_area,
                             ref_length, n_phi, eps)
        whole = half[:, None] * np.einsum("k,ckq->cq", _GAUSS_W, f[:, :w])
        halves = quarter[:, None] * (np.einsum("k,ckq->cq", _GAUSS_W, f[:, w:2 * w])
                                     + np.einsum("k,ckq->cq", _GAUSS_W, f[:, 2 * w:3 * w]))
        err = np.abs(halves - whole).max(axis=1)
        # A load that starts (or stops) between the Gauss nodes is invisible to them: a cell
        # whose Gauss values all vanish while an end or its middle does not is split too.
        gauss_zero = np.all(f[:, :3 * w] == 0.0, axis=(1, 2))
        ends_zero = np.all(f[:, 3 * w:] == 0.0, axis=(1, 2))
        hidden_onset = gauss_zero & ~ends_zero
        # ... and so is a jump between a half's outer Gauss nodes and its ends: compare the
        # values at t0, mid, t1 with the cubics through each half's Gauss values.
        left = np.einsum("ek,ckq->ceq", _TO_ENDS, f[:, w:2 * w])
        right = np.einsum("ek,ckq->ceq", _TO_ENDS, f[:, 2 * w:3 * w])
        misfit = np.max(np.abs(np.stack([left[:, 0] - f[:, 3 * w], left[:, 1] - f[:, 3 * w + 1],
                                         right[:, 0] - f[:, 3 * w + 1],
                                         right[:, 1] - f[:, 3 * w + 2]], axis=1)), axis=(1, 2))
        err = np.maximum(err, misfit * _END_MARGIN * (t1 - t0))
        done = ((err <= tol * (t1 - t0) * share[seg]) & ~hidden_onset) | (depth == _MAX_DEPTH)
        np.add.at(result, (ang[done], seg[done]), halves[done])
        np.add.at(error, ang[done], err[done])
        if np.all(done):
            break
        keep = ~done
        ang, seg, t0, t1 = (np.repeat(ang[keep], 2), np.repeat(seg[keep], 2),
                            np.column_stack([t0[keep], mid[keep]]).ravel(),
                            np.column_stack([mid[keep], t1[keep]]).ravel())
        known_t, known_f = _inherited(nodes[keep], f[keep], w)
    return result, error


def coefficients(config, alpha_deg, cp_max, moment_center_x, ref_area, ref_length, *,
                 n_phi=192, tol=1e-6, n_cells=8):
    """Newtonian CN, CA, Cm of a configuration of revolution with its exact shadow.

    Parameters
    ----------
    config : trailblazer.geometry.shapes.Configuration or sequence of
    trailblazer.geometry.shapes.Segment
        Closed outline of straight segments and arcs centred on the axis, from the nose to
        the aft axis with the solid on the right
        (:meth:`~trailblazer.geometry.shapes.Configuration.segments`).
    alpha_deg : float or array_like
        Angle(s) of attack, deg, in [0, 180].
    cp_max : float
        Cp,max of the modified Newtonian law (``"modified"`` segments), in (0, 2].
    moment_center_x : float
        Moment centre on the axis, length unit of the configuration.
    ref_area, ref_length : float
        Reference area and length (> 0).
    n_phi : int
        Azimuths sampled per ring before the edges of the lit set are bisected, a multiple
        of 4 and >= 16; the samples include the pitch plane. A lit or shadowed arc narrower
        than 2 pi / n_phi that does not contain a sample is missed; such arcs are born in
        the pitch plane (mirror symmetry) unless they come in pairs.
    tol : float
        Target absolute error of each coefficient (> 0).
    n_cells : int
        Initial Gauss cells per segment (>= 1).

    Returns
    -------
    dict
        ``"alpha_deg"``, ``"CN"``, ``"CA"``, ``"Cm"`` (arrays, or floats for a scalar
        angle), ``"error_estimate"`` (sum of the accepted cells' quadrature error
        estimates, the largest over the coefficients, per angle) and ``"components"``:
        name -> {``"CN"``, ``"CA"``, ``"Cm"``}.
    """
    cp_max = check_range("cp_max", cp_max, 1e-12, 2.0)
    xm = check_finite("moment_center_x", moment_center_x)
    ref_area = check_greater("ref_area", ref_area, 0.0)
    ref_length = check_greater("ref_length", ref_length, 0.0)
    tol = check_greater("tol", tol, 0.0)
    if int(n_phi) != n_phi or n_phi < 16 or n_phi % 4:
        raise ValueError(f"n_phi must be a multiple of 4 and >= 16, got {n_phi!r}")
    if int(n_cells) != n_cells or n_cells < 1:
        raise ValueError(f"n_cells must be an integer >= 1, got {n_cells!r}")
    scalar = np.ndim(alpha_deg) == 0
    alpha = np.atleast_1d(check_range("alpha_deg", alpha_deg, 0.0, 180.0, unit="deg"))
    segments = list(config.segments()) if hasattr(config, "segments") else list(config)
    if not segments:
        raise ValueError("config must be a Configuration or a non-empty list of Segments")
    corners = np.array([s.start for s in segments] + [s.end for s in segments], dtype=float)
    eps = 1e-9 * float(np.ptp(corners, axis=0).max() or 1.0)
    surfaces = SurfaceSet([RevolvedSurface(s) for s in segments], eps)
    per_seg, errors = _integrate(surfaces, np.radians(alpha), cp_max, xm, ref_area,
                                 ref_length, int(n_phi), tol, int(n_cells), eps)

    def pick(v):
        return float(v[0]) if scalar else v

    total = per_seg.sum(axis=1)
    out = {"alpha_deg": pick(alpha), "CA": pick(total[:, 0]), "CN": pick(total[:, 1]),
           "Cm": pick(total[:, 2]), "error_estimate": pick(errors)}
    comps = {}
    for name in sorted({s.component for s in surfaces}):
        sel = np.array([s.component == name for s in surfaces])
        part = per_seg[:, sel].sum(axis=1)
        comps[name] = {"CA": pick(part[:, 0]), "CN": pick(part[:, 1]), "Cm": pick(part[:, 2])}
    out["components"] = comps
    return out


class Reference:
    """:func:`coefficients` of one configuration as a function of alpha, remembered per angle.

    A search (maximum, trim, the same angles for several coefficients) asks for the same
    angle more than once; each angle is integrated once per instance, the missing angles of
    a call in one batch. Every angle is integrated independently of the others in a batch,
    so a remembered value is bitwise the value a fresh call would give. The memory lives
    in the instance only (nothing is kept between runs).

    Parameters
    ----------
    config, cp_max, moment_center_x, ref_area, ref_length, **settings
        As for :func:`coefficients` (``n_phi``, ``tol``, ``n_cells``).
    """

    _KEYS = ("CN", "CA", "Cm", "error_estimate")

    def __init__(self, config, cp_max, moment_center_x, ref_area, ref_length, **settings):
        self._args = (config, cp_max, moment_center_x, ref_area, ref_length)
        self._settings = dict(settings)
        self._known: dict[float, tuple] = {}

    def __call__(self, alpha_deg) -> dict:
        """``"alpha_deg"``, ``"CN"``, ``"CA"``, ``"Cm"``, ``"error_estimate"`` (arrays).

        The angles, deg in [0, 180], as a 1-D array (a scalar gives arrays of one).
        """
        alpha = np.atleast_1d(np.asarray(alpha_deg, dtype=float))
        if alpha.ndim != 1:
            raise ValueError(f"alpha_deg must be a scalar or 1-D, got shape {alpha.shape}")
        missing = list(dict.fromkeys(float(a) for a in alpha if float(a) not in self._known))
        if missing:
            config, *rest = self._args
            r = coefficients(config, np.array(missing), *rest, **self._settings)
            for i, a in enumerate(missing):
                self._known[a] = tuple(float(r[k][i]) for k in self._KEYS)
        rows = np.array([self._known[float(a)] for a in alpha]).reshape(len(alpha), 4)
        out = {"alpha_deg": alpha}
        out.update({k: rows[:, j] for j, k in enumerate(self._KEYS)})
        return out
