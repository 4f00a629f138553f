"""``simulate`` under the second reliability review's hostile scenario files.

Records S29-S31 (the exponential atmosphere's key ranges are the engine's, in the file's
units), S50 (a subnormal output step), S63 and S65 (TOML bombs), S73 and S77 (``/dev/zero``
and a FIFO as the scenario) and S58 (a name with a newline and ANSI escapes). Each gives the
exit code 2 with a message naming the file and the key, or runs and prints the name escaped;
none gives a traceback or blocks.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tomllib

import pytest
from conftest import ROOT

from trailblazer.atmosphere.tabulated import EXPONENTIAL_RANGES
from trailblazer.motion import scenario as sc
from trailblazer.motion.scenario import ScenarioError, load_scenario, parse_scenario
from trailblazer.units import FT, RANKINE, SLUG_FT3

#: The review's base case: a drag sphere (cd 0.1) dropped at 30 000 ft, 30 s at 0.1 s.
BASE = """
[scenario]
name = "t"
[run]
duration_s = 30.0
output_step_s = 0.1
[planet]
model = "wgs84_j2"
[atmosphere]
model = "us1976"
[vehicle]
mass_slug = 1.0
inertia_slug_ft2 = [3.6, 3.6, 3.6]
[aero]
model = "drag"
reference_area_ft2 = 0.2
cd = 0.1
[initial]
latitude_deg = 0.0
longitude_deg = 0.0
altitude_ft = 30000.0
euler_deg = [0.0, 0.0, 0.0]
velocity_ned_ft_s = [0.0, 0.0, 0.0]
"""

EXPONENTIAL = {"model": "exponential", "surface_density_slug_ft3": 0.0023769,
               "scale_height_ft": 23800.0, "temperature_dgR": 518.67, "top_ft": 1e6}


def base() -> dict:
    return tomllib.loads(BASE)


def simulate(tmp_path, scenario, *extra):
    out = tmp_path / "out.csv"
    return subprocess.run([sys.executable, "-m", "trailblazer", "simulate", str(scenario),
                           "-o", str(out), *extra], cwd=ROOT, capture_output=True,
                          text=True, timeout=300)


def test_the_base_case_runs(tmp_path):
    assert parse_scenario(base(), "t.toml").duration_s == 30.0


def test_a_subnormal_output_step_is_refused_by_the_row_budget():   # S50
    doc = base()
    doc["run"]["output_step_s"] = 5e-324
    with pytest.raises(ScenarioError) as info:
        parse_scenario(doc, "S50.toml")
    message = str(info.value)
    assert message.startswith("S50.toml: key 'run.output_step_s': ")
    assert "gives inf output rows, above the budget of 1000000 rows" in message


@pytest.mark.parametrize("text", [
    "x = " + "[" * 100_000 + "]" * 100_000,                      # S63: nested arrays
    "x = " + "{a = " * 5000 + "1" + "}" * 5000,                 # S65: nested inline tables
], ids=["arrays", "inline-tables"])
def test_a_toml_bomb_is_a_scenario_error(tmp_path, text):
    path = tmp_path / "bomb.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=r"bomb.toml: arrays or tables nested too deeply"):
        load_scenario(path)


def test_dev_zero_is_refused_without_reading_it():   # S73
    with pytest.raises(ScenarioError, match=r"^/dev/zero: is a device, not a regular file"):
        load_scenario("/dev/zero")


def test_a_fifo_is_refused_without_blocking(tmp_path):   # S77
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    result = simulate(tmp_path, fifo, "-q")
    assert result.returncode == 2
    assert result.stderr.strip() == f"error: {fifo}: is a FIFO, not a regular file; a " \
                                    "scenario is a TOML text file"


def test_a_link_to_a_device_is_refused(tmp_path):
    link = tmp_path / "zero.toml"
    link.symlink_to("/dev/zero")
    with pytest.raises(ScenarioError, match="is a device, not a regular file"):
        load_scenario(link)


def test_a_file_above_the_size_cap_is_refused(tmp_path):
    path = tmp_path / "huge.toml"
    with path.open("wb") as handle:   # sparse: no disk used
        handle.truncate(sc.MAX_SCENARIO_BYTES + 1)
    with pytest.raises(ScenarioError, match=r"larger than 67108864 bytes \(64 MiB\)"):
        load_scenario(path)


def test_a_name_with_control_characters_is_printed_escaped(tmp_path):   # S58
    doc = BASE.replace('name = "t"', 'name = "\\u001b[31mred\\nerror: fake line"')
    path = tmp_path / "S58.toml"
    path.write_text(doc)
    result = simulate(tmp_path, path, "-q")
    assert result.returncode == 0, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("\\x1b[31mred\\nerror: fake line: ended (completed) at t = 30")
    assert "\x1b" not in result.stderr


def test_printable_keeps_unicode_and_escapes_controls():
    assert sc.printable("🚀 émoji ünïcode ✓") == "🚀 émoji ünïcode ✓"
    assert sc.printable("a\tb\rc\x00\u202e") == "a\\tb\\rc\\x00\\u202e"


# --- S29-S31: the exponential atmosphere's key ranges are the engine's --------------------

CONVERSION = {"surface_density_slug_ft3": ("surface_density_kg_m3", SLUG_FT3),
              "scale_height_ft": ("scale_height_m", FT),
              "temperature_dgR": ("temperature_K", RANKINE),
              "top_ft": ("top_m", FT)}


def exponential(**changes) -> dict:
    doc = base()
    doc["atmosphere"] = dict(EXPONENTIAL, **changes)
    doc["initial"]["altitude_ft"] = 100.0
    return doc


@pytest.mark.parametrize("key", sorted(CONVERSION))
@pytest.mark.parametrize("end", ["low", "high"])
def test_exponential_key_ranges_end_where_the_engine_ranges_end(key, end):
    engine, factor = CONVERSION[key]
    low, high = EXPONENTIAL_RANGES[engine]
    at_end = (low if end == "low" else high) / factor
    if key == "top_ft" and end == "low":   # the start must be inside the model
        return
    # the ends themselves are accepted by the key and by the engine ...
    sim = parse_scenario(exponential(**{key: at_end}), "exp.toml")
    got = (sim.atmosphere.altitude_range_m[1] if engine == "top_m"
           else getattr(sim.atmosphere, engine))
    assert math.isclose(got, at_end * factor, rel_tol=1e-12)
    # ... and just beyond them the key names the file, the key and the range in its unit
    beyond = at_end * (1 - 1e-6) if end == "low" else at_end * (1 + 1e-6)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(exponential(**{key: beyond}), "exp.toml")
    message = str(info.value)
    assert message.startswith(f"exp.toml: key 'atmosphere.{key}': must be in "
                              f"[{low / factor}, {high / factor}]"), message


@pytest.mark.parametrize("key, value", [("temperature_dgR", 1e-9),        # S29
                                        ("scale_height_ft", 1.0),           # S31
                                        ("scale_height_ft", 3.2),
                                        ("surface_density_slug_ft3", 1e-40)])
def test_values_the_engine_refuses_are_refused_by_the_key(key, value):   # S29-S31
    with pytest.raises(ScenarioError) as info:
        parse_scenario(exponential(**{key: value}), "exp.toml")
    assert str(info.value).startswith(f"exp.toml: key 'atmosphere.{key}': must be in ")
