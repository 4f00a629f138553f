"""The build: execute the notebooks that need it with papermill, then build the HTML book.

``python -m trailblazer build [--fast] [--only NAME ...] [-p NAME VALUE ...]`` runs
:func:`build`. Notebooks in ``notebooks/`` run in name order, each in a worker process and a
kernel of its own (:mod:`trailblazer.publish.worker`), into ``build/notebooks/``; their
figures, CSVs and results go to ``build/figures`` and ``build/results``. The book is then
assembled in ``build/book_src`` from ``book/`` plus the executed notebooks, built by
jupyter-book with execution off and warnings as errors, and copied to ``build/html``.

Incremental: a notebook is executed only when its inputs changed since its last good run
(:mod:`trailblazer.publish.stamps`: its source, parameters, the earlier stages' results it
reads, and the package modules and data files it was recorded to import and open);
``--only`` executes the named notebooks regardless, then every notebook of a later stage
(the scorecard) whose inputs those runs changed, and builds the book from the executed
copies of the others when every one exists (:func:`plan_stage`). ``--force`` executes
everything.

Nothing stale can pass for fresh: before a notebook runs, what its previous run wrote is
removed; a failed or interrupted run leaves none of its outputs behind (the executed copy
of a failed run is kept in ``build/failed/`` to read the error), and as soon as any
notebook runs the previous book is removed, so ``build/html`` exists only when it was built
from the current executed notebooks. SIGINT, SIGTERM and SIGHUP end every worker and
kernel the build started and raise :class:`BuildInterrupted`.

One build at a time per build directory (:mod:`trailblazer.publish.lock`: a second one is
refused, naming the first one's PID and command). The build writes its build-info file
(:mod:`trailblazer.publish.buildinfo`) when it starts and when it ends; ``claims`` and
``tasks.py pdf`` refuse a build that did not finish.

Every kernel runs with :data:`KERNEL_ENV`: BLAS on one thread, so that the results do not
depend on the number of cores of the machine that builds them.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import trailblazer
from trailblazer.publish import buildinfo, lifetime, stamps
from trailblazer.publish.export import git_commit, repo_root
from trailblazer.publish.lock import DirectoryLocked, directory_lock
from trailblazer.publish.parameters import ParameterError, parse_value, resolve_parameters

__all__ = ["BuildError", "BuildInterrupted", "KERNEL_ENV", "NotebookRun", "execute_notebooks",
           "select_notebooks", "build_book", "build"]

PACKAGE_DIR = Path(trailblazer.__file__).resolve().parent
#: The repository: recorded modules and data files are kept relative to it.
#:
#: :meta hide-value:
ROOT = PACKAGE_DIR.parent
#: Environment every notebook kernel gets: BLAS (OpenBLAS, MKL or an OpenMP build) on one
#: thread. The panel method's sums are BLAS matrix-vector products whose last bits depend on
#: the thread count, and OpenBLAS starts one thread per core: without this a machine with
#: more cores builds other last digits (seen in Figs. 5-7's CSVs and notebook 07b's
#: convergence numbers, at 1e-11 relative), the study's ``workers=1`` differs from its
#: single-threaded joblib workers, and two kernels sharing two cores spend time spinning in
#: each other's BLAS threads. ``tasks.py lab`` sets the same for JupyterLab, so a notebook
#: run there gives the book's numbers.
KERNEL_ENV = {"OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
_BOOK_FILES = ("book_src", "jb", "html", "book.log", "book.inputs.json")


class BuildError(RuntimeError):
    """The build failed; the message says which step and why."""


class BuildInterrupted(Exception):
    """The build was stopped by a signal; every process it started has ended."""

    def __init__(self, signum: int, stopped: list[str] | None = None):
        self.signum = signum
        self.stopped = list(stopped or [])
        super().__init__(signal.Signals(signum).name)

    def describe(self) -> str:
        """One line for the terminal."""
        what = (f"stopped {', '.join(self.stopped)} (their outputs removed)"
                if self.stopped else "no notebook was running")
        return f"build interrupted by {signal.Signals(self.signum).name}: {what}"


@dataclass(frozen=True)
class NotebookRun:
    """One notebook of the build: name, executed copy, wall time (0 if up to date)."""

    name: str
    output: Path
    seconds: float
    executed: bool = True


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()


def _clean(path: Path) -> None:
    _remove(path)
    path.mkdir(parents=True)


_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
_signal_state = {"depth": 0, "fired": False}


@contextmanager
def _signals_raise():
    """While inside, SIGINT/SIGTERM/SIGHUP raise :class:`BuildInterrupted` (main thread only).

    After the first signal every further one is ignored until the outermost block exits, so
    that the clean-up (ending workers, removing partial outputs) runs to its end.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        for sig in _SIGNALS:
            signal.signal(sig, signal.SIG_IGN)
        _signal_state["fired"] = True
        raise BuildInterrupted(signum)

    outermost = _signal_state["depth"] == 0
    if outermost:
        _signal_state["fired"] = False
    previous = {sig: signal.getsignal(sig) for sig in _SIGNALS}
    if not _signal_state["fired"]:
        for sig in _SIGNALS:
            signal.signal(sig, handler)
    _signal_state["depth"] += 1
    try:
        yield
    finally:
        _signal_state["depth"] -= 1
        if outermost or not _signal_state["fired"]:
            for sig, old in previous.items():
                signal.signal(sig, old)


