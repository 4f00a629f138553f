"""The build and the data under the second reliability review's records B07, B20, B22, B25
and Y22: a process count of 0 is refused at parse time, a full disk is named (ENOSPC and
the path), a read-only checkout is one line, exported CSV cells cannot run as spreadsheet
formulas, and an impossible afterbody geometry names ``data/afterbodies.csv``, its lines and
column.
"""

from __future__ import annotations

import errno
import os
import shutil
import subprocess
import sys
import textwrap
from collections import namedtuple

import pandas as pd
import pytest
from conftest import ROOT

from trailblazer import cli
from trailblazer.publish import export, parameters, pipeline

NB11 = "11_reconstruction.ipynb"


@pytest.mark.parametrize("text", ["0", "-2"])
def test_a_process_count_below_one_is_refused_when_parsed(text):   # B07
    with pytest.raises(parameters.ParameterError) as info:
        parameters.parse_value("workers", text, int, NB11)
    assert str(info.value) == (f"parameter 'workers' of {NB11} counts processes and must be "
                               f">= 1; got {text!r}")


def test_a_process_count_below_one_is_refused_inside_the_notebook_too():
    with pytest.raises(parameters.ParameterError, match="counts processes and must be >= 1"):
        parameters.typed("workers", 0, int, NB11)
    assert parameters.typed("workers", 2, int, NB11) == 2
    assert parameters.parse_value("workers", "3", int, NB11) == 3


