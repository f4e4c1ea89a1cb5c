"""Issue 8 item 6 on the real station (FastAPI + uvicorn) and the real float-sim: loopback by default,
watch-only for other computers without a control token, the token on REST, GET /access telling each
client which applies to it, the WebSocket open for watching and carrying no commands for anyone, no
cross-origin commands, CORS closed, and formula-safe CSV exports."""

from __future__ import annotations

import csv
import io
import json
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import uvicorn
from websockets.sync.client import connect

from float_station.app import create_app
from float_station.cli import _parser as build_parser
from float_station.export import mission_csv
from float_station.settings import Settings
from float_station.testing import FloatSim, free_port, lan_address

TOKEN = "t0k3n-for-tests"


LAN = lan_address()
needs_lan = pytest.mark.skipif(LAN is None, reason="no non-loopback IPv4 address on this machine")


@pytest.fixture(scope="module")
def sim() -> Iterator[int]:
    with FloatSim(speed=20, exit_with_parent=False) as sim:
        yield sim.tcp_port


class Served:
    def __init__(self, settings: Settings) -> None:
        settings.http_port = free_port()
        self.port = settings.http_port
        self.server = uvicorn.Server(
            uvicorn.Config(create_app(settings), host="0.0.0.0", port=self.port, log_level="warning")
        )
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            assert time.monotonic() < deadline, "station did not start"
            time.sleep(0.02)

    def url(self, host: str) -> str:
        return f"http://{host}:{self.port}/api/v1"

    def wait_float_idle(self) -> None:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            b = httpx.get(self.url("127.0.0.1") + "/status", timeout=5).json().get("bridge") or {}
            if str(b.get("state", "")).startswith("CONNECTED"):
                return
            time.sleep(0.1)
        raise AssertionError("the float never reported idle")

    def close(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=15)


def _settings(tmp_path: Path, sim_port: int, token: str | None) -> Settings:
    return Settings(
        port=f"socket://127.0.0.1:{sim_port}",
        host="0.0.0.0",
        db_path=tmp_path / "station.sqlite3",
        control_token=token,
        status_poll_s=0.5,
    )


@pytest.fixture
def open_lan(tmp_path: Path, sim: int) -> Iterator[Served]:
    s = Served(_settings(tmp_path, sim, token=None))
    s.wait_float_idle()
    yield s
    s.close()


@pytest.fixture
def token_lan(tmp_path: Path, sim: int) -> Iterator[Served]:
    s = Served(_settings(tmp_path, sim, token=TOKEN))
    s.wait_float_idle()
    yield s
    s.close()