def _end_process_trees(processes: list[subprocess.Popen]) -> None:
    """End ``processes`` and every descendant at once; SIGKILL what is left after 3 s.

    Kernels run in sessions of their own, so they are found through the process tree before
    anything ends (a kernel whose worker died would be re-parented and lost). Kernels are
    killed outright (they hold nothing to save); workers get SIGTERM, on which they remove
    their kernel's sockets and connection file.
    """
    import psutil

    roots, descendants = [], []
    for process in processes:
        try:
            root = psutil.Process(process.pid)
            descendants += root.children(recursive=True)
            roots.append(root)
        except psutil.NoSuchProcess:
            pass
    for proc, action in [*((d, "kill") for d in descendants), *((r, "terminate") for r in roots)]:
        try:
            getattr(proc, action)()
        except psutil.NoSuchProcess:
            pass
    _, alive = psutil.wait_procs([*descendants, *roots], timeout=3)
    lifetime.kill_and_wait(alive)
    for process in processes:
        try:
            process.wait(timeout=1)
        except subprocess.TimeoutExpired:
            pass


def _end_process_tree(process: subprocess.Popen) -> None:
    """:func:`_end_process_trees` of one process."""
    _end_process_trees([process])


@dataclass
class _Job:
    """A notebook in flight: its worker process and where it writes."""

    notebook: Path
    parameters: dict
    key: str
    process: subprocess.Popen | None = None
    started: float = 0.0
    work: dict = field(default_factory=dict)


