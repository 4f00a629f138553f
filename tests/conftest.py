"""Shared fixtures: one fast build of every notebook and the book, made once per test session."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def run_build(build_dir: Path, *extra: str, notebook_dir: Path | None = None,
              book_dir: Path | None = None, fast: bool = True,
              timeout: float | None = None) -> subprocess.CompletedProcess:
    """Run ``python -m trailblazer build [--fast]`` into ``build_dir``; return the process."""
    command = [sys.executable, "-m", "trailblazer", "build", *(["--fast"] if fast else []),
               "--build-dir", str(build_dir), *extra]
    if notebook_dir is not None:
        command += ["--notebook-dir", str(notebook_dir)]
    if book_dir is not None:
        command += ["--book-dir", str(book_dir)]
    env = dict(os.environ)
    env.pop("TRAILBLAZER_BUILD_DIR", None)
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=env,
                          timeout=timeout)


@pytest.fixture(scope="session")
def fast_build(tmp_path_factory) -> Path:
    """A complete fast build (notebooks + book) in a temporary directory."""
    build_dir = tmp_path_factory.mktemp("fast_build")
    result = run_build(build_dir)
    if result.returncode != 0:
        pytest.fail(f"fast build failed:\n{result.stderr[-6000:]}")
    return build_dir


# --- the fast lane (``python3 tasks.py test --fast``: ``-m "not build and not browser and not
# slow"``); markers registered in pyproject.toml. CI (``tasks.py test``) runs every test.

#: Modules whose tests run ``python -m trailblazer build`` themselves (not only through the
#: session's ``fast_build``).
BUILD_MODULES = {"test_pipeline", "test_build_faults", "test_notebooks"}
#: Modules that drive headless Chromium (and build the book first).
BROWSER_MODULES = {"test_browser", "test_pdf"}
#: Modules whose fixtures integrate whole reentries or sweep fine meshes (tens of seconds),
#: or that start studies and builds in processes to kill them (about a minute in all).
SLOW_MODULES = {"test_motion_reentry", "test_motion_kernels", "test_motion_nesc",
                "test_motion_nesc_spheres", "test_study_batch", "test_process_lifetimes"}

#: Single tests of other modules that take tens of seconds (the slowest of the fast lane on
#: two cores, by ``pytest --durations``): a Dask cluster, worker pools, whole simulated runs,
#: brute-force and adaptive quadratures.
SLOW_TESTS = {
    "test_study_runner.py::test_dask_local_cluster_gives_identical_numbers",
    "test_study_runner.py::test_two_workers_give_identical_numbers",
    "test_study_runner.py::"
    "test_study_on_local_workers_and_on_a_dask_scheduler_stores_the_same_numbers",
    "test_pressure_laws.py::test_frustum_ring_quadrature_against_scipy_quad",
    "test_motion_reliability.py::test_O7_interrupt_leaves_previous_output",
    "test_motion_reliability.py::test_S41_ardc_run_to_the_ground_ends_there_with_rc0",
    "test_newtonian.py::test_body_alone_matches_brute_force_quadrature",
    "test_study_sensitivity.py::test_geometry_table_has_every_geometry_once_per_claim",
    "test_data_properties.py::test_one_corrupted_cell_is_named_or_read_as_written",
}


def pytest_collection_modifyitems(config, items):
    """Mark each test ``build``, ``browser`` or ``slow`` by its module and fixtures."""
    for item in items:
        module = item.path.stem
        if module in BROWSER_MODULES:
            item.add_marker(pytest.mark.browser)
        if module in BUILD_MODULES or module in BROWSER_MODULES or (
                "fast_build" in getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.build)
        test = f"{item.path.name}::{getattr(item, 'originalname', item.name)}"
        if module in SLOW_MODULES or test in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
