"""Connecting the study to a Dask scheduler: a short timeout, and a check of the peer.

``dask.distributed.Client(address)`` retries a refused address for 30 s, waits without end
on a peer that accepts and never answers (an HTTP server reads the client's handshake and
waits for the rest of a request line), and allocates whatever size a peer's first eight
bytes announce (a garbage answer asked for 3 EiB). :func:`connect` therefore probes the
address first with a plain socket, under :data:`CONNECT_TIMEOUT_S`:

1. the address must be ``tcp://host:port`` (or ``tls://``, not probed) with a port in
   [1, 65535];
2. the TCP connection must open;
3. the peer must send a Dask handshake at once, as every Dask server does on a new
   connection (``distributed.comm.core``): an 8-byte little-endian length of at most
   :data:`MAX_HANDSHAKE_BYTES`, then frames that decode to a mapping;

and only then opens the client (same timeout), and waits up to :data:`WORKERS_TIMEOUT_S`
for at least one worker. Every failure is a :class:`SchedulerError` whose one-line message
names the address and what was wrong.
"""

from __future__ import annotations

import socket
import struct
from urllib.parse import urlsplit

__all__ = ["SchedulerError", "CONNECT_TIMEOUT_S", "WORKERS_TIMEOUT_S", "MAX_HANDSHAKE_BYTES",
           "check_address", "probe", "connect"]

#: Seconds allowed for the TCP connection, the peer's handshake and the client's connection.
CONNECT_TIMEOUT_S = 5.0
#: Seconds allowed for the scheduler to have at least one worker.
WORKERS_TIMEOUT_S = 10.0
#: Largest first message accepted from the peer, bytes (a Dask handshake is about 100 B).
MAX_HANDSHAKE_BYTES = 1 << 16


class SchedulerError(RuntimeError):
    """The Dask scheduler address cannot be used; the message names it and why."""

    def __init__(self, address: str, problem: str):
        super().__init__(f"Dask scheduler {address!r}: {problem}")
        self.address, self.problem = address, problem


def check_address(address: str) -> tuple[str, str, int]:
    """``(scheme, host, port)`` of a scheduler address; SchedulerError if it is malformed."""
    if not isinstance(address, str) or not address.strip():
        raise SchedulerError(str(address), "empty address; give tcp://host:port")
    parts = urlsplit(address.strip())
    if parts.scheme not in ("tcp", "tls"):
        raise SchedulerError(address, f"unknown scheme {parts.scheme or '(none)'!r}; give "
                                      "tcp://host:port (or tls://host:port)")
    try:
        port = parts.port
    except ValueError:
        port = None
    if not parts.hostname or port is None or not 1 <= port <= 65535:
        raise SchedulerError(address, "needs a host and a port in [1, 65535], as "
                                      "tcp://host:8786")
    return parts.scheme, parts.hostname, port


def _receive(sock: socket.socket, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise ConnectionError("the peer closed the connection")
        data += chunk
    return data


def probe(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> dict:
    """Open a TCP connection to ``address`` and read the peer's Dask handshake.

    Returns the handshake (a dict, e.g. ``{"compression": ..., "python": ...}``). Raises
    SchedulerError when the connection fails, the peer sends nothing within ``timeout_s``,
    closes, or sends bytes that are not a Dask handshake. ``tls://`` addresses are checked
    for form only (the handshake is inside TLS).
    """
    scheme, host, port = check_address(address)
    if scheme != "tcp":
        return {}
    try:
        sock = socket.create_connection((host, port), timeout=timeout_s)
    except TimeoutError:
        raise SchedulerError(address, f"no TCP connection within {timeout_s:g} s") from None
    except OSError as exc:
        raise SchedulerError(address, f"cannot connect: {exc.strerror or exc}") from None
    with sock:
        sock.settimeout(timeout_s)
        try:
            (size,) = struct.unpack("<Q", _receive(sock, 8))
            if not 0 < size <= MAX_HANDSHAKE_BYTES:
                raise SchedulerError(address, f"the peer is not a Dask scheduler: its first "
                                              f"message announces {size} bytes (a Dask "
                                              f"handshake has at most {MAX_HANDSHAKE_BYTES})")
            payload = _receive(sock, size)
        except TimeoutError:
            raise SchedulerError(address, f"the peer accepted the connection but sent no "
                                          f"Dask handshake within {timeout_s:g} s (not a "
                                          "Dask scheduler?)") from None
        except OSError as exc:
            raise SchedulerError(address, f"the connection failed during the handshake: "
                                          f"{exc.strerror or exc}") from None
    handshake = _decode(payload)
    if not isinstance(handshake, dict):
        raise SchedulerError(address, "the peer is not a Dask scheduler: its first message "
                                      "is not a Dask handshake")
    return handshake


def _decode(payload: bytes):
    """The message in ``payload`` (Dask's frames), or None when it is not one."""
    try:
        from distributed.protocol import loads
        from distributed.protocol.utils import unpack_frames

        frames = unpack_frames(payload)
        return loads(frames, deserialize=False)
    except Exception:  # noqa: BLE001 - any failure to decode means "not Dask"
        return None


def connect(address: str, timeout_s: float = CONNECT_TIMEOUT_S,
            workers_timeout_s: float = WORKERS_TIMEOUT_S):
    """A ``dask.distributed.Client`` on ``address`` after :func:`probe`, with workers.

    Raises
    ------
    SchedulerError
        Naming the address and the problem: malformed, refused, silent, not Dask, the
        client's own failure, or no worker within ``workers_timeout_s``.
    """
    probe(address, timeout_s)
    try:
        from distributed import Client

        client = Client(address, timeout=timeout_s)
    except Exception as exc:  # noqa: BLE001 - one line, whatever the client raised
        raise SchedulerError(address, f"the client could not connect: "
                                      f"{type(exc).__name__}: {_first_line(exc)}") from None
    try:
        client.wait_for_workers(1, timeout=workers_timeout_s)
    except Exception:  # noqa: BLE001
        client.close()
        raise SchedulerError(address, f"the scheduler has no worker (none joined within "
                                      f"{workers_timeout_s:g} s); start one with "
                                      f"`dask worker {address}`") from None
    return client


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else "(no message)"