class _Runner:
    """Runs notebooks in worker processes, at most ``jobs`` at a time."""

    def __init__(self, build_dir: Path, jobs: int, timeout_s: int):
        self.build_dir = build_dir
        self.jobs = jobs
        self.timeout_s = timeout_s
        self.running: list[_Job] = []
        for folder in ("notebooks", "failed", "logs", "work", "figures", "results"):
            (build_dir / folder).mkdir(parents=True, exist_ok=True)
        self.env = {"TRAILBLAZER_BUILD_DIR": str(build_dir),
                    "TRAILBLAZER_COMMIT": git_commit()}
        pythonpath = os.environ.get("PYTHONPATH", "")
        self.pythonpath = os.pathsep.join(
            p for p in (str(PACKAGE_DIR.parent), pythonpath) if p)

    def _paths(self, name: str) -> dict:
        work = self.build_dir / "work"
        return {"spec": work / f"{name}.spec.json", "result": work / f"{name}.result.json",
                "output": work / name, "outputs_log": work / f"{name}.outputs",
                "record": work / f"{name}.record.json",
                "log": self.build_dir / "logs" / f"{Path(name).stem}.log"}

    def start(self, job: _Job, cwd: Path) -> None:
        name = job.notebook.name
        executed = self.build_dir / "notebooks" / name
        self._remove_outputs(stamps.recorded_outputs(executed))
        for stale in (executed, stamps.stamp_path(executed),
                      self.build_dir / "failed" / name):
            _remove(stale)
        paths = self._paths(name)
        for path in paths.values():
            _remove(path)
        spec = {"notebook": str(job.notebook), "output": str(paths["output"]), "cwd": str(cwd),
                "parameters": job.parameters, "timeout_s": self.timeout_s,
                "env": dict(self.env, TRAILBLAZER_OUTPUT_LOG=str(paths["outputs_log"])),
                "result": str(paths["result"]), "parent_pid": os.getpid(),
                "record": str(paths["record"]),
                "record_roots": sorted({str(p) for base in (ROOT / "data", self.build_dir)
                                        for p in (base, base.resolve())})}
        paths["spec"].write_text(json.dumps(spec))
        env = dict(os.environ, PYTHONPATH=self.pythonpath, **KERNEL_ENV)
        with paths["log"].open("w") as log:
            job.process = subprocess.Popen(
                [sys.executable, "-m", "trailblazer.publish.worker", str(paths["spec"])],
                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env,
                cwd=str(cwd), start_new_session=True,
                # a build killed outright: the worker unwinds and ends its kernel
                preexec_fn=lifetime.parent_death_preexec(signal.SIGTERM))
        job.started = time.perf_counter()
        job.work = paths
        self.running.append(job)

    def _outputs_written(self, job: _Job) -> list[str]:
        try:
            text = job.work["outputs_log"].read_text(encoding="utf-8")
        except OSError:
            return []
        return [line for line in text.splitlines() if line.strip()]

    def _remove_outputs(self, relative_paths) -> None:
        for rel in relative_paths:
            path = Path(rel) if Path(rel).is_absolute() else self.build_dir / rel
            if path.is_file():
                path.unlink()

    def poll(self) -> list[tuple[_Job, str | None, float]]:
        """Finished jobs as ``(job, error or None, seconds)``; their files moved in place."""
        finished = []
        for job in list(self.running):
            if job.process.poll() is None:
                continue
            self.running.remove(job)
            finished.append((job, *self._finish(job)))
        return finished

    def _finish(self, job: _Job) -> tuple[str | None, float]:
        name = job.notebook.name
        paths = job.work
        seconds = time.perf_counter() - job.started
        try:
            result = json.loads(paths["result"].read_text())
            error, seconds = result["error"], float(result["seconds"])
        except (OSError, ValueError, KeyError, TypeError):
            tail = _tail(paths["log"])
            error = (f"notebook {name}: its worker ended with code {job.process.returncode} "
                     f"and no result (log: {paths['log']}){tail}{_disk_full(self.build_dir)}")
        outputs = self._outputs_written(job)
        executed = self.build_dir / "notebooks" / name
        if error is None:
            paths["output"].replace(executed)
            try:
                record = json.loads(paths["record"].read_text())
            except (OSError, ValueError):
                record = None            # no record: the notebook is stale next time
            depends = stamps.dependencies(record, ROOT, self.build_dir, outputs)
            stamps.write_stamp(executed, job.key, job.parameters, self.build_dir, outputs,
                               depends)
        else:
            self._remove_outputs(outputs)
            if paths["output"].is_file():
                failed = self.build_dir / "failed" / name
                paths["output"].replace(failed)
                error += f" (executed copy: {failed}; log: {paths['log']})"
        for key in ("spec", "result", "outputs_log", "record"):
            _remove(paths[key])
        if error is not None:
            _note_in_empty_log(paths["log"], error)
        return error, seconds

    def stop_all(self) -> list[str]:
        """End every running worker and its kernel; remove what they wrote. Returns names."""
        names = []
        _end_process_trees([job.process for job in self.running])
        for job in self.running:
            self._remove_outputs(self._outputs_written(job))
            for key in ("output", "spec", "result", "outputs_log", "record"):
                _remove(job.work[key])
            names.append(job.notebook.name)
        self.running = []
        return names


#: Free space below which a worker that ended without a result is said to have hit a full
#: disk, bytes (its log, on the same disk, is then often empty).
DISK_FULL_BYTES = 1 << 20


def _disk_full(build_dir: Path) -> str:
    """``"; ENOSPC: ..."`` when the build directory's file system is (nearly) full, else ""."""
    try:
        usage = shutil.disk_usage(build_dir)
    except OSError:
        return ""
    if usage.free >= DISK_FULL_BYTES:
        return ""
    return (f"; ENOSPC: no space left on device: the file system of {build_dir} has "
            f"{usage.free} bytes free")


