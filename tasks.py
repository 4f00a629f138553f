"""The commands of the README, on a fresh machine with Python 3.11.

    python3 tasks.py book [--fast]   build the HTML book (build/html/index.html)
    python3 tasks.py test            lint, check the import layers and run every test (CI)
    python3 tasks.py test --fast     the same without the book builds, browser and long runs
    python3 tasks.py test --busy N   the tests with N CPU-bound processes per core beside them
    python3 tasks.py pdf [--fast]    the whole book as one PDF (build/trailblazer.pdf)
    python3 tasks.py lab             JupyterLab on notebooks/, to run and change them live

Each first makes sure ``.venv/`` exists and holds ``requirements.txt`` and the package
(re-installing when either file changed), so nothing has to be installed by hand. ``test``
and ``pdf`` also install Debian's ``chromium`` when it is missing (apt-get, as root, on a
Debian machine): the browser test needs it, and the PDF is Chromium's print of the book
built as one HTML page. Without it the browser test is skipped and says why, and ``pdf``
stops with the reason.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
PYTHON = VENV / "bin" / "python"
STAMP = VENV / ".trailblazer-installed"


def _run(command: list[str], env: dict | None = None) -> int:
    print("+", " ".join(str(c) for c in command), flush=True)
    return subprocess.run(command, cwd=ROOT, env=env).returncode


def _fingerprint() -> str:
    digest = hashlib.sha256()
    for name in ("requirements.txt", "requirements-nodeps.txt", "pyproject.toml"):
        digest.update((ROOT / name).read_bytes())
    return digest.hexdigest()


def ensure_environment() -> None:
    """Create ``.venv`` and install the pinned requirements and the package if needed."""
    if sys.version_info[:2] != (3, 11):
        print(f"note: this project is pinned for Python 3.11; running {sys.version.split()[0]}",
              flush=True)
    if not PYTHON.exists():
        print(f"creating the virtual environment {VENV.name}/ ...", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    if not (STAMP.exists() and STAMP.read_text() == _fingerprint()):
        _install()
    # the engine compiled ahead of time (trailblazer/motion/engine_core.py): a fraction of a
    # second to start a simulation instead of Numba's and SciPy's imports; without it (no
    # C compiler) the engine compiles on first use, with the same numbers
    _run([str(PYTHON), "-m", "trailblazer.motion.engine_core"])


def _install() -> None:
    print("installing requirements.txt and the package (first run only) ...", flush=True)
    steps = [
        [str(PYTHON), "-m", "pip", "install", "--quiet", "--upgrade", "pip"],
        [str(PYTHON), "-m", "pip", "install", "--quiet", "-r", "requirements.txt"],
        # packages whose declared bounds are stale (see the file); their needs are pinned in
        # requirements.txt
        [str(PYTHON), "-m", "pip", "install", "--quiet", "--no-deps", "-r",
         "requirements-nodeps.txt"],
        [str(PYTHON), "-m", "pip", "install", "--quiet", "--no-deps", "-e", "."],
    ]
    for step in steps:
        if _run(step) != 0:
            sys.exit(f"install failed: {' '.join(step)}")
    STAMP.write_text(_fingerprint())


CHROMIUM = Path("/usr/bin/chromium")


def ensure_chromium() -> None:
    """Install Debian's chromium for the browser test when missing and possible."""
    if CHROMIUM.exists():
        return
    apt = shutil.which("apt-get")
    if apt is None or os.geteuid() != 0:
        print("note: no Chromium and no root apt-get here; the browser test will be skipped",
              flush=True)
        return
    print("installing Debian's chromium for the browser test (first run only) ...", flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    for step in ([apt, "update", "-qq"], [apt, "install", "-y", "-qq", "chromium"]):
        if subprocess.run(step, env=env, stdout=subprocess.DEVNULL).returncode != 0:
            print(f"note: {' '.join(step)} failed; the browser test will be skipped", flush=True)
            return


BUILD = ROOT / "build"
PDF = BUILD / "trailblazer.pdf"


def pdf(argv: list[str]) -> int:
    """Build the book (unless built), then print it as one PDF with Chromium.

    The executed notebooks of the last build are used as they are, if that build finished
    (its build-info file, ``trailblazer.publish.buildinfo``, says so; otherwise nothing is
    printed and the reason is named); ``--fast`` (or ``--rebuild``) builds them again first.
    The HTML is jupyter-book's ``singlehtml`` build of the same sources, printed by Debian's
    Chromium through Playwright with the print style of
    ``book/_print/trailblazer-print.css`` (see ``tests/support/pdf.py``).
    """
    rebuild = "--rebuild" in argv
    build_args = [a for a in argv if a != "--rebuild"]
    if rebuild or build_args or not (BUILD / "book_src" / "_toc.yml").is_file():
        status = _run([str(PYTHON), "-m", "trailblazer", "build", *build_args])
        if status != 0:
            return status
    # never print a build that did not finish (killed, failed, interrupted): its book may
    # mix old and new pages; the build-info file says how the last build ended
    if subprocess.run([str(PYTHON), "-m", "trailblazer.publish.buildinfo", str(BUILD)],
                      cwd=ROOT).returncode != 0:
        print(f"pdf: not printed: the build in {BUILD} did not finish (above); rebuild with "
              f"`python3 tasks.py pdf --rebuild`", flush=True)
        return 1
    ensure_chromium()
    if not CHROMIUM.exists():
        print("pdf needs Chromium (/usr/bin/chromium): install Debian's chromium package",
              flush=True)
        return 1
    return _run([str(PYTHON), str(ROOT / "tests" / "support" / "pdf.py"), str(BUILD),
                 str(PDF)])


# BLAS on one thread, as in the build's kernels (trailblazer.publish.pipeline.KERNEL_ENV):
# the panel method's last digits depend on BLAS's thread count
KERNEL_ENV = {"OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


def lab(argv: list[str]) -> int:
    """JupyterLab from the project's environment, opened on notebooks/.

    Listens on 127.0.0.1 only. Its kernels run BLAS on one thread, as the build's do, so a
    notebook gives the book's numbers to the last digit. The notebooks are committed without
    outputs: clear them (Edit > Clear Outputs of All Cells) before committing a notebook you
    ran.
    """
    command = [str(VENV / "bin" / "jupyter"), "lab", f"--notebook-dir={ROOT / 'notebooks'}",
               "--ip=127.0.0.1"]
    if os.geteuid() == 0:
        command.append("--allow-root")  # JupyterLab refuses to start as root without it
    return _run([*command, *argv], env=dict(os.environ, **KERNEL_ENV))


#: A CPU-bound process that ends when its parent, whose PID it gets as its argument, ends
#: (``--busy``; the PID comes from the parent, so a parent killed at once is still seen).
SPINNER = ("import os, sys\nparent = int(sys.argv[1])\nwhile os.getppid() == parent:\n"
           "    sum(i * i for i in range(200000))\n")


def _busy_processes(argv: list[str]) -> tuple[list[str], list[subprocess.Popen]]:
    """Strip ``--busy N`` from ``argv`` and start N CPU-bound processes per core.

    The test suite must pass on a loaded machine: ``tasks.py test --busy 2`` runs it with two
    spinning processes per core beside it, which end with it (they poll their parent). Page
    loads of the browser test wait ``N + 1`` times longer (``TRAILBLAZER_TIMEOUT_SCALE``).
    """
    if "--busy" not in argv:
        return argv, []
    i = argv.index("--busy")
    try:
        per_core = int(argv[i + 1])
    except (IndexError, ValueError):
        raise SystemExit("tasks.py test --busy N: N, the spinning processes per core, "
                         "must be a whole number (e.g. --busy 2)") from None
    if not 1 <= per_core <= 8:
        raise SystemExit(f"tasks.py test --busy {per_core}: N must be 1 to 8")
    n = per_core * (os.cpu_count() or 1)
    print(f"+ {n} CPU-bound processes beside the tests ({per_core} per core)", flush=True)
    os.environ.setdefault("TRAILBLAZER_TIMEOUT_SCALE", str(per_core + 1))
    spinners = [subprocess.Popen([sys.executable, "-c", SPINNER, str(os.getpid())])
                for _ in range(n)]
    return argv[:i] + argv[i + 2:], spinners


#: The tests of ``tasks.py test --fast`` (pytest markers registered in pyproject.toml).
FAST_LANE = "not build and not browser and not slow"


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in ("book", "test", "pdf", "lab"):
        print(__doc__)
        return 2
    ensure_environment()
    env_python = str(PYTHON)
    if argv[0] == "book":
        return _run([env_python, "-m", "trailblazer", "build", *argv[1:]])
    if argv[0] == "pdf":
        return pdf(argv[1:])
    if argv[0] == "lab":
        return lab(argv[1:])
    status = _run([env_python, "-m", "ruff", "check", "trailblazer", "tests", "benchmarks",
                   "notebooks", "tasks.py"])
    if status != 0:
        return status
    status = _run([str(VENV / "bin" / "lint-imports")])
    if status != 0:
        return status
    rest, spinners = _busy_processes(argv[1:])
    try:
        if "--fast" in rest:
            # the inner loop: no book build, no browser, no long integration (markers
            # applied in tests/conftest.py); CI runs `tasks.py test` without it
            rest = [a for a in rest if a != "--fast"]
            return _run([env_python, "-m", "pytest", "-q", "-ra", "-m", FAST_LANE, *rest])
        ensure_chromium()
        return _run([env_python, "-m", "pytest", "-q", "-ra", *rest])
    finally:
        for p in spinners:
            p.kill()
            p.wait()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
