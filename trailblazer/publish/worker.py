"""One notebook run, in a process of its own that the build starts and can stop.

``python -m trailblazer.publish.worker SPEC.json`` executes one notebook with papermill in a
kernel of its own (private Unix sockets) and writes ``{"error": ..., "seconds": ...}`` to
the spec's ``result`` file. The build (:mod:`trailblazer.publish.pipeline`) starts each
worker in a session of its own, so a Ctrl-C at the terminal reaches the build only, which
then ends every worker and kernel it started. A worker whose build process disappeared
(killed with SIGKILL) ends its kernel and itself within a second.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from pathlib import Path

from trailblazer.publish import lifetime

__all__ = ["run", "failure_message", "ipc_kernel_manager_class", "main"]


def failure_message(name: str, exc: Exception) -> str:
    """Describe a papermill failure by notebook, cell and the error's last line."""
    ename = getattr(exc, "ename", type(exc).__name__)
    evalue = getattr(exc, "evalue", str(exc))
    cell = getattr(exc, "exec_count", None)
    where = f" in cell [{cell}]" if cell is not None else ""
    source = getattr(exc, "source", None)
    if where and isinstance(source, str):  # the execution count is not the cell's position
        first = next((line.strip() for line in source.splitlines()
                      if line.strip() and not line.lstrip().startswith("#")), "")
        if first:
            where += f" (`{first[:60]}{'...' if len(first) > 60 else ''}`)"
    return f"notebook {name} failed{where}: {ename}: {evalue}"


def ipc_kernel_manager_class(socket_dir: str):
    """A kernel manager that talks to its kernel over Unix sockets in ``socket_dir``.

    Kernels started at the same moment by parallel workers pick their TCP ports by binding
    port 0 and releasing it, so two can land on one port, and jupyter_client's default Unix
    socket names are shared by every kernel started in one directory; either way a client
    can wait forever for a reply that went to the other kernel. Sockets in a directory of
    the kernel's own cannot collide.

    It also does not interrupt the kernel when shutting it down. jupyter_client sends
    SIGINT before its shutdown request "to stop any running code"; every cell has finished
    by then, but a kernel still inside a message handler (common when two kernels share
    two cores) catches the interrupt there and logs ``[IPKernelApp] ERROR |
    KeyboardInterrupt caught in kernel.``, the line the reliability review saw in every
    parallel build. A cell that times out is still interrupted (nbclient calls
    ``interrupt_kernel`` itself), and a kernel that ignores the shutdown request is
    killed by jupyter_client after its wait.
    """
    from jupyter_client.manager import AsyncKernelManager
    from traitlets import CaselessStrEnum, default

    class IPCKernelManager(AsyncKernelManager):
        transport = CaselessStrEnum(["tcp", "ipc"], default_value="ipc", config=True)

        @default("ip")
        def _private_socket_prefix(self) -> str:
            return str(Path(socket_dir) / "kernel")

        async def _async_interrupt_kernel(self) -> None:
            if self.shutting_down:
                return
            await super()._async_interrupt_kernel()

    return IPCKernelManager


def run(spec: dict) -> dict:
    """Execute the notebook of ``spec``; return ``{"error": str or None, "seconds": float}``."""
    import tempfile

    import papermill

    from trailblazer.publish.parameters import show_effective_parameters

    os.environ.update(spec["env"])
    start = time.perf_counter()
    notebook = spec["notebook"]
    try:
        with tempfile.TemporaryDirectory(prefix="trailblazer-kernel-") as socket_dir:
            papermill.execute_notebook(
                notebook, spec["output"], parameters=spec["parameters"],
                kernel_name="python3", cwd=spec["cwd"], progress_bar=False,
                execution_timeout=spec["timeout_s"], log_output=False,
                kernel_manager_class=ipc_kernel_manager_class(socket_dir),
            )
        show_effective_parameters(Path(spec["output"]), spec["parameters"])
    except Exception as exc:  # papermill raises several types; report them all alike
        return {"error": failure_message(Path(notebook).name, exc),
                "seconds": time.perf_counter() - start}
    return {"error": None, "seconds": time.perf_counter() - start}


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the spec file ``argv[0]``, write its result file."""
    argv = sys.argv[1:] if argv is None else argv
    spec = json.loads(Path(argv[0]).read_text())
    # SIGTERM from the build: unwind, so that the kernel's sockets and files are removed
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    # the build gone (even by SIGKILL): end the kernel and its children, then this worker
    lifetime.watch_parent(int(spec["parent_pid"]))
    result = run(spec)
    Path(spec["result"]).write_text(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