def _note_in_empty_log(log: Path, error: str) -> None:
    """Write ``error`` into a worker's log that stayed empty (its writes hit a full disk).

    Called after the failed run's outputs were removed, so there is usually room again; a
    log that still cannot be written is left as it is (the build's message says why).
    """
    try:
        if log.is_file() and log.stat().st_size == 0:
            log.write_text(f"[trailblazer build] {error}\n", encoding="utf-8")
    except OSError:
        pass


def _tail(log: Path, lines: int = 15) -> str:
    try:
        text = log.read_text(errors="replace").splitlines()[-lines:]
    except OSError:
        return ""
    return ("\n" + "\n".join(text)) if text else ""


def _stages(notebooks: list[Path]) -> list[list[Path]]:
    """Group notebooks into stages: ``99_*`` (the scorecard) runs after all the others."""
    first = [nb for nb in notebooks if not nb.stem.startswith("99")]
    last = [nb for nb in notebooks if nb.stem.startswith("99")]
    return [stage for stage in (first, last) if stage]


def expected_seconds(notebook: Path) -> float:
    """The notebook's full-build run time, s, from its metadata (0 when it gives none).

    ``metadata.trailblazer.expected_seconds`` is the time the notebook took in a full build
    on two cores; the build starts the longest notebooks first so that two workers finish
    together (the order changes no result, only the wall time).
    """
    try:
        meta = json.loads(notebook.read_text()).get("metadata", {}).get("trailblazer", {})
        value = float(meta.get("expected_seconds", 0.0))
    except (OSError, ValueError, TypeError, AttributeError):
        return 0.0
    return value if math.isfinite(value) and value > 0.0 else 0.0


def longest_first(notebooks: list[Path]) -> list[Path]:
    """``notebooks`` by :func:`expected_seconds`, longest first (ties: by name)."""
    return sorted(notebooks, key=lambda nb: (-expected_seconds(nb), nb.name))


def _later_stages(notebooks: list[Path], stage_index: int) -> list[Path]:
    """Notebooks of the stages after ``stage_index``: they read what the earlier ones wrote."""
    return [nb for stage in _stages(notebooks)[stage_index + 1:] for nb in stage]


def _invalidate(build_dir: Path, notebooks: list[Path]) -> None:
    """Remove the executed copies, stamps and outputs of ``notebooks`` (no longer valid)."""
    for nb in notebooks:
        executed = build_dir / "notebooks" / nb.name
        for rel in stamps.recorded_outputs(executed):
            _remove(build_dir / rel)
        _remove(stamps.stamp_path(executed))
        _remove(executed)


def _upstream(build_dir: Path, earlier: list[Path]) -> dict[str, str]:
    """Hashes of what the notebooks of earlier stages wrote, an input of a later stage."""
    out: dict[str, str] = {}
    for nb in earlier:
        out.update(stamps.recorded_outputs(build_dir / "notebooks" / nb.name))
    return out


def select_notebooks(notebooks: list[Path], names: list[str]) -> list[Path]:
    """The notebooks ``names`` select, in the order of ``notebooks``.

    A name selects the notebook whose stem it is (``07_aerodynamics_fig05_08``, with or
    without ``.ipynb``), or whose number it is: ``07`` selects ``07_aerodynamics_fig05_08``
    but not ``07b_panel_convergence``, which ``07b`` selects. A name with an underscore also
    selects by the start of the stem (``07_aero``).
    """
    def chosen(stem: str, name: str) -> bool:
        name = name.removesuffix(".ipynb")
        return (stem == name or stem.startswith(name + "_")
                or ("_" in name and stem.startswith(name)))

    return [nb for nb in notebooks if any(chosen(nb.stem, n) for n in names)]


@dataclass(frozen=True)
class StagePlan:
    """What one stage of the build does: ``run`` (notebook, input key) pairs, the ``fresh``
    notebooks kept, and ``added``: later-stage notebooks outside ``--only`` that run because
    results they read changed."""

    run: list
    fresh: list
    added: list


