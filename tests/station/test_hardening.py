"""Issue 15 against the real station (uvicorn as `float-station serve` runs it) and a scripted ESPB:
an ERR about another line never fails a command, refreshes never flood ESPB, foreign hosts and pages
are refused, security headers everywhere, bad numbers rejected where lines are parsed and read as
missing where stored, and the limits."""

from __future__ import annotations

import contextlib
import json
import re
import socket
import sqlite3
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, make_settings, of_type, run_station
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from float_station import serial_link
from float_station.app import create_app
from float_station.export import mission_csv
from float_station.protocol import COMMANDS_BY_NAME, ParamError, command_line
from float_station.store import Store
from float_station.testing import lan_address

TOKEN = "hardening-token-1234"
RECORD = (
    '{{"company_number":"EX01","profile_id":1,"time_s":{t},"pressure_kpa":101.30,"depth_m":{d},'
    '"phase":"descent","sensor_depth_m":0.00,"seq":{seq}}}'
)


LAN = lan_address()
needs_lan = pytest.mark.skipif(LAN is None, reason="no non-loopback IPv4 address on this machine")


def _strict(text: str) -> Any:
    def refuse(name: str) -> None:
        raise AssertionError(f"bare {name} in a WebSocket frame: {text[:200]}")

    return json.loads(text, parse_constant=refuse)


# ---- 1. an ERR fails only the command it names ---------------------------------------------------------


@pytest.mark.parametrize(
    "unrelated",
    ["ERR busy: bridge queue full, STATUS dropped", "ERR line too long (120 characters, max 95)"],
)
def test_an_err_about_another_line_does_not_fail_the_command_in_flight(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher, unrelated: str
) -> None:
    # The interleaving seen on the deck: GO sent, ESPB drops a watcher's STATUS, then GO's ACK comes.
    espb.behaviour["GO"] = Behaviour(ack_delay_s=0.3, exec_s=30, idle=None)
    result: dict[str, httpx.Response] = {}
    t = threading.Thread(target=lambda: result.update(go=station.http.post("/commands/GO")))
    t.start()
    espb.wait_received(lambda line: line == "GO")
    espb.send(unrelated)
    t.join(timeout=10)
    r = result["go"]
    assert r.status_code == 200, r.text
    assert r.json()["accepted"] and r.json()["ack"] == "GO_RECVD"
    err = ws.wait_for(of_type("error", text=unrelated))  # shown
    assert err["command"] == ("STATUS" if "STATUS" in unrelated else None)
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    assert any(j["text"] == unrelated and j["direction"] == "rx" for j in journal)  # journaled
    assert station.status()["command"]["phase"] == "executing"


