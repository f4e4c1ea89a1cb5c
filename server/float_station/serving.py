"""How uvicorn serves the station: connection limits that keep the station's own computer able to send
STOP while the LAN misbehaves (docs/security.md lists each value).

uvicorn has no timeout for a request's headers (its keep-alive timeout only runs between requests),
so a client sending half a header held a connection forever; and 1 024 such sockets used up the
process's open files. The protocol below closes a connection that has not sent a whole request head
within ``HEADER_TIMEOUT_S`` and caps the connections one other computer may hold; the open-file limit
is raised to the hard limit at start.
"""

from __future__ import annotations

import asyncio
import logging
import resource
from collections import Counter
from typing import Any

import uvicorn
from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from .access import is_loopback
from .settings import Settings

log = logging.getLogger(__name__)

HEADER_TIMEOUT_S = 10.0  # a whole request head (line + headers) within this, from connect or last reply
KEEP_ALIVE_S = 5  # an idle kept-alive connection is closed after this
CONNECTIONS_PER_CLIENT = 64  # HTTP connections one other computer may hold (a browser opens ~6)
LIMIT_CONCURRENCY = 1000  # connections + running requests beyond which other computers get 503
MAX_HEADER_BYTES = 16 * 1024  # the largest incomplete request head kept (h11; httptools: 80 KiB built in)
WS_MAX_MESSAGE_BYTES = 64 * 1024  # clients send nothing the station reads
OPEN_FILES_WANTED = 65536
GRACEFUL_S = 1.5  # in-flight requests get this long after SIGTERM (then the lifespan's shutdown)


class GuardedHttp(HttpToolsProtocol):
    """uvicorn's HTTP protocol with a header timeout and a per-client connection cap."""

    per_client: Counter[str] = Counter()  # replaced per server by protocol_for()

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._counted: str | None = None
        self._header_timer: asyncio.TimerHandle | None = None
        host = self.client[0] if self.client else ""
        if is_loopback(host):
            self.limit_concurrency = None  # the station's own computer is never told 503: STOP must go
        else:
            if self.per_client[host] >= CONNECTIONS_PER_CLIENT:
                log.warning("refused a connection from %s: it holds %d already", host, self.per_client[host])
                transport.close()
                return
            self.per_client[host] += 1
            self._counted = host
        self._arm(None)

    def connection_lost(self, exc: Exception | None) -> None:
        self._release()
        super().connection_lost(exc)

    def on_response_complete(self) -> None:
        super().on_response_complete()
        self._arm(self.cycle)  # the next request's head must come in time too

    def handle_websocket_upgrade(self, *args: Any) -> None:
        self._release()  # a WebSocket now: ws.py caps those; this protocol is done with the socket
        super().handle_websocket_upgrade(*args)

    def _arm(self, cycle: Any) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
        self._header_timer = self.loop.call_later(HEADER_TIMEOUT_S, self._header_deadline, cycle)

    def _header_deadline(self, cycle_then: Any) -> None:
        self._header_timer = None
        if self.transport.is_closing() or self.cycle is not cycle_then:
            return  # a request head arrived since
        if cycle_then is None or cycle_then.response_complete:
            self.transport.close()

    def _release(self) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None
        if self._counted is not None:
            self.per_client[self._counted] -= 1
            if self.per_client[self._counted] <= 0:
                del self.per_client[self._counted]
            self._counted = None


def protocol_for() -> type[GuardedHttp]:
    """A protocol class with its own per-client table (one per server, so tests do not share one)."""
    return type("StationHttp", (GuardedHttp,), {"per_client": Counter()})


def server_config(app: Any, settings: Settings, **overrides: Any) -> uvicorn.Config:
    options: dict[str, Any] = {
        "host": settings.host,
        "port": settings.http_port,
        "http": protocol_for(),
        "timeout_keep_alive": KEEP_ALIVE_S,
        "limit_concurrency": LIMIT_CONCURRENCY,
        "h11_max_incomplete_event_size": MAX_HEADER_BYTES,
        "ws_max_size": WS_MAX_MESSAGE_BYTES,
        # No per-message deflate: the dashboard is on loopback or the deck LAN, and compressing every
        # small event costs more CPU than the bytes saved when 50 clients listen.
        "ws_per_message_deflate": False,
        # SIGTERM (a deck laptop shutting down, `docker compose down`): requests still running after
        # this long (a download waiting for its replay, a replay being built) are cancelled, so the
        # station is gone within 5 s whatever it was doing; everything stored is committed as it came.
        "timeout_graceful_shutdown": GRACEFUL_S,
    }
    options.update(overrides)
    return uvicorn.Config(app, **options)


def raise_open_file_limit(wanted: int = OPEN_FILES_WANTED) -> tuple[int, int]:
    """Raise the soft open-file limit toward ``wanted`` (at most the hard limit); returns (old, new)."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    target = wanted if hard == resource.RLIM_INFINITY else min(wanted, hard)
    if target > soft:
        try:
            resource.setrlimit(resource.RLIMIT_NOFILE, (target, hard))
        except (ValueError, OSError) as exc:
            log.warning("could not raise the open-file limit from %d: %s", soft, exc)
            return soft, soft
        return soft, target
    return soft, soft
