"""A body of revolution described as a list of pieces from the nose to the base.

Each piece continues the outline from where the previous one ended, in the (x, r) half
plane of :mod:`trailblazer.geometry.shapes` (nose tip at x = 0, x aft, r from the axis), and
becomes one or more :class:`~trailblazer.geometry.shapes.Segment` objects: straight lines
and circular arcs centred on the axis, the shapes the panel mesh
(:func:`trailblazer.geometry.mesh.revolve`) and the exact shadow
(:mod:`trailblazer.aero.exact_shadow`) both take. Lengths are in any one unit.

Pieces (:data:`PIECE_KEYS` lists the keys of each; "one of" keys exclude each other):

- ``sphere_nose``: spherical cap from the nose tip, ``radius`` and one of
  ``tangent_half_angle_deg`` (ends where its surface meets a cone of that half angle
  tangentially: x = R (1 - sin theta), r = R cos theta; 0 gives a hemisphere) or
  ``end_radius`` (<= ``radius``; a capsule's heat shield). First piece only.
- ``flat_nose``: flat disk of ``radius`` at the nose (a flat-faced cylinder). First only.
- ``cone``, ``flare``: straight frustum (a ``cone`` as the first piece starts at the sharp
  tip), two of ``length`` (axial, > 0), ``end_radius``
  (>= 0) and ``half_angle_deg`` (in (-90, 90), positive when the radius grows aft).
- ``cylinder``: ``length`` (> 0) at the current radius.
- ``flat_base``: flat face at the current station to ``end_radius`` (default 0, the axis;
  a value above the current radius makes a forward-facing step).
- ``sphere_base``: convex spherical cap of ``radius`` (>= the current radius) centred on
  the axis, closing the body on the axis (a capsule's aft cover).
- ``nozzle``: protruding nozzle (as :class:`~trailblazer.geometry.shapes.Nozzle`): a base
  annulus down to ``root_radius``, a frustum ``length`` aft to ``exit_radius``, a flat
  exit face to the axis.
- ``recessed_nozzle``: a base annulus down to ``lip_radius``, a wall ``depth`` forward into
  the body to ``bottom_radius`` (default ``lip_radius``), a flat bottom to the axis.
- ``skirt``: flared skirt around the base (as :class:`~trailblazer.geometry.shapes.FlaredSkirt`):
  a base annulus to ``root_radius``, the outer wall ``length`` aft to ``lip_radius``, the lip
  face (``wall_thickness`` normal to the wall) and the inner wall back to the base.

Every straight piece but the first may give ``start_radius``: it must equal the radius
where the previous piece ended (a check that the drawing's pieces join). The outline must
end on the axis. Laws and components follow :class:`~trailblazer.geometry.shapes.Configuration`:
``"impact"`` on frustums (``cone``), ``"modified"`` on spheres and flat faces (``nose``,
``base``); afterbody walls are ``nozzle`` and ``antenna``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from trailblazer.geometry.shapes import Segment

__all__ = ["PIECE_KEYS", "PieceError", "PieceBody", "outline"]

#: Allowed keys per piece kind (lengths without unit; the body file adds the unit).
PIECE_KEYS = {
    "sphere_nose": ("radius", "tangent_half_angle_deg", "end_radius"),
    "flat_nose": ("radius",),
    "cone": ("length", "end_radius", "half_angle_deg", "start_radius"),
    "flare": ("length", "end_radius", "half_angle_deg", "start_radius"),
    "cylinder": ("length", "start_radius"),
    "flat_base": ("end_radius", "start_radius"),
    "sphere_base": ("radius", "start_radius"),
    "nozzle": ("root_radius", "length", "exit_radius", "start_radius"),
    "recessed_nozzle": ("lip_radius", "depth", "bottom_radius", "start_radius"),
    "skirt": ("root_radius", "lip_radius", "length", "wall_thickness", "start_radius"),
}
#: Keys that are lengths (the rest are angles in deg).
LENGTH_KEYS = frozenset(k for keys in PIECE_KEYS.values() for k in keys
                        if not k.endswith("_deg"))

_NOSES = ("sphere_nose", "flat_nose")
_FIRST = _NOSES + ("cone",)


class PieceError(ValueError):
    """A piece that cannot be built; ``index`` and ``key`` say which piece and value."""

    def __init__(self, index, key, problem):
        super().__init__(f"piece {index} key {key!r}: {problem}")
        self.index, self.key, self.problem = index, key, problem


@dataclass(frozen=True)
class PieceBody:
    """A closed outline of revolution built from pieces; takes the place of a Configuration.

    Attributes
    ----------
    pieces : tuple of (str, dict)
        ``(kind, {key: value})`` from the nose to the base.
    """

    pieces: tuple

    def __post_init__(self):
        outline(self.pieces)        # fail early with the piece and key

    def segments(self) -> list[Segment]:
        """Closed outline from the nose tip to the aft axis, solid on the right."""
        return outline(self.pieces)

    @property
    def overall_length(self) -> float:
        """Axial extent of the outline (nose tip to the aftmost point)."""
        xs = [p[0] for s in self.segments() for p in (s.start, s.end)]
        return max(xs) - min(xs)

    @property
    def max_radius(self) -> float:
        """Largest radius of the outline (a corner or an arc's widest point)."""
        best = 0.0
        for s in self.segments():
            best = max(best, s.start[1], s.end[1])
            if s.kind == "arc":
                best = max(best, float(s.points(256)[:, 1].max()))
        return best


def _need(index, kind, values, key):
    if key not in values:
        raise PieceError(index, key, f"missing (a {kind} needs {PIECE_KEYS[kind]})")
    return float(values[key])


def _positive(index, values, key, allow_zero=False):
    value = float(values[key])
    if value < 0.0 or (value == 0.0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise PieceError(index, key, f"must be {bound}, got {value}")
    return value


def _frustum(index, kind, values, x0, r0):
    """End point of a cone/flare from two of length, end_radius, half_angle_deg."""
    given = [k for k in ("length", "end_radius", "half_angle_deg") if k in values]
    if len(given) != 2:
        raise PieceError(index, given[-1] if given else "length",
                         f"a {kind} needs exactly two of length, end_radius, half_angle_deg, "
                         f"got {given}")
    if "half_angle_deg" in values:
        angle = float(values["half_angle_deg"])
        if not -90.0 < angle < 90.0:
            raise PieceError(index, "half_angle_deg", f"must be in (-90, 90) deg, got {angle}")
        slope = math.tan(math.radians(angle))
    if "length" in values:
        length = _positive(index, values, "length")
        end = r0 + slope * length if "half_angle_deg" in values else \
            _positive(index, values, "end_radius", allow_zero=True)
        if end < 0.0:
            raise PieceError(index, "length", f"{length} at {values['half_angle_deg']} deg "
                             f"takes the radius {r0:.6g} through the axis")
        return x0 + length, end
    end = _positive(index, values, "end_radius", allow_zero=True)
    if slope == 0.0 or (end - r0) / slope <= 0.0:
        nose = " (the nose is larger than the base)" if index == 1 else ""
        raise PieceError(index, "end_radius", f"{end:.6g} cannot be reached from the radius "
                         f"{r0:.6g} where the piece starts at a half angle of "
                         f"{values['half_angle_deg']} deg{nose}")
    return x0 + (end - r0) / slope, end


def _nose(index, kind, values):
    """Segments of a nose piece, which starts at the tip (0, 0)."""
    radius = _positive(index, values, "radius")
    if kind == "flat_nose":
        return [Segment("line", (0.0, 0.0), (0.0, radius), "modified", "nose")]
    has_angle, has_end = "tangent_half_angle_deg" in values, "end_radius" in values
    if has_angle == has_end:
        raise PieceError(index, "tangent_half_angle_deg", "give exactly one of "
                         "tangent_half_angle_deg or end_radius")
    if has_angle:
        theta = float(values["tangent_half_angle_deg"])
        if not 0.0 <= theta < 90.0:
            raise PieceError(index, "tangent_half_angle_deg", f"must be in [0, 90) deg, got "
                             f"{theta}")
        t = math.radians(theta)
        end = (radius * (1.0 - math.sin(t)), radius * math.cos(t))
    else:
        r_end = _positive(index, values, "end_radius")
        if r_end > radius:
            raise PieceError(index, "end_radius", f"{r_end:.6g} exceeds the sphere radius "
                             f"{radius:.6g}; a cap cannot be wider than its sphere")
        end = (radius - math.sqrt(radius * radius - r_end * r_end), r_end)
    return [Segment("arc", (0.0, 0.0), end, "modified", "nose", center=(radius, 0.0))]


def _piece(index, kind, values, here, scale):
    """Segments of one piece that starts at ``here`` = (x0, r0)."""
    x0, r0 = here
    if "start_radius" in values:
        start = float(values["start_radius"])
        if abs(start - r0) > 1e-9 * scale:
            raise PieceError(index, "start_radius", f"{start:.9g} does not join the previous "
                             f"piece, which ends at radius {r0:.9g}")
    if kind in ("cone", "flare"):
        return [Segment("line", here, _frustum(index, kind, values, x0, r0), "impact", "cone")]
    if kind == "cylinder":
        return [Segment("line", here, (x0 + _positive(index, values, "length"), r0),
                        "impact", "cone")]
    if kind == "flat_base":
        end = _positive(index, values, "end_radius", allow_zero=True) \
            if "end_radius" in values else 0.0
        if end == r0:
            raise PieceError(index, "end_radius", f"equals the current radius {r0:.6g}: a flat "
                             "face needs two different radii")
        return [Segment("line", here, (x0, end), "modified", "base")]
    if kind == "sphere_base":
        radius = _positive(index, values, "radius")
        if radius < r0:
            raise PieceError(index, "radius", f"{radius:.6g} is below the body radius "
                             f"{r0:.6g} where the base starts; the cap cannot close it")
        xc = x0 - math.sqrt(radius * radius - r0 * r0)
        return [Segment("arc", here, (xc + radius, 0.0), "modified", "base", center=(xc, 0.0))]
    if kind == "nozzle":
        root = _inside(index, values, "root_radius", r0)
        length = _positive(index, values, "length")
        exit_r = _positive(index, values, "exit_radius")
        segs = [Segment("line", here, (x0, root), "modified", "base")] if root < r0 else []
        return segs + [Segment("line", (x0, root), (x0 + length, exit_r), "impact", "nozzle"),
                       Segment("line", (x0 + length, exit_r), (x0 + length, 0.0), "modified",
                               "nozzle")]
    if kind == "recessed_nozzle":
        lip = _inside(index, values, "lip_radius", r0)
        depth = _positive(index, values, "depth")
        bottom = _positive(index, values, "bottom_radius") if "bottom_radius" in values else lip
        segs = [Segment("line", here, (x0, lip), "modified", "base")] if lip < r0 else []
        return segs + [
                Segment("line", (x0, lip), (x0 - depth, bottom), "impact", "nozzle"),
                Segment("line", (x0 - depth, bottom), (x0 - depth, 0.0), "modified", "nozzle")]
    if kind == "skirt":
        root = _inside(index, values, "root_radius", r0)
        lip = _positive(index, values, "lip_radius")
        length = _positive(index, values, "length")
        thickness = _positive(index, values, "wall_thickness")
        flare = math.atan2(lip - root, length)
        shift = thickness / math.cos(flare)
        inner_root, inner_lip = root - shift, lip - shift
        if min(inner_root, inner_lip) <= 0.0:
            raise PieceError(index, "wall_thickness", f"{thickness:.6g} leaves no inner radius "
                             f"(root {root:.6g}, lip {lip:.6g})")
        x_lip = x0 + length
        segs = [Segment("line", here, (x0, root), "modified", "base")] if root < r0 else []
        return segs + [
                Segment("line", (x0, root), (x_lip, lip), "impact", "antenna"),
                Segment("line", (x_lip, lip), (x_lip, inner_lip), "modified", "antenna"),
                Segment("line", (x_lip, inner_lip), (x0, inner_root), "impact", "antenna")]
    raise PieceError(index, "kind", f"must be one of {sorted(PIECE_KEYS)}, got {kind!r}")


def _inside(index, values, key, r0):
    value = _positive(index, values, key)
    if value > r0:
        raise PieceError(index, key, f"{value:.6g} exceeds the body radius {r0:.6g} where the "
                         "piece starts")
    return value


def outline(pieces) -> list[Segment]:
    """Segments of a body given as pieces; see the module docstring for kinds and keys.

    Parameters
    ----------
    pieces : sequence of (str, mapping)
        ``(kind, {key: float})`` from the nose to the base, lengths in one unit.

    Returns
    -------
    list of trailblazer.geometry.shapes.Segment
        Closed outline from the nose tip (0, 0) to the aft axis, solid on the right.

    Raises
    ------
    PieceError
        (a ValueError) naming the piece index (from 0), the key and the problem: an unknown
        kind or key, a missing or out-of-range value, a piece that does not join the previous
        one, a nose wider than the base, an outline that does not end on the axis.
    """
    pieces = list(pieces)
    if not pieces:
        raise PieceError(0, "kind", "a body needs at least a nose and a base piece")
    scale = 0.0
    for index, (kind, values) in enumerate(pieces):
        if kind not in PIECE_KEYS:
            raise PieceError(index, "kind", f"must be one of {sorted(PIECE_KEYS)}, got {kind!r}")
        for key, value in values.items():
            if key not in PIECE_KEYS[kind]:
                raise PieceError(index, key, f"unknown key for a {kind} (allowed: "
                                 f"{PIECE_KEYS[kind]})")
            if not math.isfinite(float(value)):
                raise PieceError(index, key, f"must be finite, got {value}")
            if key in LENGTH_KEYS:
                scale = max(scale, abs(float(value)))
        if (kind in _NOSES and index > 0) or (index == 0 and kind not in _FIRST):
            raise PieceError(index, "kind", f"the first piece must be one of {_FIRST}, and "
                             f"{_NOSES} only the first, got {kind!r}")
    if pieces[0][0] == "cone":
        segments = _piece(0, "cone", pieces[0][1], (0.0, 0.0), scale)
    else:
        segments = _nose(0, *pieces[0])
    for index, (kind, values) in enumerate(pieces[1:], start=1):
        here = segments[-1].end
        if here[1] == 0.0:
            raise PieceError(index, "kind", f"the outline is already closed on the axis at "
                             f"x = {here[0]:.6g}; no piece may follow")
        for seg in _piece(index, kind, values, here, scale):
            segments.append(seg)
    end = segments[-1].end
    if end[1] != 0.0:
        raise PieceError(len(pieces) - 1, "kind", f"the outline ends at radius {end[1]:.6g}, "
                         "not on the axis; close it with flat_base, sphere_base or a nozzle")
    return segments
