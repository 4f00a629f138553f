"""Child processes that end when their parent ends, however the parent ends.

A process the command line starts (a notebook worker, jupyter-book, a joblib/loky worker of
the reconstruction study) must not outlive the command: a ``kill -9`` of the command runs
none of its clean-up code, and its children are re-parented to PID 1 (or to the nearest
subreaper) and live on. Two mechanisms, used together where they fit:

- the Linux parent-death signal, ``prctl(PR_SET_PDEATHSIG, sig)`` (``man 2 prctl``), set in
  the child before it runs anything (:func:`parent_death_preexec`, for
  :class:`subprocess.Popen`'s ``preexec_fn``): the kernel sends ``sig`` to the child when
  the thread that started it ends;
- a watchdog thread in the child (:func:`watch_parent`, :func:`end_with_parent`) that polls
  its parent's PID every half second and ends the child and its own children once the parent
  is gone (``os.getppid()`` changes when the parent dies). It works on every POSIX system and
  for children started by code we do not control (loky starts its workers itself).

Both act within a second, well inside the 5 s the project promises.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

__all__ = ["PR_SET_PDEATHSIG", "POLL_S", "set_parent_death_signal", "parent_death_preexec",
           "watch_parent", "end_with_parent", "pool_worker_initializer",
           "end_children_and_exit", "kill_and_wait"]

#: ``PR_SET_PDEATHSIG`` of ``<linux/prctl.h>``.
PR_SET_PDEATHSIG = 1
#: Watchdog polling interval, s.
POLL_S = 0.5

_watched = {"pid": None}


def set_parent_death_signal(signum: int = signal.SIGKILL) -> bool:
    """Ask the Linux kernel to send ``signum`` to this process when its parent ends.

    Returns True when the request was accepted, False on a system without ``prctl``
    (anything but Linux) or when the call failed; callers then rely on
    :func:`watch_parent`.
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(signum), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def parent_death_preexec(signum: int = signal.SIGKILL):
    """A ``preexec_fn`` for :class:`subprocess.Popen`: the child gets ``signum`` when we end.

    The parent's PID is taken before the fork; a child whose parent already ended between the
    fork and the ``prctl`` call (the signal would never come) ends itself at once.
    """
    parent = os.getpid()

    def preexec() -> None:
        set_parent_death_signal(signum)
        if os.getppid() != parent:
            os._exit(1)

    return preexec


def kill_and_wait(processes, timeout_s: float = 3.0) -> None:
    """SIGKILL each ``psutil.Process`` of ``processes`` (gone ones skipped), then wait for
    them, at most ``timeout_s`` seconds."""
    import psutil

    for process in processes:
        try:
            process.kill()
        except psutil.NoSuchProcess:
            pass
    psutil.wait_procs(processes, timeout=timeout_s)


def end_children_and_exit(code: int = 3) -> None:
    """Kill every descendant of this process (psutil), then leave with ``code``."""
    try:
        import psutil

        kill_and_wait(psutil.Process().children(recursive=True))
    finally:
        os._exit(code)


def watch_parent(parent_pid: int, on_gone=end_children_and_exit,
                 poll_s: float = POLL_S) -> threading.Thread:
    """Start a daemon thread that calls ``on_gone()`` once ``parent_pid`` is no longer our parent.

    Parameters
    ----------
    parent_pid : int
        The PID of the parent to watch (``os.getppid()`` at start, usually).
    on_gone : callable
        Called once the parent is gone; the default kills this process's descendants and
        exits with code 3.
    poll_s : float
        Polling interval, s.
    """
    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        on_gone()

    thread = threading.Thread(target=watch, daemon=True, name="parent-watch")
    thread.start()
    return thread


def end_with_parent() -> None:
    """Make the calling process (a pool worker) end with its parent; idempotent per process.

    Meant to be called at the start of each task a joblib/loky (or multiprocessing) worker
    runs: the first call in a worker sets the parent-death signal (SIGKILL; a pool worker
    holds nothing to save) and starts :func:`watch_parent`; later calls cost a dictionary
    look-up. In the process that owns the pool (``workers=1`` runs tasks in place) it does
    nothing, so the command itself is never ended by it. The signal is tied to the thread
    that started the worker; loky starts its workers from the executor's own threads, which
    live as long as the pool, and the watchdog covers the rest.
    """
    pid = os.getpid()
    if _watched["pid"] == pid:
        return
    _watched["pid"] = pid
    parent = _pool_parent()
    if parent is None:
        return
    set_parent_death_signal(signal.SIGKILL)
    if os.getppid() != parent:   # the owner died while this worker was starting
        end_children_and_exit()
    watch_parent(parent)


def _pool_parent() -> int | None:
    """PID of the process that started this pool worker; None outside a pool worker."""
    import multiprocessing

    parent = multiprocessing.parent_process()
    return None if parent is None else parent.pid


def pool_worker_initializer() -> None:
    """Initializer of the study's pool workers: :func:`end_with_parent`, and no Ctrl-C.

    Ctrl-C at a terminal sends SIGINT to the whole foreground process group, workers
    included; each would print its own ``KeyboardInterrupt`` traceback. The owner handles
    the interrupt and ends its pool, so a worker ignores SIGINT (only in a pool worker).
    """
    end_with_parent()
    if _pool_parent() is not None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
