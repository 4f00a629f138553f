"""``study`` under hostile arguments: Dask addresses, budgets, seeds, unusable directories.

Records Y01-Y19 of the second reliability review: every failure is one line on stderr that
names the address or the argument and what was wrong, never a traceback, and never a hang.
Network faults are made on loopback only (127.0.0.1): a server in the test that accepts and
never answers, one that answers with garbage bytes, a closed port; never another address.
"""

from __future__ import annotations

import socket
import threading

import pytest

from trailblazer import cli
from trailblazer.note.study import command, scheduler
from trailblazer.note.study.scheduler import SchedulerError


def run_cli(argv, capsys):
    try:
        code = cli.main(argv)
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


class LoopbackServer:
    """A TCP server on 127.0.0.1 that accepts and then sends ``reply`` (or nothing)."""

    def __init__(self, reply: bytes | None):
        self.reply = reply
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.address = f"tcp://127.0.0.1:{self.sock.getsockname()[1]}"
        self.accepted: list[socket.socket] = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self):
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.accepted.append(conn)
            if self.reply is not None:
                conn.sendall(self.reply)

    def close(self):
        for conn in self.accepted:
            conn.close()
        self.sock.close()


@pytest.fixture
def server(request):
    s = LoopbackServer(request.param)
    yield s
    s.close()


def _closed_port() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"tcp://127.0.0.1:{port}"


GARBAGE = bytes(range(256)) * 4
HTTP = b"HTTP/1.0 400 Bad request\r\nContent-Type: text/html\r\n\r\n<html></html>\r\n"


@pytest.mark.parametrize("server, words", [
    (None, ["sent no Dask handshake within 5 s"]),           # Y16: accepts, never answers
    (GARBAGE, ["not a Dask scheduler", "announces"]),         # Y11: garbage bytes
    (HTTP, ["not a Dask scheduler", "announces"]),            # an HTTP server's answer
    (b"\x10\x00\x00\x00\x00\x00\x00\x00" + b"x" * 16, ["not a Dask scheduler", "handshake"]),
], indirect=["server"], ids=["silent", "garbage", "http", "bad-frames"])
def test_a_peer_that_is_not_dask_is_named_in_one_line(server, words, capsys, tmp_path):
    code, out, err = run_cli(["study", "--scheduler", server.address, "--build-dir",
                              str(tmp_path), "-q"], capsys)
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"study failed: Dask scheduler '{server.address}': "), err
    for word in words:
        assert word in lines[0], err
    assert "Traceback" not in err


@pytest.mark.parametrize("address, words", [
    ("closed", ["cannot connect", "refused"]),                          # Y10
    ("http://127.0.0.1:8786", ["unknown scheme 'http'"]),                # Y13
    ("tcp://127.0.0.1", ["needs a host and a port"]),
    ("tcp://127.0.0.1:99999", ["needs a host and a port"]),
    ("127.0.0.1:8786", ["unknown scheme"]),
    ("   ", ["empty address"]),
])
def test_a_bad_or_refused_address_is_named_in_one_line(address, words, capsys, tmp_path):
    address = _closed_port() if address == "closed" else address
    code, out, err = run_cli(["study", "--scheduler", address, "--build-dir",
                              str(tmp_path), "-q"], capsys)
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("study failed: Dask scheduler "), err
    for word in words:
        assert word in lines[0], err


def test_the_environment_variable_address_is_checked_the_same_way(monkeypatch, capsys,
                                                                    tmp_path):
    address = _closed_port()
    monkeypatch.setenv("TRAILBLAZER_DASK_SCHEDULER", address)
    code, out, err = run_cli(["study", "--build-dir", str(tmp_path), "-q"], capsys)
    assert code == 1 and f"'{address}'" in err and "cannot connect" in err


def test_a_real_dask_scheduler_passes_the_probe_and_one_without_workers_is_named():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=None,
                                  host="127.0.0.1", protocol="tcp://") as cluster:
        handshake = scheduler.probe(cluster.scheduler_address)
        assert isinstance(handshake, dict) and "compression" in handshake
        with pytest.raises(SchedulerError, match="has no worker"):
            scheduler.connect(cluster.scheduler_address, workers_timeout_s=1.0)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None, host="127.0.0.1",
                                  protocol="tcp://") as cluster:
        with scheduler.connect(cluster.scheduler_address) as client:
            assert len(client.scheduler_info()["workers"]) == 1
            assert client.submit(sum, [1, 2]).result(timeout=30) == 3


@pytest.mark.parametrize("argv, words", [
    (["--runs", "0"], ["--runs must be an integer >= 1, got 0"]),            # Y01
    (["--runs", "-1"], ["--runs must be an integer >= 1, got -1"]),          # Y02
    (["--workers", "-1"], ["--workers must be an integer >= 1, got -1"]),    # Y07
    (["--workers", "0"], ["--workers must be an integer >= 1, got 0"]),
    (["--seed", "-1"], ["--seed must be an integer >= 0, got -1"]),          # Y14
    (["--seed", str(2**40)], ["--seed must be below 2**32"]),
])
def test_bad_study_arguments_name_the_flag_and_range(argv, words, capsys, tmp_path):
    code, out, err = run_cli(["study", *argv, "--build-dir", str(tmp_path), "-q"], capsys)
    assert code == 1
    assert "Traceback" not in err
    for word in words:
        assert word in err, err


def test_a_build_directory_that_is_a_file_is_named(capsys, tmp_path):   # Y08
    afile = tmp_path / "afile"
    afile.write_text("not a directory\n")
    code, out, err = run_cli(["study", "--build-dir", str(afile), "-q"], capsys)
    assert code == 1
    assert "Traceback" not in err
    assert err.startswith("study failed: ") and str(afile) in err
    assert "ENOTDIR" in err or "EEXIST" in err, err


def test_a_budget_below_the_design_says_so_and_ctrl_c_is_one_line(monkeypatch, capsys,
                                                                    tmp_path):
    """Y19 (--runs 1 runs the design's fixed part) and Y17 (Ctrl-C: no traceback)."""
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(command, "run_study", interrupted)
    code, out, err = run_cli(["study", "--runs", "1", "--build-dir", str(tmp_path), "-q"],
                             capsys)
    assert code == 130
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    floor = command.minimum_runs()
    assert f"a budget of 1 runs is below the design's fixed part, {floor} runs" in err
    assert "study interrupted" in err.strip().splitlines()[-1]
    # the fixed part: one-at-a-time, factorials and two Morris trajectories, three runs each
    assert floor % 3 == 0 and floor > 1


def test_an_unexpected_error_in_the_study_is_one_line(monkeypatch, capsys, tmp_path):
    def broken(*args, **kwargs):
        raise MemoryError("Unable to allocate 3.07 EiB")

    monkeypatch.setattr(command, "run_study", broken)
    code, out, err = run_cli(["study", "--build-dir", str(tmp_path), "-q"], capsys)
    assert code == 1
    assert err.strip().splitlines()[-1] == "study failed: MemoryError: Unable to allocate " \
                                           "3.07 EiB"


@pytest.mark.parametrize("argv, words", [
    (["--seed", "abc"], "argument --seed: invalid int value: 'abc'"),    # Y04
    (["--factor", "mach"], "unrecognized arguments: --factor mach"),     # Y05
])
def test_unknown_or_untyped_study_flags_are_argparse_errors(argv, words, capsys):
    code, out, err = run_cli(["study", *argv], capsys)
    assert code == 2 and words in err
