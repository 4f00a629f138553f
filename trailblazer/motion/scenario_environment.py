"""The environment tables of a scenario file: ``[planet]``, ``[atmosphere]``, ``[wind]``,
and the ``drag`` model of ``[aero]``.

Each function takes the table's reader (:class:`trailblazer.motion.scenario._Reader`: typed,
range-checked access that names the file and the dotted key in its errors) and returns the
engine object. Units are in the key names (ft, slug, deg R), as everywhere in scenario
files.

``[planet]``
    ``model`` = one of :data:`~trailblazer.motion.planet.PLANETS` ("wgs84_j2",
    "spherical_tn_d641", "nesc_round_nonrotating", "nesc_round_rotating"), or instead of a
    model the constants ``equatorial_radius_ft`` (required), ``gm_ft3_s2`` (required; 0 is
    no gravity), ``flattening`` (0), ``j2`` (0), ``rotation_rate_rad_s`` (0) and a
    ``name``.
``[atmosphere]``
    ``model`` = "us1976", "ardc1959", "vacuum" or "exponential"; the exponential model takes
    ``surface_density_slug_ft3`` and ``scale_height_ft`` (required), ``temperature_dgR``
    (518.67) and ``top_ft`` (1e6).
``[wind]`` (optional)
    ``model`` = "none", "constant" with ``velocity_ned_ft_s`` = [north, east, down] (the
    direction the air moves to), or "linear_shear" with ``lower_altitude_ft``,
    ``lower_velocity_ned_ft_s``, ``upper_altitude_ft``, ``upper_velocity_ned_ft_s``.
``[aero]`` model = "drag"
    ``reference_area_ft2``; ``cd`` (a constant) or ``mach`` + ``cd_mach`` (a table); and
    optionally rate damping ``span_ft``, ``chord_ft``, ``clp_per_rad``, ``cmq_per_rad``,
    ``cnr_per_rad``.
"""

from __future__ import annotations

from trailblazer.atmosphere.tabulated import EXPONENTIAL_RANGES, Exponential, atmosphere_by_name
from trailblazer.motion.aero import Drag, RateDamping
from trailblazer.motion.planet import PLANETS, Planet
from trailblazer.motion.wind import MAX_WIND_M_S, ConstantWind, LinearShear
from trailblazer.units import FT, RANKINE, SLUG_FT3

__all__ = ["ATMOSPHERES", "planet_from_table", "atmosphere_from_table", "wind_from_table",
           "drag_from_table"]

ATMOSPHERES = ("us1976", "ardc1959", "vacuum", "exponential")
PLANET_CONSTANTS = ("equatorial_radius_ft", "gm_ft3_s2", "flattening", "j2",
                    "rotation_rate_rad_s", "name")
MAX_WIND_FT_S = round(MAX_WIND_M_S / FT, 1)


def planet_from_table(reader) -> Planet:
    """A named planet, or one of explicit constants (see the module docstring)."""
    given = [key for key in PLANET_CONSTANTS if reader.has(key)]
    if reader.has("model"):
        if given:
            reader.fail(given[0], "give either model (a named planet) or the planet's "
                                  "constants, not both")
        planet = PLANETS[reader.choice("model", set(PLANETS), required=True)]
        reader.finish()
        return planet
    if not given:
        reader.fail("model", f"missing: give a named model ({sorted(PLANETS)}) or the "
                             "constants equatorial_radius_ft and gm_ft3_s2 (with flattening, "
                             "j2, rotation_rate_rad_s)")
    radius_ft = reader.number("equatorial_radius_ft", 1e3, 1e12, required=True)
    gm = reader.number("gm_ft3_s2", 0.0, 1e27, required=True)
    flattening = reader.number("flattening", 0.0, 0.1, default=0.0)
    j2 = reader.number("j2", -0.1, 0.1, default=0.0)
    rotation = reader.number("rotation_rate_rad_s", -1e-3, 1e-3, default=0.0)
    name = reader.get("name", str, default="custom")
    reader.finish()
    return Planet(name=name, gm_m3_s2=gm * FT**3, equatorial_radius_m=radius_ft * FT,
                  flattening=flattening, j2=j2, rotation_rate_rad_s=rotation)


