"""Body files (TOML): a body of revolution or a closed mesh, its flow, laws, angles, reference.

A body file is read with the scenario files' machinery (:class:`trailblazer.tomlfile.TableReader`):
typed values, ranges, unknown keys rejected, and every error a :class:`BodyFileError` naming
the file, the dotted key and the allowed range. Tables:

``[body]``
    ``name`` (required), ``description``, ``source``; then either ``[[body.piece]]``
    tables from the nose to the base (``kind`` and the keys of
    :data:`trailblazer.geometry.pieces.PIECE_KEYS`, lengths with the file's unit in the
    name: ``radius_m``, ``length_in``) or
    ``mesh = "file.stl"`` (also ``.obj``, ``.ply``; relative to the body file; coordinates in
    the file's unit, body axes x aft from the nose tip, z up) with optional
    ``mesh_law = "modified"`` or ``"impact"`` (the Newtonian label of its faces).
``[flow]``
    ``mach`` (in (1, 100]) and ``gas`` (:data:`GASES`) or ``gamma`` (in (1, 5/3]);
    ``laws``: one of the seven named law sets (:data:`trailblazer.aero.pressure_laws.PRESETS`,
    default ``"modified"``); ``detached``: ``"bridge"`` or ``"modified"``.
``[angles]``
    ``alpha_deg``: a list increasing within [0, 180], or ``alpha_step_deg`` with
    ``alpha_start_deg`` (0) and ``alpha_stop_deg`` (180); ``beta_deg``: sideslip list within
    [-90, 90] (meshes only, default [0]).
``[reference]``
    ``area_<unit>2`` and ``length_<unit>`` (default for a body of revolution: the largest
    cross-section pi r_max^2 and diameter 2 r_max; required for a mesh); moment centre
    ``moment_center_x_<unit>`` on the axis (revolution, default 0) or
    ``moment_center_<unit> = [x, y, z]`` (mesh, default the origin).
``[panel]`` (optional, bodies of revolution)
    ``n_around`` (in [8, 720], even) and ``n_along`` (in [4, 720], even): the revolved panel
    mesh; the estimate of its discretisation error uses the mesh of half those counts.

One length unit per file (:data:`LENGTH_UNITS`), named in the keys.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

from trailblazer.aero.pressure_laws import DETACHED_RULES, PRESETS, LawSet
from trailblazer.geometry.pieces import LENGTH_KEYS, PIECE_KEYS, PieceBody, PieceError
from trailblazer.tomlfile import TableReader, read_toml
from trailblazer.units import FT, IN

__all__ = ["BodyFileError", "BodySpec", "GASES", "LENGTH_UNITS", "load_body_file",
           "parse_body"]

#: Length units a body file may use (key suffix -> metres per unit).
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "ft": FT, "in": IN}
#: Test gases by name -> ratio of specific heats (calorically perfect).
GASES = {"air": 1.4, "nitrogen": 1.4, "helium": 5.0 / 3.0, "argon": 5.0 / 3.0}
MESH_SUFFIXES = (".stl", ".obj", ".ply")
_UNIT_KEY = re.compile(r"_(m|cm|mm|ft|in)2?$")


class BodyFileError(ValueError):
    """A malformed body file; the message names the file, the key and the problem."""


class _Reader(TableReader):
    error = BodyFileError


@dataclass(frozen=True)
class BodySpec:
    """A parsed body file.

    Attributes
    ----------
    name : str
    unit : str
        Length unit of the file (:data:`LENGTH_UNITS`).
    body : PieceBody or None
        The body of revolution, or None for a mesh.
    mesh : trailblazer.geometry.mesh.TriMesh or None
        The checked closed mesh, or None.
    mesh_path : pathlib.Path or None
    laws : trailblazer.aero.pressure_laws.LawSet
    gas : str
        Gas name, or ``"gamma"`` when gamma was given.
    alpha_deg, beta_deg : tuple of float
    ref_area, ref_length : float
        In the file's unit (squared for the area).
    moment_center : tuple of 3 float
        In the file's unit (on the axis for a body of revolution).
    n_around, n_along : int
    digest : str
        SHA-256 of the body file's bytes (and of the mesh file's, for a mesh).
    source : str
        The body file's path as given.
    """

    name: str
    unit: str
    body: PieceBody | None
    mesh: object
    mesh_path: Path | None
    laws: LawSet
    gas: str
    alpha_deg: tuple
    beta_deg: tuple
    ref_area: float
    ref_length: float
    moment_center: tuple
    n_around: int
    n_along: int
    digest: str
    source: str

    @property
    def is_mesh(self) -> bool:
        """True for a mesh body, False for a body of revolution."""
        return self.mesh is not None

    @property
    def metres_per_unit(self) -> float:
        """Metres per length unit of the file."""
        return LENGTH_UNITS[self.unit]


def _file_unit(source, data):
    """The one length unit named by the file's keys; BodyFileError at a key of another."""
    found = []
    body = data.get("body", {}) if isinstance(data.get("body"), dict) else {}
    pieces = body.get("piece", [])
    if isinstance(pieces, list):
        for i, piece in enumerate(pieces):
            if isinstance(piece, dict):
                found += [(f"body.piece[{i}].{k}", k) for k in piece]
    ref = data.get("reference", {})
    if isinstance(ref, dict):
        found += [(f"reference.{k}", k) for k in ref]
    units = [(where, m.group(1)) for where, key in found if (m := _UNIT_KEY.search(key))]
    if not units:
        return None
    first = units[0][1]
    for where, unit in units:
        if unit != first:
            _fail_at(source, where, f"uses the unit {unit!r} but the file's first length key "
                                   f"{units[0][0]!r} uses {first!r}; one length unit per "
                                   f"file (any of {sorted(LENGTH_UNITS)})")
    return first


