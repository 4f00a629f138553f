"""What the package expects of each key of the value files in ``data/``: unit and range.

The ``unit`` column of a value file says in which unit its author wrote the value; the code
that reads the key expects one unit. :func:`expectation` returns that unit (and, where the
physics bounds it, the allowed range of the value) for a key of a file. The loader
(:func:`trailblazer.note.data.load_value_rows`) converts a value written in another unit of
the same dimension (``1.625,ft`` for a key read in inches gives 19.5) through
:data:`trailblazer.units.UNITS`, and refuses a unit of another dimension or a value outside
the range, naming file, line, column, key, value and range.

Rules are tried in order, the file's own rules first; the first whose pattern
(``fnmatch.fnmatchcase``) matches the key wins. General rules read the unit from the
key's name (``_deg``, ``_in``, ``_ft_s`` ...), the convention of the package. A test checks
that every key of every shipped value file has a rule and that the rule's unit is the one
the file is written in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fnmatch import fnmatchcase

__all__ = ["Expectation", "GENERAL_RULES", "FILE_RULES", "expectation"]


@dataclass(frozen=True)
class Expectation:
    """Unit a key is read in and its allowed range ``[low, high]`` (open ends if flagged)."""

    unit: str
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False

    def contains(self, value: float) -> bool:
        """True when ``value`` lies in the range."""
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def describe(self) -> str:
        """The range in interval notation, e.g. ``(0, 1)`` or ``> 0``."""
        if math.isinf(self.low) and math.isinf(self.high):
            return "any finite value"
        if math.isinf(self.high):
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if math.isinf(self.low):
            return f"{'<' if self.high_open else '<='} {self.high:g}"
        return (f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}"
                f"{')' if self.high_open else ']'}")


def _positive(unit: str) -> Expectation:
    return Expectation(unit, 0.0, math.inf, low_open=True)


def _open(unit: str, low: float, high: float) -> Expectation:
    return Expectation(unit, low, high, low_open=True, high_open=True)


#: Unit from the key's name, for every file (more specific suffixes first).
GENERAL_RULES: tuple[tuple[str, Expectation], ...] = (
    ("*_per_rad", Expectation("1/rad")),
    ("*_per_ft", Expectation("1/ft")),
    ("*_rad_s", Expectation("rad/s")),
    ("*_ft_s2", Expectation("ft/s^2")),
    ("*_ft_s", Expectation("ft/s")),
    ("*_slug_ft2", _positive("slug*ft^2")),
    ("*_ft2", Expectation("ft^2")),
    ("*_ft", Expectation("ft")),
    ("*_in", Expectation("in")),
    ("*_deg", Expectation("deg")),
    ("*_rad", Expectation("rad")),
    ("*_lb", Expectation("lb")),
    ("*_over_base_radius", _open("1", 0.0, 1.0)),
    ("*_over_base_diameter", _positive("1")),
)

#: Rules of one file (by stem), tried before :data:`GENERAL_RULES`.
FILE_RULES: dict[str, tuple[tuple[str, Expectation], ...]] = {
    "models": (
        ("*.half_angle_deg", _open("deg", 0.0, 90.0)),
        ("*.bluntness", _open("1", 0.0, 1.0)),
        ("scale.*", Expectation("1", 0.0, 1.0, low_open=True)),
        ("*base_diameter_in", _positive("in")),
    ),
    "afterbodies": (
        ("physical_boundary_angle_deg", _open("deg", 0.0, 90.0)),
    ),
    "figure_callouts": (
        ("*.angle_*deg", Expectation("deg")),
        ("fig*.c*", _positive("in")),
    ),
    "table1": (
        ("*.cg_body_diameters", _positive("1")),
        ("*.weight_lb", _positive("lb")),
        ("*.gravity_ft_s2", _positive("ft/s^2")),
        ("*.reference_area_ft2", _positive("ft^2")),
        ("*.reference_length_ft", _positive("ft")),
        ("*.altitude_ft", Expectation("ft", 0.0)),
        ("*.flight_path_angle_rad", Expectation("rad", -math.pi, math.pi)),
    ),
    "test_conditions": (
        ("*.mach_accuracy", Expectation("1", 0.0)),
        ("*mach*", _positive("1")),
        ("*.stagnation_pressure", _positive("atm")),
        ("*.stagnation_temperature", Expectation("F", -459.67, math.inf, low_open=True)),
        ("helium.stagnation_temperature_other_reading",
         Expectation("F", -459.67, math.inf, low_open=True)),
        ("*reynolds_per_ft*", _positive("1/ft")),
        ("angle_of_attack_accuracy", Expectation("deg", 0.0)),
        ("*.alpha_max", Expectation("deg", 0.0, 180.0)),
        ("flow_turn.altitude", Expectation("ft", 0.0)),
        ("flow_turn.velocity", _positive("ft/s")),
        ("flow_turn.equilibrium", Expectation("deg")),
        ("flow_turn.frozen", Expectation("deg")),
        ("physical_boundary_angle", _open("deg", 0.0, 90.0)),
        ("*.gamma", Expectation("1", 1.0, 3.0, low_open=True)),
    ),
    "note_statements": (
        ("*.cn_slope_below_theory", Expectation("1", 0.0, 1.0)),
        ("*.cn_max_increase_percent", Expectation("percent")),
    ),
    "reconstruction": (
        ("cn_reading.*", Expectation("1", 0.0, 1.0)),
        ("cn_deficit_offset.*", Expectation("percentage points", -100.0, 100.0)),
        ("cn_recovery.*", Expectation("1", 0.0, 1.0)),
        ("xcp_mach_shift.*", Expectation("body diameters")),
        ("fig10.label_mach", _positive("1")),
        ("boundary_reading.*", _open("deg", 0.0, 90.0)),
        ("lip_radius.*", _open("r_lip / R", 0.0, 1.0)),
        ("base_diameter.*", _positive("in")),
        ("reference_area.*", Expectation("ft^2", 0.0)),
        ("damping_length.*", Expectation("ft", 0.0)),
        ("arm_length.*", Expectation("ft", 0.0)),
        ("cmq_rate.*", _positive("1")),
        ("table1_rates.*", Expectation("rad/s")),
        ("table1_weight.*", _positive("lb")),
        ("atmosphere.*", Expectation("year", 1900.0, 2100.0)),
    ),
    "atmosphere_reference": (
        ("*.temperature", _positive("K")),
        ("*.pressure", _positive("Pa")),
        ("*.density", _positive("kg/m^3")),
    ),
}


def expectation(file_stem: str, key: str) -> Expectation | None:
    """The :class:`Expectation` of ``key`` in the value file ``file_stem``, or None."""
    for pattern, expected in (*FILE_RULES.get(file_stem, ()), *GENERAL_RULES):
        if fnmatchcase(key, pattern):
            return expected
    return None
