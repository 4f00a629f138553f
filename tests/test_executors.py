"""The generic executor: the same results, in task order, in-process, on local processes
and on a Dask cluster; and the aero table of a mesh does not depend on the executor."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from trailblazer.executors import run_tasks

BODIES = Path(__file__).resolve().parents[1] / "bodies"


def test_results_come_back_in_task_order_on_local_processes():
    tasks = [(float(x),) for x in range(7)]
    expected = [math.sqrt(x) for x in range(7)]
    assert run_tasks(math.sqrt, tasks, workers=1) == expected
    assert run_tasks(math.sqrt, tasks, workers=2) == expected


def test_results_come_back_in_task_order_on_a_dask_cluster():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None) as c:
        assert run_tasks(math.sqrt, [(4.0,), (9.0,), (16.0,)], scheduler=c.scheduler_address) \
            == [2.0, 3.0, 4.0]


def test_bad_worker_count_is_refused():
    with pytest.raises(ValueError, match="workers must be an integer >= 1, got 0"):
        run_tasks(math.sqrt, [(1.0,)], workers=0)


def test_mesh_table_is_the_same_on_two_workers():
    from trailblazer.aerotable.bodyfile import load_body_file
    from trailblazer.aerotable.table import coefficient_table

    spec = load_body_file(BODIES / "box.toml")
    one, _ = coefficient_table(spec, workers=1)
    two, _ = coefficient_table(spec, workers=2)
    np.testing.assert_allclose(two.to_numpy(), one.to_numpy(), rtol=1e-12, atol=1e-15)
