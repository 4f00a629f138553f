"""One process at a time per build directory: an advisory lock with its holder named.

``build`` and ``study`` write shared files (``build/work``, the executed notebooks, the
study's cache); two at once in one directory collide or do the work twice. The lock is
``fcntl.flock`` on ``<folder>/.lock``: the kernel releases it when its process ends,
however it ends (SIGKILL included), so a lock left by a dead process is taken over by the
next one without any clean-up. The holder writes its PID, command line and start time into
the file, and a second process is refused with a message naming them.
"""

from __future__ import annotations

import fcntl
import json
import os
import sys
import time
from contextlib import contextmanager
from pathlib import Path

__all__ = ["LOCK_NAME", "DirectoryLocked", "directory_lock", "lock_holder"]

LOCK_NAME = ".lock"


class DirectoryLocked(RuntimeError):
    """Another running process holds the directory's lock; the message names it."""


def lock_holder(folder: Path) -> dict:
    """What the lock file of ``folder`` says of its last holder (empty if unreadable)."""
    try:
        info = json.loads((Path(folder) / LOCK_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return info if isinstance(info, dict) else {}


def _command_line() -> str:
    try:
        import psutil

        return " ".join(psutil.Process().cmdline())
    except Exception:  # psutil missing or /proc unreadable: the interpreter's arguments
        return " ".join([sys.executable, *sys.argv])


@contextmanager
def directory_lock(folder: Path, what: str = "build"):
    """Hold the lock of ``folder`` (created if needed) while inside the block.

    Parameters
    ----------
    folder : pathlib.Path
        The directory to lock.
    what : str
        What the directory is for, in the message (``"build"``, ``"study"``).

    Raises
    ------
    DirectoryLocked
        When another process holds it: names that process's PID, command line and start.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = lock_holder(folder)
            pid = holder.get("pid", "unknown")
            command = holder.get("command") or "unknown command"
            since = holder.get("started", "an unknown time")
            raise DirectoryLocked(
                f"{what} directory {folder} is in use by PID {pid} ({command}, since "
                f"{since}); wait for it to end, or stop it, then try again "
                f"(lock: {path})") from None
        record = {"pid": os.getpid(), "command": _command_line(),
                  "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        os.ftruncate(fd, 0)
        os.pwrite(fd, (json.dumps(record) + "\n").encode(), 0)
        yield record
    finally:
        os.close(fd)   # releases the lock; the file stays, with the last holder's record
