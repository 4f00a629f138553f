"""The build pipeline: a broken notebook fails the build by name, and builds are deterministic."""

from __future__ import annotations

import json
import shutil

import nbformat
from conftest import ROOT, run_build

from trailblazer.publish.pipeline import KERNEL_ENV, expected_seconds, longest_first

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_committed_notebooks_have_no_outputs_and_kernel_python3():
    assert NOTEBOOKS, "no notebooks found"
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        assert nb.metadata["kernelspec"]["name"] == "python3", path.name
        for cell in nb.cells:
            if cell.cell_type == "code":
                assert not cell.outputs, f"{path.name}: committed with outputs"
                assert cell.execution_count is None, f"{path.name}: execution count set"


def test_every_notebook_has_a_fast_parameter():
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        tagged = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
        assert len(tagged) == 1, f"{path.name}: needs exactly one 'parameters' cell"
        assert "fast = False" in tagged[0].source, f"{path.name}: parameters must set fast = False"


def test_every_notebook_states_its_run_time_and_the_longest_start_first(tmp_path):
    for path in NOTEBOOKS:
        assert expected_seconds(path) > 0.0, f"{path.name}: metadata.trailblazer.expected_seconds"
    order = longest_first(NOTEBOOKS)
    times = [expected_seconds(nb) for nb in order]
    assert times == sorted(times, reverse=True)
    # no or bad metadata: 0 s, after the others and among themselves by name
    for name, meta in (("b.ipynb", {}), ("a.ipynb", {"trailblazer": {"expected_seconds": "x"}}),
                       ("c.ipynb", {"trailblazer": {"expected_seconds": 5}}),
                       ("d.ipynb", {"trailblazer": {"expected_seconds": float("nan")}})):
        nb = nbformat.v4.new_notebook(metadata=meta)
        nbformat.write(nb, tmp_path / name)
    assert [nb.name for nb in longest_first(sorted(tmp_path.glob("*.ipynb")))] == [
        "c.ipynb", "a.ipynb", "b.ipynb", "d.ipynb"]


def test_broken_notebook_fails_the_build_and_is_named(tmp_path):
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    source = ROOT / "notebooks" / "01_cpmax.ipynb"
    nb = nbformat.read(source, as_version=4)
    nb.cells.insert(3, nbformat.v4.new_code_cell("raise RuntimeError('deliberately broken')"))
    nbformat.write(nb, notebooks / "01_cpmax.ipynb")
    build_dir = tmp_path / "build"
    result = run_build(build_dir, notebook_dir=notebooks)
    assert result.returncode != 0
    assert "01_cpmax.ipynb" in result.stderr
    assert "RuntimeError" in result.stderr and "deliberately broken" in result.stderr
    assert not (build_dir / "html" / "index.html").exists(), "half-built book left behind"


def test_kernels_run_single_threaded_blas_whatever_the_caller_set(tmp_path, monkeypatch):
    # the panel method's last digits depend on BLAS's thread count (pipeline.KERNEL_ENV)
    assert KERNEL_ENV == {"OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                          "OMP_NUM_THREADS": "1"}
    tasks = (ROOT / "tasks.py").read_text()
    assert f"KERNEL_ENV = {KERNEL_ENV!r}".replace("'", '"') in tasks, "tasks.py lab differs"
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    nb = nbformat.read(ROOT / "notebooks" / "01_cpmax.ipynb", as_version=4)
    nb.cells.insert(3, nbformat.v4.new_code_cell(
        "import os\n"
        f"seen = {{k: os.environ.get(k) for k in {sorted(KERNEL_ENV)!r}}}\n"
        f"assert seen == {KERNEL_ENV!r}, seen"))
    nbformat.write(nb, notebooks / "01_cpmax.ipynb")
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "7")   # the build overrides a caller's setting
    result = run_build(tmp_path / "build", "--no-book", notebook_dir=notebooks)
    assert result.returncode == 0, result.stderr[-3000:]