def _fail_at(source, where, problem):
    raise BodyFileError(f"{source}: key '{where}': {problem}")


def _pieces(body, source, unit):
    """``(kind, values)`` of each ``[[body.piece]]`` and the PieceBody."""
    raw = body.data.get("piece")
    body.used.add("piece")
    if not isinstance(raw, list) or not raw or not all(isinstance(p, dict) for p in raw):
        body.fail("piece", "must be an array of tables [[body.piece]] (at least a nose and a "
                           "base)")
    pieces = []
    for i, table in enumerate(raw):
        reader = _Reader(source, table, f"body.piece[{i}].")
        kind = reader.choice("kind", set(PIECE_KEYS), required=True)
        values = {}
        for key in PIECE_KEYS[kind]:
            name = key if key not in LENGTH_KEYS else f"{key}_{unit}"
            if reader.has(name):
                values[key] = reader.number(name)
        for key in table:
            if key not in reader.used:
                allowed = ["kind"] + [k if k not in LENGTH_KEYS else f"{k}_{unit}"
                                      for k in PIECE_KEYS[kind]]
                reader.fail(key, f"unknown key for a {kind} (allowed: {allowed})")
        pieces.append((kind, values))
    try:
        return PieceBody(tuple(pieces))
    except PieceError as exc:
        key = exc.key if exc.key not in LENGTH_KEYS else f"{exc.key}_{unit}"
        _fail_at(source, f"body.piece[{exc.index}].{key}", exc.problem)


def _angles(reader, is_mesh):
    if reader.has("alpha_deg") and reader.has("alpha_step_deg"):
        reader.fail("alpha_step_deg", "give either alpha_deg or alpha_step_deg, not both")
    if reader.has("alpha_deg"):
        alpha = reader.vector("alpha_deg", length=0)
        if any(not 0.0 <= a <= 180.0 for a in alpha):
            reader.fail("alpha_deg", f"must lie within [0, 180] deg, got {list(alpha)}")
        if any(b <= a for a, b in zip(alpha, alpha[1:], strict=False)):
            reader.fail("alpha_deg", f"must increase strictly, got {list(alpha)}")
    else:
        step = reader.number("alpha_step_deg", 0.0, 180.0, default=5.0, strict_lower=True)
        start = reader.number("alpha_start_deg", 0.0, 180.0, default=0.0)
        stop = reader.number("alpha_stop_deg", start, 180.0, default=180.0)
        n = math.floor((stop - start) / step + 1e-9)
        alpha = tuple(min(start + i * step, 180.0) for i in range(n + 1))
        if len(alpha) > 3601:
            reader.fail("alpha_step_deg", f"gives {len(alpha)} angles; at most 3601")
    if len(alpha) > 3601:
        reader.fail("alpha_deg", f"holds {len(alpha)} angles; at most 3601")
    beta = (0.0,)
    if reader.has("beta_deg"):
        if not is_mesh:
            reader.fail("beta_deg", "sideslip is for meshes only; a body of revolution's "
                                    "table is a function of the total angle of attack")
        beta = reader.vector("beta_deg", length=0)
        if any(not -90.0 <= b <= 90.0 for b in beta) or len(beta) > 181:
            reader.fail("beta_deg", f"must hold at most 181 angles within [-90, 90] deg, got "
                                    f"{list(beta)}")
    reader.finish()
    return alpha, beta


def _flow(reader):
    mach = reader.number("mach", 1.0, 100.0, required=True, strict_lower=True)
    if reader.has("gas") == reader.has("gamma"):
        reader.fail("gas", f"give exactly one of gas (one of {sorted(GASES)}) or gamma")
    if reader.has("gas"):
        gas = reader.choice("gas", set(GASES))
        gamma = GASES[gas]
    else:
        gas = "gamma"
        gamma = reader.number("gamma", 1.0, 5.0 / 3.0, strict_lower=True)
    name = reader.choice("laws", set(PRESETS), default="modified")
    detached = reader.choice("detached", set(DETACHED_RULES), default="bridge")
    reader.finish()
    return LawSet.preset(name, mach, gamma, detached), gas


