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
                                    "scenario file is a TOML text file"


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


# --- the review's other S records: still a clear error naming the key, or handled ---------

PLANET = {"equatorial_radius_ft": 2.0925e7, "gm_ft3_s2": 1.4076e16}


def _set(**tables):
    """A change of the base case: ``table={...}`` replaces keys of that table (None: drop)."""
    def change(doc):
        for table, keys in tables.items():
            if keys is None:
                doc.pop(table, None)
                continue
            target = doc.setdefault(table, {})
            for key, value in keys.items():
                if value is None:
                    target.pop(key, None)
                else:
                    target[key] = value
        return doc
    return change


def _replace(table, content):
    def change(doc):
        doc[table] = content
        return doc
    return change


DRAG_TABLE = {"model": "drag", "reference_area_ft2": 0.2}
EXP = dict(EXPONENTIAL)

CLEAR_RECORDS = {
    "S02": (_replace("planet", dict(PLANET, gm_ft3_s2=-1.4e16)), "planet.gm_ft3_s2",
            "must be in [0.0, 1e+27], got -1.4e+16"),
    "S05": (_replace("planet", dict(PLANET, j2=0.5)), "planet.j2", "must be in [-0.1, 0.1]"),
    "S07": (_set(planet={"gm_ft3_s2": 1.4e16}), "planet.gm_ft3_s2",
            "give either model (a named planet) or the planet's constants, not both"),
    "S08": (_replace("planet", dict(PLANET, equatorial_radius_ft=0.0)),
            "planet.equatorial_radius_ft", "must be in [1000.0, 1000000000000.0], got 0.0"),
    "S11": (_replace("planet", dict(PLANET, gm_ft3_s2="1.4e16")), "planet.gm_ft3_s2",
            "must be a number, got str '1.4e16'"),
    "S13": (_replace("planet", {}), "planet.model", "missing: give a named model"),
    "S14": (_replace("planet", dict(PLANET, flattening=math.nan)), "planet.flattening",
            "must be finite, got nan"),
    "S16": (_replace("wind", {"model": "linear_shear", "lower_altitude_ft": 1000.0,
                              "lower_velocity_ned_ft_s": [0.0, 0.0, 0.0],
                              "upper_altitude_ft": 1000.0,
                              "upper_velocity_ned_ft_s": [10.0, 0.0, 0.0]}),
            "wind.upper_altitude_ft", "must be above lower_altitude_ft = 1000.0, got 1000.0"),
    "S17": (_replace("wind", {"model": "constant", "velocity_ned_ft_s": [5000.0, 0.0, 0.0]}),
            "wind.velocity_ned_ft_s", "north component must be in [-3280.8, 3280.8] ft/s"),
    "S19": (_replace("wind", {"model": "constant", "velocity_ned_ft_s": [math.nan, 0, 0]}),
            "wind.velocity_ned_ft_s", "must hold finite numbers"),
    "S20": (_replace("wind", {"model": "constant"}), "wind.velocity_ned_ft_s",
            "missing (required)"),
    "S22": (_replace("wind", {"model": "linear_shear", "lower_altitude_ft": -1e5,
                              "lower_velocity_ned_ft_s": [0.0, 0.0, 0.0],
                              "upper_altitude_ft": 1000.0,
                              "upper_velocity_ned_ft_s": [10.0, 0.0, 0.0]}),
            "wind.lower_altitude_ft", "must be in [-30000.0, 30000000.0], got -100000.0"),
    "S23": (_replace("wind", {"model": "gust"}), "wind.model",
            "must be one of ['constant', 'linear_shear', 'none'], got 'gust'"),
    "S26": (_replace("atmosphere", dict(EXP, scale_height_ft=0.0)),
            "atmosphere.scale_height_ft", "must be in ["),
    "S28": (_replace("atmosphere", dict(EXP, top_ft=1000.0)), "initial.altitude_ft",
            "must be in [0, 1000] ft for atmosphere 'exponential', got 30000.0"),
    "S32": (_set(atmosphere={"scale_height_ft": 2e4}), "atmosphere.scale_height_ft",
            "unknown key"),
    "S34": (_replace("atmosphere", dict(EXP, temperature_dgR=0.0)),
            "atmosphere.temperature_dgR", "must be in ["),
    "S37": (_set(aero={"cd": -0.1}), "aero.cd", "must be in [0.0, 100.0], got -0.1"),
    "S38": (_replace("aero", dict(DRAG_TABLE, mach=[0.0, 2.0], cd_mach=[0.1, -0.2])),
            "aero.cd_mach", "every value must be in [0, 100], got [0.1, -0.2]"),
    "S40": (_replace("aero", dict(DRAG_TABLE, mach=[0.0, 1.0, 2.0], cd_mach=[0.1, 0.2])),
            "aero.cd_mach", "must be a list of 3 numbers, got [0.1, 0.2]"),
    "S41": (_replace("aero", dict(DRAG_TABLE, mach=[0.0, 2.0, 1.0], cd_mach=[0.1] * 3)),
            "aero.mach", "must hold at least 2 Mach numbers increasing strictly"),
    "S43": (_set(aero={"span_ft": 1.0}), "aero.chord_ft", "missing (required)"),
    "S44": (_set(aero={"reference_area_ft2": 0.0}), "aero.reference_area_ft2",
            "must be in (0.0, 10000.0], got 0.0"),
    "S46": (_replace("aero", dict(DRAG_TABLE, mach=[], cd_mach=[])), "aero.mach",
            "must hold at least 2 Mach numbers"),
    "S47": (_set(run={"duration_s": 1e9}), "run.duration_s",
            "must be in (0, 1000000.0], got 1000000000.0"),
    "S49": (_set(run={"output_step_s": 1e-9}), "run.output_step_s",
            "gives 30000000001 output rows, above the budget of 1000000 rows"),
    "S52": (_set(integrator={"max_step_s": 5e-324}), "integrator.max_step_s",
            "= inf steps, above the step budget max_steps = 1000000"),
}


