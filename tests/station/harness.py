"""Test harness: a real uvicorn station on a free port, and a WebSocket watcher."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import uvicorn
from websockets.sync.client import connect

from float_station.app import create_app
from float_station.serving import server_config
from float_station.settings import Settings
from float_station.testing import free_port


class RunningStation:
    def __init__(self, settings: Settings, server: uvicorn.Server, thread: threading.Thread) -> None:
        self.settings = settings
        self.server = server
        self.thread = thread
        self.base = f"http://127.0.0.1:{settings.http_port}"
        self.http = httpx.Client(base_url=self.base + "/api/v1", timeout=30)
        self.ws_url = f"ws://127.0.0.1:{settings.http_port}/api/v1/ws"

    @property
    def station(self) -> Any:
        """The in-process Station (for looking at state only; tests act through HTTP and WS)."""
        return self._app.state.station  # type: ignore[attr-defined]

    def status(self) -> dict[str, Any]:
        return self.http.get("/status").json()

    def wait_linked(self, timeout: float = 10.0) -> dict[str, Any]:
        """Until the serial link is up and ESPB has answered STATUS."""
        return self.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None, timeout)

    def wait_status(self, pred: Callable[[dict[str, Any]], bool], timeout: float = 10.0) -> dict[str, Any]:
        deadline = time.monotonic() + timeout
        body = self.status()
        while not pred(body):
            if time.monotonic() > deadline:
                raise AssertionError(f"status never matched; last: {body}")
            time.sleep(0.02)
            body = self.status()
        return body


def make_settings(tmp_path: Path, port: str, **kw: object) -> Settings:
    """Fast timings for tests against a scripted ESPB."""
    s = Settings(
        port=port,
        db_path=tmp_path / "station.sqlite3",
        ack_timeout_s=0.6,
        status_poll_s=0.3,
        status_timeout_s=1.0,
        journal_flush_s=0.05,
        serial_handshake_s=0.6,
        time_sync=False,  # a scripted ESPB answers what each test scripts; clock sync has its own tests
        auto_download=False,  # likewise: the automatic download has its own (test_auto_download.py)
    )
    for k, v in kw.items():
        setattr(s, k, v)
    return s


@contextmanager
def run_station(
    settings: Settings, startup_timeout: float = 20.0, bind: str = "127.0.0.1"
) -> Iterator[RunningStation]:
    """The station as `float-station serve` runs it (serving.server_config), bound to ``bind``."""
    settings.http_port = settings.http_port if settings.http_port not in (0, 8000) else free_port()
    app = create_app(settings)
    config = server_config(app, settings, host=bind, log_level="warning", lifespan="on")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + startup_timeout
    while not server.started:
        if not thread.is_alive():
            raise RuntimeError("station failed to start")
        if time.monotonic() > deadline:
            server.should_exit = True
            raise TimeoutError("station did not start in time")
        time.sleep(0.01)
    rs = RunningStation(settings, server, thread)
    rs._app = app  # type: ignore[attr-defined]
    try:
        yield rs
    finally:
        rs.http.close()
        server.should_exit = True
        thread.join(timeout=15)


class WsWatcher:
    """Collects every WebSocket event in a background thread; ``wait_for`` returns the first match."""

    def __init__(self, url: str) -> None:
        self.events: list[dict[str, Any]] = []
        self._cond = threading.Condition()
        self._ws = connect(url, max_size=None).__enter__()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            for msg in self._ws:
                ev = json.loads(msg)
                with self._cond:
                    self.events.append(ev)
                    self._cond.notify_all()
        except Exception:  # noqa: BLE001 - closed at the end of a test
            pass

    def wait_for(
        self, pred: Callable[[dict[str, Any]], bool], timeout: float = 10.0, start: int = 0
    ) -> dict[str, Any]:
        deadline = time.monotonic() + timeout
        with self._cond:
            i = start
            while True:
                while i < len(self.events):
                    if pred(self.events[i]):
                        return self.events[i]
                    i += 1
                left = deadline - time.monotonic()
                if left <= 0:
                    types = [e.get("type") for e in self.events[-30:]]
                    raise AssertionError(
                        f"no matching WebSocket event within {timeout} s; last types {types}"
                    )
                self._cond.wait(left)

    def index_of(self, ev: dict[str, Any]) -> int:
        with self._cond:
            return next(i for i, e in enumerate(self.events) if e is ev)

    def mark(self) -> int:
        with self._cond:
            return len(self.events)

    def close(self) -> None:
        self._ws.close()
        self._thread.join(timeout=5)


def of_type(t: str, **fields: Any) -> Callable[[dict[str, Any]], bool]:
    return lambda e: e.get("type") == t and all(e.get(k) == v for k, v in fields.items())


@contextmanager
def watching(station: RunningStation) -> Iterator[WsWatcher]:
    """A WebSocket watcher of ``station``, past its first snapshot; closed at the end."""
    w = WsWatcher(station.ws_url)
    try:
        w.wait_for(lambda e: e["type"] == "snapshot")
        yield w
    finally:
        w.close()
