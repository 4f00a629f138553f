"""Scenario files (TOML): loading with validation, running, and writing the CSV time history.

A scenario is a TOML file with the tables below; units are in the key names (the note's
and NESC's units: ft, slug, lb, deg); unknown keys are errors, so typos do not pass
silently. See ``scenarios/*.toml`` for complete examples.

``[scenario]`` name, description, source (strings; name required).
``[run]`` duration_s (required), output_step_s (0.1), altitude_floor_ft (optional, below
the start); at most :data:`~trailblazer.motion.integrate.MAX_OUTPUT_ROWS` output rows.
``[integrator]`` method ("DOP853"), rtol (1e-10), max_step_s, max_rate_deg_s (5.7e4, the
runaway guard), max_steps (1 000 000, the step budget; duration_s / max_step_s may not
exceed it).
``[planet]`` model: "wgs84_j2", "spherical_tn_d641", "nesc_round_nonrotating",
"nesc_round_rotating", or the planet's constants instead (equatorial_radius_ft, gm_ft3_s2,
flattening, j2, rotation_rate_rad_s; see :mod:`~trailblazer.motion.scenario_environment`).
``[atmosphere]`` model: "us1976", "ardc1959", "vacuum" or "exponential" (with
surface_density_slug_ft3, scale_height_ft, temperature_dgR, top_ft).
``[wind]`` (optional) model: "none", "constant" (velocity_ned_ft_s) or "linear_shear"
(lower/upper_altitude_ft, lower/upper_velocity_ned_ft_s).
``[vehicle]`` mass_slug or weight_lb (with standard gravity 32.174 ft/s^2);
inertia_slug_ft2 = [Ixx, Iyy, Izz] (principal, about the c.g.).
``[aero]`` model = "none" | "rate_damping" | "axisymmetric_table" | "drag" with the
parameters of :class:`~trailblazer.motion.aero.RateDamping`,
:class:`~trailblazer.motion.aero.AxisymmetricTableAero` or
:class:`~trailblazer.motion.aero.Drag` (reference_area_ft2; cd, or mach + cd_mach; optional
rate damping) in feet.
``[initial]`` latitude_deg, longitude_deg, altitude_ft, body_rate_wrt_inertial_deg_s or
body_rate_wrt_inertial_rad_s; and either euler_deg + velocity_ned_ft_s, or the note's
Table I form flight_path_from_vertical_rad + heading_deg + velocity_body_ft_s. The start
must lie at or above the ground, above the floor, inside the atmosphere model and below
the runaway rate: the events that end a run fire on crossings only.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from trailblazer.motion.aero import AxisymmetricTableAero, NoAero, RateDamping
from trailblazer.motion.integrate import (
    MAX_OUTPUT_ROWS,
    MAX_STEPS,
    InitialState,
    IntegratorSettings,
    Simulation,
    SimulationError,
    euler_for_flight_path,
    output_rows,
    simulate,
)
from trailblazer.motion.outputs import time_history, time_history_columns
from trailblazer.motion.rigidbody import MassProperties
from trailblazer.motion.scenario_environment import (
    atmosphere_from_table,
    drag_from_table,
    planet_from_table,
    wind_from_table,
)
from trailblazer.tomlfile import MAX_TOML_BYTES, TableReader, read_toml
from trailblazer.units import FT, SLUG, SLUG_FT2, STANDARD_GRAVITY_FT_S2

__all__ = [
    "ScenarioError",
    "printable",
    "MAX_SCENARIO_BYTES",
    "OutputError",
    "check_output_path",
    "write_time_history",
    "load_scenario",
    "parse_scenario",
    "run_scenario",
    "simulate_command",
]



class ScenarioError(ValueError):
    """A malformed scenario; the message names the file, the key and the problem."""


class _Reader(TableReader):
    """The scenario files' :class:`~trailblazer.tomlfile.TableReader`: raises ScenarioError."""

    error = ScenarioError