def plan_stage(stage_all: list[Path], selected: list[Path], build_dir: Path, hasher,
               per_notebook: dict, upstream: dict, *, only: bool, force: bool,
               later: bool, root: Path = ROOT) -> StagePlan:
    """Which notebooks of a stage run (longest first) and which are up to date.

    Without ``only``, a selected notebook runs when it is not fresh
    (:func:`trailblazer.publish.stamps.is_fresh`) or ``force``. With ``only``, the selected
    notebooks always run, and in a later stage (``later``: the scorecard, which reads the
    others' results) every other notebook whose executed copy is not fresh any more runs
    too, so that no page of the book shows results older than those it reads.
    """
    run, fresh, added = [], [], []
    for nb in longest_first(stage_all):
        chosen = nb in selected
        if not chosen and not (only and later):
            continue
        key = stamps.input_key(hasher, nb, per_notebook[nb.name], upstream)
        executed = build_dir / "notebooks" / nb.name
        if chosen and (force or only):
            run.append((nb, key))
        elif stamps.is_fresh(executed, key, build_dir, root):
            if chosen:
                fresh.append(nb)
        else:
            run.append((nb, key))
            if not chosen:
                added.append(nb)
    return StagePlan(run, fresh, added)


def execute_notebooks(notebook_dir: Path, build_dir: Path, *, fast: bool,
                      only: list[str] | None = None, jobs: int = 2,
                      timeout_s: int = 1800, parameters: list[tuple[str, str]] | None = None,
                      force: bool = False, on_first_run=None) -> list[NotebookRun]:
    """Execute the notebooks of ``notebook_dir`` that need it into ``build_dir/notebooks``.

    Parameters
    ----------
    notebook_dir, build_dir : pathlib.Path
        Where the committed notebooks are, and the build directory.
    fast : bool
        Passed to each notebook's ``parameters`` cell as ``fast``.
    only : list of str, optional
        Execute only (and always) the notebooks these name (:func:`select_notebooks`).
    jobs : int
        Notebooks run at once (each in its own worker and kernel), >= 1. Notebooks named
        ``99_*`` read the others' results and run after them.
    timeout_s : int
        Per-cell timeout in seconds.
    parameters : list of (name, text), optional
        ``-p NAME VALUE`` pairs, typed by each notebook's parameters cell.
    force : bool
        Execute every selected notebook even if up to date.
    on_first_run : callable, optional
        Called once, before the first notebook starts (the build removes the old book).

    Returns
    -------
    list of NotebookRun
        Every selected notebook, executed or up to date, by name.

    Raises
    ------
    BuildError
        When a notebook fails (naming notebook, cell and error) or a parameter is invalid.
    BuildInterrupted
        On SIGINT/SIGTERM/SIGHUP, after ending every worker and kernel.
    """
    if jobs < 1:
        raise BuildError(f"jobs must be >= 1, got {jobs}")
    notebooks = sorted(notebook_dir.glob("*.ipynb"))
    selected = select_notebooks(notebooks, only) if only else notebooks
    if not selected:
        raise BuildError(f"no notebooks to run in {notebook_dir}"
                         + (f" matching {only}" if only else ""))
    try:
        per_notebook = resolve_parameters(selected, parameters or [], fast=fast)
        if only:   # later stages may have to run too (plan_stage), with their defaults
            later = [nb for nb in notebooks if nb not in selected
                     and any(nb in st for st in _stages(notebooks)[1:])]
            per_notebook.update(resolve_parameters(later, [], fast=fast))
    except ParameterError as exc:
        raise BuildError(str(exc)) from None
    hasher = stamps.InputHasher(ROOT)
    runner = _Runner(build_dir, jobs, timeout_s)
    runs: list[NotebookRun] = []
    errors: list[str] = []
    mode = "fast" if fast else "full"
    started_any = False
    done = 0
    stage_index = 0
    total = len(selected)
    earlier: list[Path] = []
    try:
        with _signals_raise():
            for stage_index, stage_all in enumerate(_stages(notebooks)):
                upstream = _upstream(build_dir, earlier) if earlier else {}
                earlier += stage_all
                plan = plan_stage(stage_all, selected, build_dir, hasher, per_notebook,
                                  upstream, only=bool(only), force=force,
                                  later=stage_index > 0)
                for nb in plan.fresh:
                    done += 1
                    _log(f"[{done}/{total}] {nb.name} up to date")
                    runs.append(NotebookRun(nb.stem, build_dir / "notebooks" / nb.name, 0.0,
                                            executed=False))
                for nb in plan.added:
                    total += 1
                    _log(f"{nb.name} reads the results that changed: it runs as well")
                queue = [_Job(nb, per_notebook[nb.name], key) for nb, key in plan.run]
                if queue:
                    if not started_any and on_first_run is not None:
                        on_first_run()
                    later = " that read the others' outputs" if stage_index else ""
                    _log(f"running {len(queue)} notebook(s){later}, {min(jobs, len(queue))} "
                         f"at a time ({mode} parameters) ...")
                    started_any = True
                while queue or runner.running:
                    while queue and len(runner.running) < jobs:
                        runner.start(queue.pop(0), notebook_dir)
                    for job, error, seconds in runner.poll():
                        done += 1
                        name = job.notebook.name
                        if error:
                            _log(f"[{done}/{total}] {name} FAILED ({seconds:.1f} s)")
                            errors.append(error)
                        else:
                            _log(f"[{done}/{total}] {name} ok ({seconds:.1f} s)")
                            runs.append(NotebookRun(job.notebook.stem,
                                                    build_dir / "notebooks" / name, seconds))
                    time.sleep(0.05)
                if errors:
                    _invalidate(build_dir, _later_stages(notebooks, stage_index))
                    raise BuildError("\n".join(errors))
    except BuildInterrupted as exc:
        exc.stopped = runner.stop_all()
        _invalidate(build_dir, _later_stages(notebooks, stage_index))
        raise
    finally:
        if runner.running:  # an unexpected error: leave no process behind
            runner.stop_all()
    return sorted(runs, key=lambda run: run.name)