def test_fast_build_is_deterministic(fast_build, tmp_path):
    """Two fast builds give byte-identical results, figure data, PNGs and SVGs (review T01-T04)."""
    second = tmp_path / "second"
    result = run_build(second, "--no-book")
    assert result.returncode == 0, result.stderr[-4000:]
    for folder, patterns in (("results", ("*.json",)),
                             ("figures", ("*.csv", "*.columns.json", "*.png", "*.svg"))):
        for pattern in patterns:
            first_files = sorted(p.name for p in (fast_build / folder).glob(pattern))
            second_files = sorted(p.name for p in (second / folder).glob(pattern))
            assert first_files == second_files and first_files, (folder, pattern)
            differ = [name for name in first_files
                      if (fast_build / folder / name).read_bytes()
                      != (second / folder / name).read_bytes()]
            assert not differ, f"{folder}/{pattern} differ between two fast builds: {differ}"
    assert len(list((second / "figures").glob("*.svg"))) >= 20


def test_rebuild_without_changes_executes_nothing(fast_build):
    """Every notebook up to date and the book too; nothing written changes (issue 16)."""
    before = {p: p.read_bytes() for p in sorted(fast_build.rglob("*"))
              if p.is_file() and p.parts[len(fast_build.parts)] in ("figures", "results",
                                                                    "notebooks", "html")}
    result = run_build(fast_build)
    assert result.returncode == 0, result.stderr[-4000:]
    n_notebooks = len(list((ROOT / "notebooks").glob("*.ipynb")))
    assert f"0 notebook(s) executed, {n_notebooks} up to date" in result.stderr
    assert "book up to date" in result.stderr
    after = {p: p.read_bytes() for p in before}
    assert after == before


def test_book_has_every_chapter(fast_build):
    html = fast_build / "html"
    assert (html / "index.html").is_file()
    toc = (ROOT / "book" / "_toc.yml").read_text()
    files = [line.split("file:")[1].strip() for line in toc.splitlines() if "file:" in line]
    assert files
    for name in files:
        assert (html / f"{name}.html").is_file(), f"missing page {name}.html"


def test_book_publishes_figure_data(fast_build):
    for csv in (fast_build / "figures").glob("*.csv"):
        published = fast_build / "html" / "figures" / csv.name
        assert published.is_file() and published.stat().st_size > 0, csv.name


def test_broken_book_page_fails_the_build(tmp_path):
    book = tmp_path / "book"
    shutil.copytree(ROOT / "book", book)
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    shutil.copy(ROOT / "notebooks" / "01_cpmax.ipynb", notebooks)
    # a toc with only the intro and the one notebook, and a dangling reference in the intro
    (book / "_toc.yml").write_text(
        "format: jb-book\nroot: intro\nchapters:\n  - file: notebooks/01_cpmax\n")
    (book / "intro.md").write_text("# Intro\n\nSee {doc}`no_such_page`.\n")
    result = run_build(tmp_path / "build", notebook_dir=notebooks, book_dir=book)
    assert result.returncode != 0
    assert "no_such_page" in result.stderr
    meta = json.dumps(result.stderr)
    assert "jupyter-book failed" in meta


def test_figures_index_links_exist(fast_build):
    import re

    text = (ROOT / "book" / "figures.md").read_text()
    links = re.findall(r'href="((?:figures|results)/[^"]+)"', text)
    assert len(links) >= 20
    missing = [link for link in links if not (fast_build / "html" / link).is_file()]
    assert not missing, f"figures.md links to files the build does not publish: {missing}"



def _notebook(path, source="x = 1"):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    cell = nbformat.v4.new_code_cell("fast = False")
    cell.metadata["tags"] = ["parameters"]
    nb.cells = [cell, nbformat.v4.new_code_cell(source)]
    nbformat.write(nb, path)
    return path