def _aero(reader):
    model = reader.choice("model", {"none", "rate_damping", "axisymmetric_table", "drag"},
                          "none")
    if model == "drag":
        return drag_from_table(reader)
    if model == "none":
        aero = NoAero()
    elif model == "rate_damping":
        aero = RateDamping(
            reference_area_m2=reader.number("reference_area_ft2", 0, required=True,
                                            strict_lower=True) * FT * FT,
            span_m=reader.number("span_ft", 0, required=True, strict_lower=True) * FT,
            chord_m=reader.number("chord_ft", 0, required=True, strict_lower=True) * FT,
            clp_per_rad=reader.number("clp_per_rad", -1e3, 1e3, default=0.0),
            cmq_per_rad=reader.number("cmq_per_rad", -1e3, 1e3, default=0.0),
            cnr_per_rad=reader.number("cnr_per_rad", -1e3, 1e3, default=0.0),
        )
    else:
        alpha = reader.vector("alpha_deg", length=0, required=True)
        if len(alpha) < 2:
            reader.fail("alpha_deg", f"must hold at least 2 angles (deg), got {list(alpha)}")
        tables = {k: reader.vector(k, length=len(alpha), required=True)
                  for k in ("ca", "cn", "xcp_over_diameter")}
        if any(b <= a for a, b in zip(alpha, alpha[1:], strict=False)) or alpha[0] < 0 \
                or alpha[-1] > 180:
            reader.fail("alpha_deg", "must increase strictly within [0, 180] deg")
        try:
            aero = AxisymmetricTableAero(
                alpha_deg=alpha, **tables,
                xcg_over_diameter=reader.number("xcg_over_diameter", 0, 10, required=True),
                diameter_m=reader.number("diameter_ft", 0, 100, required=True,
                                         strict_lower=True) * FT,
                reference_area_m2=reader.number("reference_area_ft2", 0, 1e4, required=True,
                                                strict_lower=True) * FT * FT,
                reference_length_m=reader.number("reference_length_ft", 0, 100, required=True,
                                                 strict_lower=True) * FT,
                cmq_per_rad=reader.number("cmq_per_rad", -1e3, 0.0, default=0.0),
            )
        except ScenarioError:
            raise
        except ValueError as exc:
            reader.fail("model", f"invalid axisymmetric table: {exc}")
    reader.finish()
    return aero


def _initial(reader):
    lat = reader.number("latitude_deg", -90, 90, default=0.0)
    lon = reader.number("longitude_deg", -360, 360, default=0.0)
    alt_ft = reader.number("altitude_ft", -3.0e4, 3.0e7, required=True)
    rate_key = "body_rate_wrt_inertial_deg_s"
    if reader.has("body_rate_wrt_inertial_rad_s"):
        rate_key = "body_rate_wrt_inertial_rad_s"
        if reader.has("body_rate_wrt_inertial_deg_s"):
            reader.fail("body_rate_wrt_inertial_deg_s", "give either "
                        "body_rate_wrt_inertial_deg_s or body_rate_wrt_inertial_rad_s, not both")
        rates = reader.vector("body_rate_wrt_inertial_rad_s")
    else:
        rates = tuple(math.radians(v) for v in
                      reader.vector("body_rate_wrt_inertial_deg_s", default=(0.0, 0.0, 0.0)))
    if reader.has("flight_path_from_vertical_rad"):
        for key in ("euler_deg", "velocity_ned_ft_s"):
            if reader.has(key):
                reader.fail(key, "give either euler_deg/velocity_ned_ft_s or the "
                                 "flight-path form, not both")
        fpa = reader.number("flight_path_from_vertical_rad", 0.0, math.pi, required=True)
        heading = math.radians(reader.number("heading_deg", -360, 360, default=0.0))
        u, v, w = reader.vector("velocity_body_ft_s", required=True)
        speed = math.sqrt(u * u + v * v + w * w)
        if speed == 0:
            reader.fail("velocity_body_ft_s", "speed must be > 0 in the flight-path form")
        euler, direction = euler_for_flight_path(fpa, heading, math.atan2(w, u),
                                                 math.asin(v / speed))
        velocity_ned = tuple(direction * speed * FT)
    else:
        euler = tuple(math.radians(v) for v in reader.vector("euler_deg", default=(0, 0, 0)))
        velocity_ned = tuple(v * FT for v in reader.vector("velocity_ned_ft_s",
                                                           default=(0.0, 0.0, 0.0)))
    reader.finish()
    if alt_ft < 0.0:
        reader.fail("altitude_ft", f"must be >= 0 ft (the ground ends every run, so a start "
                                   f"below it would never be stopped), got {alt_ft}")
    state = InitialState(latitude_rad=math.radians(lat), longitude_rad=math.radians(lon),
                         altitude_m=alt_ft * FT, euler_rad=euler,
                         velocity_ned_m_s=velocity_ned, body_rate_wrt_inertial_rad_s=rates)
    return state, alt_ft, rate_key


