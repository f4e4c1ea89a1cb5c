"""Limits on what one client may take (issue 15): body size, validation errors, wrong tokens, header
timeouts, connections, requests in flight and WebSockets; the operator is never locked out."""

from __future__ import annotations

import contextlib
import json
import socket
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx
import pytest
from fake_espb import FakeEspb
from harness import RunningStation, make_settings, run_station
from hostile import LAN, TOKEN, needs_lan
from websockets.sync.client import connect

from float_station.app import create_app


def test_a_large_body_is_refused_before_parsing(station: RunningStation, espb: FakeEspb) -> None:
    big = json.dumps({"params": {"kp": 1, "ki": 1, "kd": 1, "pad": "x" * 2_600_000}})
    r = station.http.post("/commands/PARAMS", content=big, headers={"Content-Type": "application/json"})
    assert r.status_code == 413 and "at most 65536 bytes" in r.json()["detail"]
    assert len(r.content) < 1000

    def chunks() -> Iterator[bytes]:  # no Content-Length: chunked
        for _ in range(100):
            yield b" " * 10_000

    r = station.http.post("/commands/PARAMS", content=chunks(), headers={"Content-Type": "application/json"})
    assert r.status_code == 413
    r = station.http.post(
        "/commands/PARAMS",
        content=iter([b'{"params":{"kp":1,"ki":2,"kd":3}}']),
        headers={"Content-Type": "application/json"},
    )
    assert r.status_code == 200, r.text  # a small chunked body still reaches the route


def test_validation_errors_are_bounded(station: RunningStation) -> None:
    body = {"params": {f"k{i}": i for i in range(5000)} | {"kp": 1, "ki": 1, "kd": 1}}
    r = station.http.post("/commands/PARAMS", json=body)
    assert r.status_code == 422
    out = r.json()
    assert len(out["errors"]) == 20 and out["error_count"] >= 5000
    assert "more errors not shown" in out["detail"] and len(r.content) < 20_000


@needs_lan
def test_wrong_tokens_are_slowed_down_per_client(tmp_path: Path, espb: FakeEspb) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", control_token=TOKEN)
    with run_station(settings, bind="0.0.0.0") as st:
        remote = httpx.Client(base_url=f"http://{LAN}:{settings.http_port}/api/v1", timeout=10)
        wrong = {"Authorization": "Bearer not-the-token-0000"}
        codes = [remote.get("/access", headers=wrong).json()["token"] for _ in range(5)]
        assert codes == ["wrong"] * 5  # typos are free
        assert remote.post("/commands/DEBUG", headers=wrong).status_code == 401
        r = remote.post("/commands/DEBUG", headers=wrong)
        assert r.status_code == 429 and "try again in" in r.json()["detail"]
        assert int(r.headers["Retry-After"]) >= 1
        # While locked out, even the right token is not checked: guessing runs at 1 per wait.
        right = {"Authorization": f"Bearer {TOKEN}"}
        assert remote.post("/commands/DEBUG", headers=right).status_code == 429
        assert "try again" in remote.get("/access", headers=right).json()["detail"]
        # The station's own computer needs no token: a wrong one is named wrong, never slowed down.
        for _ in range(10):
            assert st.http.post("/commands/STOP", headers=wrong).status_code == 401
        assert st.http.post("/commands/STOP").status_code == 200
        time.sleep(1.1)
        assert remote.post("/commands/DEBUG", headers=right).status_code == 200
        remote.close()


def test_the_wrong_token_table_is_bounded_without_forgetting_active_back_offs() -> None:
    from float_station import access

    now = [0.0]
    guard = access.TokenGuard(clock=lambda: now[0])
    for _ in range(access.FREE_WRONG_TOKENS + 3):
        guard.wrong("198.51.100.7")
    assert guard.wait_s("198.51.100.7") >= 4
    for i in range(access.MAX_TRACKED + 50):  # a spray of addresses, each one wrong token
        guard.wrong(f"10.{i >> 16 & 255}.{i >> 8 & 255}.{i & 255}")
    assert guard.wait_s("198.51.100.7") >= 4  # still waiting
    assert len(guard._wrong) <= access.MAX_TRACKED and len(guard._until) <= access.MAX_TRACKED
    now[0] += 10
    guard.wrong("198.51.100.7")  # its count was kept: the next wrong token waits longer still
    assert guard.wait_s("198.51.100.7") >= 8


def test_a_short_token_is_refused_with_a_clear_error(tmp_path: Path) -> None:
    settings = make_settings(tmp_path, "socket://127.0.0.1:9", control_token="short")
    with pytest.raises(ValueError, match="at least 12 characters"):
        create_app(settings)