@pytest.mark.parametrize("record", sorted(CLEAR_RECORDS))
def test_a_bad_key_names_the_file_the_key_and_the_range(record):
    change, key, words = CLEAR_RECORDS[record]
    with pytest.raises(ScenarioError) as info:
        parse_scenario(change(base()), f"{record}.toml")
    message = str(info.value)
    assert message.startswith(f"{record}.toml: key '{key}': "), message
    assert words in message, message


@pytest.mark.parametrize("record, text, words", [
    ("S64", "[" + ".".join(["a"] * 20000) + "]\n", "key 'a': unknown key"),
    ("S67", BASE.replace('name = "t"', 'name = "t"\n"name" = "u"'),
     "not valid TOML: Cannot overwrite a value"),
    ("S68", BASE + "[run]\nduration_s = 1.0\n", "not valid TOML: Cannot declare ('run',) twice"),
    ("S70", BASE.replace("cd = 0.1", "cd = 0.1\ncd = 0.2"),
     "not valid TOML: Cannot overwrite a value"),
])
def test_malformed_toml_names_the_file_and_the_problem(tmp_path, record, text, words):
    path = tmp_path / f"{record}.toml"
    path.write_text(BASE + text if record == "S64" else text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert words in str(info.value)


@pytest.mark.parametrize("record, change", [
    ("S04", _replace("planet", dict(PLANET, flattening=0.1, j2=0.1))),
    ("S35", _replace("aero", dict(DRAG_TABLE, mach=[0.0, 1.0, 2.0], cd_mach=[0.3, 0.2, 0.1]))),
    ("S56", _set(scenario={"name": "🚀 émoji ünïcode ✓"})),
    ("S59", _set(scenario={"name": "<script>alert(1)</script>",
                           "description": "<img src=x onerror=alert(1)>"})),
    ("S62", _set(scenario={"description": "d" * 1_000_000})),
])
def test_edge_inputs_the_review_found_handled_still_parse(record, change):
    sim = parse_scenario(change(base()), f"{record}.toml")
    assert sim.duration_s == 30.0


def test_no_gravity_and_no_air_keeps_the_body_where_it_is():   # S01
    doc = _replace("planet", dict(PLANET, gm_ft3_s2=0.0))(base())
    doc["atmosphere"] = {"model": "vacuum"}
    result, table = sc.run_scenario(parse_scenario(doc, "S01.toml"))
    assert len(table) == 301
    assert table["altitudeMsl_ft"].to_numpy() == pytest.approx(30000.0, abs=1e-6)


def test_an_updraft_blows_a_light_sphere_upward():   # S25
    doc = _replace("wind", {"model": "constant",
                            "velocity_ned_ft_s": [0.0, 0.0, -3000.0]})(base())
    result, table = sc.run_scenario(parse_scenario(doc, "S25.toml"))
    assert table["altitudeMsl_ft"].iloc[-1] > 30000.0


def test_a_step_budget_of_one_stops_the_run_with_code_3(tmp_path, capsys):   # S53
    doc = BASE + "[integrator]\nmax_steps = 1\n"
    path = tmp_path / "S53.toml"
    path.write_text(doc)
    code = sc.simulate_command(path, tmp_path / "S53.csv", progress=False)
    err = capsys.readouterr().err
    assert code == 3
    assert "stopped after 1 integrator steps" in err and "Traceback" not in err


def test_the_strongest_gravity_on_the_smallest_planet_hits_the_ground():   # S10
    doc = _replace("planet", {"equatorial_radius_ft": 1000.0, "gm_ft3_s2": 1e27})(base())
    result, table = sc.run_scenario(parse_scenario(doc, "S10.toml"))
    assert result.status == "ground impact"
    assert table["altitudeMsl_ft"].iloc[-1] == pytest.approx(0.0, abs=1e-3)


def test_long_comments_are_read(tmp_path):   # S61, scaled to 5 MB
    path = tmp_path / "S61.toml"
    path.write_text(("#" + "c" * 999 + "\n") * 5000 + BASE)
    assert load_scenario(path).duration_s == 30.0


@pytest.mark.parametrize("record", ["S71", "S79"])
def test_an_output_symlink_is_replaced_and_its_target_untouched(tmp_path, record, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE)
    decoy = tmp_path / "decoy"
    decoy.write_text("root:x:0:0\n")
    link = tmp_path / "out.csv"
    link.symlink_to(decoy if record == "S71" else tmp_path / "no_such_dir" / "x.csv")
    assert sc.simulate_command(scenario, link, progress=False) == 0
    assert not link.is_symlink() and link.read_text().startswith("time")
    assert decoy.read_text() == "root:x:0:0\n"
    assert not (tmp_path / "no_such_dir").exists()


def test_the_csv_can_go_to_standard_output(tmp_path):   # S76
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE)
    result = subprocess.run([sys.executable, "-m", "trailblazer", "simulate", str(scenario),
                             "-o", "/dev/stdout", "-q"], cwd=ROOT, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("time") and len(result.stdout.splitlines()) == 302


def test_a_relative_output_path_out_of_the_working_directory_is_written_there(tmp_path):
    # S74: the path is the user's choice; it is written where it points, and said so
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE)
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    (tmp_path / "out").mkdir()
    result = subprocess.run([sys.executable, "-m", "trailblazer", "simulate", str(scenario),
                             "-o", "../../out/x.csv"], cwd=work, capture_output=True,
                            text=True, timeout=300, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert result.returncode == 0, result.stderr
    assert "-> ../../out/x.csv" in result.stderr
    assert len((tmp_path / "out" / "x.csv").read_text().splitlines()) == 302


def test_a_long_table_is_written_in_pieces_with_progress_and_the_same_bytes(tmp_path,
                                                                             monkeypatch):
    # S55
    """A long time history (the review's 990 001 rows took a minute to write, silently) is
    written piece by piece with a progress line each; the file is the one-piece file."""
    import numpy as np
    import pandas as pd

    from trailblazer.motion import scenario

    table = pd.DataFrame({"time": np.linspace(0.0, 1.0, 2501),
                          "altitudeMsl_ft": np.linspace(3e4, 2.9e4, 2501) / 3.0})
    scenario.write_time_history(table, tmp_path / "one.csv")
    monkeypatch.setattr(scenario, "WRITE_CHUNK_ROWS", 1000)
    calls = []
    scenario.write_time_history(table, tmp_path / "pieces.csv",
                                progress=lambda done, rows: calls.append((done, rows)))
    assert calls == [(1000, 2501), (2000, 2501), (2501, 2501)]
    assert (tmp_path / "pieces.csv").read_bytes() == (tmp_path / "one.csv").read_bytes()


def test_time_history_csv_is_the_text_pandas_writes(tmp_path):
    """The engine writes its CSV without pandas; the bytes are pandas' ``to_csv`` with
    ``"%.12g"`` (NaN empty), for ordinary, tiny, huge, negative-zero, infinite and NaN values
    and for a real run's table."""
    import numpy as np
    import pandas as pd

    from trailblazer.motion import scenario
    from trailblazer.motion.outputs import time_history_columns

    rng = np.random.default_rng(7)
    values = rng.standard_normal(400) * 10.0 ** rng.integers(-300, 300, 400)
    values[:6] = [0.0, -0.0, np.inf, -np.inf, np.nan, 5e-324]
    columns = {"time": np.arange(400) * 0.1, "x_ft": values, "y": values[::-1].copy()}
    scenario.write_time_history(columns, tmp_path / "ours.csv")
    expected = pd.DataFrame(columns).to_csv(index=False, float_format="%.12g",
                                            lineterminator="\n")
    assert (tmp_path / "ours.csv").read_text() == expected

    result = scenario.simulate(scenario.load_scenario(ROOT / "scenarios" / "nesc_case02.toml"))
    table = time_history_columns(result)
    scenario.write_time_history(table, tmp_path / "run.csv")
    assert (tmp_path / "run.csv").read_text() == pd.DataFrame(table).to_csv(
        index=False, float_format="%.12g", lineterminator="\n")