def _vehicle(vehicle):
    """Mass properties from ``[vehicle]``, every value checked as written (slug, ft, lb)."""
    if vehicle.has("mass_slug") == vehicle.has("weight_lb"):
        vehicle.fail("mass_slug", "give exactly one of mass_slug or weight_lb")
    if vehicle.has("mass_slug"):
        mass_kg = vehicle.number("mass_slug", 0, 1e7, strict_lower=True) * SLUG
    else:
        mass_kg = (vehicle.number("weight_lb", 0, 1e9, strict_lower=True)
                   / STANDARD_GRAVITY_FT_S2 * SLUG)
    inertia = vehicle.vector("inertia_slug_ft2", required=True)
    for axis, value in zip(("Ixx", "Iyy", "Izz"), inertia, strict=True):
        if not 0.0 < value <= 1e9:
            vehicle.fail("inertia_slug_ft2", f"{axis} must be in (0, 1e9] slug ft^2, got "
                                             f"{value} in {list(inertia)}")
    try:
        mass = MassProperties(mass_kg, tuple(v * SLUG_FT2 for v in inertia))
    except ValueError as exc:
        vehicle.fail("inertia_slug_ft2", f"{list(inertia)} slug ft^2: {exc}")
    vehicle.finish()
    return mass


def parse_scenario(data: dict, source: str = "<scenario>") -> Simulation:
    """Build a :class:`~trailblazer.motion.integrate.Simulation` from parsed TOML ``data``.

    Besides every key's type and range, the start is checked against the events and
    guards that end a run (above the ground, above the floor, inside the atmosphere model,
    below the runaway rate) and the run against the output and step budgets
    (:data:`~trailblazer.motion.integrate.MAX_OUTPUT_ROWS`, ``[integrator] max_steps``).

    Raises
    ------
    ScenarioError
        Naming ``source``, the dotted key and the problem (missing, wrong type, out of
        range, unknown key).
    """
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: a scenario must be a TOML table, got "
                            f"{type(data).__name__}")
    root = _Reader(source, data)
    meta = root.table("scenario")
    name = meta.get("name", str, required=True)
    meta.get("description", str)
    meta.get("source", str)
    meta.finish()

    run = root.table("run")
    duration = run.number("duration_s", 0, 1e6, required=True, strict_lower=True)
    step = run.number("output_step_s", 0, 1e4, default=0.1, strict_lower=True)
    floor_ft = run.number("altitude_floor_ft", 0, 3.0e7)
    # a subnormal step gives an infinite ratio: no row count to take the floor of
    ratio = duration / step
    rows = output_rows(duration, step) if math.isfinite(ratio) else math.inf
    if rows > MAX_OUTPUT_ROWS:
        run.fail("output_step_s", f"duration_s / output_step_s = {duration:g} / {step:g} "
                                  f"gives {rows} output rows, above the budget of "
                                  f"{MAX_OUTPUT_ROWS} rows (about 1.2 kB of memory each); "
                                  "raise output_step_s or shorten duration_s")
    run.finish()

    integ = root.table("integrator", required=False)
    method = integ.choice("method", {"DOP853", "RK45", "RK23", "Radau", "LSODA", "BDF"},
                          default="DOP853")
    rtol = integ.number("rtol", 1e-14, 1e-2, default=1e-10)
    max_step = integ.number("max_step_s", 0, 1e6, default=math.inf, strict_lower=True)
    max_rate_deg_s = integ.number("max_rate_deg_s", 0, 1e7, default=5.7e4, strict_lower=True)
    max_steps = integ.number("max_steps", 1, 100 * MAX_STEPS, default=MAX_STEPS)
    if max_steps != int(max_steps):
        integ.fail("max_steps", f"must be a whole number, got {max_steps}")
    max_steps = int(max_steps)
    if duration / max_step > max_steps:
        integ.fail("max_step_s", f"duration_s / max_step_s = {duration:g} / {max_step:g} = "
                                 f"{duration / max_step:.3g} steps, above the step budget "
                                 f"max_steps = {max_steps}; raise max_step_s")
    settings = IntegratorSettings(method=method, rtol=rtol, max_step_s=max_step,
                                  max_rate_rad_s=math.radians(max_rate_deg_s),
                                  max_steps=max_steps)
    integ.finish()

    planet = planet_from_table(root.table("planet"))
    atmosphere = atmosphere_from_table(root.table("atmosphere"))
    atmosphere_name = atmosphere.name
    wind = wind_from_table(root.table("wind", required=False))

    mass = _vehicle(root.table("vehicle"))
    aero = _aero(root.table("aero"))
    initial_table = root.table("initial")
    initial, altitude_ft, rate_key = _initial(initial_table)
    root.finish()

    if floor_ft is not None and floor_ft >= altitude_ft:
        run.fail("altitude_floor_ft", f"must be below the start altitude (initial.altitude_ft "
                                      f"= {altitude_ft}), got {floor_ft}")
    low, high = atmosphere.altitude_range_m
    if not low <= initial.altitude_m <= high:
        initial_table.fail("altitude_ft", f"must be in [{low / FT:.0f}, {high / FT:.0f}] ft for "
                                          f"atmosphere {atmosphere_name!r}, got {altitude_ft}")
    rate = math.sqrt(sum(v * v for v in initial.body_rate_wrt_inertial_rad_s))
    if rate >= settings.max_rate_rad_s:
        initial_table.fail(rate_key, f"|omega| = {math.degrees(rate):.6g} deg/s must be below "
                                     f"the runaway guard integrator.max_rate_deg_s = "
                                     f"{max_rate_deg_s:g} deg/s")
    try:
        return Simulation(mass=mass, initial=initial, duration_s=duration, output_step_s=step,
                          planet=planet, atmosphere=atmosphere, aero=aero, integrator=settings,
                          altitude_floor_m=None if floor_ft is None else floor_ft * FT,
                          name=name, wind=wind)
    except ValueError as exc:   # a check of the engine that the keys above did not catch
        raise ScenarioError(f"{source}: {exc}") from None