def test_an_err_naming_the_command_in_flight_still_fails_it(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["GO"] = Behaviour(ack="ERR float: GO refused: the syringe is not homed; send HOME_MOTOR")
    r = station.http.post("/commands/GO")
    assert r.status_code == 409 and "not committed" in r.json()["detail"]


# ---- 2. watchers never write to ESPB -------------------------------------------------------------------


def _status_lines(espb: FakeEspb, start: int) -> int:
    return sum(1 for line in espb.received[start:] if line == "STATUS")


def test_concurrent_refreshes_share_one_rate_limited_status_request(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(make_settings(tmp_path, espb.url, status_poll_s=3600)) as st:
        st.wait_status(lambda b: b["bridge"] is not None)
        start = len(espb.received)
        t0 = time.monotonic()

        def refresh_loop() -> None:
            with httpx.Client(base_url=st.base + "/api/v1", timeout=10) as c:
                for _ in range(10):
                    assert c.get("/status", params={"refresh": "true"}).status_code == 200

        threads = [threading.Thread(target=refresh_loop) for _ in range(12)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        elapsed = time.monotonic() - t0
        # 120 refreshes: at most one STATUS line per second (status_refresh_min_s), plus the first.
        assert _status_lines(espb, start) <= int(elapsed / 1.0) + 2  # status_refresh_min_s = 1 s


@needs_lan
def test_a_forced_refresh_needs_command_rights(tmp_path: Path, espb: FakeEspb) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", control_token=TOKEN, status_poll_s=3600)
    with run_station(settings, bind="0.0.0.0") as st:
        st.wait_status(lambda b: b["bridge"] is not None)
        remote = f"http://{LAN}:{settings.http_port}/api/v1"
        start = len(espb.received)
        r = httpx.get(remote + "/status", params={"refresh": "true"}, timeout=5)
        assert r.status_code == 401 and "needs command rights" in r.json()["detail"]
        assert httpx.get(remote + "/status", timeout=5).status_code == 200  # the cached one is open
        time.sleep(0.3)
        assert _status_lines(espb, start) == 0
        r = httpx.get(
            remote + "/status", params={"refresh": "true"}, headers={"Authorization": f"Bearer {TOKEN}"}
        )
        assert r.status_code == 200 and _status_lines(espb, start) == 1


# ---- 3. hosts and origins ------------------------------------------------------------------------------


def _raw_get(port: int, path: str, host: str, extra: str = "") -> tuple[int, dict[str, str], bytes]:
    """A GET with a chosen Host header (what a page on a rebound name sends)."""
    r = httpx.get(f"http://127.0.0.1:{port}{path}", headers={"Host": host, **_hdrs(extra)}, timeout=5)
    return r.status_code, dict(r.headers), r.content


def _hdrs(extra: str) -> dict[str, str]:
    return dict(h.split(": ", 1) for h in extra.split("\n") if h)


@pytest.mark.parametrize("path", ["/", "/api/v1/status", "/api/v1/missions", "/openapi.json", "/docs"])
def test_a_foreign_host_is_refused_on_every_route(station: RunningStation, path: str) -> None:
    port = station.settings.http_port
    code, _, body = _raw_get(port, path, f"rebind.example:{port}")
    assert code == 403 and b"--allow-host" in body
    for ok in (f"127.0.0.1:{port}", f"localhost:{port}", f"[::1]:{port}"):
        assert _raw_get(port, path, ok)[0] == 200


def test_a_rebound_page_cannot_command(station: RunningStation, espb: FakeEspb) -> None:
    port = station.settings.http_port
    host = f"rebind.example:{port}"
    r = httpx.post(
        f"http://127.0.0.1:{port}/api/v1/commands/GO",
        headers={"Host": host, "Origin": f"http://{host}"},
        timeout=5,
    )
    assert r.status_code == 403
    time.sleep(0.2)
    assert "GO" not in espb.received


def test_allow_host_adds_a_name(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(make_settings(tmp_path, espb.url, allowed_hosts=("Deck-Laptop.local",))) as st:
        port = st.settings.http_port
        assert _raw_get(port, "/api/v1/status", f"deck-laptop.local:{port}")[0] == 200
        assert _raw_get(port, "/api/v1/status", f"other.local:{port}")[0] == 403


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


# ---- 4. security headers -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "path", ["/", "/app.js", "/api/v1/status", "/api/v1/missions/999", "/api/v1/journal?limit=0", "/nope"]
)
def test_every_response_carries_the_security_headers(station: RunningStation, path: str) -> None:
    r = httpx.get(station.base + path, timeout=5)
    assert (
        r.headers["content-security-policy"]
        == "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'"
    )
    assert r.headers["x-frame-options"] == "DENY"
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["referrer-policy"] == "no-referrer"


# ---- 5. bad numbers ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("line", "why"),
    [
        ('{"type":"live","depth_m":NaN,"time_s":1.0}', "NaN"),
        ('{"type":"live","depth_m":1e999,"time_s":1.0}', "not a finite number"),
        ('{"type":"live","depth_m":-Infinity,"time_s":1.0}', "-Infinity"),
        ('{"type":"live","depth_m":12345.0,"time_s":1.0}', "outside"),
        ("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 9999999 | RSSI: -60", "BATTERY"),
    ],
)
def test_a_non_finite_or_out_of_range_line_is_rejected_with_a_journaled_reason(
    station: RunningStation, espb: FakeEspb, line: str, why: str
) -> None:
    frames: list[str] = []
    with connect(station.ws_url, open_timeout=5) as ws:
        ws.recv(timeout=5)
        before = station.status()["bridge"]
        espb.send(line)
        espb.send("# after the bad line")
        while True:
            frames.append(ws.recv(timeout=5))  # type: ignore[arg-type]
            if "# after the bad line" in frames[-1] and '"type":"log"' in frames[-1]:
                break
    events = [_strict(f) for f in frames]  # no bare NaN / Infinity in any frame
    rejected = [e for e in events if e["type"] == "rejected"]
    assert len(rejected) == 1 and why in rejected[0]["reason"] and rejected[0]["text"] == line
    assert not any(e["type"] in ("packet", "record") for e in events)
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    row = next(j for j in journal if j["text"] == line)
    assert why in row["note"]
    if line.startswith("CONNECTED"):
        assert station.status()["bridge"]["battery_mv"] == before["battery_mv"]


def test_a_bad_value_in_a_downloaded_record_is_missing_and_the_record_kept(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.records = [
        RECORD.format(t="0.0", d="0.5", seq=1),
        RECORD.format(t="NaN", d="0.6", seq=2),
        RECORD.format(t="10.0", d="1500", seq=3),  # beyond any pool: that value only is missing
        RECORD.format(t="15.0", d="0.8", seq=4),
    ]
    r = station.http.post("/missions/download", params={"timeout_s": 20})
    assert r.status_code == 200, r.text
    assert r.json()["complete"] and r.json()["record_count"] == 4
    m = station.http.get(f"/missions/{r.json()['id']}").json()
    packets = [rec["packet"] for rec in m["records"]]
    assert [p["seq"] for p in packets] == [1, 2, 3, 4]
    assert packets[1]["time_s"] is None and packets[1]["depth_m"] == 0.6  # the valid depth stays
    assert packets[2]["depth_m"] is None and packets[2]["time_s"] == 10.0  # the valid time stays
    csv_rows = station.http.get(f"/missions/{r.json()['id']}.csv").text.splitlines()
    assert csv_rows[2].split(",")[2:5] == ["", "101.30", "0.6"]
    assert csv_rows[3].split(",")[2:5] == ["10.0", "101.30", ""] and "1500" not in csv_rows[3]
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    note = next(j["note"] for j in journal if '"seq":2' in j["text"])
    assert "NaN" in note and "stored with that value as missing" in note
    assert "1500" in next(j["note"] for j in journal if '"seq":3' in j["text"])


@pytest.mark.parametrize(
    ("reply", "why"),
    [
        ('{"type":"live","company_number":"EX01","time_s":12.0,"depth_m":1500}', "depth_m = 1500"),
        ('{"type":"live","company_number":"EX01","time_s":NaN,"depth_m":0.5}', "NaN"),
    ],
)
def test_a_rejected_live_packet_answers_send_package_with_the_reason(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher, reply: str, why: str
) -> None:
    espb.behaviour["SEND_PACKAGE"] = Behaviour(ack=reply)
    r = station.http.post("/commands/SEND_PACKAGE")
    assert r.status_code == 200, r.text  # the float answered: committed, not a 504
    body = r.json()
    assert body["accepted"] and body["ack"] == "live packet" and why in body["rejected"]
    ack = ws.wait_for(of_type("ack", command="SEND_PACKAGE"))
    assert why in ack["rejected"]  # what the dashboard shows
    assert why in ws.wait_for(of_type("rejected", text=reply))["reason"]


def _store_bad_missions(db: Path) -> None:
    """Missions as an older station stored them: a NaN, an Infinity and 1e999 in SQLite."""
    store = Store(db)
    good = [(1.0 + i, RECORD.format(t=f"{5.0 * i}", d="0.5", seq=i + 1)) for i in range(3)]
    store.add_mission(
        started_at=1.0,
        complete=True,
        records=good,
        predescent=None,
        predescent_live=None,
        predescent_live_at=None,
        port=None,
    )
    bad = [
        (1.0, RECORD.format(t="NaN", d="0.5", seq=1)),
        (2.0, RECORD.format(t="5.0", d="Infinity", seq=2)),
        (3.0, RECORD.format(t="10.0", d="1e999", seq=3)),
    ]
    store.add_mission(
        started_at=2.0,
        complete=True,
        records=bad,
        predescent='{"type":"pre_descent","time_s":NaN}',
        predescent_live=None,
        predescent_live_at=None,
        port=None,
    )
    store.close()
    raw = sqlite3.connect(db).execute("SELECT raw FROM records WHERE mission_id = 2").fetchall()
    assert "NaN" in raw[0][0]  # it really is in SQLite


def test_one_bad_stored_mission_never_breaks_the_list_across_restarts(tmp_path: Path, espb: FakeEspb) -> None:
    db = tmp_path / "station.sqlite3"
    _store_bad_missions(db)
    for _ in range(2):  # and again after a restart
        with run_station(make_settings(tmp_path, espb.url, db_path=db)) as st:
            listed = st.http.get("/missions")
            assert listed.status_code == 200, listed.text
            assert [m["id"] for m in listed.json()] == [1, 2]
            for path in ("/missions/2", "/missions/2/verdict", "/missions/2.csv", "/missions/2.json"):
                r = st.http.get(path)
                assert r.status_code == 200, (path, r.text)
            recs = st.http.get("/missions/2").json()["records"]
            assert recs[0]["packet"]["time_s"] is None and recs[1]["packet"]["depth_m"] is None
            assert recs[2]["packet"]["depth_m"] is None
            assert st.http.get("/missions/2").json()["predescent"]["time_s"] is None
            csv_text = st.http.get("/missions/2.csv").text
            assert "nan" not in csv_text.lower() and "inf" not in csv_text.lower()
            _strict(st.http.get("/missions/2.json").text)


# ---- 6. limits -----------------------------------------------------------------------------------------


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


def test_csv_header_cells_are_neutralised_like_data_cells() -> None:
    raw = '{"company_number":"EX01","=HYPERLINK(\\"http://x\\")":"=1+1","-1+cmd":-0.5}'
    header, row = mission_csv([{"raw": raw}]).splitlines()[:2]
    assert "'=HYPERLINK" in header and ",'-1+cmd" in header
    assert "'=1+1" in row and "-0.5" in row


def test_text_parameters_are_matched_whole() -> None:
    with pytest.raises(ParamError):
        command_line(COMMANDS_BY_NAME["COMPANY_SET"], {"company": "EX01\n"})
    assert command_line(COMMANDS_BY_NAME["COMPANY_SET"], {"company": "EX01"}) == "COMPANY_SET EX01"


def test_the_journal_orders_a_command_before_its_ack(
    tmp_path: Path, espb: FakeEspb, monkeypatch: pytest.MonkeyPatch
) -> None:
    # ESPB answers while the station is still in flush(): the ACK is read before the write returns.
    real_open = serial_link.SerialLink._open

    def slow_flush_open(self: Any, port: str) -> Any:
        s = real_open(self, port)
        flush = s.flush

        def slow() -> None:
            flush()
            time.sleep(0.15)

        s.flush = slow
        return s

    monkeypatch.setattr(serial_link.SerialLink, "_open", slow_flush_open)
    with run_station(make_settings(tmp_path, espb.url, status_poll_s=3600)) as st:
        st.wait_status(lambda b: b["serial"]["connected"])
        for _ in range(3):
            assert st.http.post("/commands/DEBUG").status_code == 200
        journal = st.http.get("/journal", params={"limit": 5000}).json()
    texts = [j["text"] for j in journal if j["text"] in ("DEBUG", "DEBUG_MODE_RECVD")]
    assert texts == ["DEBUG", "DEBUG_MODE_RECVD"] * 3


# ---- 7. /docs offline ----------------------------------------------------------------------------------


def test_docs_use_only_the_stations_own_swagger_ui_files(station: RunningStation) -> None:
    r = httpx.get(station.base + "/docs", timeout=5)
    assert r.status_code == 200
    html = r.text
    assert "cdn" not in html.lower() and "https://" not in html and "http://" not in html
    assets = re.findall(r"""(?:src|href)=['"]([^'"]+)['"]""", html)
    assert any(a.endswith("swagger-ui-bundle.js") for a in assets)
    assert any(a.endswith("swagger-ui.css") for a in assets)
    for a in assets:
        assert a.startswith("/"), a
        assert httpx.get(station.base + a, timeout=5).status_code == 200, a
    assert "script-src 'self' 'sha256-" in r.headers["content-security-policy"]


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


# ---- review of c6a8783 ---------------------------------------------------------------------------------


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
        assert _raw_get(port, "/api/v1/status", foreign)[0] == 403  # nor named as the Host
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


def test_watchers_reading_while_lines_are_journaled_never_fail_nor_lose_a_line(
    station: RunningStation, espb: FakeEspb
) -> None:
    # FastAPI runs the missions/journal routes in its threadpool while the event loop journals lines:
    # the same SQLite connection from two threads at once.
    stop = time.monotonic() + 3.0
    codes: dict[int | str, int] = {}
    lock = threading.Lock()

    def watch() -> None:
        with httpx.Client(base_url=station.base + "/api/v1", timeout=10) as c:
            while time.monotonic() < stop:
                for path in ("/journal?limit=1&after_id=999999999", "/missions", "/journal?limit=50"):
                    try:
                        code: int | str = c.get(path).status_code
                    except httpx.HTTPError as exc:
                        code = type(exc).__name__
                    with lock:
                        codes[code] = codes.get(code, 0) + 1

    watchers = [threading.Thread(target=watch) for _ in range(6)]
    for t in watchers:
        t.start()
    sent = 0
    while time.monotonic() < stop:
        for _ in range(20):
            espb.send(f"# spray {sent}")
            sent += 1
        time.sleep(0.01)
    for t in watchers:
        t.join()
    assert set(codes) == {200}, codes
    espb.send("# spray end")
    deadline = time.monotonic() + 10
    while True:
        rows = station.http.get("/journal", params={"limit": 5000, "after_id": 0}).json()
        texts = [j["text"] for j in rows if j["text"].startswith("# spray")]
        after = [j for j in rows if j["text"] == "# spray end"]
        if after or time.monotonic() > deadline:
            break
        time.sleep(0.1)
    db_count = (
        sqlite3.connect(station.settings.db_path)
        .execute("SELECT COUNT(*) FROM journal WHERE text LIKE '# spray %' AND text != '# spray end'")
        .fetchone()[0]
    )
    assert db_count == sent, (db_count, sent, len(texts))


def test_a_failed_journal_flush_keeps_its_lines(tmp_path: Path) -> None:
    store = Store(tmp_path / "s.sqlite3")
    store.journal(1.0, "rx", "# one")
    store.journal(2.0, "rx", "# two")
    real_tx = store._tx

    def failing() -> Any:
        raise sqlite3.OperationalError("cannot start a transaction within a transaction")

    store._tx = failing  # type: ignore[method-assign]
    with pytest.raises(sqlite3.OperationalError):
        store.flush()
    store._tx = real_tx  # type: ignore[method-assign]
    store.journal(3.0, "rx", "# three")
    assert [j["text"] for j in store.journal_lines()] == ["# one", "# two", "# three"]
    store.close()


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
            time.sleep(0.3)
            r = httpx.get(remote + "/status", timeout=5)
            assert r.status_code == 429 and "at most 3 in flight" in r.json()["detail"]
            assert r.headers["retry-after"] == "1" and r.headers["x-frame-options"] == "DENY"
            # The token holder on the same computer and the station's own computer are not throttled.
            right = {"Authorization": f"Bearer {TOKEN}"}
            assert httpx.get(remote + "/status", headers=right, timeout=5).status_code == 200
            assert st.http.post("/commands/STOP").status_code == 200
        finally:
            for s in held:
                s.close()
        time.sleep(0.3)
        assert httpx.get(remote + "/status", timeout=5).status_code == 200  # the slots are free again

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


def test_a_text_parameter_is_matched_whole_by_the_request_model(
    station: RunningStation, espb: FakeEspb
) -> None:
    start = len(espb.received)
    for bad in ("EX 01", "EX01!", "x;GO"):
        r = station.http.post("/commands/COMPANY_SET", json={"params": {"company": bad}})
        assert r.status_code == 422, (bad, r.text)
        out = r.json()
        assert out["errors"] and out["errors"][0]["loc"][-1] == "company"  # the request model's error
    pattern = httpx.get(station.base + "/openapi.json", timeout=5).json()["components"]["schemas"][
        "CompanySetParams"
    ]["properties"]["company"]["pattern"]
    assert pattern.startswith("^") and pattern.endswith("$")
    time.sleep(0.1)
    assert not any(line.startswith("COMPANY_SET") for line in espb.received[start:])


def test_a_500_carries_the_security_headers(station: RunningStation, monkeypatch: pytest.MonkeyPatch) -> None:
    def broken() -> None:
        raise RuntimeError("a bug in a route")

    monkeypatch.setattr(station.station.store, "missions", broken)
    r = httpx.get(station.base + "/api/v1/missions", timeout=5)
    assert r.status_code == 500
    assert r.headers["x-frame-options"] == "DENY" and r.headers["x-content-type-options"] == "nosniff"
    assert "frame-ancestors 'none'" in r.headers["content-security-policy"]
    assert r.headers["referrer-policy"] == "no-referrer"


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


def test_a_line_the_parser_chokes_on_is_journaled_and_the_batch_goes_on(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher, monkeypatch: pytest.MonkeyPatch
) -> None:
    from float_station import station as station_module

    real = station_module.parse_line

    def choking(text: str, ts: float) -> Any:
        if text == "# poison":
            raise ValueError("a parser bug")
        return real(text, ts)

    monkeypatch.setattr(station_module, "parse_line", choking)
    espb.send("# poison")
    espb.send("# after the poison")
    ws.wait_for(of_type("log", text="# after the poison"))
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    row = next(j for j in journal if j["text"] == "# poison")
    assert "could not parse" in row["note"]


def test_a_refused_websocket_handshake_carries_the_security_headers(station: RunningStation) -> None:
    with pytest.raises(InvalidStatus) as refused:
        connect(station.ws_url, additional_headers={"Origin": "http://evil.example"}, open_timeout=5)
    response = refused.value.response
    assert response.status_code == 403
    assert response.headers["X-Frame-Options"] == "DENY"
    assert response.headers["X-Content-Type-Options"] == "nosniff"
    assert b"not this station's" in response.body
