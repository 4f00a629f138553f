"""Planet constants, drag, wind and the exponential atmosphere: formulas and bad input.

Bad ``[planet]``, ``[aero] model = "drag"``, ``[wind]`` and ``[atmosphere]`` input must give
a ScenarioError naming the file, the key and the allowed range; the models themselves are
checked against their defining formulas.
"""

import copy
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from trailblazer.atmosphere.tabulated import AmbientState, Exponential
from trailblazer.motion.aero import Drag, RateDamping
from trailblazer.motion.integrate import air_relative, initial_state_vector
from trailblazer.motion.planet import NESC_ROUND_ROTATING, PLANETS, WGS84_J2
from trailblazer.motion.scenario import ScenarioError, load_scenario, parse_scenario
from trailblazer.motion.wind import ConstantWind, LinearShear
from trailblazer.units import FT, SLUG_FT3

ROOT = Path(__file__).resolve().parent.parent
SHEAR = tomllib.loads((ROOT / "scenarios" / "nesc_case08.toml").read_text())
AIR = AmbientState(250.0, 3e4, 0.4, 317.0)


@pytest.mark.parametrize("table, drop, changes, key, words", [
    ("planet", [], {"gm_ft3_s2": 1e16}, "planet.gm_ft3_s2", ["not both"]),
    ("planet", ["model"], {"equatorial_radius_ft": 1.0}, "planet.equatorial_radius_ft",
     ["[1000.0, 1000000000000.0]", "1.0"]),
    ("planet", ["model"], {"equatorial_radius_ft": 2e7, "gm_ft3_s2": -1.0}, "planet.gm_ft3_s2",
     ["[0.0, 1e+27]", "-1.0"]),
    ("planet", ["model"], {"equatorial_radius_ft": 2e7, "gm_ft3_s2": 1e16, "flattening": 0.5},
     "planet.flattening", ["[0.0, 0.1]", "0.5"]),
    ("planet", ["model"], {"equatorial_radius_ft": 2e7, "gm_ft3_s2": 1e16, "j2": 1.0},
     "planet.j2", ["[-0.1, 0.1]", "1.0"]),
    ("planet", ["model"], {"equatorial_radius_ft": 2e7, "gm_ft3_s2": 1e16,
                           "rotation_rate_rad_s": 1.0},
     "planet.rotation_rate_rad_s", ["[-0.001, 0.001]", "1.0"]),
    ("planet", ["model"], {}, "planet.model", ["nesc_round_rotating", "equatorial_radius_ft"]),
    ("planet", [], {"model": "moon"}, "planet.model", ["must be one of", "'moon'"]),
    ("aero", [], {"cd": -0.1}, "aero.cd", ["[0.0, 100.0]", "-0.1"]),
    ("aero", [], {"cd_mach": [0.1, 0.2]}, "aero.cd", ["exactly one of cd"]),
    ("aero", [], {"mach": [0, 1]}, "aero.mach", ["only with cd_mach"]),
    ("aero", ["cd"], {"mach": [0, 2, 1], "cd_mach": [0.1, 0.2, 0.3]}, "aero.mach",
     ["increasing strictly within [0, 1000]", "[0.0, 2.0, 1.0]"]),
    ("aero", ["cd"], {"mach": [0, 1], "cd_mach": [0.1]}, "aero.cd_mach", ["list of 2"]),
    ("aero", ["cd"], {"mach": [0, 1], "cd_mach": [0.1, -2.0]}, "aero.cd_mach",
     ["[0, 100]", "-2.0"]),
    ("aero", [], {"reference_area_ft2": 0.0}, "aero.reference_area_ft2",
     ["(0.0, 10000.0]", "0.0"]),
    ("aero", [], {"span_ft": 1.0}, "aero.chord_ft", ["missing"]),
    ("aero", [], {"span_ft": 1.0, "chord_ft": 1.0, "cmq_per_rad": 5e3}, "aero.cmq_per_rad",
     ["[-1000.0, 1000.0]", "5000.0"]),
    ("wind", [], {"model": "gale"}, "wind.model", ["must be one of", "'gale'"]),
    ("wind", [], {"upper_velocity_ned_ft_s": [0, 5000, 0]}, "wind.upper_velocity_ned_ft_s",
     ["east component", "[-3280.8, 3280.8] ft/s", "5000.0"]),
    ("wind", [], {"upper_altitude_ft": -5.0}, "wind.upper_altitude_ft",
     ["above lower_altitude_ft = 0.0", "-5.0"]),
    ("wind", [], {"lower_altitude_ft": -1e6}, "wind.lower_altitude_ft",
     ["[-30000.0, 30000000.0]", "-1000000.0"]),
    ("wind", [], {"velocity_ned_ft_s": [0, 1, 0]}, "wind.velocity_ned_ft_s", ["unknown key"]),
    ("wind", ["lower_velocity_ned_ft_s"], {}, "wind.lower_velocity_ned_ft_s", ["missing"]),
    ("atmosphere", [], {"model": "exponential"}, "atmosphere.surface_density_slug_ft3",
     ["missing"]),
    ("atmosphere", [], {"model": "exponential", "surface_density_slug_ft3": 0.002,
                        "scale_height_ft": 0.5},
     "atmosphere.scale_height_ft", [f"[{1.0 / FT}, {1e12 / FT}]", "0.5"]),
    ("atmosphere", [], {"model": "exponential", "surface_density_slug_ft3": -0.002,
                        "scale_height_ft": 2e4},
     "atmosphere.surface_density_slug_ft3", [f"[{1e-30 / SLUG_FT3}, {1e4 / SLUG_FT3}]",
                                             "-0.002"]),
    ("atmosphere", [], {"model": "exponential", "surface_density_slug_ft3": 0.002,
                        "scale_height_ft": 2e4, "top_ft": 1000.0},
     "initial.altitude_ft", ["[0, 1000] ft", "'exponential'", "30000.0"]),
    ("atmosphere", [], {"scale_height_ft": 2e4}, "atmosphere.scale_height_ft",
     ["unknown key"]),
])
def test_bad_environment_input_names_key_and_range(table, drop, changes, key, words):
    doc = copy.deepcopy(SHEAR)
    for name in drop:
        doc[table].pop(name)
    doc[table].update(changes)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(doc, source="env.toml")
    message = str(info.value)
    assert message.startswith(f"env.toml: key '{key}'"), message
    for word in words:
        assert word in message, message


