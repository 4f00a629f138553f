"""One notebook run, in a process of its own that the build starts and can stop.

``python -m trailblazer.publish.worker SPEC.json`` executes one notebook with papermill in a
kernel of its own (private Unix sockets) and writes ``{"error": ..., "seconds": ...}`` to
the spec's ``result`` file. The build (:mod:`trailblazer.publish.pipeline`) starts each
worker in a session of its own, so a Ctrl-C at the terminal reaches the build only, which
then ends every worker and kernel it started. A worker whose build process disappeared
(killed with SIGKILL) ends its kernel and itself within a second.

What the run used is recorded for the incremental build (:mod:`trailblazer.publish.stamps`):
the worker runs the notebook with one cell before its first (:data:`RECORD_START`: a Python
audit hook noting every file opened for reading and every folder listed under the spec's
``record_roots``) and one after its last (:data:`RECORD_END`: those and the ``trailblazer``
modules of ``sys.modules``, written to the spec's ``record`` file). Both cells are removed
from the executed copy, and the execution counts renumbered as if they had not run.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from pathlib import Path

from trailblazer.publish import lifetime

__all__ = ["run", "failure_message", "ipc_kernel_manager_class", "main", "RECORD_START",
           "RECORD_END", "RECORD_TAG", "with_record_cells", "without_record_cells"]

#: Tag of the two cells the worker adds around a notebook to record what it used.
RECORD_TAG = "trailblazer-record"
#: First cell: an audit hook on file opens and folder listings under the record roots.
RECORD_START = """\
def _trailblazer_record():
    import os
    import sys
    roots = tuple(os.environ["TRAILBLAZER_RECORD_ROOTS"].split(os.pathsep))
    opened, listed = set(), set()

    def hook(event, args):
        if event == "open":
            path, mode, flags = args
            if isinstance(mode, str) and any(c in mode for c in "wax+"):
                return
            if mode is None and isinstance(flags, int) and flags & 3:
                return
        elif event in ("os.scandir", "os.listdir"):
            path = args[0] if args else "."
        else:
            return
        try:
            path = os.path.realpath(os.fsdecode(os.fspath(path)))
        except (TypeError, ValueError, OSError):
            return
        if path.startswith(roots):
            (opened if event == "open" else listed).add(path)

    sys.addaudithook(hook)
    return opened, listed


_trailblazer_opened, _trailblazer_listed = _trailblazer_record()
del _trailblazer_record
"""
#: Last cell: write the record (``modules``, ``opened``, ``listed``) to the record file.
RECORD_END = """\
import json as _trailblazer_json
import os as _trailblazer_os
import sys as _trailblazer_sys

with open(_trailblazer_os.environ["TRAILBLAZER_RECORD"], "w") as _trailblazer_file:
    _trailblazer_json.dump({
        "modules": {name: getattr(module, "__file__", None)
                    for name, module in list(_trailblazer_sys.modules.items())
                    if name == "trailblazer" or name.startswith("trailblazer.")},
        "opened": sorted(_trailblazer_opened), "listed": sorted(_trailblazer_listed)},
        _trailblazer_file)
"""


def with_record_cells(nb):
    """``nb`` (an nbformat notebook) with the two record cells around its cells."""
    import copy

    import nbformat

    nb = copy.deepcopy(nb)
    cells = [nbformat.v4.new_code_cell(source, metadata={"tags": [RECORD_TAG]})
             for source in (RECORD_START, RECORD_END)]
    nb.cells = [cells[0], *nb.cells, cells[1]]
    return nb


def without_record_cells(nb):
    """``nb`` without the record cells, execution counts renumbered from 1 (in place)."""
    nb.cells = [c for c in nb.cells if RECORD_TAG not in c.get("metadata", {}).get("tags", [])]
    for cell in nb.cells:
        if cell.cell_type == "code" and isinstance(cell.get("execution_count"), int):
            cell.execution_count = max(1, cell.execution_count - 1)
            for output in cell.get("outputs", []):
                if isinstance(output.get("execution_count"), int):
                    output["execution_count"] = max(1, output["execution_count"] - 1)
    return nb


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

    import nbformat
    import papermill

    from trailblazer.publish.parameters import show_effective_parameters

    os.environ.update(spec["env"])
    start = time.perf_counter()
    notebook = spec["notebook"]
    output = Path(spec["output"])
    recording = "record" in spec
    if recording:
        os.environ["TRAILBLAZER_RECORD"] = spec["record"]
        os.environ["TRAILBLAZER_RECORD_ROOTS"] = os.pathsep.join(spec["record_roots"])
    try:
        source = nbformat.read(notebook, as_version=4)
        with tempfile.TemporaryDirectory(prefix="trailblazer-kernel-") as socket_dir:
            papermill.execute_notebook(
                with_record_cells(source) if recording else source, str(output),
                parameters=spec["parameters"],
                kernel_name="python3", cwd=spec["cwd"], progress_bar=False,
                execution_timeout=spec["timeout_s"], log_output=False,
                kernel_manager_class=ipc_kernel_manager_class(socket_dir),
            )
        _strip_record_cells(output, notebook)
        show_effective_parameters(output, spec["parameters"])
    except Exception as exc:  # papermill raises several types; report them all alike
        _strip_record_cells(output, notebook)
        return {"error": failure_message(Path(notebook).name, exc),
                "seconds": time.perf_counter() - start}
    return {"error": None, "seconds": time.perf_counter() - start}


def _strip_record_cells(output: Path, notebook: str) -> None:
    """Remove the record cells from the executed copy; name the input as papermill would."""
    import nbformat

    if not output.is_file():
        return
    nb = nbformat.read(output, as_version=4)
    without_record_cells(nb)
    nb.metadata.setdefault("papermill", {})["input_path"] = str(notebook)
    nbformat.write(nb, output)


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
