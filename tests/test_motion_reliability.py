"""Bad and edge-case scenarios and output paths of ``simulate``: refused or run, never a crash.

Each case below (labelled S.. scenario, O.. output path, C.. command line) is a call of
``simulate_command`` (or the command line).
Expected: the exit code and the words the message must contain (file, key, value, allowed
range), or for the runs that must succeed, numbers of the written time history checked
against the scenario (its start, its event) or a closed form.

Exit codes of ``simulate``: 0 ended normally (duration, ground, floor), 2 bad scenario or
output path (nothing run), 3 a guard stopped the run, 4 the CSV could not be written,
130 interrupted.
"""

import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from trailblazer.cli import main
from trailblazer.motion.scenario import simulate_command

ROOT = Path(__file__).resolve().parent.parent
CASE1 = (ROOT / "scenarios" / "nesc_case01.toml").read_text()
CASE3 = (ROOT / "scenarios" / "nesc_case03.toml").read_text()
MODEL1 = (ROOT / "scenarios" / "trailblazer_model1.toml").read_text()


def sub(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


def without_line(text, start):
    lines = [line for line in text.splitlines(keepends=True) if not line.startswith(start)]
    assert len(lines) < len(text.splitlines())
    return "".join(lines)


def without_table(text, name):
    start = text.index(f"[{name}]")
    end = text.index("\n[", start + 1) + 1
    return text[:start] + text[end:]


ALPHA = "alpha_deg = [0, 2.5, 5, 7.5, 10, 12.5, 15, 17.5, 20, 22.5, 25, 27.5, 30]"
CA = "ca = [0.42445, 0.425069,"

# (review id, scenario text, expected exit code, words the stderr message must contain)
REJECTED = [
    ("S01", without_table(CASE1, "run"), ["'run'", "missing table"]),
    ("S02", without_line(CASE1, "duration_s"), ["'run.duration_s'", "missing"]),
    ("S03", sub(CASE1, "duration_s = 30.0", 'duration_s = "30"'),
     ["'run.duration_s'", "must be a number", "'30'"]),
    ("S04", sub(CASE1, "duration_s = 30.0", "duration_s = nan"),
     ["'run.duration_s'", "finite", "nan"]),
    ("S05", sub(CASE1, "duration_s = 30.0", "duration_s = inf"),
     ["'run.duration_s'", "finite", "inf"]),
    ("S06", sub(CASE1, "mass_slug = 1.0", "mass_slug = -1.0"),
     ["'vehicle.mass_slug'", "(0, 10000000.0]", "-1.0"]),
    ("S07", sub(CASE1, "inertia_slug_ft2 = [0.1, 0.1, 0.1]",
                "inertia_slug_ft2 = [0.1, -0.1, 0.1]"),
     ["'vehicle.inertia_slug_ft2'", "Iyy", "(0, 1e9] slug ft^2", "-0.1"]),
    ("S08", sub(CASE1, "duration_s = 30.0", "duration_s = 1e6"),
     ["'run.output_step_s'", "10000001 output rows", "budget of 1000000 rows"]),
    ("S09", sub(sub(sub(CASE1, "duration_s = 30.0", "duration_s = 1e6"),
                    "output_step_s = 0.1", "output_step_s = 0.001"),
                "altitude_ft = 30000.0", "altitude_ft = 2.9e7"),
     ["'run.output_step_s'", "1000000001 output rows", "budget of 1000000 rows"]),
    ("S10", sub(CASE1, "output_step_s = 0.1", "output_step_s = 0.0"),
     ["'run.output_step_s'", "(0, 10000.0]", "0.0"]),
    ("S11", sub(CASE1, "duration_s = 30.0", "duration_s = 30.0\nduraton_s = 30.0"),
     ["'run.duraton_s'", "unknown key"]),
    ("S12", sub(CASE1, "altitude_ft = 30000.0", "altitude_ft = -1000.0"),
     ["'initial.altitude_ft'", ">= 0 ft", "-1000.0"]),
    ("S13", sub(sub(CASE1, "altitude_ft = 30000.0", "altitude_ft = -1000.0"),
                'model = "us1976"', 'model = "vacuum"'),
     ["'initial.altitude_ft'", ">= 0 ft", "-1000.0"]),
    ("S14", "this is not = = toml [[[", ["not valid TOML", "line 1"]),
    ("S15", "", ["'scenario'", "missing table"]),
    ("S16", sub(CASE1, "inertia_slug_ft2 = [0.1, 0.1, 0.1]", "inertia_slug_ft2 = [0.1, 0.1]"),
     ["'vehicle.inertia_slug_ft2'", "list of 3", "[0.1, 0.1]"]),
    ("S17", sub(CASE1, "inertia_slug_ft2 = [0.1, 0.1, 0.1]",
                "inertia_slug_ft2 = [10, 0.1, 0.1]"),
     ["'vehicle.inertia_slug_ft2'", "[10.0, 0.1, 0.1] slug ft^2", "triangle"]),
    ("S18", sub(CASE1, "mass_slug = 1.0", "mass_slug = true"),
     ["'vehicle.mass_slug'", "must be a number", "bool True"]),
    ("S19", sub(CASE1, "mass_slug = 1.0", "mass_slug = 1.0\nweight_lb = 32.0"),
     ["'vehicle.mass_slug'", "exactly one of mass_slug or weight_lb"]),
    ("S20", sub(CASE1, 'model = "wgs84_j2"', 'model = "mars"'),
     ["'planet.model'", "must be one of", "wgs84_j2", "'mars'"]),
    ("S21", sub(CASE1, 'name = "nesc_case01"', 'name = "nesc_case01"\nrun = 5'),
     ["'scenario.run'", "unknown key"]),
    ("S22", sub(sub(CASE1, "body_rate_wrt_inertial_deg_s = [0.0, 0.0, 0.0]",
                    "body_rate_wrt_inertial_deg_s = [1e6, 2e5, 0.0]"),
                "inertia_slug_ft2 = [0.1, 0.1, 0.1]", "inertia_slug_ft2 = [0.1, 0.2, 0.25]"),
     ["'initial.body_rate_wrt_inertial_deg_s'", "1.0198e+06 deg/s",
      "integrator.max_rate_deg_s = 57000 deg/s"]),
    ("S24", sub(CASE1, "rtol = 1e-12", "rtol = 0.5"),
     ["'integrator.rtol'", "[1e-14, 0.01]", "0.5"]),
    ("S25", sub(CASE1, 'method = "DOP853"', 'method = "Euler"'),
     ["'integrator.method'", "must be one of", "DOP853", "'Euler'"]),
    ("S26", sub(MODEL1, ALPHA, ALPHA.replace("[0, 2.5, 5,", "[0, 5, 2.5,")),
     ["'aero.alpha_deg'", "must increase strictly within [0, 180] deg"]),
    ("S27", sub(MODEL1, CA, "ca = [0.425069,"), ["'aero.ca'", "list of 13 numbers"]),
    ("S28", sub(MODEL1, ALPHA, ALPHA.replace("27.5, 30]", "27.5, 300]")),
     ["'aero.alpha_deg'", "[0, 180] deg"]),
    ("S29", sub(MODEL1, "cn = [0, 0.0326586,", "cn = [nan, 0.0326586,"),
     ["'aero.cn'", "finite"]),
    ("S30", sub(MODEL1, "xcg_over_diameter = 0.662", "xcg_over_diameter = 11"),
     ["'aero.xcg_over_diameter'", "[0, 10]", "11.0"]),
    ("S31", sub(MODEL1, "cmq_per_rad = -3.148", "cmq_per_rad = 3.148"),
     ["'aero.cmq_per_rad'", "[-1000.0, 0.0]", "3.148"]),
    ("S32", sub(sub(sub(sub(MODEL1, ALPHA, "alpha_deg = [0]"),
                        "ca = [", "ca = [0.4]\nca_old = ["),
                    "cn = [", "cn = [0.0]\ncn_old = ["),
                "xcp_over_diameter = [", "xcp_over_diameter = [0.8]\nxcp_old = ["),
     ["'aero.alpha_deg'", "at least 2 angles", "[0.0]"]),
    ("S33", sub(MODEL1, ALPHA, "alpha_deg = []"),
     ["'aero.alpha_deg'", "at least 2 angles", "[]"]),
    ("S35", sub(MODEL1, ALPHA, 'alpha_deg = ["0", "30"]'),
     ["'aero.alpha_deg'", "numbers only", "'0'"]),
    ("S36", sub(MODEL1, "flight_path_from_vertical_rad = 0.461",
                "flight_path_from_vertical_rad = 4.0"),
     ["'initial.flight_path_from_vertical_rad'", "[0.0, 3.14159", "4.0"]),
    ("S37", sub(MODEL1, "velocity_body_ft_s = [20285, 0, 5435]", "velocity_body_ft_s = [0, 0, 0]"),
     ["'initial.velocity_body_ft_s'", "speed must be > 0"]),
    ("S38", sub(MODEL1, "heading_deg = 0.0", "heading_deg = 0.0\neuler_deg = [0.0, 0.0, 0.0]"),
     ["'initial.euler_deg'", "not both"]),
    ("S39", sub(MODEL1, "altitude_floor_ft = 80000.0", "altitude_floor_ft = 300000.0"),
     ["'run.altitude_floor_ft'", "below the start altitude", "250000.0", "300000.0"]),
    ("S40", sub(CASE1, "mass_slug = 1.0", "mass_slug = 1.0\nmass_slug = 2.0"),
     ["not valid TOML", "line"]),
    ("S42", sub(MODEL1, "altitude_ft = 250000.0", "altitude_ft = 400000.0"),
     ["'initial.altitude_ft'", "[0, 295276] ft", "'ardc1959'", "400000.0"]),
    ("S43", sub(CASE3, "altitude_ft = 30000.0", "altitude_ft = 300000.0"),
     ["'initial.altitude_ft'", "[-3281, 265748] ft", "'us1976'", "300000.0"]),
    ("S44", sub(CASE1, "rtol = 1e-12", "rtol = 1e-12\nmax_step_s = 1e-9"),
     ["'integrator.max_step_s'", "3e+10 steps", "max_steps = 1000000"]),
]


PROGRESS = " s, altitude = "   # in every progress line of a run


def _write(tmp_path, text, name="bad.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("case, text, words", REJECTED, ids=[r[0] for r in REJECTED])
def test_rejected_scenario_names_file_key_value_and_range(tmp_path, capsys, case, text,
                                                          words):
    out = tmp_path / "out.csv"
    code = simulate_command(_write(tmp_path, text), out)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("bad.toml") == 1, err          # the file, named once
    for word in words:
        assert word in err, f"{case}: {word!r} not in {err!r}"
    assert "invalid axisymmetric table" not in err  # S30/S31: no double wrapping
    assert PROGRESS not in err and not out.exists()   # nothing was run or written
    assert "Traceback" not in err


def _history(path):
    return pd.read_csv(path)


def test_S08_long_duration_stops_at_ground(tmp_path, capsys):
    """S08 with a coarser output step: a 1e6 s run of the dragless drop ends at the ground.
    Closed form for the fall time from 30 000 ft under ~32.1 ft/s^2: sqrt(2 h / g) ~ 43 s."""
    text = sub(sub(CASE1, "duration_s = 30.0", "duration_s = 1e6"),
               "output_step_s = 0.1", "output_step_s = 10.0")
    out = tmp_path / "out.csv"
    assert simulate_command(_write(tmp_path, text), out, progress=False) == 0
    assert "ground impact" in capsys.readouterr().err
    table = _history(out)
    assert table["altitudeMsl_ft"].iloc[-1] == pytest.approx(0.0, abs=1e-6)
    assert table["time"].iloc[-1] == pytest.approx(math.sqrt(2 * 30000 / 32.1), rel=0.01)


def test_S23_runaway_stops_with_rc3_and_writes_history_to_the_event(tmp_path, capsys):
    text = CASE3.replace("_per_rad = -1.0", "_per_rad = 1000.0")
    out = tmp_path / "out.csv"
    assert simulate_command(_write(tmp_path, text), out, progress=False) == 3
    err = capsys.readouterr().err
    assert "body rate exceeded max_rate_rad_s = 994.8" in err and "runaway rates" in err
    table = _history(out)
    last = table.iloc[-1]
    rate = math.sqrt(sum(last[f"bodyAngularRateWrtEi_deg_s_{a}"] ** 2
                         for a in ("Roll", "Pitch", "Yaw")))
    assert rate == pytest.approx(5.7e4, rel=1e-6)     # the guard value, located
    assert f"at t = {last['time']:.4f} s" in err


def test_S34_thrusting_table_reports_the_state_and_keeps_the_history(tmp_path, capsys):
    text = sub(MODEL1, CA, "ca = [-50, 0.425069,")
    out = tmp_path / "out.csv"
    assert simulate_command(_write(tmp_path, text), out, progress=False) == 3
    err = capsys.readouterr().err
    assert "integrator failed" in err and "axial-force coefficient" in err
    assert "speed" in err and "altitude" in err
    table = _history(out)
    assert table["time"].iloc[0] == 0.0 and len(table) > 10


def test_S41_ardc_run_to_the_ground_ends_there_with_rc0(tmp_path, capsys):
    """The done check of part 1: model 1 without a floor flies to the ground."""
    text = without_line(MODEL1, "altitude_floor_ft")
    out = tmp_path / "out.csv"
    assert simulate_command(_write(tmp_path, text), out, progress=False) == 0
    err = capsys.readouterr().err
    assert "ground impact" in err
    table = _history(out)
    assert table["altitudeMsl_ft"].iloc[-1] == pytest.approx(0.0, abs=1e-3)
    assert table["altitudeMsl_ft"].iloc[:-1].min() > 0.0
    # the whole history: every 0.005 s from 0 to the event, plus the event row
    t_end = table["time"].iloc[-1]
    assert len(table) == math.floor(t_end / 0.005) + 2
    assert table["time"].iloc[0] == 0.0 and table["altitudeMsl_ft"].iloc[0] == 250000.0


@pytest.mark.parametrize("case, atmosphere", [("S45", "us1976"), ("S46", "vacuum")])
def test_pole_start_has_no_nan(tmp_path, capsys, case, atmosphere):
    """Latitude 90: a drop along the spin axis; altitude falls by the free-fall closed
    form of the polar gravity (g ~ 32.26 ft/s^2 there) to 2 %."""
    text = sub(sub(sub(CASE1, "latitude_deg = 0.0", "latitude_deg = 90.0"),
                   'model = "us1976"', f'model = "{atmosphere}"'),
               "duration_s = 30.0", "duration_s = 5.0")
    out = tmp_path / "out.csv"
    assert simulate_command(_write(tmp_path, text), out, progress=False) == 0, \
        capsys.readouterr().err
    table = _history(out)
    assert not table.isna().any().any()
    assert table["latitude_deg"].tolist() == pytest.approx([90.0] * len(table), abs=1e-9)
    drop = 30000.0 - table["altitudeMsl_ft"].iloc[-1]
    assert drop == pytest.approx(0.5 * 32.26 * 25.0, rel=0.02)


@pytest.mark.parametrize("case, changes, rows", [
    ("S47", [("output_step_s = 0.1", "output_step_s = 1000")], [0.0, 30.0]),
    ("S48", [("duration_s = 30.0", "duration_s = 1e-9")], [0.0, 1e-9]),
    ("S49", [("latitude_deg = 0.0", "latitude_deg = 89.9999"),
             ("duration_s = 30.0", "duration_s = 1.0"), ("output_step_s = 0.1",
                                                          "output_step_s = 1.0")], [0.0, 1.0]),
])
def test_edge_runs_that_succeed(tmp_path, capsys, case, changes, rows):
    text = CASE1
    for old, new in changes:
        text = sub(text, old, new)
    out = tmp_path / "out.csv"
    assert simulate_command(_write(tmp_path, text), out, progress=False) == 0
    table = _history(out)
    assert table["time"].tolist() == pytest.approx(rows)
    assert not table.isna().any().any()


@pytest.mark.parametrize("case, content, words", [
    ("S50", b"\xef\xbb\xbf" + CASE1.encode(), ["bad.toml", "byte-order mark", "BOM"]),
    ("S51", bytes(range(120, 256)) * 2, ["bad.toml", "not UTF-8 text", "byte 0x"]),
])
def test_unreadable_bytes(tmp_path, capsys, case, content, words):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    assert simulate_command(path, tmp_path / "out.csv") == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words), err


def test_missing_scenario_file_and_directory_are_refused(tmp_path, capsys):
    assert simulate_command(tmp_path / "nope" / "x.toml", tmp_path / "o.csv") == 2
    assert "x.toml: file not found" in capsys.readouterr().err
    assert simulate_command(tmp_path, tmp_path / "o.csv") == 2
    assert "is a directory, not a scenario file" in capsys.readouterr().err


FAST = sub(CASE1, "duration_s = 30.0", "duration_s = 0.5")


def test_O1_output_equal_to_input_is_refused(tmp_path, capsys):
    path = _write(tmp_path, FAST, "same.toml")
    assert simulate_command(path, path) == 2
    assert "scenario file itself" in capsys.readouterr().err
    assert path.read_text() == FAST
    # the same file through another spelling of the path
    other = tmp_path / "." / "sub" / ".." / "same.toml"
    assert simulate_command(path, other) == 2
    assert path.read_text() == FAST


@pytest.mark.parametrize("case, target, words", [
    ("O2", "/proc/trailblazer-missing/out.csv", ["cannot create directory"]),
    ("O3", "{tmp}", ["is a directory"]),
    ("O4", "{tmp}/file.toml/out.csv", ["file.toml is a file, not a directory"]),
    ("O6", "/sys/out.csv", ["cannot write in /sys"]),
])
def test_unwritable_output_is_refused_before_the_run(tmp_path, capsys, case, target,
                                                     words):
    scenario = _write(tmp_path, FAST, "file.toml")
    target = target.format(tmp=tmp_path)
    top = Path("/" + target.split("/")[1])
    if case in ("O2", "O6") and not top.is_dir():
        pytest.skip(f"no {top} here")
    assert simulate_command(scenario, target) == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words), err
    assert PROGRESS not in err          # refused before any integration step


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full")
def test_O5_full_device_is_refused_before_the_run(tmp_path, capsys):
    """A device that takes no bytes is found before the run, so no computed result is lost."""
    assert simulate_command(_write(tmp_path, FAST), "/dev/full") == 2
    err = capsys.readouterr().err
    assert "/dev/full: cannot be written: No space left on device" in err, err
    assert PROGRESS not in err          # refused before any integration step