def test_websockets_per_client_are_capped(tmp_path: Path, espb: FakeEspb) -> None:
    if LAN is None:
        pytest.skip("no non-loopback IPv4 address on this machine")
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", ws_per_client=3)
    with run_station(settings, bind="0.0.0.0") as st:
        url = f"ws://{LAN}:{settings.http_port}/api/v1/ws"
        with contextlib.ExitStack() as stack:
            conns = [stack.enter_context(connect(url, open_timeout=5)) for _ in range(3)]
            for c in conns:
                assert json.loads(c.recv(timeout=5))["type"] == "snapshot"
            with connect(url, open_timeout=5) as extra:
                with pytest.raises(Exception):  # noqa: B017 - closed with 1013 instead of a snapshot
                    extra.recv(timeout=5)
                assert extra.close_code == 1013 and "per computer" in (extra.close_reason or "")
            with connect(st.ws_url, open_timeout=5) as local:  # this computer is not capped per client
                assert json.loads(local.recv(timeout=5))["type"] == "snapshot"


def test_header_timeout_closes_a_half_sent_request(
    tmp_path: Path, espb: FakeEspb, monkeypatch: pytest.MonkeyPatch
) -> None:
    from float_station import serving

    monkeypatch.setattr(serving, "HEADER_TIMEOUT_S", 0.5)
    with run_station(make_settings(tmp_path, espb.url)) as st:
        with socket.create_connection(("127.0.0.1", st.settings.http_port), timeout=5) as s:
            s.sendall(b"GET /api/v1/status HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
            t0 = time.monotonic()
            assert s.recv(100) == b""  # closed by the station
            assert time.monotonic() - t0 < 5
        assert st.http.get("/status").status_code == 200


@needs_lan
def test_another_computer_cannot_hold_every_connection(tmp_path: Path, espb: FakeEspb) -> None:
    from float_station import serving

    settings = make_settings(tmp_path, espb.url, host="0.0.0.0")
    with run_station(settings, bind="0.0.0.0") as st:
        held = []
        try:
            for _ in range(serving.CONNECTIONS_PER_CLIENT + 10):
                s = socket.create_connection((LAN, settings.http_port), timeout=5)
                s.sendall(b"GET / HTTP/1.1\r\nHost: x")  # half a request, held open
                held.append(s)
            time.sleep(0.3)
            closed = 0
            for s in held:
                s.settimeout(0.05)
                try:
                    closed += s.recv(1) == b""
                except ConnectionResetError:
                    closed += 1
                except TimeoutError:
                    pass  # still held: within the cap
            assert closed >= 10  # the ones over the cap were closed at once
            r = st.http.post("/commands/STOP")  # the station's own computer still commands
            assert r.status_code == 200, r.text
        finally:
            for s in held:
                s.close()


def test_the_open_file_limit_is_raised() -> None:
    import resource

    from float_station.serving import raise_open_file_limit

    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    try:
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(1024, hard), hard))
        old, new = raise_open_file_limit(4096)
        assert old == min(1024, hard) and new == min(4096, hard)
        assert resource.getrlimit(resource.RLIMIT_NOFILE)[0] == new
    finally:
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))


def test_the_cli_refuses_a_short_token_and_takes_allowed_hosts(tmp_path: Path) -> None:
    import subprocess
    import sys

    from float_station.cli import _parser

    for how in (["--token", "short"], []):
        env = {"FLOAT_STATION_TOKEN": "short-too"} if not how else {}
        r = subprocess.run(
            [sys.executable, "-m", "float_station.cli", "serve", "--port", "socket://127.0.0.1:9", *how],
            capture_output=True,
            text=True,
            timeout=30,
            env={"PATH": "/usr/bin:/bin", **env, "FLOAT_STATION_DB": str(tmp_path / "db.sqlite3")},
        )
        assert r.returncode == 2 and "at least 12 characters" in r.stderr, r.stderr
    args = _parser().parse_args(["serve", "--allow-host", "deck.local", "--allow-host", "judge.lan"])
    assert args.allow_host == ["deck.local", "judge.lan"]


def _first(ask: Callable[[], httpx.Response], ok: Callable[[httpx.Response], bool]) -> httpx.Response:
    """Ask again until the answer is ``ok`` (the station's state has caught up); 10 s at the most."""
    deadline = time.monotonic() + 10.0
    while not ok(r := ask()):
        assert time.monotonic() < deadline, f"still {r.status_code}: {r.text[:200]}"
        time.sleep(0.02)
    return r