def _book_key(book_dir: Path, build_dir: Path) -> str:
    digest = hashlib.sha256()
    for base, folder in ((book_dir, None), (build_dir, "notebooks"), (build_dir, "figures"),
                         (build_dir, "results")):
        root = base if folder is None else base / folder
        if not root.is_dir():
            continue
        for path in sorted(p for p in root.rglob("*") if p.is_file()):
            if folder == "notebooks" and path.suffix != ".ipynb":
                continue
            digest.update(f"{folder}/{path.relative_to(root)}\0{stamps.hash_file(path)}\0"
                          .encode())
    # the API reference pages render the package's docstrings
    package = Path(__file__).resolve().parents[1]
    for path in sorted(p for p in package.rglob("*.py") if "__pycache__" not in p.parts):
        digest.update(f"package/{path.relative_to(package)}\0{stamps.hash_file(path)}\0"
                      .encode())
    return digest.hexdigest()


def remove_book(build_dir: Path) -> None:
    """Remove the built book and its sources, so that no stale book stays behind."""
    for name in _BOOK_FILES:
        _remove(build_dir / name)


def build_book(book_dir: Path, build_dir: Path, *, force: bool = False) -> Path:
    """Assemble the book sources with the executed notebooks and build the HTML.

    Returns the path of ``build_dir/html/index.html``. Skips the work when the book was
    built from the same sources, executed notebooks, figures and results.

    Raises
    ------
    BuildError
        When jupyter-book reports an error or a warning (warnings are errors).
    BuildInterrupted
        On SIGINT/SIGTERM/SIGHUP, after ending jupyter-book and removing the partial book.
    """
    html = build_dir / "html"
    key = _book_key(book_dir, build_dir)
    stamp = build_dir / "book.inputs.json"
    if not force and (html / "index.html").is_file() and stamp.is_file():
        try:
            if json.loads(stamp.read_text()).get("inputs") == key:
                _log("book up to date")
                return html / "index.html"
        except ValueError:
            pass
    remove_book(build_dir)
    src = build_dir / "book_src"
    _clean(src)
    shutil.copytree(book_dir, src, dirs_exist_ok=True)
    (src / "notebooks").mkdir(exist_ok=True)
    for nb in sorted((build_dir / "notebooks").glob("*.ipynb")):
        shutil.copy2(nb, src / "notebooks" / nb.name)
    extra = src / "_extra"
    for folder in ("figures", "results"):
        if (build_dir / folder).is_dir():
            shutil.copytree(build_dir / folder, extra / folder, dirs_exist_ok=True)
    jb_out = build_dir / "jb"
    command = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main;"
               " sys.argv[0] = 'jupyter-book'; sys.exit(main())", "build", str(src),
               "--path-output", str(jb_out), "-W", "-n", "--keep-going", "--quiet"]
    _log("building the book (jupyter-book, warnings are errors) ...")
    start = time.perf_counter()
    log_path = build_dir / "book.log"
    try:
        with _signals_raise(), log_path.open("w") as log:
            process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT, start_new_session=True,
                                       preexec_fn=lifetime.parent_death_preexec())
            try:
                while process.poll() is None:
                    time.sleep(0.1)
            except BuildInterrupted as exc:
                _end_process_tree(process)
                remove_book(build_dir)
                exc.stopped = ["jupyter-book"]
                raise
    finally:
        if "process" in locals() and process.poll() is None:
            _end_process_tree(process)
    text = log_path.read_text(errors="replace")
    if process.returncode != 0:
        tail = "\n".join(line for line in text.splitlines() if "WARNING" in line or "ERROR" in line)
        _remove(jb_out)
        raise BuildError(f"jupyter-book failed (log: {log_path}):\n{tail or text[-3000:]}")
    shutil.copytree(jb_out / "_build" / "html", html)
    stamp.write_text(json.dumps({"inputs": key}) + "\n")
    _log(f"book built ({time.perf_counter() - start:.1f} s)")
    return html / "index.html"