def test_planet_constants_give_the_same_planet_as_the_named_model():
    doc = copy.deepcopy(SHEAR)
    doc["planet"] = {"name": "mine", "equatorial_radius_ft": 20902255.199,
                     "gm_ft3_s2": 1.4076443110e16, "rotation_rate_rad_s": 7.292115e-5}
    mine = parse_scenario(doc, source="env.toml").planet
    named = PLANETS["nesc_round_rotating"]
    assert mine.name == "mine"
    for attribute in ("gm_m3_s2", "equatorial_radius_m", "flattening", "j2",
                      "rotation_rate_rad_s"):
        assert getattr(mine, attribute) == pytest.approx(getattr(named, attribute), rel=1e-15)


def test_nesc_round_earth_constants():
    """GM = 1.4076443110e16 ft^3/s^2, R = 20 902 255.199 ft (NASA/TM-2015-218675)."""
    for name, rate in (("nesc_round_nonrotating", 0.0), ("nesc_round_rotating", 7.292115e-5)):
        planet = PLANETS[name]
        assert planet.gm_m3_s2 / 0.3048**3 == pytest.approx(1.4076443110e16, rel=1e-15)
        assert planet.equatorial_radius_m / 0.3048 == pytest.approx(20902255.199, rel=1e-15)
        assert planet.flattening == 0.0 and planet.j2 == 0.0
        assert planet.rotation_rate_rad_s == rate


def test_drag_acts_along_the_air_velocity_with_q_s_cd():
    drag = Drag(reference_area_m2=0.02, cd=0.5)
    v = np.array([30.0, -40.0, 120.0])
    force, moment = drag.forces_and_moments(v, (0.1, 0.2, 0.3), AIR)
    speed = np.linalg.norm(v)
    np.testing.assert_allclose(force, -0.5 * AIR.density_kg_m3 * speed**2 * 0.02 * 0.5
                               * v / speed, rtol=1e-14)
    assert np.all(moment == 0.0)
    assert np.all(drag.forces_and_moments((0.0, 0.0, 0.0), (0, 0, 0), AIR)[0] == 0.0)


