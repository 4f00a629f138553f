"""The library API under the second reliability review's hostile arguments (area A).

Arguments that passed a constructor and failed later with a TypeError, IndexError or a
NumPy/SciPy message (A04, A20, A28, A29, A34, A41, A46, A50, A59, A64, A70, A71), and silent
results (A09 |sin| > 1 clipped, A40 gravity at the centre, A42 the height of the centre,
A44 latitude 10 rad, A67 the exponential density below the ground): each is now a
ValueError naming the argument and the allowed range or shape. The valid edge cases the
review found handled (NaN passing through, round-off beyond |sin| = 1) stay as they were.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trailblazer.aero import pressure_laws as pl
from trailblazer.atmosphere import tabulated as tb
from trailblazer.flow import local_inclination as li
from trailblazer.motion import planet as pn
from trailblazer.motion import wind as wd


@pytest.fixture(scope="module")
def laws():
    return pl.LawSet.note(6.8, 1.4)


def _column_case(bad):
    grid = np.arange(11.0)
    columns = [np.ones(11)] * 4
    return lambda L: tb.TabulatedAtmosphere("x", grid, bad, *columns[1:])


CASES = {
    "A04": (lambda L: pl.LawSet(np.array([6.8, 21.2]), 1.4),
            "LawSet.mach must be a single number"),
    "A04-str": (lambda L: pl.LawSet("6.8", 1.4), "LawSet.mach must be a single number"),
    "A09": (lambda L: pl.windward_cp("modified", 1.5, L), "sin_delta must be in [-1, 1], got 1.5"),
    "A09-lee": (lambda L: pl.leeward_cp("prandtl_meyer", -3.0, L),
                "sin_delta must be in [-1, 1], got -3.0"),
    "A09-surface": (lambda L: pl.surface_cp([2.0], ["nose"], [True], L),
                    "sin_delta must be in [-1, 1], got 2.0"),
    "A20": (lambda L: pl.surface_cp([0.5], ["nose"], [True], "note"),
            "laws must be a LawSet (e.g. LawSet.note(mach, gamma)), got str 'note'"),
    "A28": (lambda L: li.tangent_cone_cp(0.1, 1e6),
            "no tangent-cone (Taylor-Maccoll) table for mach = 1000000.0, gamma = 1.4"),
    "A29": (lambda L: li.tangent_cone_cp(0.1, 6.8, gamma=1.0000001),
            "no tangent-cone (Taylor-Maccoll) table for mach = 6.8, gamma = 1.0000001"),
    "A34": (lambda L: li.max_cone_angle([6.8, 21.2]),
            "mach must be a single number (one free stream per call), got an array of "
            "shape (2,)"),
    "A34-wedge": (lambda L: li.tangent_wedge_cp(0.1, np.array([6.8, 21.2])),
                  "mach must be a single number"),
    "A40": (lambda L: pn.gravity_acceleration(pn.WGS84_J2, np.zeros(3)),
            "r must not be the planet's centre"),
    "A41": (lambda L: pn.gravity_acceleration(pn.WGS84_J2, [1, 2]),
            "r must be one position (x, y, z) in m, shape (3,), got shape (2,)"),
    "A41-str": (lambda L: pn.gravity_acceleration(pn.WGS84_J2, "abc"),
                "r must be numbers (m), got 'abc'"),
    "A42": (lambda L: pn.geodetic_from_ecef(pn.WGS84_J2, np.zeros(3)),
            "r must be at least a e^2 = 42697.7 m from the centre of 'wgs84_j2'"),
    "A44": (lambda L: pn.ecef_from_geodetic(pn.WGS84_J2, 10.0, 0.0, 0.0),
            "latitude_rad must be in [-1.57"),
    "A44-nan": (lambda L: pn.ecef_from_geodetic(pn.WGS84_J2, 0.1, math.nan, 0.0),
                "longitude_rad must be finite, got nan"),
    "A46": (lambda L: pn.geodetic_from_ecef(pn.WGS84_J2, np.ones((3, 2))),
            "r must hold positions (x, y, z) in m, shape (..., 3), got shape (3, 2)"),
    "A50": (lambda L: wd.ConstantWind("abc"),
            "velocity_ned_m_s must be 3 numbers (north, east, down) in m/s, got 'abc'"),
    "A50-shear": (lambda L: wd.LinearShear(0.0, (0, 0, 0), 1000.0, ["a", "b", "c"]),
                  "upper_velocity_ned_m_s must be 3 numbers"),
    "A59": (_column_case(np.ones(10)),
            "temperature_K must have one value per grid altitude, shape (11,), got shape "
            "(10,)"),
    "A64": (_column_case(["a"] * 11), "temperature_K must be numbers, got ['a'"),
    "A64-grid": (lambda L: tb.TabulatedAtmosphere("x", "abc", *[[1.0]] * 4),
                 "altitude_m must be numbers, got 'abc'"),
    "A67": (lambda L: tb.Exponential().density(-1e6),
            "altitude_m must be in [0, 1000000] m for atmosphere 'exponential', got "
            "-1000000.0 m"),
    "A67-array": (lambda L: tb.Exponential().density(np.array([0.0, 2e6])),
                  "altitude_m must be in [0, 1000000] m"),
    "A70": (lambda L: tb.US1976(step_m=-10), "step_m must be in [0.001, 82000.0] m, got -10.0"),
    "A70-nan": (lambda L: tb.US1976(step_m=math.nan), "step_m must be finite, got nan"),
    "A71": (lambda L: tb.ARDC1959(top_m=-5), "top_m must be > 0.0, got -5.0"),
    "A71-step": (lambda L: tb.ARDC1959(step_m=0.0), "step_m must be in [0.001"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_argument_is_a_value_error_naming_it(case, laws):
    call, words = CASES[case]
    with pytest.raises(ValueError) as info:
        call(laws)
    assert words in str(info.value), str(info.value)


def test_round_off_beyond_a_unit_sine_is_clipped_and_nan_passes(laws):
    k = laws.cp_max
    assert pl.windward_cp("modified", 1.0 + 1e-12, laws) == pytest.approx(k, rel=1e-15)
    assert np.isnan(pl.windward_cp("impact", [0.5, math.nan], laws)[1])   # A10
    assert pl.leeward_cp("zero", -1.0 - 1e-12, laws) == 0.0


def test_the_exponential_density_inside_its_range_is_the_closed_form():
    atm = tb.Exponential(surface_density_kg_m3=1.2, scale_height_m=7000.0)
    h = np.array([0.0, 7000.0, 14000.0])
    assert atm.density(h) == pytest.approx(1.2 * np.exp(-h / 7000.0), rel=1e-15)
    assert atm.density(7000.0) == pytest.approx(atm(7000.0).density_kg_m3, rel=1e-15)


def test_planet_functions_still_agree_with_closed_forms_outside_the_refused_region():
    # a point 50 km from the centre, just outside a e^2 = 42.7 km, on the equator: the
    # height above the ellipsoid is |r| - a there
    lat, lon, height = pn.geodetic_from_ecef(pn.WGS84_J2, [5.0e4, 0.0, 0.0])
    assert lat == 0.0 and lon == 0.0
    assert height == pytest.approx(5.0e4 - pn.WGS84_J2.equatorial_radius_m, rel=1e-12)
    # on a sphere the centre is a point like any other: height -R, as the closed form says
    sphere = pn.NESC_ROUND_NONROTATING
    assert pn.geodetic_from_ecef(sphere, np.zeros(3))[2] == -sphere.equatorial_radius_m
    # gravity of a point mass on the axis: GM / r^2 towards the centre
    g = pn.gravity_acceleration(sphere, [0.0, 0.0, 7.0e6])
    assert g == pytest.approx([0.0, 0.0, -sphere.gm_m3_s2 / 7.0e6**2], rel=1e-15)
    # a latitude of exactly +-90 deg is accepted (the pole)
    pole = pn.ecef_from_geodetic(pn.WGS84_J2, math.pi / 2, 0.0, 0.0)
    assert pole[2] == pytest.approx(pn.WGS84_J2.polar_radius_m, rel=1e-12)


# --- the review's clear errors and handled edge cases stay so ------------------------------

def _grid_atmosphere(**columns):
    base = {"temperature_K": np.ones(11), "pressure_Pa": np.ones(11),
            "density_kg_m3": np.ones(11), "speed_of_sound_m_s": np.ones(11)}
    base.update(columns)
    return tb.TabulatedAtmosphere("x", np.arange(11.0), base["temperature_K"],
                                  base["pressure_Pa"], base["density_kg_m3"],
                                  base["speed_of_sound_m_s"])


CLEAR = {
    "A01": (lambda L: pl.LawSet(mach=1.0, gamma=1.4), "mach must be > 1.0, got 1.0"),
    "A02": (lambda L: pl.LawSet(mach=math.nan, gamma=1.4), "mach must be finite, got nan"),
    "A05": (lambda L: pl.SurfaceLaw("newtonian"), "SurfaceLaw.windward must be one of"),
    "A07": (lambda L: pl.LawSet.preset("bogus", 6.8, 1.4), "preset must be one of"),
    "A08": (lambda L: pl.LawSet(6.8, 1.4, detached="x"), "LawSet.detached must be one of"),
    "A14": (lambda L: pl.windward_cp("bogus", 0.5, L), "windward law must be one of"),
    "A16": (lambda L: pl.surface_cp([0.5], ["wing"], [True], L), "kinds must be in"),
    "A19": (lambda L: pl.surface_cp_fraction([0.5], ["nose"], [1.5], L),
            "visible_fraction must be in [0.0, 1.0], got 1.5"),
    "A23": (lambda L: li.vacuum_cp(0.5), "mach must be > 1.0, got 0.5"),
    "A25": (lambda L: li.tangent_wedge_cp(-0.1, 6.8), "deflection_rad must be in [0.0, "),
    "A26": (lambda L: li.tangent_wedge_cp(1.4, 6.8), "deflection_rad must be in [0.0, "),
    "A32": (lambda L: li.prandtl_meyer_mach(5.0), "nu_rad must be in [0.0, "),
    "A35": (lambda L: pn.Planet("x", -1.0, 6.4e6), "gm_m3_s2 must be in [0.0, 1e+26]"),
    "A37": (lambda L: pn.Planet("x", 3.986e14, 6.4e6, rotation_rate_rad_s=1.0),
            "rotation_rate_rad_s must be in [-0.001, 0.001], got 1.0"),
    "A38": (lambda L: pn.Planet("x", 3.986e14, math.nan),
            "equatorial_radius_m must be finite, got nan"),
    "A47": (lambda L: wd.ConstantWind((math.nan, 0, 0)),
            "velocity_ned_m_s must be finite, got nan"),
    "A49": (lambda L: wd.ConstantWind((1, 2)),
            "velocity_ned_m_s must have 3 components (north, east, down), got 2"),
    "A55": (lambda L: tb.TabulatedAtmosphere("x", [], [], [], [], []),
            "altitude_m must be a 1-D increasing grid with >= 2 points"),
    "A56": (lambda L: _grid_atmosphere(temperature_K=np.full(11, math.nan)),
            "temperature_K must be finite and > 0 on every grid altitude"),
    "A62": (lambda L: _grid_atmosphere(density_kg_m3=-np.ones(11)),
            "density_kg_m3 must be finite and > 0 on every grid altitude"),
    "A65": (lambda L: tb.Exponential(scale_height_m=0),
            "scale_height_m must be in [1.0, 1000000000000.0] m, got 0.0 m"),
    "A68": (lambda L: tb.atmosphere_by_name("US1976"),
            "atmosphere model must be one of ['ardc1959', 'us1976', 'vacuum'], got 'US1976'"),
}


@pytest.mark.parametrize("record", sorted(CLEAR))
def test_clear_errors_of_the_review_stay_clear(record, laws):
    call, words = CLEAR[record]
    with pytest.raises(ValueError) as info:
        call(laws)
    assert words in str(info.value), str(info.value)


def test_edge_inputs_the_review_found_handled(laws):
    assert pl.windward_cp("tangent_cone", [], laws).shape == (0,)                    # A11
    cp = pl.windward_cp("tangent_cone", np.array([0, 1], dtype=int), laws)           # A13
    assert cp[0] == 0.0 and cp[1] == pytest.approx(laws.cp_max, rel=0.2)
    assert pl.surface_cp([], [], [], laws).shape == (0,)                             # A17
    big = pl.surface_cp(np.full((20, 2000), 0.5), ["nose"] * 2000,                   # A22
                        np.ones((20, 2000), dtype=bool), laws)
    assert big.shape == (20, 2000)
    gamma, mach = 1.4, 6.8                                                           # A31
    assert li.prandtl_meyer_cp(3.0, mach, gamma) == pytest.approx(-2 / (gamma * mach**2),
                                                                  rel=1e-12)
    lat, lon, h = pn.geodetic_from_ecef(pn.WGS84_J2, [math.nan, 0.0, 0.0])           # A43
    assert math.isnan(lat) and math.isnan(h)
    shear = wd.LinearShear(0.0, (0, 0, 0), 1000.0, (10, 0, 0))                       # A52
    assert np.all(np.isnan(shear(math.nan)))
    assert list(wd.ConstantWind((1, 2, 3))(math.nan)) == [1.0, 2.0, 3.0]             # A53
    ints = tb.TabulatedAtmosphere("x", np.arange(11), *[np.ones(11, dtype=int)] * 4)  # A58
    assert ints(5.0).density_kg_m3 == 1.0
    many = _grid_atmosphere()                                                        # A61
    assert many(3.5).temperature_K == 1.0
