"""Running independent tasks on local worker processes or on a Dask cluster.

The generic part of the reconstruction study's executor
(:mod:`trailblazer.note.study.runner`): a list of picklable tasks, each a call of one
top-level function, runs in the calling process (``workers=1``), on ``workers`` local
processes through joblib, or, given a scheduler address, on that Dask cluster through
``dask.distributed``. Results come back in the order of the tasks whatever the order in
which they finish, so the executor changes no result (beyond the last bits that BLAS's
thread count can move: joblib's workers run single-threaded BLAS).
"""

from __future__ import annotations

import os

__all__ = ["SCHEDULER_ENV", "run_tasks"]

#: Environment variable naming a Dask scheduler address used when none is given.
SCHEDULER_ENV = "TRAILBLAZER_DASK_SCHEDULER"


def _call(index, function, args):
    return index, function(*args)


def run_tasks(function, tasks, *, workers: int = 1, scheduler: str | None = None) -> list:
    """``[function(*args) for args in tasks]``, computed on the chosen executor.

    Parameters
    ----------
    function : callable
        A module-level function (picklable by reference).
    tasks : sequence of tuple
        The arguments of each call (picklable).
    workers : int
        Local processes (>= 1); 1 runs every task in the calling process. Ignored when a
        scheduler is used.
    scheduler : str, optional
        Dask scheduler address (``tcp://host:8786``); default the environment variable
        :data:`SCHEDULER_ENV`; unset or empty: local processes.

    Returns
    -------
    list
        The results, in the order of ``tasks``.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    tasks = [tuple(t) for t in tasks]
    if scheduler is None:
        scheduler = os.environ.get(SCHEDULER_ENV) or None
    results = [None] * len(tasks)
    if scheduler:
        from dask.distributed import Client, as_completed

        with Client(scheduler) as client:
            futures = {client.submit(function, *args, pure=False): i
                       for i, args in enumerate(tasks)}
            for future in as_completed(futures):
                results[futures[future]] = future.result()
        return results
    if workers == 1 or len(tasks) <= 1:
        return [function(*args) for args in tasks]
    from joblib import Parallel, delayed

    parallel = Parallel(n_jobs=min(workers, len(tasks)), return_as="generator_unordered")
    for i, result in parallel(delayed(_call)(i, function, args) for i, args in enumerate(tasks)):
        results[i] = result
    return results
