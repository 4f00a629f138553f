"""The build under faults: failed and partial runs leave nothing stale, signals end every
process, ``--only`` and ``-p`` do what they say, unchanged inputs are not executed again.

The B, C, I and P cases are the tries of the reliability review (areas B, C, I, P), run on a
small project (two notebooks and a two-page book) so that each takes seconds. No timing is
asserted; only outcomes, exit codes and messages.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import psutil
import pytest
from conftest import ROOT, run_build

from trailblazer.publish import parameters as params
from trailblazer.publish import stamps


def run(build_dir: Path, *extra: str, notebook_dir: Path | None = None,
        book_dir: Path | None = None, fast: bool = True) -> subprocess.CompletedProcess:
    return run_build(build_dir, *extra, notebook_dir=notebook_dir, book_dir=book_dir,
                     fast=fast, timeout=600)


@pytest.fixture
def mini(tmp_path):
    """Notebooks 01 and 04, and a book of an intro and those two pages."""
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    for name in ("01_cpmax.ipynb", "04_table1.ipynb"):
        shutil.copy(ROOT / "notebooks" / name, notebooks)
    book = tmp_path / "book"
    shutil.copytree(ROOT / "book", book)
    (book / "_toc.yml").write_text("format: jb-book\nroot: intro\nchapters:\n"
                                   "  - file: notebooks/01_cpmax\n  - file: notebooks/04_table1\n")
    (book / "intro.md").write_text("# Intro\n\nA two-page book for the build tests.\n")
    return {"notebooks": notebooks, "book": book, "build": tmp_path / "build"}


def build_mini(mini, *extra, fast=True):
    return run(mini["build"], *extra, notebook_dir=mini["notebooks"], book_dir=mini["book"],
               fast=fast)


def break_notebook(path: Path, message="deliberate failure for the build test"):
    nb = nbformat.read(path, as_version=4)
    nb.cells.insert(3, nbformat.v4.new_code_cell(f"raise RuntimeError({message!r})"))
    nbformat.write(nb, path)


def snapshot(build: Path) -> dict[str, bytes]:
    return {str(p.relative_to(build)): p.read_bytes() for p in sorted(build.rglob("*"))
            if p.is_file() and p.parts[len(build.parts)] in ("figures", "results", "notebooks")}


# --- B: a failed build leaves nothing that looks fresh --------------------------------------

def _scorecard_like_notebook(directory: Path) -> None:
    """A ``99_*`` notebook: it runs after the others and would read their results."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    cell = nbformat.v4.new_code_cell("fast = False")
    cell.metadata["tags"] = ["parameters"]
    nb.cells = [cell, nbformat.v4.new_code_cell(
        "from trailblazer.publish.export import save_results\n"
        "save_results('99_after.ipynb', {'read_the_others': True})")]
    nbformat.write(nb, directory / "99_after.ipynb")


def test_failed_build_removes_the_book_and_the_failed_notebooks_outputs(mini):
    _scorecard_like_notebook(mini["notebooks"])
    good = build_mini(mini)
    assert good.returncode == 0, good.stderr[-3000:]
    build = mini["build"]
    assert (build / "html" / "index.html").is_file()
    assert (build / "figures" / "cpmax.png").is_file()
    assert (build / "results" / "99_after.json").is_file()
    break_notebook(mini["notebooks"] / "01_cpmax.ipynb")
    bad = build_mini(mini)
    assert bad.returncode == 1
    assert "build failed: notebook 01_cpmax.ipynb failed in cell" in bad.stderr
    assert "RuntimeError: deliberate failure for the build test" in bad.stderr
    for stale in ("html", "jb", "book_src", "book.log", "book.inputs.json",
                  "figures/cpmax.png", "figures/cpmax.csv", "results/01_cpmax.json",
                  "notebooks/01_cpmax.ipynb", "notebooks/01_cpmax.inputs.json"):
        assert not (build / stale).exists(), f"{stale} survived a failed build (B02)"
    assert (build / "failed" / "01_cpmax.ipynb").is_file()  # the error, to read
    assert (build / "results" / "04_table1.json").is_file()  # fresh: 04 did not fail
    # the later stage read the failed notebook's results: its outputs are not current either
    assert not (build / "results" / "99_after.json").exists()
    assert not (build / "notebooks" / "99_after.ipynb").exists()