def atmosphere_from_table(reader):
    """The atmosphere model of ``[atmosphere]`` (see the module docstring)."""
    model = reader.choice("model", set(ATMOSPHERES), required=True)
    if model != "exponential":
        reader.finish()
        return atmosphere_by_name(model)
    # the key ranges are the engine's (Exponential), in the file's units
    density = reader.number("surface_density_slug_ft3", *_in_file_units(
        EXPONENTIAL_RANGES["surface_density_kg_m3"], SLUG_FT3), required=True)
    scale = reader.number("scale_height_ft", *_in_file_units(
        EXPONENTIAL_RANGES["scale_height_m"], FT), required=True)
    temperature = reader.number("temperature_dgR", *_in_file_units(
        EXPONENTIAL_RANGES["temperature_K"], RANKINE), default=518.67)
    top = reader.number("top_ft", *_in_file_units(EXPONENTIAL_RANGES["top_m"], FT),
                        default=1e6)
    reader.finish()
    values = {"surface_density_kg_m3": density * SLUG_FT3, "scale_height_m": scale * FT,
              "temperature_K": temperature * RANKINE, "top_m": top * FT}
    for engine_name, value in values.items():
        low, high = EXPONENTIAL_RANGES[engine_name]
        # a value at the end of the key's range may convert a rounding outside the engine's
        values[engine_name] = min(max(value, low), high)
    return Exponential(**values)


def _in_file_units(engine_range, factor):
    """``(lower, upper)`` of an engine range (SI) in the file's unit (SI / ``factor``)."""
    low, high = engine_range
    return low / factor, high / factor


def _wind_vector(reader, key):
    vector = reader.vector(key, required=True)
    for component, value in zip(("north", "east", "down"), vector, strict=True):
        if abs(value) > MAX_WIND_FT_S:
            reader.fail(key, f"{component} component must be in [-{MAX_WIND_FT_S}, "
                             f"{MAX_WIND_FT_S}] ft/s, got {value}")
    return tuple(v * FT for v in vector)


def wind_from_table(reader):
    """The wind of ``[wind]`` (None for no wind; see the module docstring)."""
    model = reader.choice("model", {"none", "constant", "linear_shear"}, default="none")
    if model == "none":
        wind = None
    elif model == "constant":
        wind = ConstantWind(_wind_vector(reader, "velocity_ned_ft_s"))
    else:
        lower = reader.number("lower_altitude_ft", -3e4, 3e7, required=True)
        upper = reader.number("upper_altitude_ft", -3e4, 3e7, required=True)
        if not upper > lower:
            reader.fail("upper_altitude_ft", f"must be above lower_altitude_ft = {lower}, "
                                             f"got {upper}")
        wind = LinearShear(lower * FT, _wind_vector(reader, "lower_velocity_ned_ft_s"),
                           upper * FT, _wind_vector(reader, "upper_velocity_ned_ft_s"))
    reader.finish()
    return wind


DAMPING_KEYS = ("span_ft", "chord_ft", "clp_per_rad", "cmq_per_rad", "cnr_per_rad")


def drag_from_table(reader) -> Drag:
    """The ``drag`` model of ``[aero]`` (see the module docstring)."""
    area_m2 = reader.number("reference_area_ft2", 0.0, 1e4, required=True,
                            strict_lower=True) * FT * FT
    if reader.has("cd") == reader.has("cd_mach"):
        reader.fail("cd", "give exactly one of cd (a constant) or cd_mach with mach (a table)")
    if reader.has("cd"):
        if reader.has("mach"):
            reader.fail("mach", "is used only with cd_mach (a table), not with a constant cd")
        cd, mach, table = reader.number("cd", 0.0, 100.0, required=True), None, None
    else:
        cd = None
        mach = reader.vector("mach", length=0, required=True)
        if len(mach) < 2 or any(b <= a for a, b in zip(mach, mach[1:], strict=False)) \
                or mach[0] < 0 or mach[-1] > 1e3:
            reader.fail("mach", f"must hold at least 2 Mach numbers increasing strictly within "
                                f"[0, 1000], got {list(mach)}")
        table = reader.vector("cd_mach", length=len(mach), required=True)
        if not all(0.0 <= v <= 100.0 for v in table):
            reader.fail("cd_mach", f"every value must be in [0, 100], got {list(table)}")
    damping = None
    if any(reader.has(key) for key in DAMPING_KEYS):
        damping = RateDamping(
            reference_area_m2=area_m2,
            span_m=reader.number("span_ft", 0, 1e3, required=True, strict_lower=True) * FT,
            chord_m=reader.number("chord_ft", 0, 1e3, required=True, strict_lower=True) * FT,
            clp_per_rad=reader.number("clp_per_rad", -1e3, 1e3, default=0.0),
            cmq_per_rad=reader.number("cmq_per_rad", -1e3, 1e3, default=0.0),
            cnr_per_rad=reader.number("cnr_per_rad", -1e3, 1e3, default=0.0),
        )
    reader.finish()
    return Drag(reference_area_m2=area_m2, cd=cd, mach=mach, cd_mach=table, damping=damping)