def test_null_device_is_still_a_valid_output(tmp_path):
    assert simulate_command(_write(tmp_path, FAST), "/dev/null", progress=False) == 0


def test_output_is_replaced_atomically(tmp_path, capsys):
    """An existing output is replaced by the complete new file, no temporary file left."""
    out = tmp_path / "out.csv"
    out.write_text("old")
    assert simulate_command(_write(tmp_path, FAST), out, progress=False) == 0
    assert out.read_text().startswith("time,eiPosition_ft_X")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "out.csv"]
    # a new file gets the usual mode (0666 less the umask), not the 0600 of a temporary file
    fresh = tmp_path / "fresh.csv"
    assert simulate_command(tmp_path / "bad.toml", fresh, progress=False) == 0
    umask = os.umask(0)
    os.umask(umask)
    assert fresh.stat().st_mode & 0o777 == 0o666 & ~umask


def test_interrupt_leaves_previous_output(tmp_path):
    """Ctrl-C during a run: rc 130, one line, the previous output untouched.

    The run is long (to the ground at rtol 1e-13: about a second of the compiled
    integrator) and the signal goes at its second progress line, so it arrives mid-run."""
    text = sub(without_line(MODEL1, "altitude_floor_ft"), "rtol = 1e-08", "rtol = 1e-13")
    scenario = _write(tmp_path, text, "long.toml")
    out = tmp_path / "out.csv"
    out.write_text("previous")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "trailblazer", "simulate", str(scenario),
                             "-o", str(out)], stderr=subprocess.PIPE, text=True, env=env)
    for _ in range(2):                       # the second progress line: the run is going
        line = proc.stderr.readline()
        assert PROGRESS in line, line
    proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 130, err[-2000:]
    assert "interrupted; nothing written" in err and "Traceback" not in err
    assert out.read_text() == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["long.toml", "out.csv"]