def test_failed_only_run_removes_that_notebooks_previous_outputs(mini):
    assert build_mini(mini, "--only", "01", "--no-book").returncode == 0
    build = mini["build"]
    assert (build / "results" / "01_cpmax.json").is_file()
    break_notebook(mini["notebooks"] / "01_cpmax.ipynb")
    bad = build_mini(mini, "--only", "01", "--no-book")
    assert bad.returncode == 1 and "01_cpmax.ipynb failed" in bad.stderr
    for stale in ("figures/cpmax.png", "results/01_cpmax.json", "notebooks/01_cpmax.ipynb"):
        assert not (build / stale).exists(), f"{stale} survived a failed --only run (B03)"


# --- incremental builds ----------------------------------------------------------------------

def test_unchanged_inputs_are_not_executed_again_and_outputs_stay_identical(mini):
    assert build_mini(mini).returncode == 0
    build = mini["build"]
    before = snapshot(build)
    index_mtime = (build / "html" / "index.html").stat().st_mtime_ns
    again = build_mini(mini)
    assert again.returncode == 0, again.stderr[-3000:]
    assert "[1/2] 01_cpmax.ipynb up to date" in again.stderr
    assert "[2/2] 04_table1.ipynb up to date" in again.stderr
    assert "book up to date" in again.stderr and "running" not in again.stderr
    assert snapshot(build) == before
    assert (build / "html" / "index.html").stat().st_mtime_ns == index_mtime
    # a changed notebook runs again, the other does not
    nb = nbformat.read(mini["notebooks"] / "04_table1.ipynb", as_version=4)
    nb.cells.append(nbformat.v4.new_markdown_cell("An added remark."))
    nbformat.write(nb, mini["notebooks"] / "04_table1.ipynb")
    changed = build_mini(mini)
    assert changed.returncode == 0
    assert "01_cpmax.ipynb up to date" in changed.stderr
    assert "04_table1.ipynb ok" in changed.stderr and "book built" in changed.stderr
    # other parameters (full instead of fast) are other inputs
    full = build_mini(mini, "--no-book", fast=False)
    assert "01_cpmax.ipynb ok" in full.stderr and "04_table1.ipynb ok" in full.stderr
    # an output edited by hand is not taken for the notebook's
    (build / "results" / "01_cpmax.json").write_text("{}\n")
    edited = build_mini(mini, "--no-book", fast=False)
    assert "01_cpmax.ipynb ok" in edited.stderr and "04_table1.ipynb up to date" in edited.stderr


def test_input_key_follows_notebook_parameters_and_requirements(tmp_path):
    notebook = tmp_path / "nb.ipynb"
    (tmp_path / "requirements.txt").write_text("numpy==2.0.0\n")
    notebook.write_text("{}")

    def key(parameters=None):
        hasher = stamps.InputHasher(tmp_path)
        return stamps.input_key(hasher, notebook, parameters or {"fast": True})

    first = key()
    assert key() == first
    assert key({"fast": False}) != first
    for path, text in ((notebook, '{"a": 1}'), (tmp_path / "requirements.txt", "x==1\n")):
        old = key()
        path.write_text(text)
        assert key() != old, f"changing {path.name} did not change the input key"


# --- notebook grain: what a run imported and opened decides whether it reruns -------------

def _notebook_modules(path: Path, package_dir: Path) -> dict[str, str]:
    """The package modules a notebook imports, with their files in ``package_dir``: what the
    worker's record holds after a run (``sys.modules``), from the import statements."""
    import ast

    from trailblazer.publish import provenance

    names = set()
    for cell in nbformat.read(path, as_version=4).cells:
        if cell.cell_type != "code":
            continue
        try:
            tree = ast.parse(cell.source)
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("trailblazer"):
                names |= {node.module, *(f"{node.module}.{a.name}" for a in node.names)}
            elif isinstance(node, ast.Import):
                names |= {a.name for a in node.names if a.name.startswith("trailblazer")}
    closure = provenance.module_closure(names, package_dir)
    return {name: str(provenance.module_file(name, package_dir)) for name in closure}


