"""UTC without asking: the station sends TIME_SYNC itself when it finds the float idle after a
(re)connect and before GO; a setting turns it off; an operator's command is never refused because of it."""

from __future__ import annotations

import asyncio
import concurrent.futures
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, make_settings, run_station

from float_station.clock_sync import ClockSync


@pytest.fixture
def synced(tmp_path: Path, espb: FakeEspb) -> Iterator[RunningStation]:
    with run_station(make_settings(tmp_path, espb.url, time_sync=True)) as st:
        yield st


def _syncs(espb: FakeEspb) -> list[int]:
    return [int(line.split()[1]) for line in espb.received if line.startswith("TIME_SYNC ")]


def test_the_float_found_idle_after_connecting_gets_this_computers_utc(
    synced: RunningStation, espb: FakeEspb
) -> None:
    before = time.time() * 1000
    line = espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5)
    assert abs(int(line.split()[1]) - before) < 5000, "this computer's clock, in ms"
    body = synced.wait_status(lambda b: (b["clock_sync"]["last"] or {}).get("ok") is True)
    assert body["clock_sync"]["needed"] is False
    journal = synced.http.get("/journal", params={"limit": 5000}).json()
    assert any(j["direction"] == "tx" and j["text"] == line for j in journal), "journaled as sent"
    # idle polls go on: one sync per (re)connect, not one per poll
    for _ in range(2):
        espb.wait_received(lambda x: x == "STATUS", timeout=10, start=len(espb.received))
    assert len(_syncs(espb)) == 1


def test_go_is_preceded_by_a_fresh_time_sync(synced: RunningStation, espb: FakeEspb) -> None:
    espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5)
    synced.wait_status(lambda b: b["command"] is None and b["clock_sync"]["last"] is not None)
    start = len(espb.received)
    r = synced.http.post("/commands/GO")
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD", r.text
    sent = [x.split()[0] for x in espb.received[start:] if x != "STATUS"]
    # CONFIG_GET: the station holds no copy of the float's profile yet, so it reads it first.
    assert sent[:3] == ["CONFIG_GET", "TIME_SYNC", "GO"]


def test_a_reconnect_syncs_again(synced: RunningStation, espb: FakeEspb) -> None:
    espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5)
    espb.conn = "CONN_LOST"  # the float link drops (e.g. the float rebooted), then comes back
    synced.wait_status(lambda b: b["bridge"]["link"] == "CONN_LOST")
    espb.conn = "CONN_OK"
    start = len(espb.received)
    espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5, start=start)


def test_a_reconnect_while_the_sync_is_in_flight_still_asks_for_its_own() -> None:
    """CI once saw the second sync never sent: the link dropped and came back while the first was
    awaiting its ACK, and that first sync's success then cleared what the reconnect had asked for.
    On a loop of its own in a thread of its own: a worker's main thread may hold the browser suite's."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        pool.submit(asyncio.run, _reconnect_while_in_flight()).result(timeout=30)


async def _reconnect_while_in_flight() -> None:
    now = [1000.0]
    answered = asyncio.Event()
    acks: list[int] = []

    async def send(unix_ms: int) -> dict[str, Any]:
        await answered.wait()
        acks.append(unix_ms)
        clock.synced(unix_ms, sent_at=unix_ms / 1000)  # as the station's command path reports it
        return {}

    clock = ClockSync(True, send, lambda e: None, clock=lambda: now[0])
    clock.float_idle()  # found idle after connecting: the sync starts
    await asyncio.sleep(0)
    now[0] += 1.0
    clock.reconnected()  # meanwhile the float link dropped and came back (the float may have rebooted)
    now[0] += 1.0
    answered.set()
    await clock.settled()
    assert acks == [1_000_000] and clock.last is not None and clock.last["ok"] is True
    assert clock.needed is True, "the sync sent before the reconnect does not answer it"
    clock.float_idle()  # the float found idle again: the reconnect's own sync
    await clock.settled()
    assert acks == [1_000_000, 1_002_000] and clock.needed is False


def test_a_command_sent_during_the_stations_own_sync_waits_instead_of_409(
    tmp_path: Path, espb: FakeEspb
) -> None:
    espb.behaviour["TIME_SYNC"] = Behaviour(ack_delay_s=0.4, exec_s=0.1)
    with run_station(make_settings(tmp_path, espb.url, time_sync=True)) as st:
        espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5)
        r = st.http.post("/commands/HOME_MOTOR")
        assert r.status_code == 200, r.text
        assert r.json()["ack"] == "HOME_RECVD"


def test_a_failed_sync_never_blocks_go(synced: RunningStation, espb: FakeEspb, tmp_path: Path) -> None:
    espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5)
    synced.wait_status(lambda b: b["command"] is None and b["clock_sync"]["last"] is not None)
    espb.behaviour["TIME_SYNC"] = Behaviour(ack="ERR refused TIME_SYNC refused for this test")
    ws = WsWatcher(synced.ws_url)
    try:
        r = synced.http.post("/commands/GO")
        assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD", r.text
        warn = ws.wait_for(lambda e: e["type"] == "log" and "TIME_SYNC before GO failed" in e["text"])
        assert "float time" in warn["text"]
    finally:
        ws.close()


def test_turned_off_it_sends_no_time_sync(station: RunningStation, espb: FakeEspb) -> None:
    assert station.status()["clock_sync"]["enabled"] is False
    assert station.http.post("/commands/GO").status_code == 200
    espb.wait_received(lambda x: x == "GO")  # a TIME_SYNC would have gone before it
    assert _syncs(espb) == []


def test_the_cli_flag_turns_it_off() -> None:
    from float_station.cli import _parser

    assert _parser().parse_args(["serve"]).time_sync is True
    assert _parser().parse_args(["serve", "--no-time-sync"]).time_sync is False
