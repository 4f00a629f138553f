"""The ``[aero]`` table of a 6-DOF scenario file from a body's coefficient table.

``python -m trailblazer aero BODY.toml -o TABLE.csv --scenario SCENARIO.toml`` replaces the
``[aero]`` table of an existing scenario file (:mod:`trailblazer.motion.scenario`) by an
``axisymmetric_table`` (:class:`trailblazer.motion.aero.AxisymmetricTableAero`) made from the
table, so that ``python -m trailblazer simulate SCENARIO.toml`` flies the body: body ->
coefficients -> flight in two commands. The rest of the file is kept as written.

- CA, CN, x_cp over alpha: the exact-shadow columns of a body of revolution when present,
  else the panel's; for a mesh its beta = 0 rows (the engine's table is a function of the
  total angle of attack, so a mesh is flown as if it were a body of revolution; the file
  says so). Where CN vanishes (0 and 180 deg) x_cp is undefined and takes the value of the
  nearest angle: the normal force, and with it the moment of x_cp, is zero there.
- ``diameter_ft``: the largest diameter of a body of revolution, the reference length of a
  mesh (it only scales x_cp and x_cg); ``xcg_over_diameter``: the body file's moment centre
  (the c.g. of the flight), so the moments of the flight are those of the table;
  ``reference_area_ft2``, ``reference_length_ft``: the body file's; ``cmq_per_rad``: kept
  from the scenario's old ``[aero]`` table (Newtonian theory gives no damping), else 0.

The new file is checked by :func:`trailblazer.motion.scenario.parse_scenario` before it
replaces the old one (atomically).
"""

from __future__ import annotations

import os
import re
import tempfile
import tomllib
from pathlib import Path

import numpy as np

from trailblazer.aerotable.table import nearest_finite
from trailblazer.motion.scenario import ScenarioError, parse_scenario
from trailblazer.tomlfile import read_toml
from trailblazer.units import FT

__all__ = ["aero_table_toml", "scenario_text", "write_scenario_aero"]

_HEADER = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\"' -]+?)\s*\]\]?\s*(#.*)?$")


def _vec(values):
    return "[" + ", ".join(f"{float(v):.10g}" for v in values) + "]"


def _flight_columns(spec, table):
    """alpha, CA, CN, x_cp (file unit) for the engine, and which columns they came from."""
    if spec.is_mesh:
        rows = table[table["beta_deg"] == 0.0]
        if len(rows) < 2:
            raise ValueError("the table has fewer than 2 angles at beta = 0; add 0 to "
                             "angles.beta_deg and at least 2 angles of attack")
        return (rows["alpha_deg"], rows["CA"], rows["CN"], rows[f"xcp_{spec.unit}"],
                "mesh panel values at beta = 0 (flown as a body of revolution)")
    if len(table) < 2:
        raise ValueError("the table has fewer than 2 angles of attack; the engine "
                         "interpolates between at least 2")
    kind = "exact" if np.all(np.isfinite(table["CA_exact"])) else "panel"
    return (table["alpha_deg"], table[f"CA_{kind}"], table[f"CN_{kind}"],
            table[f"xcp_{kind}_{spec.unit}"], f"{kind}-shadow values" if kind == "exact"
            else "panel values")


def aero_table_toml(spec, table, cmq_per_rad=0.0) -> str:
    """Text of the ``[aero]`` table (with a comment naming the body and its hash)."""
    alpha, ca, cn, xcp, what = _flight_columns(spec, table)
    if not np.any(np.isfinite(xcp)):
        raise ValueError("the normal force is zero at every angle, so the centre of pressure "
                         "is undefined; give angles where the body carries a normal force")
    to_ft = spec.metres_per_unit / FT
    if spec.is_mesh:
        diameter = spec.ref_length
    else:
        diameter = 2.0 * spec.body.max_radius
    xcp_d = nearest_finite(np.asarray(xcp, dtype=float)) / diameter
    xcg_d = spec.moment_center[0] / diameter
    return "\n".join([
        f"# Written by python -m trailblazer aero from {spec.source} (sha256 "
        f"{spec.digest[:16]}...), law set {spec.laws.name}, M = {spec.laws.mach:g}, "
        f"gamma = {spec.laws.gamma:.6g}: {what}.",
        "[aero]",
        'model = "axisymmetric_table"',
        f"alpha_deg = {_vec(alpha)}",
        f"ca = {_vec(ca)}",
        f"cn = {_vec(cn)}",
        f"xcp_over_diameter = {_vec(xcp_d)}",
        f"xcg_over_diameter = {xcg_d:.10g}",
        f"diameter_ft = {diameter * to_ft:.10g}",
        f"reference_area_ft2 = {spec.ref_area * to_ft * to_ft:.10g}",
        f"reference_length_ft = {spec.ref_length * to_ft:.10g}",
        f"cmq_per_rad = {float(cmq_per_rad):.10g}",
        "",
    ])


def _replace_aero(text, block):
    """``text`` with its ``[aero]`` table (and the comment lines just above it) replaced."""
    lines = text.splitlines(keepends=True)
    start = end = None
    for i, line in enumerate(lines):
        match = _HEADER.match(line)
        if match is None:
            continue
        name = match.group(1).strip().strip("\"'")
        if start is None and name == "aero" and not line.lstrip().startswith("[["):
            start = i
        elif start is not None:
            end = i
            break
    if start is None:
        joined = text if text.endswith("\n") or not text else text + "\n"
        return joined + "\n" + block
    end = len(lines) if end is None else end
    while start > 0 and lines[start - 1].lstrip().startswith("# Written by python -m "
                                                             "trailblazer aero"):
        start -= 1
    tail = lines[end:]
    return "".join(lines[:start]) + block + ("\n" if tail else "") + "".join(tail)


def scenario_text(spec, table, scenario_path) -> str:
    """The text of ``scenario_path`` with its ``[aero]`` table replaced by the body's.

    Raises
    ------
    ScenarioError
        If the scenario file cannot be read, is not valid TOML, or would not be a valid
        scenario with the new table.
    ValueError
        If the table cannot make an engine table (fewer than 2 angles, no normal force).
    """
    path = Path(scenario_path)
    data = read_toml(path, ScenarioError, what="scenario file")
    old = data.get("aero", {})
    cmq = old.get("cmq_per_rad", 0.0) if isinstance(old, dict) else 0.0
    if isinstance(cmq, bool) or not isinstance(cmq, int | float):
        cmq = 0.0
    text = _replace_aero(path.read_text(encoding="utf-8"), aero_table_toml(spec, table, cmq))
    try:
        parse_scenario(tomllib.loads(text), source=path.name)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path.name}: the [aero] table could not be replaced cleanly: "
                            f"{exc}") from None
    return text


def write_scenario_aero(spec, table, scenario_path, text=None) -> Path:
    """Replace the ``[aero]`` table of ``scenario_path`` by the body's (atomically).

    ``text`` is :func:`scenario_text`'s result when already made; errors as there.
    """
    path = Path(scenario_path)
    if text is None:
        text = scenario_text(spec, table, path)
    handle, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as stream:
            stream.write(text)
        os.chmod(name, path.stat().st_mode & 0o7777)
        os.replace(name, path)
    except BaseException:
        Path(name).unlink(missing_ok=True)
        raise
    return path