#: Largest scenario file read, bytes (:data:`trailblazer.tomlfile.MAX_TOML_BYTES`).
MAX_SCENARIO_BYTES = MAX_TOML_BYTES


def printable(text: str) -> str:
    """``text`` with control and other unprintable characters escaped (``\\n``, ``\\x1b``).

    A scenario's name is echoed to the terminal; a newline or an ANSI escape in it must not
    forge a line (``error: ...``) or change the terminal.
    """
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


def load_scenario(path) -> Simulation:
    """Read and validate a TOML scenario file; see the module docstring for the keys.

    Raises
    ------
    ScenarioError
        (a ValueError) naming the file, the key and the problem, also for a file that cannot
        be read (missing, a directory, no permission), is not UTF-8 text or not valid TOML.
    """
    path = Path(path)
    data = read_toml(path, ScenarioError, what="scenario file")
    return parse_scenario(data, source=path.name)


def run_scenario(scenario, progress=None, progress_interval_s=1.0):
    """Run a scenario (path or Simulation); return ``(result, time_history_dataframe)``."""
    sim = scenario if isinstance(scenario, Simulation) else load_scenario(scenario)
    result = simulate(sim, progress=progress, progress_interval_s=progress_interval_s)
    return result, time_history(result)


class OutputError(ValueError):
    """The output path of ``simulate`` cannot take the time history."""