def _remove_orphans(notebook_dir: Path, build_dir: Path) -> None:
    """Drop the executed copy, stamp and outputs of notebooks that no longer exist.

    Only files a stamp records are removed: anything else in the build directory (the
    ``claims`` command's scorecard, say) is left alone.
    """
    names = {nb.name for nb in notebook_dir.glob("*.ipynb")}
    for executed in (build_dir / "notebooks").glob("*.ipynb"):
        if executed.name in names:
            continue
        for rel in stamps.recorded_outputs(executed):
            _remove(build_dir / rel)
        _remove(stamps.stamp_path(executed))
        _remove(executed)


def build(*, fast: bool = False, only: list[str] | None = None, book: bool = True,
          notebook_dir: Path | None = None, build_dir: Path | None = None,
          book_dir: Path | None = None, jobs: int | None = None,
          parameters: list[tuple[str, str]] | None = None, force: bool = False) -> Path | None:
    """Execute the notebooks that need it, then build the book; return index.html or None.

    ``only`` executes the named notebooks; the book is then built from their new copies and
    the executed copies of the others, when every other notebook has one (otherwise the
    book is not built, and a line says which are missing). See the module docstring.

    Raises
    ------
    BuildError
        A notebook or the book failed, or an argument is invalid.
    BuildInterrupted
        The build was stopped by a signal.
    """
    root = repo_root()
    notebook_dir = Path(notebook_dir or root / "notebooks").resolve()
    build_dir = Path(build_dir or root / "build").resolve()
    book_dir = Path(book_dir or root / "book").resolve()
    if build_dir.exists() and not build_dir.is_dir():
        raise BuildError(f"build directory {build_dir} exists and is not a directory")
    for what, path in (("notebook", notebook_dir), ("book", book_dir if book else None)):
        if path is not None and not path.is_dir():
            raise BuildError(f"{what} directory {path} does not exist")
    jobs = min(2, os.cpu_count() or 1) if jobs is None else jobs
    if jobs < 1:
        raise BuildError(f"jobs must be >= 1, got {jobs}")
    fast, parameters = _fast_from_parameters(fast, list(parameters or []))
    build_dir.mkdir(parents=True, exist_ok=True)
    try:
        with directory_lock(build_dir, "build"), _signals_raise():
            info = buildinfo.write_start(build_dir, commit=git_commit(),
                                         command=_command_line(), fast=fast, only=only,
                                         book=book)
            status, failed = "failed", []
            try:
                index = _build(notebook_dir, build_dir, book_dir, fast=fast, only=only,
                               book=book, jobs=jobs, parameters=parameters, force=force)
                status = "ok"
                return index
            except BuildInterrupted:
                status = "interrupted"
                raise
            except BuildError as exc:
                failed = re.findall(r"notebook (\S+\.ipynb)", str(exc))
                raise
            finally:
                buildinfo.write_end(build_dir, info, status, failed=failed,
                                    notebooks=_input_keys(notebook_dir, build_dir))
    except DirectoryLocked as exc:
        raise BuildError(str(exc)) from None