def test_the_station_binds_loopback_by_default(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FLOAT_STATION_TOKEN", raising=False)
    assert Settings().host == "127.0.0.1" and Settings().control_token is None
    args = build_parser().parse_args(["serve"])
    assert args.host == "127.0.0.1" and args.cors_origin == []
    monkeypatch.setenv("FLOAT_STATION_TOKEN", "from-env")
    assert Settings().control_token == "from-env"


@needs_lan
@pytest.mark.sim
def test_without_a_token_other_computers_watch_but_cannot_command(open_lan: Served) -> None:
    remote = open_lan.url(LAN)
    assert httpx.get(remote + "/status", timeout=5).status_code == 200
    assert httpx.get(remote + "/missions", timeout=5).status_code == 200
    r = httpx.post(remote + "/commands/DEBUG", timeout=10)
    assert r.status_code == 403 and "watch but not command" in r.json()["detail"]
    r = httpx.post(remote + "/missions/download", timeout=10)
    assert r.status_code == 403
    # the same command from this computer goes through to the float
    r = httpx.post(open_lan.url("127.0.0.1") + "/commands/DEBUG", timeout=10)
    assert r.status_code == 200 and r.json()["ack"] == "DEBUG_MODE_RECVD"


@needs_lan
@pytest.mark.sim
def test_the_websocket_is_open_for_watching_from_other_computers(open_lan: Served) -> None:
    # The sync client: other tests (Playwright) may leave an event loop running in this thread.
    with connect(f"ws://{LAN}:{open_lan.port}/api/v1/ws", open_timeout=10) as ws:
        assert json.loads(ws.recv(timeout=10))["type"] == "snapshot"


@needs_lan
@pytest.mark.sim
def test_with_a_token_other_computers_command_only_when_they_present_it(token_lan: Served) -> None:
    remote = token_lan.url(LAN)
    r = httpx.post(remote + "/commands/DEBUG", timeout=10)
    assert r.status_code == 401 and "control token" in r.json()["detail"]
    r = httpx.post(remote + "/commands/DEBUG", headers={"Authorization": "Bearer wrong"}, timeout=10)
    assert r.status_code == 401 and "wrong control token" in r.json()["detail"]
    r = httpx.post(remote + "/commands/DEBUG", headers={"Authorization": f"Bearer {TOKEN}"}, timeout=10)
    assert r.status_code == 200 and r.json()["ack"] == "DEBUG_MODE_RECVD"
    r = httpx.post(remote + "/commands/DEBUG", headers={"X-Float-Token": TOKEN}, timeout=10)
    assert r.status_code == 200
    assert httpx.get(remote + "/status", timeout=5).status_code == 200  # watching needs no token


def _access(url: str, token: str | None = None) -> dict[str, object]:
    headers = {"Authorization": f"Bearer {token}"} if token is not None else {}
    r = httpx.get(url + "/access", headers=headers, timeout=5)
    assert r.status_code == 200
    assert TOKEN not in r.text  # the answer never carries the secret
    return r.json()


@needs_lan
@pytest.mark.sim
def test_access_tells_each_client_whether_it_may_command(token_lan: Served) -> None:
    assert _access(token_lan.url("127.0.0.1"))["control"] == "local"
    remote = token_lan.url(LAN)
    watch = _access(remote)
    assert watch["control"] == "watch-only" and watch["token_accepted"] is True and watch["token"] == "none"
    assert "control token" in str(watch["detail"])
    wrong = _access(remote, "not-it")
    assert wrong["control"] == "watch-only" and wrong["token"] == "wrong"
    assert "wrong control token" in str(wrong["detail"])
    right = _access(remote, TOKEN)
    assert right["control"] == "token" and right["token"] == "right"
    # what /access said is what a command gets
    r = httpx.post(remote + "/commands/DEBUG", headers={"X-Float-Token": "not-it"}, timeout=10)
    assert r.status_code == 401


@needs_lan
@pytest.mark.sim
def test_access_on_a_lan_station_without_a_token_says_how_to_allow_commands(open_lan: Served) -> None:
    assert _access(open_lan.url("127.0.0.1"))["control"] == "local"
    none = _access(open_lan.url(LAN), TOKEN)  # no token can help here
    assert none["control"] == "watch-only" and none["token_accepted"] is False and none["token"] == "none"
    assert "--token" in str(none["detail"])


def _sent(served: Served, text: str) -> int:
    """How many times the station wrote TEXT to ESPB (its journal)."""
    r = httpx.get(served.url("127.0.0.1") + "/journal", params={"limit": 5000}, timeout=10)
    return sum(1 for j in r.json() if j["direction"] == "tx" and j["text"] == text)


@needs_lan
@pytest.mark.sim
def test_the_websocket_carries_no_commands_even_with_the_token(token_lan: Served) -> None:
    """Browsers cannot set headers on a WebSocket, so a token would have to ride in the URL or a
    message; the station takes commands over REST only and tells a writing client so."""
    before = _sent(token_lan, "DEBUG")
    for host in (LAN, "127.0.0.1"):
        url = f"ws://{host}:{token_lan.port}/api/v1/ws?token={TOKEN}"
        with connect(url, open_timeout=10, additional_headers={"Authorization": f"Bearer {TOKEN}"}) as ws:
            assert json.loads(ws.recv(timeout=10))["type"] == "snapshot"
            ws.send("DEBUG")
            ws.send(json.dumps({"type": "command", "command": "DEBUG", "token": TOKEN}))
            ws.send(b"DEBUG\n")
            while (event := json.loads(ws.recv(timeout=10)))["type"] != "notice":
                pass
            assert "only sends events" in event["text"] and "POST /api/v1/commands" in event["text"]
    # One DEBUG over REST with the token afterwards: it, and only it, reaches ESPB.
    r = httpx.post(token_lan.url(LAN) + "/commands/DEBUG", headers={"X-Float-Token": TOKEN}, timeout=10)
    assert r.status_code == 200 and r.json()["ack"] == "DEBUG_MODE_RECVD"
    assert _sent(token_lan, "DEBUG") == before + 1


@needs_lan
@pytest.mark.sim
def test_a_flood_of_watchers_never_fails_an_operators_commands(token_lan: Served) -> None:
    """Issue 15: 12 watch-only loops asking for forced refreshes (and plain status) from another
    computer while the operator commands from the station's own: ESPB's queue never sees a watcher's
    STATUS, so every command is accepted (before, ~5 000 STATUS lines in 15 s filled ESPB's queue and
    commands failed with 503, or with a false "not committed" on ERR bridge_busy STATUS ...)."""
    remote, local = token_lan.url(LAN), token_lan.url("127.0.0.1")
    stop = threading.Event()
    refused: list[int] = []

    def watcher() -> None:
        with httpx.Client(timeout=10) as c:
            while not stop.is_set():
                refused.append(c.post(remote + "/status/refresh").status_code)
                c.get(remote + "/status")

    status_before = _sent(token_lan, "STATUS")
    started = time.monotonic()
    watchers = [threading.Thread(target=watcher) for _ in range(12)]
    for t in watchers:
        t.start()
    try:
        deadline = time.monotonic() + 30.0
        while len(refused) < 2 * len(watchers):  # the flood is under way before the first command
            assert time.monotonic() < deadline, "the watchers never got an answer"
            time.sleep(0.01)
        results = [httpx.post(local + "/commands/DEBUG", timeout=15) for _ in range(10)]
    finally:
        stop.set()
        for t in watchers:
            t.join(timeout=15)
    elapsed = time.monotonic() - started
    assert [r.status_code for r in results] == [200] * 10, [r.text for r in results if r.status_code != 200]
    # 401: no command rights; 429: beyond the requests one watching computer may have in flight.
    assert len(refused) > 100 and 401 in refused and set(refused) <= {401, 429}
    # Only the station's own poll (every 0.5 s here) wrote STATUS meanwhile, never a watcher.
    assert _sent(token_lan, "STATUS") - status_before <= elapsed / 0.5 + 3


@pytest.mark.sim
def test_cross_origin_commands_are_refused_and_cors_is_closed(open_lan: Served) -> None:
    local = open_lan.url("127.0.0.1")
    evil = {"Origin": "http://evil.example"}
    r = httpx.post(local + "/commands/DEBUG", headers=evil, timeout=10)
    assert r.status_code == 403 and "cross-origin" in r.json()["detail"]
    r = httpx.get(local + "/status", headers=evil, timeout=5)
    assert r.status_code == 200 and "access-control-allow-origin" not in r.headers
    pre = httpx.options(
        local + "/commands/DEBUG",
        headers={**evil, "Access-Control-Request-Method": "POST"},
        timeout=5,
    )
    assert "access-control-allow-origin" not in pre.headers
    # the dashboard's own origin may command
    own = {"Origin": f"http://127.0.0.1:{open_lan.port}"}
    r = httpx.post(local + "/commands/DEBUG", headers=own, timeout=10)
    assert r.status_code == 200


def test_csv_export_is_safe_against_formula_injection() -> None:
    packets = [
        {"company_number": '=HYPERLINK("http://x")', "profile_id": 1, "time_s": 5.0, "depth_m": -0.02},
        {"company_number": "-A1", "profile_id": 1, "time_s": 10.0, "depth_m": 2.5, "phase": "@cmd"},
        {"company_number": "EX01", "profile_id": 2, "time_s": 15.0, "depth_m": -1.5e-3, "phase": "+x"},
    ]
    text = mission_csv([{"raw": json.dumps(p)} for p in packets])
    rows = list(csv.DictReader(io.StringIO(text)))
    assert rows[0]["company_number"] == '\'=HYPERLINK("http://x")'
    assert rows[1]["company_number"] == "'-A1" and rows[1]["phase"] == "'@cmd"
    assert rows[2]["phase"] == "'+x" and rows[2]["company_number"] == "EX01"
    # numbers stay numbers, negative ones included
    assert [r["depth_m"] for r in rows] == ["-0.02", "2.5", "-0.0015"]