def check_output_path(output_path, scenario_path=None) -> Path:
    """Check, before a run, that ``output_path`` can be written; return it as a Path.

    Refuses the scenario file itself, a directory, a path below a regular file, and a
    directory that cannot be created or written (a temporary file is created and removed
    to prove it). Missing parent directories are created.

    Raises
    ------
    OutputError
        Naming the path and the reason.
    """
    out = Path(output_path)
    if scenario_path is not None:
        scenario = Path(scenario_path)
        same = out.resolve() == scenario.resolve()
        if not same and out.exists() and scenario.exists():
            same = os.path.samefile(out, scenario)
        if same:
            raise OutputError(f"output {out} is the scenario file itself; refusing to "
                              "overwrite the input (give another -o path)")
    if out.is_dir():
        raise OutputError(f"output {out} is a directory; give a file path")
    if out.exists() and not out.is_file():
        _probe_device(out)
        return out      # a device or pipe (e.g. /dev/stdout): written in place, not replaced
    parent = out.parent
    for ancestor in (parent, *parent.parents):
        if ancestor.exists():
            if not ancestor.is_dir():
                raise OutputError(f"output {out}: {ancestor} is a file, not a directory")
            break
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"output {out}: cannot create directory {parent}: "
                          f"{exc.strerror or exc}") from None
    try:
        probe, name = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise OutputError(f"output {out}: cannot write in {parent}: "
                          f"{exc.strerror or exc}") from None
    os.close(probe)
    os.unlink(name)
    return out


