"""Issue 22 item 6: one back-off for every token check. With a watcher's WebSocket slots full, a
handshake carrying a candidate token once told right (accepted) from wrong (closed) at full speed; now
every path checks a token once, within the same back-off, and while it runs a right token is treated
like a wrong one. And a global cap on all watchers' requests beside the per-computer one."""

from __future__ import annotations

import contextlib
import json
import socket
from pathlib import Path

import httpx
import pytest
from fake_espb import FakeEspb
from harness import make_settings, run_station
from websockets.sync.client import connect

from float_station.access import FREE_WRONG_TOKENS
from float_station.testing import lan_address

TOKEN = "backoff-token-123456"
LAN = lan_address()
needs_lan = pytest.mark.skipif(LAN is None, reason="no non-loopback IPv4 address on this machine")


def _accepted(url: str, token: str) -> bool:
    with connect(url, open_timeout=5, additional_headers={"Authorization": f"Bearer {token}"}) as ws:
        try:
            return json.loads(ws.recv(timeout=5))["type"] == "snapshot"
        except Exception:  # noqa: BLE001 - closed with 1013: refused
            return False


@needs_lan
def test_the_websocket_cap_does_not_tell_a_right_token_from_a_wrong_one_past_the_back_off(
    tmp_path: Path, espb: FakeEspb
) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", ws_per_client=2, control_token=TOKEN)
    with run_station(settings, bind="0.0.0.0") as st:
        url = f"ws://{LAN}:{settings.http_port}/api/v1/ws"
        remote = f"http://{LAN}:{settings.http_port}/api/v1"
        with contextlib.ExitStack() as stack:
            for _ in range(2):  # the watcher's own slots, full
                c = stack.enter_context(connect(url, open_timeout=5))
                assert json.loads(c.recv(timeout=5))["type"] == "snapshot"
            guesses = [_accepted(url, f"wrong-guess-{i:06d}-xx") for i in range(FREE_WRONG_TOKENS + 1)]
            assert not any(guesses)
            # The back-off runs: the right token gets what a wrong one gets, on every path.
            assert not _accepted(url, TOKEN), "the cap-overflow path revealed the right token"
            right = {"Authorization": f"Bearer {TOKEN}"}
            r = httpx.post(remote + "/commands/DEBUG", headers=right, timeout=5)
            assert r.status_code == 429 and "retry-after" in r.headers
            access = httpx.get(remote + "/access", headers=right, timeout=5).json()
            assert access["control"] == "watch-only" and access["token"] != "right"
        assert st.http.post("/commands/STOP").status_code == 200  # this computer is never slowed


@needs_lan
def test_all_watchers_together_have_a_cap_beside_each_computers(tmp_path: Path, espb: FakeEspb) -> None:
    settings = make_settings(
        tmp_path, espb.url, host="0.0.0.0", requests_per_client=50, watcher_requests_total=3
    )
    with run_station(settings, bind="0.0.0.0") as st:
        port = settings.http_port
        held = []
        for _ in range(3):  # requests stuck mid-body: in flight until closed
            s = socket.create_connection((LAN, port), timeout=5)
            s.sendall(
                f"POST /api/v1/commands/DEBUG HTTP/1.1\r\nHost: {LAN}:{port}\r\nTransfer-Encoding: chunked"
                "\r\nContent-Type: application/json\r\n\r\n1\r\n{\r\n".encode()
            )
            held.append(s)
        try:
            r = httpx.get(f"http://{LAN}:{port}/api/v1/status", timeout=5)
            assert r.status_code == 429 and "watchers' requests" in r.json()["detail"], r.text
            assert r.headers["retry-after"] == "1"
            assert st.http.post("/commands/STOP").status_code == 200
        finally:
            for s in held:
                s.close()