@pytest.mark.parametrize("case, argv, words", [
    ("C01", ["simulate"], ["required", "scenario", "-o/--output"]),
    ("C02", ["simulate", "x.toml"], ["required", "-o/--output"]),
    ("C03", ["simulate", "x.toml", "-o"], ["-o/--output", "expected one argument"]),
    ("C04", ["simulate", "x.toml", "-o", "x.csv", "--fast"], ["unrecognized arguments: --fast"]),
    ("C05", ["simulate", "a.toml", "b.toml", "-o", "x.csv"], ["unrecognized arguments: b.toml"]),
])
def test_command_line_usage_errors(capsys, case, argv, words):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words), err


def test_progress_reports_real_states_not_trial_evaluations():
    """S22/S44 noted progress times of trial evaluations (t = 1.11 s right after t = 0).
    Progress now comes from accepted steps: times increase, lie within the run, and the
    altitude is that of the time history at that time (dragless drop: to 1e-6 ft)."""
    import tomllib

    import numpy as np

    from trailblazer.motion.integrate import simulate
    from trailblazer.motion.outputs import time_history
    from trailblazer.motion.scenario import parse_scenario

    sim = parse_scenario(tomllib.loads(CASE1), source="case1")
    reports = []
    result = simulate(sim, progress=lambda t, h: reports.append((t, h)),
                      progress_interval_s=1.0)
    times = np.array([t for t, _ in reports])
    assert times[0] == 0.0 and np.all(np.diff(times) > 0) and times[-1] <= 30.0
    assert np.all(np.diff(times) >= 1.0 - 1e-12)          # at most one report per second
    history = time_history(result)
    # between output rows the altitude is smooth: compare with a cubic through four rows
    for t, h in reports[1:]:
        i = int(np.searchsorted(history["time"], t))
        start = min(max(i - 2, 0), len(history) - 4)
        rows = history.iloc[start:start + 4]
        fit = np.polyfit(rows["time"] - t, rows["altitudeMsl_ft"], 3)
        assert h / 0.3048 == pytest.approx(fit[-1], abs=1e-4)