@pytest.fixture
def recorded(tmp_path):
    """A copy of the package and data/, and a build where every committed notebook has an
    executed copy and an inputs record of the modules it imports and the data it opens."""
    from trailblazer.publish import provenance

    root = tmp_path / "repo"
    shutil.copytree(ROOT / "trailblazer", root / "trailblazer",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "data", root / "data")
    build = tmp_path / "build"
    (build / "notebooks").mkdir(parents=True)
    hasher = stamps.InputHasher(root)
    keys = {}
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        modules = _notebook_modules(nb, root / "trailblazer")
        opened = [str(p) for p in provenance.data_references(modules, root / "data",
                                                             root / "trailblazer")]
        listed = []
        if "trailblazer.note.data" in modules:   # value_files(): lists data/, opens each CSV
            listed.append(str(root / "data"))
            opened += [str(p) for p in sorted((root / "data").glob("*.csv"))]
        record = {"modules": modules, "opened": opened, "listed": listed}
        executed = build / "notebooks" / nb.name
        shutil.copy(nb, executed)
        keys[nb.name] = stamps.input_key(hasher, nb, {"fast": True})
        stamps.write_stamp(executed, keys[nb.name], {"fast": True}, build, [],
                           stamps.dependencies(record, root, build))
    return {"root": root, "build": build, "keys": keys}


def _stale(recorded) -> set[str]:
    return {name for name, key in recorded["keys"].items()
            if not stamps.is_fresh(recorded["build"] / "notebooks" / name, key,
                                   recorded["build"], recorded["root"])}


def test_comment_in_the_wind_model_makes_stale_only_the_notebooks_that_import_it(recorded):
    assert _stale(recorded) == set()
    importers = {name for name in recorded["keys"]
                 if "trailblazer/motion/wind.py" in stamps.read_stamp(
                     recorded["build"] / "notebooks" / name)["depends"]["files"]}
    assert importers and importers != set(recorded["keys"])
    wind = recorded["root"] / "trailblazer" / "motion" / "wind.py"
    wind.write_text(wind.read_text() + "\n# a comment added by the test\n")
    assert _stale(recorded) == importers
    reasons = stamps.stale_reasons(recorded["build"] / "notebooks" / sorted(importers)[0],
                                   recorded["keys"][sorted(importers)[0]], recorded["build"],
                                   recorded["root"])
    assert reasons == ["trailblazer/motion/wind.py changed"]


def test_new_unrelated_data_file_makes_no_notebook_stale(recorded):
    data = recorded["root"] / "data"
    (data / "zz_unrelated_notes.txt").write_text("nothing any notebook reads\n")
    (data / "zz_new_folder").mkdir()
    (data / "zz_new_folder" / "points.csv").write_text("x,y\n")
    assert _stale(recorded) == set()
    # a new value file is another matter: value_files() lists data/*.csv
    (data / "zz_new_values.csv").write_text("key,value\n")
    assert _stale(recorded) and _stale(recorded) == {
        name for name in recorded["keys"] if stamps.read_stamp(
            recorded["build"] / "notebooks" / name)["depends"]["listings"]}


def test_changed_data_value_makes_stale_the_notebooks_that_read_the_file(recorded):
    csv = recorded["root"] / "data" / "afterbodies.csv"
    readers = {name for name in recorded["keys"]
               if "data/afterbodies.csv" in stamps.read_stamp(
                   recorded["build"] / "notebooks" / name)["depends"]["files"]}
    assert readers and readers != set(recorded["keys"])
    csv.write_text(csv.read_text().replace("0.02,", "0.01,", 1))
    assert _stale(recorded) == readers


def test_notebook_without_a_record_of_its_dependencies_is_stale(recorded):
    name = "01_cpmax.ipynb"
    executed = recorded["build"] / "notebooks" / name
    stamps.write_stamp(executed, recorded["keys"][name], {"fast": True}, recorded["build"],
                       [], None)
    assert _stale(recorded) == {name}
    assert stamps.stale_reasons(executed, recorded["keys"][name], recorded["build"],
                                recorded["root"]) == ["no record of what it imported and read"]


# --- C12 and the newcomer's "change a parameter, regenerate one figure" ---------------------

def test_only_rebuilds_the_book_from_the_others_executed_copies(mini):
    assert build_mini(mini).returncode == 0
    build = mini["build"]
    table_before = (build / "notebooks" / "04_table1.ipynb").read_bytes()
    result = build_mini(mini, "--only", "01")
    assert result.returncode == 0, result.stderr[-3000:]
    assert "[1/1] 01_cpmax.ipynb ok" in result.stderr and "build failed" not in result.stderr
    assert "HTML book:" in result.stdout and (build / "html" / "index.html").is_file()
    assert (build / "notebooks" / "04_table1.ipynb").read_bytes() == table_before