def _held_requests(port: int, n: int) -> list[socket.socket]:
    """``n`` requests from this machine's LAN address, each stuck mid-body (in flight until closed)."""
    held = []
    for _ in range(n):
        s = socket.create_connection((LAN, port), timeout=5)
        s.sendall(
            f"POST /api/v1/commands/DEBUG HTTP/1.1\r\nHost: {LAN}:{port}\r\n"
            "Transfer-Encoding: chunked\r\nContent-Type: application/json\r\n\r\n1\r\n{\r\n".encode()
        )
        held.append(s)
    return held


@needs_lan
def test_a_watcher_gets_429_beyond_its_requests_in_flight_and_the_operator_never(
    tmp_path: Path, espb: FakeEspb
) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", control_token=TOKEN, requests_per_client=3)
    with run_station(settings, bind="0.0.0.0") as st:
        port = settings.http_port
        remote = f"http://{LAN}:{port}/api/v1"
        held = _held_requests(port, 3)
        try:
            # The three are in flight once the station has read their headers: wait for it to say so.
            r = _first(lambda: httpx.get(remote + "/status", timeout=5), lambda r: r.status_code == 429)
            assert "at most 3 in flight" in r.json()["detail"]
            assert r.headers["retry-after"] == "1" and r.headers["x-frame-options"] == "DENY"
            # The token holder on the same computer and the station's own computer are not throttled.
            right = {"Authorization": f"Bearer {TOKEN}"}
            assert httpx.get(remote + "/status", headers=right, timeout=5).status_code == 200
            assert st.http.post("/commands/STOP").status_code == 200
        finally:
            for s in held:
                s.close()
        # the slots are free again once the station has seen the held connections close
        _first(lambda: httpx.get(remote + "/status", timeout=5), lambda r: r.status_code == 200)

        # A flood of watchers: beyond the cap they get 429, never a 500; every operator command goes.
        for i in range(600):
            espb.send(f"# journal line {i}")
        stop = time.monotonic() + 3.0
        codes: dict[int | str, int] = {}
        lock = threading.Lock()

        def flood() -> None:
            with httpx.Client(base_url=remote, timeout=10) as c:
                while time.monotonic() < stop:
                    try:
                        code: int | str = c.get("/journal", params={"limit": 5000}).status_code
                    except httpx.HTTPError as exc:
                        code = type(exc).__name__
                    with lock:
                        codes[code] = codes.get(code, 0) + 1

        threads = [threading.Thread(target=flood) for _ in range(10)]
        for t in threads:
            t.start()
        results = []
        while time.monotonic() < stop - 0.5:
            results.append(st.http.post("/commands/STOP").status_code)
            time.sleep(0.2)
        for t in threads:
            t.join()
        assert results and set(results) == {200}, results
        assert set(codes) <= {200, 429} and codes.get(429, 0) > 0, codes
        page = httpx.get(remote + "/journal", params={"limit": 5000}, timeout=10).json()
        assert len(page) == 500  # a watcher's page is capped
        assert len(st.http.get("/journal", params={"limit": 5000}).json()) > 600


@needs_lan
def test_watchers_filling_every_websocket_never_lock_out_the_operator(tmp_path: Path, espb: FakeEspb) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", ws_total=4, ws_per_client=8)
    with run_station(settings, bind="0.0.0.0") as st:
        url = f"ws://{LAN}:{settings.http_port}/api/v1/ws"
        with contextlib.ExitStack() as stack:
            watchers = [stack.enter_context(connect(url, open_timeout=5)) for _ in range(4)]
            for w in watchers:
                assert json.loads(w.recv(timeout=5))["type"] == "snapshot"
            with connect(url, open_timeout=5) as extra:  # the watchers' slots are full
                with pytest.raises(Exception):  # noqa: B017 - closed with 1013 instead of a snapshot
                    extra.recv(timeout=5)
                assert extra.close_code == 1013
            # The dashboard on the station's own computer still connects, twice (two tabs).
            locals_ = [stack.enter_context(connect(st.ws_url, open_timeout=5)) for _ in range(2)]
            for c in locals_:
                assert json.loads(c.recv(timeout=5))["type"] == "snapshot"


def test_a_validation_error_never_echoes_a_long_key_or_message_whole(station: RunningStation) -> None:
    key = "k" * 30_000  # a body under the size limit whose one bad key is most of it
    r = station.http.post("/commands/PARAMS", json={"params": {key: 1, "kp": 1, "ki": 1, "kd": 1}})
    assert r.status_code == 422
    out = r.json()
    assert "unknown parameter" in out["detail"] and "valid parameters: kp, ki, kd" in out["detail"]
    assert len(out["detail"]) <= 400
    assert all(len(str(x)) <= 200 for e in out["errors"] for x in e["loc"])
    assert all(len(e["msg"]) <= 200 for e in out["errors"])
    assert len(r.content) < 2_000
