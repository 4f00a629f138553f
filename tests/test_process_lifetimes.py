"""Every process the command line starts ends when the command dies, even by SIGKILL.

``kill -9`` of ``study`` (joblib/loky workers and their resource tracker), of ``build`` in
its notebook phase (workers and kernels) and in its book phase (jupyter-book): 5 s later no
process of theirs is alive (looked up with psutil by PID and start time). The reliability
review's records Y24 (study workers orphaned for good) and B16 (jupyter-book orphaned).
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import nbformat
import psutil
import pytest
from conftest import ROOT

from trailblazer.publish import lifetime

#: The promise: every child gone this many seconds after its parent was killed.
GRACE_S = 5.0


def _env() -> dict:
    env = dict(os.environ)
    env.pop("TRAILBLAZER_BUILD_DIR", None)
    env.pop("TRAILBLAZER_DASK_SCHEDULER", None)
    return env


def _wait_for(process: psutil.Process, wanted, what: str, timeout=240.0) -> list:
    """Descendants of ``process`` once ``wanted(descendants)`` holds (polling)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            tree = process.children(recursive=True)
            lines = [" ".join(p.cmdline()) for p in tree]
        except psutil.NoSuchProcess:
            tree, lines = [], []
        if wanted(lines):
            return tree
        if not process.is_running():
            break
        time.sleep(0.2)
    raise AssertionError(f"{what} did not start")


def _kill_and_look_up(popen: subprocess.Popen, tree: list) -> list:
    """SIGKILL the command; the descendants still alive GRACE_S later (then killed)."""
    root = psutil.Process(popen.pid)
    tree = {p.pid: p for p in tree + root.children(recursive=True)}.values()
    popen.kill()
    popen.wait(timeout=30)
    time.sleep(GRACE_S)
    alive = []
    for proc in tree:
        try:
            if proc.is_running() and proc.status() != psutil.STATUS_ZOMBIE:
                alive.append((proc.pid, " ".join(proc.cmdline())[:120]))
        except psutil.NoSuchProcess:
            pass
    for proc in tree:  # leave nothing behind, even when the test fails
        try:
            proc.kill()
        except psutil.NoSuchProcess:
            pass
    return alive