def test_only_without_the_others_runs_and_says_why_there_is_no_book(mini):
    result = build_mini(mini, "--only", "01")
    assert result.returncode == 0, result.stderr[-3000:]
    assert "book not built: no executed copy of 04_table1.ipynb" in result.stderr
    assert not (mini["build"] / "html").exists()


# --- P: parameters typed by the parameters cell ---------------------------------------------

@pytest.mark.parametrize(("text", "value"), [
    ("no", False), ("No", False), ("false", False), ("0", False), ("off", False),
    ("yes", True), ("True", True), ("1", True), ("on", True),
])
def test_bool_parameter_words(text, value):
    assert params.parse_value("fast", text, bool, "01_cpmax.ipynb") is value


@pytest.mark.parametrize(("name", "text", "kind", "words"), [
    ("fast", "maybe", bool, ["parameter 'fast' of nb.ipynb is a bool", "got 'maybe'"]),
    ("mach", '"6.8"', float, ["parameter 'mach' of nb.ipynb is a float", "got '\"6.8\"'"]),
    ("mach", "nan", float, ["parameter 'mach' of nb.ipynb must be finite", "got 'nan'"]),
    ("n", "2.5", int, ["parameter 'n' of nb.ipynb is an int", "got '2.5'"]),
    ("x", "1", None, ["parameter 'x' of nb.ipynb", "type is unknown"]),
])
def test_bad_parameter_values_are_refused(name, text, kind, words):
    with pytest.raises(params.ParameterError) as info:
        params.parse_value(name, text, kind, "nb.ipynb")
    for word in words:
        assert word in str(info.value)


def test_every_committed_parameters_cell_declares_types():
    """Every parameter of every notebook has a type the build can parse ``-p`` values by."""
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        declared = params.declared_parameters(path)
        assert declared.get("fast") is bool, path.name
        untyped = [name for name, kind in declared.items() if kind is None]
        assert not untyped, f"{path.name}: parameters without a literal default: {untyped}"


# review P01-P07 as build commands: (args, exit code, words in stderr)
P_CASES = {
    "P01": (["-p", "fast", "no"], 0, ["[1/1] 01_cpmax.ipynb ok", "(full parameters)"]),
    "P02": (["-p", "fast", "yes"], 0, ["[1/1] 01_cpmax.ipynb ok", "(fast parameters)"]),
    "P03": (["-p", "bogus", "1", "-p", "fast", "True"], 1,
            ["no notebook to run declares parameter 'bogus'", "declare: fast"]),
    "P04": (["-p", "fast", "0"], 0, ["[1/1] 01_cpmax.ipynb ok"]),
    "P06": (["-p", "mach", '"6.8"'], 1, ["no notebook to run declares parameter 'mach'"]),
    "fast_twice": (["-p", "fast", "no", "-p", "fast", "yes"], 1,
                   ["parameter 'fast' given more than once"]),
    "interactive": (["-p", "interactive", "true"], 1, ["parameter 'interactive' cannot be set"]),
    "maybe": (["-p", "fast", "maybe"], 1, ["parameter 'fast' of every notebook is a bool",
                                           "got 'maybe'"]),
}


@pytest.mark.parametrize("case", sorted(P_CASES))
def test_bad_notebook_parameters_are_refused_before_running(mini, case):
    args, code, words = P_CASES[case]
    result = run(mini["build"], "--only", "01", "--no-book", *args,
                 notebook_dir=mini["notebooks"], fast=False)
    assert result.returncode == code, result.stderr[-3000:]
    for word in words:
        assert word in result.stderr, f"{case}: {word!r} not in {result.stderr[-2000:]!r}"
    if code == 0:
        lines = (mini["build"] / "figures" / "cpmax.csv").read_text().count("\n")
        fast = case == "P02"
        assert lines == (121 if fast else 801), f"{case}: {lines} lines"  # the review's wc -l
        executed = nbformat.read(mini["build"] / "notebooks" / "01_cpmax.ipynb", 4)
        cell = next(c for c in executed.cells if "parameters" in c.metadata.get("tags", []))
        assert cell.source.startswith(f"fast = {fast}")