def _reference(reader, unit, body, is_mesh):
    if is_mesh:
        area = reader.number(f"area_{unit}2", 0.0, required=True, strict_lower=True)
        length = reader.number(f"length_{unit}", 0.0, required=True, strict_lower=True)
        centre = reader.vector(f"moment_center_{unit}", default=(0.0, 0.0, 0.0))
    else:
        r_max = body.max_radius
        area = reader.number(f"area_{unit}2", 0.0, default=math.pi * r_max**2,
                             strict_lower=True)
        length = reader.number(f"length_{unit}", 0.0, default=2.0 * r_max, strict_lower=True)
        centre = (reader.number(f"moment_center_x_{unit}", default=0.0), 0.0, 0.0)
    reader.finish()
    return area, length, centre


def _panel(reader, is_mesh):
    if is_mesh and reader.data:
        reader.fail(next(iter(reader.data)), "the [panel] table is for bodies of revolution "
                                             "(a mesh is used as it is)")
    counts = []
    for key, low, default in (("n_around", 8, 72), ("n_along", 4, 36)):
        value = reader.number(key, low, 720, default=default)
        if value != int(value) or int(value) % 2:
            reader.fail(key, f"must be an even whole number in [{low}, 720], got {value}")
        counts.append(int(value))
    reader.finish()
    return tuple(counts)


def parse_body(data: dict, source: str = "<body>", directory: Path | None = None,
               digest: str = "") -> BodySpec:
    """Build a :class:`BodySpec` from parsed TOML ``data`` (see the module docstring).

    Parameters
    ----------
    data : dict
        The parsed file.
    source : str
        File name for messages.
    directory : pathlib.Path, optional
        Where a relative ``mesh`` path is found (default the working directory).
    digest : str
        SHA-256 of the file's bytes (the mesh's is appended for a mesh).

    Raises
    ------
    BodyFileError
        Naming ``source``, the dotted key and the problem.
    """
    from trailblazer.aerotable.meshfile import load_mesh

    if not isinstance(data, dict):
        raise BodyFileError(f"{source}: a body file must be a TOML table")
    root = _Reader(source, data)
    unit = _file_unit(source, data)
    body_table = root.table("body")
    name = body_table.get("name", str, required=True)
    body_table.get("description", str)
    body_table.get("source", str)
    if body_table.has("mesh") == body_table.has("piece"):
        body_table.fail("mesh", "give exactly one of mesh = \"file.stl\" or [[body.piece]] "
                                "tables")
    is_mesh = body_table.has("mesh")
    if unit is None:
        where = "reference.length_<unit>" if is_mesh else "body.piece[0].radius_<unit>"
        _fail_at(source, where, f"no key names a length unit; name one of "
                                f"{sorted(LENGTH_UNITS)} in the length keys (radius_m, ...)")
    mesh = mesh_path = body = None
    if is_mesh:
        mesh_name = body_table.get("mesh", str)
        law = body_table.choice("mesh_law", {"modified", "impact"}, default="modified")
        mesh_path = Path(mesh_name)
        if not mesh_path.is_absolute():
            mesh_path = (directory or Path.cwd()) / mesh_path
        if mesh_path.suffix.lower() not in MESH_SUFFIXES:
            body_table.fail("mesh", f"must name a {'/'.join(MESH_SUFFIXES)} file, got "
                                    f"{mesh_name!r}")
        mesh = load_mesh(mesh_path, law, lambda problem: body_table.fail("mesh", problem))
        digest = hashlib.sha256(digest.encode() + mesh_path.read_bytes()).hexdigest()
    else:
        body = _pieces(body_table, source, unit)
    body_table.finish()
    laws, gas = _flow(root.table("flow"))
    alpha, beta = _angles(root.table("angles"), is_mesh)
    area, length, centre = _reference(root.table("reference", required=is_mesh), unit, body,
                                      is_mesh)
    n_around, n_along = _panel(root.table("panel", required=False), is_mesh)
    root.finish()
    return BodySpec(name=name, unit=unit, body=body, mesh=mesh, mesh_path=mesh_path, laws=laws,
                    gas=gas, alpha_deg=tuple(alpha), beta_deg=tuple(beta), ref_area=area,
                    ref_length=length, moment_center=tuple(centre), n_around=n_around,
                    n_along=n_along, digest=digest, source=source)


def load_body_file(path) -> BodySpec:
    """Read and check a body file; see the module docstring for the keys.

    Raises
    ------
    BodyFileError
        (a ValueError) naming the file, the key and the problem, also for a file that cannot
        be read or is not valid TOML, and for a mesh that is not closed and consistently
        oriented.
    """
    path = Path(path)
    data = read_toml(path, BodyFileError, what="body file")
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    return parse_body(data, source=path.name, directory=path.parent, digest=digest)