def test_the_build_refuses_p_workers_0_before_running_anything(tmp_path):   # B07
    result = subprocess.run([sys.executable, "-m", "trailblazer", "build", "--fast", "--only",
                             "11", "--no-book", "-p", "workers", "0", "--build-dir",
                             str(tmp_path / "b")], cwd=ROOT, capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 1
    assert "parameter 'workers' of 11_reconstruction.ipynb counts processes" in result.stderr
    assert not (tmp_path / "b" / "notebooks").exists() or \
        not list((tmp_path / "b" / "notebooks").glob("*.ipynb"))


def test_a_full_disk_is_named_with_enospc_and_the_path(tmp_path, monkeypatch):   # B20
    Usage = namedtuple("Usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: Usage(1536000, 1536000, 0))
    note = pipeline._disk_full(tmp_path)
    assert note == (f"; ENOSPC: no space left on device: the file system of {tmp_path} has "
                    "0 bytes free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: Usage(10**9, 10**8, 9 * 10**8))
    assert pipeline._disk_full(tmp_path) == ""


@pytest.mark.parametrize("code, name", [(errno.EROFS, "EROFS"), (errno.ENOSPC, "ENOSPC"),
                                        (errno.ENOTDIR, "ENOTDIR")])
def test_an_os_error_of_the_build_is_one_line_naming_errno_and_path(monkeypatch, capsys,
                                                                    tmp_path, code, name):
    path = str(tmp_path / "build" / "failed" / "01_cpmax.ipynb")   # B22's path

    def failing(**kwargs):
        raise OSError(code, os.strerror(code), path)

    monkeypatch.setattr(pipeline, "build", failing)
    assert cli.main(["build", "--fast", "--build-dir", str(tmp_path / "build")]) == 1
    err = capsys.readouterr().err
    assert err.strip() == f"build failed: {name} {os.strerror(code)}: {path}"


@pytest.mark.parametrize("cell, safe", [
    ("=cmd|' /C calc'!A0", "'=cmd|' /C calc'!A0"),    # B25
    ("+1+1", "'+1+1"), ("-1+2", "'-1+2"), ("@SUM(A1)", "'@SUM(A1)"),
    ("\t=1", "'\t=1"), ("\r=1", "'\r=1"),
    ("-0.5", "-0.5"), ("+3e5", "+3e5"), ("plain text", "plain text"), ("", ""),
])
def test_formula_cells_get_a_leading_quote_and_numbers_stay(cell, safe):
    assert export.formula_safe_text(cell) == safe


def test_exported_figure_csv_is_formula_safe(tmp_path, monkeypatch):   # B25
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.setenv("TRAILBLAZER_BUILD_DIR", str(tmp_path))
    monkeypatch.delenv("TRAILBLAZER_OUTPUT_LOG", raising=False)
    frame = pd.DataFrame({"value": [-0.5, 1.0], "note": ["=cmd|' /C calc'!A0", "-x"]})
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    export.save_figure(fig, "zz_test", frame, notebook="x.ipynb", caption="c",
                       columns={"value": "a number, 1", "note": "a note"}, show=False)
    plt.close(fig)
    text = (tmp_path / "figures" / "zz_test.csv").read_text()
    assert text.splitlines() == ["value,note", "-0.5,'=cmd|' /C calc'!A0", "1,'-x"]
    assert frame["note"][0] == "=cmd|' /C calc'!A0"   # the caller's frame is untouched


def test_an_impossible_afterbody_geometry_names_the_file_lines_and_column(tmp_path):   # Y22
    data = tmp_path / "data"
    shutil.copytree(ROOT / "data", data)
    path = data / "afterbodies.csv"
    key = "antenna.wall_thickness_over_base_diameter"
    lines = path.read_text().splitlines()
    line = next(i for i, text in enumerate(lines) if text.startswith(key + ","))
    lines[line] = lines[line].replace(f"{key},0.02,", f"{key},0.08,")
    path.write_text("\n".join(lines) + "\n")
    script = textwrap.dedent("""
        import sys
        from pathlib import Path
        from trailblazer.note import data
        data.DATA_DIR = Path(sys.argv[1])
        from trailblazer.note import bodies
        from trailblazer.note.study import afterbody
        for make in (lambda: bodies.configuration("model1", "nozzle_antenna"),
                     lambda: afterbody.configuration("model1", "axis", 0.7)):
            try:
                make()
                print("built")
            except data.DataFileError as exc:
                print(exc)
    """)
    result = subprocess.run([sys.executable, "-c", script, str(data)], cwd=ROOT,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    messages = result.stdout.strip().splitlines()
    assert len(messages) == 2, result.stdout
    for message in messages:
        assert message.startswith("afterbodies.csv: the afterbody values make no geometry: "
                                  "antenna inner radius"), message
        assert "must exceed the nozzle radius" in message
        assert f"{key} = 0.08 (line {line + 1}, column value)" in message


# --- the review's other B records (-p and --only) stay clear ------------------------------

NB07 = "07_aerodynamics_fig05_08.ipynb"


@pytest.mark.parametrize("record, name, text, kind, words", [
    ("B01", "law_spread", "inf", bool, "is a bool; got 'inf', expected one of true, yes"),
    ("B02", "law_spread", "nan", bool, "is a bool; got 'nan'"),
    ("B04", "workers", "", int, "is an int; got ''"),
    ("B05", "workers", "[1, 2]", int, "is an int; got '[1, 2]'"),
])
def test_a_parameter_value_of_the_wrong_type_is_refused(record, name, text, kind, words):
    with pytest.raises(parameters.ParameterError) as info:
        parameters.parse_value(name, text, kind, NB07)
    assert str(info.value) == f"parameter {name!r} of {NB07} {words}" or \
        words in str(info.value), str(info.value)


@pytest.mark.parametrize("record, argv, words", [
    ("B08", ["--only", "zzz", "07", "-p", "law_spread", "maybe"],
     "parameter 'law_spread' of 07_aerodynamics_fig05_08.ipynb is a bool; got 'maybe'"),
    ("B10", ["--only", "../notebooks/01_cpmax.ipynb"],
     "matching ['../notebooks/01_cpmax.ipynb']"),
    ("B11", ["--only", "0"], "matching ['0']"),
    ("B13", ["--only", "07", "-p", "law_spread", "true", "-p", "law_spread", "false"],
     "parameter 'law_spread' given more than once"),
])
def test_bad_only_and_parameter_arguments_run_nothing(record, argv, words, capsys, tmp_path):
    build = tmp_path / "b"
    assert cli.main(["build", "--fast", "--no-book", "--build-dir", str(build), *argv]) == 1
    err = capsys.readouterr().err
    assert err.startswith("build failed: ") and words in err, err
    assert not build.exists() or not list((build / "notebooks").glob("*.ipynb"))


def test_an_unknown_task_prints_the_usage(tmp_path):   # T02
    result = subprocess.run([sys.executable, "tasks.py", "bogus"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert "tasks.py" in result.stdout + result.stderr


def test_an_empty_worker_log_gets_the_builds_message(tmp_path):   # B20
    log = tmp_path / "03.log"
    log.write_text("")
    pipeline._note_in_empty_log(log, "notebook 03: its worker ended; ENOSPC: ...")
    assert log.read_text() == "[trailblazer build] notebook 03: its worker ended; ENOSPC: ...\n"
    pipeline._note_in_empty_log(log, "another message")   # a log with content is kept
    assert "another" not in log.read_text()


def test_busy_option_starts_two_spinners_per_core_that_end_with_their_parent():
    """``tasks.py test --busy N`` loads the machine: N CPU-bound processes per core, which
    end when the process that started them ends (even when it is killed)."""
    import importlib.util
    import os
    import time

    spec = importlib.util.spec_from_file_location("tasks_module", ROOT / "tasks.py")
    tasks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tasks)
    parent = subprocess.Popen(
        [sys.executable, "-c", "import os, subprocess, sys, time\n"
         f"spinners = [subprocess.Popen([sys.executable, '-c', {tasks.SPINNER!r}, "
         "str(os.getpid())]) for _ in range(2)]\n"
         "print(' '.join(str(p.pid) for p in spinners), flush=True)\ntime.sleep(600)\n"],
        stdout=subprocess.PIPE, text=True)
    pids = [int(p) for p in parent.stdout.readline().split()]
    assert len(pids) == 2
    for pid in pids:
        os.kill(pid, 0)   # running
    parent.kill()
    parent.wait()
    deadline = time.monotonic() + 30.0
    alive = pids
    while alive and time.monotonic() < deadline:
        time.sleep(0.2)
        alive = [pid for pid in alive if os.path.exists(f"/proc/{pid}")
                 and open(f"/proc/{pid}/stat").read().split()[2] != "Z"]
    assert alive == [], f"spinners {alive} outlived their parent"
    rest, spinners = tasks._busy_processes(["-k", "x"])
    assert (rest, spinners) == (["-k", "x"], [])
    with pytest.raises(SystemExit, match="must be 1 to 8"):
        tasks._busy_processes(["--busy", "9"])
    with pytest.raises(SystemExit, match="whole number"):
        tasks._busy_processes(["--busy", "two"])