def test_drag_table_in_mach_and_rate_damping_combined():
    damping = RateDamping(reference_area_m2=0.02, span_m=0.1, chord_m=0.2, clp_per_rad=-1.0,
                          cmq_per_rad=-2.0, cnr_per_rad=-3.0)
    drag = Drag(reference_area_m2=0.02, mach=(0.0, 1.0, 2.0), cd_mach=(0.4, 0.8, 0.6),
                damping=damping)
    assert drag.drag_coefficient(0.5) == pytest.approx(0.6)
    assert drag.drag_coefficient(1.5) == pytest.approx(0.7)
    assert drag.drag_coefficient(5.0) == pytest.approx(0.6)    # held beyond the table
    v = np.array([1.5 * AIR.speed_of_sound_m_s, 0.0, 0.0])
    w = np.array([0.1, 0.2, 0.3])
    force, moment = drag.forces_and_moments(v, w, AIR)
    q = 0.5 * AIR.density_kg_m3 * v[0] ** 2
    np.testing.assert_allclose(force, [-q * 0.02 * 0.7, 0.0, 0.0], rtol=1e-13)
    np.testing.assert_allclose(moment, damping.forces_and_moments(v, w, AIR)[1], rtol=1e-15)
    with pytest.raises(ValueError, match="either cd"):
        Drag(reference_area_m2=0.02)
    with pytest.raises(ValueError, match="cd_mach"):
        Drag(reference_area_m2=0.02, mach=(0.0, 1.0), cd_mach=(0.1,))


def test_wind_models():
    constant = ConstantWind((1.0, 2.0, 3.0))
    assert constant(1e4).tolist() == [1.0, 2.0, 3.0]
    shear = LinearShear(0.0, (0.0, -6.096, 0.0), 9144.0, (0.0, 21.336, 0.0))
    assert shear(4572.0)[1] == pytest.approx(0.5 * (21.336 - 6.096))
    assert shear(-100.0)[1] == pytest.approx(-6.096)     # held below the lower altitude
    assert shear(2e4)[1] == pytest.approx(21.336)        # and above the upper one
    with pytest.raises(ValueError, match="upper_altitude_m"):
        LinearShear(10.0, (0, 0, 0), 5.0, (0, 0, 0))
    with pytest.raises(ValueError, match="velocity_ned_m_s"):
        ConstantWind((0.0, 2000.0, 0.0))


def test_air_relative_velocity_with_wind_at_the_equator():
    """At rest on the rotating Earth at latitude 0, longitude 30 deg, yaw 0: the air velocity
    is minus the wind; body x points north, y east, z down."""
    from trailblazer.motion.integrate import InitialState

    state = InitialState(latitude_rad=0.0, longitude_rad=math.radians(30.0), altitude_m=1000.0)
    y = initial_state_vector(NESC_ROUND_ROTATING, state)
    wind = ConstantWind((3.0, 4.0, -1.0))
    v_air, _, _, altitude = air_relative(NESC_ROUND_ROTATING, 0.0, y, wind)
    np.testing.assert_allclose(v_air, [-3.0, -4.0, 1.0], atol=1e-9)
    assert altitude == pytest.approx(1000.0, abs=1e-6)
    # later in time (the Earth has turned) and on the ellipsoid, the same holds
    y2 = initial_state_vector(WGS84_J2, InitialState(latitude_rad=0.7, altitude_m=500.0))
    v_air2, *_ = air_relative(WGS84_J2, 0.0, y2, wind)
    assert np.linalg.norm(v_air2) == pytest.approx(math.sqrt(26.0), rel=1e-12)


def test_exponential_atmosphere_formula():
    model = Exponential(surface_density_kg_m3=1.2, scale_height_m=7000.0, temperature_K=250.0)
    state = model(7000.0)
    assert state.density_kg_m3 == pytest.approx(1.2 / math.e, rel=1e-15)
    assert state.pressure_Pa == pytest.approx(1.2 / math.e * 287.05287 * 250.0, rel=1e-15)
    assert state.speed_of_sound_m_s == pytest.approx(math.sqrt(1.4 * 287.05287 * 250.0))
    with pytest.raises(ValueError, match="altitude_m"):
        model(2e6)
    with pytest.raises(ValueError, match="scale_height_m"):
        Exponential(scale_height_m=0.1)


def test_worked_examples_load():
    """Every scenario file in scenarios/ is valid."""
    for path in sorted((ROOT / "scenarios").glob("*.toml")):
        assert load_scenario(path).name == path.stem


def test_readme_example_is_the_case7_scenario():
    """The README's scenario example parses, and flies what scenarios/nesc_case07.toml does."""
    text = (ROOT / "README.md").read_text()
    block = text.split("```toml\n", 1)[1].split("```", 1)[0]
    example = parse_scenario(tomllib.loads(block), source="README.md")
    case7 = load_scenario(ROOT / "scenarios" / "nesc_case07.toml")
    for field in ("planet", "wind", "aero", "mass", "initial", "duration_s", "output_step_s"):
        assert getattr(example, field) == getattr(case7, field), field