def _command_line() -> str:
    try:
        import psutil

        return " ".join(psutil.Process().cmdline())
    except Exception:  # no /proc: the interpreter's own arguments
        return " ".join([sys.executable, *sys.argv])


def _input_keys(notebook_dir: Path, build_dir: Path) -> dict[str, str]:
    """``{notebook: input key}`` of every executed copy the build directory holds."""
    out = {}
    for nb in sorted(notebook_dir.glob("*.ipynb")):
        record = stamps.read_stamp(build_dir / "notebooks" / nb.name)
        if record is not None:
            out[nb.name] = record.get("inputs")
    return out


def _fast_from_parameters(fast: bool, pairs: list[tuple[str, str]]):
    """``-p fast VALUE`` sets the build's fast mode (like ``--fast``); returns (fast, rest)."""
    values = [text for name, text in pairs if name == "fast"]
    if len(values) > 1:
        raise BuildError("parameter 'fast' given more than once")
    if not values:
        return fast, pairs
    try:
        value = parse_value("fast", values[0], bool, "every notebook")
    except ParameterError as exc:
        raise BuildError(str(exc)) from None
    if fast and not value:
        raise BuildError(f"--fast and -p fast {values[0]} contradict each other")
    return value, [(name, text) for name, text in pairs if name != "fast"]


def _build(notebook_dir, build_dir, book_dir, *, fast, only, book, jobs, parameters, force):
    start = time.perf_counter()
    runs = execute_notebooks(notebook_dir, build_dir, fast=fast, only=only, jobs=jobs,
                             parameters=parameters, force=force,
                             on_first_run=lambda: remove_book(build_dir))
    ran = [run for run in runs if run.executed]
    mode = "fast" if fast else "full"
    _log(f"{len(ran)} notebook(s) executed, {len(runs) - len(ran)} up to date, in "
         f"{time.perf_counter() - start:.1f} s ({mode} parameters)")
    if ran and not only:
        _remove_orphans(notebook_dir, build_dir)
    if not book:
        return None
    missing = [nb.name for nb in sorted(notebook_dir.glob("*.ipynb"))
               if not stamps.read_stamp(build_dir / "notebooks" / nb.name)]
    if missing:
        _log(f"book not built: no executed copy of {', '.join(missing)}; "
             f"`python -m trailblazer build{' --fast' if fast else ''}` runs only what is "
             f"missing")
        return None
    if only:
        stale = _stale_others(notebook_dir, build_dir, fast, only)
        if stale:
            _log(f"note: the book uses executed copies made from other inputs for "
                 f"{', '.join(stale)} (their sources, the package, data/ or parameters "
                 f"changed since they ran)")
    index = build_book(book_dir, build_dir)
    _log(f"total {time.perf_counter() - start:.1f} s")
    return index


def _stale_others(notebook_dir, build_dir, fast, only) -> list[str]:
    """Names of notebooks outside ``only`` whose executed copy is not fresh."""
    notebooks = sorted(notebook_dir.glob("*.ipynb"))
    others = [nb for nb in notebooks if not any(nb.stem.startswith(o) for o in only)]
    if not others:
        return []
    try:
        per_notebook = resolve_parameters(others, [], fast=fast)
    except ParameterError:
        return [nb.name for nb in others]
    hasher = stamps.InputHasher(ROOT)
    stale = []
    earlier: list[Path] = []
    for stage in _stages(notebooks):
        upstream = _upstream(build_dir, earlier) if earlier else {}
        earlier += stage
        for nb in stage:
            if nb not in others:
                continue
            key = stamps.input_key(hasher, nb, per_notebook[nb.name], upstream)
            if not stamps.is_fresh(build_dir / "notebooks" / nb.name, key, build_dir, ROOT):
                stale.append(nb.name)
    return stale
