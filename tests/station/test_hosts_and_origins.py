"""Hosts and origins (issue 15): a foreign Host or Origin is refused on every route and on the
WebSocket, so a rebound or framing page cannot command the station."""

from __future__ import annotations

import json
import time
from pathlib import Path

import httpx
import pytest
from fake_espb import FakeEspb
from harness import RunningStation, make_settings, run_station
from hostile import LAN, TOKEN, needs_lan, raw_get
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect


@pytest.mark.parametrize("path", ["/", "/api/v1/status", "/api/v1/missions", "/openapi.json", "/docs"])
def test_a_foreign_host_is_refused_on_every_route(station: RunningStation, path: str) -> None:
    port = station.settings.http_port
    code, _, body = raw_get(port, path, f"rebind.example:{port}")
    assert code == 403 and b"--allow-host" in body
    for ok in (f"127.0.0.1:{port}", f"localhost:{port}", f"[::1]:{port}"):
        assert raw_get(port, path, ok)[0] == 200


def test_a_rebound_page_cannot_command(station: RunningStation, espb: FakeEspb) -> None:
    port = station.settings.http_port
    host = f"rebind.example:{port}"
    r = httpx.post(
        f"http://127.0.0.1:{port}/api/v1/commands/GO",
        headers={"Host": host, "Origin": f"http://{host}"},
        timeout=5,
    )
    assert r.status_code == 403
    # A command from the station's own computer goes down the same line after anything queued.
    assert station.http.post("/commands/DEBUG").status_code == 200
    espb.wait_received(lambda line: line == "DEBUG")
    assert "GO" not in espb.received


def test_allow_host_adds_a_name(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(make_settings(tmp_path, espb.url, allowed_hosts=("Deck-Laptop.local",))) as st:
        port = st.settings.http_port
        assert raw_get(port, "/api/v1/status", f"deck-laptop.local:{port}")[0] == 200
        assert raw_get(port, "/api/v1/status", f"other.local:{port}")[0] == 403


def test_origin_is_compared_with_the_allow_list_and_the_port(station: RunningStation, espb: FakeEspb) -> None:
    port = station.settings.http_port
    url = f"http://127.0.0.1:{port}/api/v1/commands/DEBUG"
    own = {"Host": f"localhost:{port}"}
    # Another local port (a dev server, another app) is another origin, even on an allowed name.
    r = httpx.post(url, headers={**own, "Origin": f"http://localhost:{port + 1}"}, timeout=5)
    assert r.status_code == 403 and "cross-origin" in r.json()["detail"]
    r = httpx.post(url, headers={**own, "Origin": "null"}, timeout=5)
    assert r.status_code == 403
    r = httpx.post(url, headers={**own, "Origin": f"http://localhost:{port}"}, timeout=5)
    assert r.status_code == 200, r.text


def test_the_websocket_refuses_foreign_origins_and_hosts(station: RunningStation) -> None:
    port = station.settings.http_port
    url = station.ws_url
    for headers in (
        {"Origin": "http://evil.example"},
        {"Origin": f"http://localhost:{port + 1}"},
    ):
        with pytest.raises(InvalidStatus) as refused:
            connect(url, additional_headers=headers, open_timeout=5)
        assert refused.value.response.status_code == 403
    with pytest.raises(InvalidStatus):
        connect(url.replace("127.0.0.1", "localhost"), additional_headers={"Host": "rebind.example"})
    with connect(url, additional_headers={"Origin": f"http://127.0.0.1:{port}"}, open_timeout=5) as ws:
        assert json.loads(ws.recv(timeout=5))["type"] == "snapshot"
    with connect(url, open_timeout=5) as ws:  # scripts send no Origin
        assert json.loads(ws.recv(timeout=5))["type"] == "snapshot"


def test_ipv4_mapped_loopback_is_loopback() -> None:
    from float_station.access import is_loopback

    assert is_loopback("::ffff:127.0.0.1") and is_loopback("127.0.0.2") and is_loopback("::1")
    assert not is_loopback("::ffff:192.0.2.1") and not is_loopback(None)


@needs_lan
def test_a_page_on_another_machines_address_cannot_command_a_wildcard_station(
    tmp_path: Path, espb: FakeEspb
) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", control_token=TOKEN, status_poll_s=3600)
    with run_station(settings, bind="0.0.0.0") as st:
        port = settings.http_port
        foreign = f"203.0.113.5:{port}"  # a hostile server's page (TEST-NET-3: only ever a header here)
        start = len(espb.received)
        # The no-cors POST such a page sends through the operator's browser to the station.
        for base in (st.base, f"http://{LAN}:{port}"):
            r = httpx.post(
                base + "/api/v1/commands/DEBUG",
                headers={"Origin": f"http://{foreign}", "Content-Type": "text/plain"},
                content=b"",
                timeout=5,
            )
            assert r.status_code == 403 and "cross-origin" in r.json()["detail"], r.text
        assert raw_get(port, "/api/v1/status", foreign)[0] == 403  # nor named as the Host
        with pytest.raises(InvalidStatus) as refused:
            connect(st.ws_url, additional_headers={"Origin": f"http://{foreign}"}, open_timeout=5)
        assert refused.value.response.status_code == 403
        # A loopback Origin on a request that reached the LAN address is another computer's own page.
        r = httpx.post(
            f"http://{LAN}:{port}/api/v1/commands/DEBUG",
            headers={"Origin": f"http://127.0.0.1:{port}", "Authorization": f"Bearer {TOKEN}"},
            timeout=5,
        )
        assert r.status_code == 403
        time.sleep(0.2)
        assert "DEBUG" not in espb.received[start:]
        # This machine's own address is the station's: its page commands (with the token) and watches.
        own = f"http://{LAN}:{port}"
        r = httpx.post(
            own + "/api/v1/commands/DEBUG",
            headers={"Origin": own, "Authorization": f"Bearer {TOKEN}"},
            timeout=5,
        )
        assert r.status_code == 200, r.text
        with connect(f"ws://{LAN}:{port}/api/v1/ws", additional_headers={"Origin": own}, open_timeout=5) as w:
            assert json.loads(w.recv(timeout=5))["type"] == "snapshot"
        r = httpx.post(st.base + "/api/v1/commands/STOP", headers={"Origin": st.base}, timeout=5)
        assert r.status_code == 200, r.text