def _probe_device(out):
    """Open a device or pipe for writing and write zero bytes: refuses e.g. ``/dev/full``.

    A zero-length write puts nothing in the stream (``/dev/null``, ``/dev/stdout``, a pipe)
    but still reaches the device's write handler, which for ``/dev/full`` fails with ENOSPC.
    """
    try:
        handle = os.open(out, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise OutputError(f"output {out}: cannot be opened for writing: "
                          f"{exc.strerror or exc}") from None
    try:
        os.write(handle, b"")
    except BlockingIOError:
        pass            # a pipe nobody reads yet: writable once the run has output
    except OSError as exc:
        raise OutputError(f"output {out}: cannot be written: {exc.strerror or exc} "
                          "(checked before the run)") from None
    finally:
        os.close(handle)


def _new_file_mode(path):
    """Mode of the file ``path`` replaces: its own if it exists, else 0666 less the umask."""
    if path.exists():
        return path.stat().st_mode & 0o7777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


#: Rows per piece when a long table is written with progress (:func:`write_time_history`).
WRITE_CHUNK_ROWS = 100_000


def _table_rows(table) -> int:
    """Rows of ``table``: a DataFrame or a dict of equal-length columns."""
    return len(next(iter(table.values()))) if isinstance(table, dict) else len(table)


def _csv_text(table, names, start, stop) -> str:
    """Rows ``start:stop`` of ``table`` as CSV lines: each value ``"%.12g"``, NaN empty.

    The text ``DataFrame.to_csv(index=False, float_format="%.12g", header=False)`` writes
    for float columns (``tests/test_scenario_hostile.py`` compares the two), without pandas.
    """
    block = np.column_stack([np.asarray(table[name], dtype=float)[start:stop]
                             for name in names])
    line = ",".join(["%.12g"] * len(names)) + "\n"
    if not np.isnan(block).any():
        return "".join([line % row for row in map(tuple, block.tolist())])
    return "".join(",".join("" if v != v else f"{v:.12g}" for v in row) + "\n"
                   for row in block.tolist())


def _write_csv(table, stream, progress) -> None:
    """``table`` (a DataFrame or a dict of columns) as CSV into ``stream``, header first, in
    pieces of :data:`WRITE_CHUNK_ROWS` rows with ``progress(rows written, rows)`` after each
    when ``progress`` is given (the same text either way)."""
    names = list(table)
    n = _table_rows(table)
    stream.write(",".join(names) + "\n")
    for start in range(0, n, WRITE_CHUNK_ROWS):
        stream.write(_csv_text(table, names, start, start + WRITE_CHUNK_ROWS))
        if progress is not None:
            progress(min(start + WRITE_CHUNK_ROWS, n), n)
    if progress is not None and n == 0:
        progress(0, 0)


def write_time_history(table, output_path, progress=None) -> None:
    """Write the CSV atomically: a temporary file beside ``output_path``, then os.replace.

    An existing output is replaced only by a complete file; on any error it is left as it
    was and the temporary file removed. Devices and pipes are written in place. With
    ``progress``, a callable ``progress(rows written, rows)``, the table is written in pieces
    of :data:`WRITE_CHUNK_ROWS` rows and the callable told after each (the same bytes).

    Raises
    ------
    OutputError
        Naming the path and the reason (e.g. no space left on the device).
    """
    out = Path(output_path)
    try:
        if out.exists() and not out.is_file():
            with open(out, "w", newline="") as stream:
                _write_csv(table, stream, progress)
            return
        handle, name = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
        try:
            with os.fdopen(handle, "w", newline="") as stream:
                _write_csv(table, stream, progress)
            os.chmod(name, _new_file_mode(out))   # mkstemp makes 0600; keep the usual mode
            os.replace(name, out)
        except BaseException:
            Path(name).unlink(missing_ok=True)
            raise
    except OSError as exc:
        raise OutputError(f"output {out}: could not be written: {exc.strerror or exc}") from None


def simulate_command(scenario_path, output_path, progress=True) -> int:
    """Command-line entry: run ``scenario_path`` and write the NESC-named CSV to ``output_path``.

    When ``progress`` is true, prints the simulated time and altitude to stderr every 5 % of
    the run or every simulated second, whichever is more often. A last line always says what
    ended the run (duration reached, ground impact, altitude floor, or the guard).

    Returns
    -------
    int
        0: the run ended normally (duration, ground or floor) and the CSV is written;
        2: a bad scenario or output path, nothing was run; 3: a guard stopped the run (the
        time history up to the stop is written when the engine has one); 4: the CSV could
        not be written; 130: interrupted (Ctrl-C), nothing written.
    """
    try:
        sim = load_scenario(scenario_path)
        output_path = check_output_path(output_path, scenario_path)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    shown = printable(sim.name)

    def report(time_s, altitude_m):
        print(f"{shown}: t = {time_s:8.2f} s, altitude = {altitude_m / FT:11.1f} ft",
              file=sys.stderr)

    interval = min(max(sim.duration_s / 20.0, 1e-3), 1.0)
    code, partial = 0, None
    try:
        result = simulate(sim, progress=report if progress else None,
                          progress_interval_s=interval)
        table = time_history_columns(result)
    except KeyboardInterrupt:
        print(f"error: {shown}: interrupted; nothing written to {output_path}",
              file=sys.stderr)
        return 130
    except SimulationError as exc:
        print(f"error: {printable(str(exc))}", file=sys.stderr)
        if exc.result is None or exc.result.time_s.size == 0:
            return 3
        code, result, partial = 3, exc.result, True
        table = time_history_columns(result)
    except ValueError as exc:
        print(f"error: {shown}: {printable(str(exc))}", file=sys.stderr)
        return 3
    def writing(done, rows):
        print(f"{shown}: writing {output_path}: {done} of {rows} rows", file=sys.stderr)

    # a long table takes a while to write (about 10 s per million rows on one core): say so
    rows = _table_rows(table)
    long_table = progress and rows > 2 * WRITE_CHUNK_ROWS
    try:
        write_time_history(table, output_path, progress=writing if long_table else None)
    except OutputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 4
    what = "stopped by the guard" if partial else "ended"
    print(f"{shown}: {what} ({result.status}) at t = {result.time_s[-1]:.6g} s, altitude "
          f"{table['altitudeMsl_ft'][-1]:.1f} ft; {rows} rows -> {output_path}",
          file=sys.stderr)
    return code