def test_flowfield_mach_is_not_a_parameter(tmp_path):
    # The review passed a string and a subsonic Mach number to notebook 06's `mach`. The Mach
    # number of Fig. 4 is now a fact of the note read from data/ (not a knob), so both are
    # refused before anything runs, naming the parameters the notebooks do declare.
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    shutil.copy(ROOT / "notebooks" / "06_flowfield_fig04.ipynb", notebooks)
    for value in ('"6.8"', "0.5"):
        result = run(tmp_path / "build", "--no-book", "-p", "mach", value,
                     notebook_dir=notebooks)
        assert result.returncode == 1
        assert "no notebook to run declares parameter 'mach'" in result.stderr
        assert "declare: fast" in result.stderr
        assert "running" not in result.stderr  # refused before anything ran


def test_book_shows_the_parameters_a_notebook_ran_with(fast_build):
    executed = nbformat.read(fast_build / "notebooks" / "01_cpmax.ipynb", 4)
    cell = next(c for c in executed.cells if "parameters" in c.metadata.get("tags", []))
    assert cell.source.startswith("fast = True  # set by the build (notebook default: False)")
    page = (fast_build / "html" / "notebooks" / "01_cpmax.html").read_text()
    assert "set by the build (notebook default: False)" in page


# --- I: signals end every process the build started ------------------------------------------

def sleep_notebooks(directory: Path, count=3) -> Path:
    directory.mkdir()
    for i in range(count):
        nb = nbformat.v4.new_notebook()
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        cell = nbformat.v4.new_code_cell("fast = False\nseconds = 120.0")
        cell.metadata["tags"] = ["parameters"]
        name = f"{i:02d}_sleep.ipynb"
        nb.cells = [cell, nbformat.v4.new_code_cell(
            "import time\nfrom trailblazer.publish.export import save_results\n"
            f"save_results({name!r}, {{'started': True}})\ntime.sleep(seconds)")]
        nbformat.write(nb, directory / name)
    return directory