def _start(command: list[str], cwd: Path = ROOT) -> subprocess.Popen:
    return subprocess.Popen(command, cwd=cwd, env=_env(), stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def test_a_parent_death_signal_ends_a_popen_child_when_its_parent_is_killed(tmp_path):
    script = tmp_path / "parent.py"
    script.write_text(textwrap.dedent("""
        import subprocess, sys, time
        from trailblazer.publish import lifetime
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"],
                                 start_new_session=True,
                                 preexec_fn=lifetime.parent_death_preexec())
        print(child.pid, flush=True)
        time.sleep(600)
    """))
    parent = subprocess.Popen([sys.executable, str(script)], cwd=ROOT, env=_env(),
                              stdout=subprocess.PIPE, text=True)
    child = psutil.Process(int(parent.stdout.readline()))
    assert _kill_and_look_up(parent, [child]) == []


def test_a_pool_worker_ends_with_its_parent_and_the_owner_is_left_alone(tmp_path):
    script = tmp_path / "owner.py"
    script.write_text(textwrap.dedent("""
        import os, time
        from joblib import Parallel, delayed
        from trailblazer.publish import lifetime
        lifetime.end_with_parent()   # in the owner itself: no effect
        pids = Parallel(n_jobs=2, initializer=lifetime.end_with_parent)(
            delayed(os.getpid)() for _ in range(4))
        print(" ".join(map(str, sorted(set(pids)))), flush=True)
        time.sleep(600)
    """))
    owner = subprocess.Popen([sys.executable, str(script)], cwd=ROOT, env=_env(),
                             stdout=subprocess.PIPE, text=True)
    workers = [psutil.Process(int(pid)) for pid in owner.stdout.readline().split()]
    assert 1 <= len(workers) <= 2   # on a busy machine one worker may take every task
    assert owner.poll() is None   # end_with_parent in the owner did not end it
    tree = psutil.Process(owner.pid).children(recursive=True)
    assert _kill_and_look_up(owner, tree) == []


def test_kill_9_of_a_study_leaves_no_worker_or_resource_tracker(tmp_path):
    command = [sys.executable, "-m", "trailblazer", "study", "--runs", "1", "--workers", "2",
               "--build-dir", str(tmp_path / "build"), "-q"]
    popen = _start(command)
    try:
        tree = _wait_for(psutil.Process(popen.pid),
                         lambda lines: sum("LokyProcess" in line for line in lines) >= 2,
                         "the study's two loky workers")
        time.sleep(1.0)   # the workers have taken their first task
        alive = _kill_and_look_up(popen, tree)
    finally:
        if popen.poll() is None:
            popen.kill()
    assert alive == [], f"alive {GRACE_S} s after kill -9 of the study: {alive}"


def _sleep_notebook(directory: Path, name: str, seconds: float) -> None:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    cell = nbformat.v4.new_code_cell(f"fast = False\nseconds = {seconds!r}")
    cell.metadata["tags"] = ["parameters"]
    nb.cells = [nbformat.v4.new_markdown_cell("# A page"), cell,
                nbformat.v4.new_code_cell("import time\ntime.sleep(seconds)")]
    nbformat.write(nb, directory / name)


def _small_project(tmp_path: Path, seconds: float) -> tuple[Path, Path]:
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    _sleep_notebook(notebooks, "00_sleep.ipynb", seconds)
    book = tmp_path / "book"
    book.mkdir()
    (book / "_config.yml").write_text("title: t\nauthor: t\nexecute:\n  execute_notebooks: "
                                      "'off'\n")
    (book / "_toc.yml").write_text("format: jb-book\nroot: intro\nchapters:\n"
                                   "  - file: notebooks/00_sleep\n")
    (book / "intro.md").write_text("# Intro\n\nA one-page book for the lifetime tests.\n")
    return notebooks, book


def test_kill_9_of_a_build_in_its_notebook_phase_leaves_no_worker_or_kernel(tmp_path):
    notebooks, book = _small_project(tmp_path, 600.0)
    command = [sys.executable, "-m", "trailblazer", "build", "--build-dir",
               str(tmp_path / "build"), "--notebook-dir", str(notebooks), "--book-dir",
               str(book)]
    popen = _start(command)
    try:
        tree = _wait_for(psutil.Process(popen.pid),
                         lambda lines: any("ipykernel_launcher" in line for line in lines),
                         "the notebook's kernel")
        alive = _kill_and_look_up(popen, tree)
    finally:
        if popen.poll() is None:
            popen.kill()
    assert alive == [], f"alive {GRACE_S} s after kill -9 of the build: {alive}"


def test_kill_9_of_a_build_in_its_book_phase_leaves_no_jupyter_book(tmp_path):
    notebooks, book = _small_project(tmp_path, 0.0)
    command = [sys.executable, "-m", "trailblazer", "build", "--build-dir",
               str(tmp_path / "build"), "--notebook-dir", str(notebooks), "--book-dir",
               str(book)]
    popen = _start(command)
    try:
        tree = _wait_for(psutil.Process(popen.pid),
                         lambda lines: any("jupyter_book" in line for line in lines),
                         "jupyter-book")
        alive = _kill_and_look_up(popen, tree)
    finally:
        if popen.poll() is None:
            popen.kill()
    assert alive == [], f"alive {GRACE_S} s after kill -9 of the build: {alive}"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="prctl is Linux's")
def test_the_parent_death_signal_is_accepted_on_linux():
    # prctl(PR_SET_PDEATHSIG, 0) clears it again: the call itself is what is checked
    assert lifetime.set_parent_death_signal(0) is True


def test_ctrl_c_of_a_study_is_one_line_and_leaves_no_worker(tmp_path):   # Y17
    import signal

    command = [sys.executable, "-m", "trailblazer", "study", "--runs", "1", "--workers", "2",
               "--build-dir", str(tmp_path / "build"), "-q"]
    popen = subprocess.Popen(command, cwd=ROOT, env=_env(), stdin=subprocess.DEVNULL,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    try:
        _wait_for(psutil.Process(popen.pid),
                  lambda lines: sum("LokyProcess" in line for line in lines) >= 2,
                  "the study's two loky workers")
        # the review's Y17: Ctrl-C once the workers have finished a batch (a cache file)
        cache = tmp_path / "build" / "study" / "cache"
        deadline = time.monotonic() + 600
        while not list(cache.glob("*.json")) and time.monotonic() < deadline:
            time.sleep(0.5)
        tree = psutil.Process(popen.pid).children(recursive=True)
        os.killpg(popen.pid, signal.SIGINT)   # what Ctrl-C at a terminal does
        out, err = popen.communicate(timeout=120)
    finally:
        if popen.poll() is None:
            popen.kill()
    gone, alive = psutil.wait_procs(tree, timeout=GRACE_S)
    for proc in alive:
        proc.kill()
    assert popen.returncode == 130, err[-2000:]
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err[-2000:]
    # loky's resource tracker (its own process, sharing stderr) may warn after we exit about
    # a temporary folder it could not remove; that warning is not the study's output (seen
    # once in four CI runs): the study's own last line is the one-line message
    ours = [line for line in err.strip().splitlines() if "resource_tracker" not in line]
    assert ours[-1].startswith("study interrupted: finished batches are kept in the cache")
    assert not alive, [p.pid for p in alive]