def test_only_also_reruns_the_scorecard_when_the_results_it_reads_changed(tmp_path):
    """``build --only 07``: the scorecard (stage 2) reads 07's results; once 07 has written
    new ones, the plan of stage 2 runs the scorecard too, so the book shows no stale page.
    With 07's results unchanged it stays up to date."""
    from trailblazer.publish import stamps
    from trailblazer.publish.pipeline import ROOT as REPO
    from trailblazer.publish.pipeline import _stages, _upstream, plan_stage

    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    nb07 = _notebook(notebooks / "07_aero.ipynb")
    nb08 = _notebook(notebooks / "08_motion.ipynb")
    nb99 = _notebook(notebooks / "99_scorecard.ipynb")
    build = tmp_path / "build"
    for folder in ("notebooks", "results"):
        (build / folder).mkdir(parents=True)
    hasher = stamps.InputHasher(REPO)
    params = {nb.name: {"fast": True} for nb in (nb07, nb08, nb99)}

    def executed(nb, outputs):
        shutil.copy(nb, build / "notebooks" / nb.name)
        for rel, text in outputs.items():
            (build / rel).write_text(text)
        return list(outputs)

    out07 = executed(nb07, {"results/07_aero.json": '{"cn": 1.0}'})
    out08 = executed(nb08, {"results/08_motion.json": '{"q": 2.0}'})
    for nb, outputs in ((nb07, out07), (nb08, out08)):
        stamps.write_stamp(build / "notebooks" / nb.name,
                           stamps.input_key(hasher, nb, params[nb.name]), params[nb.name],
                           build, outputs, {"files": {}, "build_files": {}, "listings": {}})
    first, second = _stages(sorted(notebooks.glob("*.ipynb")))
    assert second == [nb99]
    upstream = _upstream(build, first)
    executed(nb99, {"results/99_scorecard.json": "{}"})
    stamps.write_stamp(build / "notebooks" / nb99.name,
                       stamps.input_key(hasher, nb99, params[nb99.name], upstream),
                       params[nb99.name], build, ["results/99_scorecard.json"],
                       {"files": {}, "build_files": {}, "listings": {}})

    def plan():
        return plan_stage(second, [nb07], build, hasher, params, _upstream(build, first),
                          only=True, force=False, later=True)

    assert plan().run == [] and plan().added == []
    # 07 ran again (--only 07) and wrote other numbers
    out07 = executed(nb07, {"results/07_aero.json": '{"cn": 1.5}'})
    stamps.write_stamp(build / "notebooks" / nb07.name,
                       stamps.input_key(hasher, nb07, params[nb07.name]), params[nb07.name],
                       build, out07, {"files": {}, "build_files": {}, "listings": {}})
    again = plan()
    assert [nb for nb, _ in again.run] == [nb99] and again.added == [nb99]
    # without --only, stage 2 is planned the same way: stale, so it runs
    plain = plan_stage(second, [nb07, nb08, nb99], build, hasher, params,
                       _upstream(build, first), only=False, force=False, later=True)
    assert [nb for nb, _ in plain.run] == [nb99] and plain.added == []


def test_a_checkout_in_a_non_ascii_path_with_spaces_builds(tmp_path):
    # B23: a clone under "ü 🚀 sp" runs a notebook and writes its results there
    import os
    import subprocess
    import sys

    where = tmp_path / "ü 🚀 sp" / "c"
    where.parent.mkdir()
    shutil.copytree(ROOT / "trailblazer", where / "trailblazer")
    for folder in ("data", "notebooks", "book"):
        shutil.copytree(ROOT / folder, where / folder)
    result = subprocess.run([sys.executable, "-m", "trailblazer", "build", "--fast", "--only",
                             "01", "--no-book", "--build-dir", str(where / "build")],
                            cwd=where, capture_output=True, text=True, timeout=600,
                            env={**os.environ, "PYTHONPATH": str(where)})
    assert result.returncode == 0, result.stderr[-3000:]
    assert "01_cpmax.ipynb ok" in result.stdout + result.stderr
    results = json.loads((where / "build" / "results" / "01_cpmax.json").read_text())
    assert results