def _kernels_running(process: psutil.Process, count: int, timeout=90.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        tree = process.children(recursive=True)
        kernels = [p for p in tree if "ipykernel_launcher" in " ".join(p.cmdline())]
        if len(kernels) >= count:
            return tree
        time.sleep(0.2)
    raise AssertionError("the kernels did not start")


@pytest.mark.parametrize("how", ["SIGTERM to the build", "SIGINT to its process group"])
def test_signals_end_workers_and_kernels(tmp_path, how):
    notebooks = sleep_notebooks(tmp_path / "notebooks")
    build = tmp_path / "build"
    command = [sys.executable, "-m", "trailblazer", "build", "--no-book", "--build-dir",
               str(build), "--notebook-dir", str(notebooks)]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        tree = _kernels_running(psutil.Process(process.pid), 2)
        if how.startswith("SIGTERM"):
            process.send_signal(signal.SIGTERM)
            code, name = 128 + signal.SIGTERM, "SIGTERM"
        else:  # what Ctrl-C at a terminal does
            os.killpg(process.pid, signal.SIGINT)
            code, name = 128 + signal.SIGINT, "SIGINT"
        stdout, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == code
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert lines[-1].startswith(f"build interrupted by {name}: stopped 00_sleep.ipynb, "
                                f"01_sleep.ipynb (their outputs removed)")
    assert len(lines) == 2, stderr  # "running ..." and the one line
    gone, alive = psutil.wait_procs(tree, timeout=10)
    assert not alive, f"left running: {[p.cmdline() for p in alive]}"
    leftovers = [p for p in psutil.process_iter(["cmdline"])
                 if str(build) in " ".join(p.info["cmdline"] or [])]
    assert not leftovers, [p.info["cmdline"] for p in leftovers]
    assert not list((build / "results").glob("*.json")), "an interrupted run left results"
    assert not list((build / "notebooks").glob("*.ipynb"))
    # I03: the next build recovers (the parameter makes the notebooks quick)
    again = run(build, "--no-book", "-p", "seconds", "0", notebook_dir=notebooks)
    assert again.returncode == 0, again.stderr[-3000:]
    assert json.loads((build / "results" / "00_sleep.json").read_text()) == {"started": True}


def test_worker_of_a_killed_build_ends_with_its_kernel(tmp_path):
    """SIGKILL cannot be handled: the workers notice the build is gone and end (review I01)."""
    notebooks = sleep_notebooks(tmp_path / "notebooks", count=2)
    command = [sys.executable, "-m", "trailblazer", "build", "--no-book", "--build-dir",
               str(tmp_path / "build"), "--notebook-dir", str(notebooks)]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        tree = _kernels_running(psutil.Process(process.pid), 2)
        process.kill()
        process.wait(timeout=10)
        gone, alive = psutil.wait_procs(tree, timeout=15)
    finally:
        if process.poll() is None:
            process.kill()
    for proc in alive:  # do not leave them behind even when the test fails
        proc.kill()
    assert not alive, f"orphans: {[p.pid for p in alive]}"
    # the build-info written at the start still says running: claims and pdf refuse it
    from trailblazer.publish.buildinfo import read_info, unfinished

    info = read_info(tmp_path / "build")
    assert info["status"] == "running" and info["finished"] is None
    assert info["pid"] == process.pid
    assert "did not finish" in unfinished(tmp_path / "build")[0]


def test_no_keyboard_interrupt_line_in_a_parallel_build(fast_build):
    """The kernel is no longer interrupted at shutdown (the cause of the review's line)."""
    logs = sorted((fast_build / "logs").glob("*.log"))
    assert len(logs) >= 10
    for log in logs:
        assert "KeyboardInterrupt caught in kernel" not in log.read_text(), log.name


# --- D23: a corrupted data file fails the build by file, line and column ---------------------

def test_corrupt_data_fails_the_build_naming_file_line_column(tmp_path):
    project = tmp_path / "project"
    shutil.copytree(ROOT / "trailblazer", project / "trailblazer",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "data", project / "data")
    for name in ("pyproject.toml", "requirements.txt"):
        shutil.copy(ROOT / name, project)
    (project / "notebooks").mkdir()
    shutil.copy(ROOT / "notebooks" / "02_models_fig01_02.ipynb", project / "notebooks")
    models = project / "data" / "models.csv"
    text = models.read_text()
    line = next(i for i, t in enumerate(text.split("\n"), 1) if t.startswith("model1.bluntness"))
    models.write_text(text.replace("model1.bluntness,0.660,", "model1.bluntness,0.66O,", 1))
    env = dict(os.environ, PYTHONPATH=str(project))
    env.pop("TRAILBLAZER_BUILD_DIR", None)
    result = subprocess.run(
        [sys.executable, "-m", "trailblazer", "build", "--fast", "--only", "02", "--no-book",
         "--build-dir", str(tmp_path / "build")],
        cwd=project, capture_output=True, text=True, env=env, timeout=600)
    assert result.returncode == 1
    assert "notebook 02_models_fig01_02.ipynb failed in cell" in result.stderr
    assert (f"DataFileError: models.csv: line {line}, column 'value': '0.66O' is not a number "
            f"(key 'model1.bluntness')") in result.stderr


# P01 as the review ran it: plain papermill, outside our build, with -p fast no
@pytest.mark.parametrize("value, rows, error", [
    ("no", 801, None),              # the text "no" is False, as through the build
    ("yes", 121, None),
    ("maybe", None, "parameter 'fast' of this notebook is a bool; got 'maybe'"),
])
def test_P01_plain_papermill_types_fast(tmp_path, value, rows, error):
    out = tmp_path / "out.ipynb"
    command = [sys.executable, "-m", "papermill", "--cwd", str(ROOT / "notebooks"),
               str(ROOT / "notebooks" / "01_cpmax.ipynb"), str(out), "-p", "fast", value]
    env = dict(os.environ, TRAILBLAZER_BUILD_DIR=str(tmp_path / "build"))
    result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
    if error is None:
        assert result.returncode == 0, result.stderr[-3000:]
        csv = tmp_path / "build" / "figures" / "cpmax.csv"
        assert csv.read_text().count("\n") == rows      # the review's wc -l: 801 full, 121 fast
    else:
        assert result.returncode != 0
        assert error in result.stderr, result.stderr[-3000:]


# --- one build per directory; the build-info file; unfinished builds are refused ------------

HOLDER = """\
import sys, time
from trailblazer.publish.lock import directory_lock
with directory_lock(sys.argv[1], sys.argv[2]):
    print("locked", flush=True)
    time.sleep(600)
"""


def _holder(folder: Path, what: str) -> subprocess.Popen:
    """A second, real process holding the lock of ``folder``."""
    process = subprocess.Popen([sys.executable, "-c", HOLDER, str(folder), what],
                               stdout=subprocess.PIPE, text=True, cwd=ROOT)
    assert process.stdout.readline().strip() == "locked"
    return process


def test_second_build_is_refused_naming_the_holder_and_a_dead_holders_lock_is_taken(mini):
    from trailblazer.publish.lock import DirectoryLocked, directory_lock, lock_holder

    build = mini["build"]
    holder = _holder(build, "build")
    try:
        with pytest.raises(DirectoryLocked) as refused:
            with directory_lock(build, "build"):
                pass
        message = str(refused.value)
        assert f"PID {holder.pid}" in message and "directory_lock" in message
        assert str(build) in message
        result = build_mini(mini, "--no-book")
        assert result.returncode == 1
        assert f"is in use by PID {holder.pid}" in result.stderr
        assert "running" not in result.stderr       # nothing was started
    finally:
        holder.kill()                               # SIGKILL: no clean-up of its lock file
        holder.wait()
    assert lock_holder(build)["pid"] == holder.pid  # the dead holder's record is still there
    with directory_lock(build, "build") as record:
        assert record["pid"] == os.getpid()
        assert lock_holder(build)["pid"] == os.getpid()


def _write_info(build: Path, **fields) -> None:
    info = {"format": 1, "commit": "abc1234", "started": "2026-01-01T00:00:00Z",
            "finished": "2026-01-01T00:01:00Z", "status": "ok", "success": True,
            "pid": 4321, "command": "python -m trailblazer build"} | fields
    (build / ".build-info.json").write_text(json.dumps(info))


UNFINISHED = {
    "running": ({"status": "running", "success": False, "finished": None},
                "did not finish", "status 'running'"),
    "failed": ({"status": "failed", "success": False, "failed": ["03_x.ipynb"]},
               "did not succeed (03_x.ipynb failed)", "status 'failed'"),
    "interrupted": ({"status": "interrupted", "success": False},
                    "did not succeed", "status 'interrupted'"),
    "missing end": ({"finished": None}, "gives no end time", "did not finish"),
}


@pytest.mark.parametrize("case", sorted(UNFINISHED))
def test_claims_refuses_an_unfinished_build_naming_why(tmp_path, case):
    from trailblazer.note.claims.freshness import build_problems

    fields, *words = UNFINISHED[case]
    build = tmp_path / "build"
    (build / "results").mkdir(parents=True)
    (build / "results" / "01_cpmax.json").write_text("{}")
    register = tmp_path / "claims.csv"
    register.write_text("id\n")
    os.utime(register, (0.0, 0.0))
    _write_info(build)
    assert build_problems(build, register) == []
    _write_info(build, **fields)
    problems = build_problems(build, register)
    assert len(problems) == 1 and all(w in problems[0] for w in words), problems
    assert "rebuild before scoring" in problems[0]


@pytest.mark.parametrize("case", [*sorted(UNFINISHED), "no build info"])
def test_pdf_refuses_an_unfinished_build_naming_why(tmp_path, monkeypatch, capfd, case):
    import importlib

    monkeypatch.syspath_prepend(str(ROOT))
    tasks = importlib.import_module("tasks")
    build = tmp_path / "build"
    (build / "book_src").mkdir(parents=True)
    (build / "book_src" / "_toc.yml").write_text("root: intro\n")
    monkeypatch.setattr(tasks, "BUILD", build)
    monkeypatch.setattr(tasks, "ensure_chromium", lambda: pytest.fail("went on to print"))
    if case in UNFINISHED:
        _write_info(build, **UNFINISHED[case][0])
        words = UNFINISHED[case][1:]
    else:
        words = ("no build info", "did not record how it ended")
    assert tasks.pdf([]) == 1
    err = capfd.readouterr()
    text = err.out + err.err
    assert "pdf: not printed" in text and all(w in text for w in words), text


def test_build_writes_its_build_info_at_the_end_with_status_and_input_keys(mini):
    from trailblazer.publish.buildinfo import read_info

    break_notebook(mini["notebooks"] / "01_cpmax.ipynb")
    result = build_mini(mini, "--no-book")
    assert result.returncode == 1
    info = read_info(mini["build"])
    assert info["status"] == "failed" and info["success"] is False
    assert info["failed"] == ["01_cpmax.ipynb"] and info["finished"]
    assert info["pid"] != os.getpid() and "build" in info["command"]
    record = stamps.read_stamp(mini["build"] / "notebooks" / "04_table1.ipynb")
    assert info["notebooks"] == {"04_table1.ipynb": record["inputs"]}
