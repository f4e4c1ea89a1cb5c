"""Issue 22, the command path: STOP waits for nothing (not the thread pool other work uses, not the
station's own TIME_SYNC), and a late ACK of an earlier command never fails the next one. Against the
real station (uvicorn) and the scripted ESPB over TCP."""

from __future__ import annotations

import asyncio
import threading
import time
from pathlib import Path

from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, make_settings, run_station, watching


def _fill_default_pool(station: RunningStation, seconds: float, jobs: int = 64) -> None:
    """Occupies the station loop's default thread pool, as replay rebuilds and fits once did."""
    loop = station.station.link._loop

    def occupy() -> None:
        for _ in range(jobs):
            loop.run_in_executor(None, time.sleep, seconds)

    loop.call_soon_threadsafe(occupy)
    time.sleep(0.1)


def test_stop_is_written_while_the_default_thread_pool_is_full(
    station: RunningStation, espb: FakeEspb
) -> None:
    _fill_default_pool(station, seconds=8.0)
    t0 = time.monotonic()
    r = station.http.post("/commands/STOP")
    took = time.monotonic() - t0
    assert r.status_code == 200 and r.json()["ack"] == "STOP_RECVD", r.text
    assert took < 3.0, f"STOP waited {took:.1f} s behind the thread pool"


def test_stop_preempts_the_stations_own_time_sync_awaiting_its_ack(tmp_path: Path, espb: FakeEspb) -> None:
    espb.next_behaviours["TIME_SYNC"] = [Behaviour(ack_delay_s=1.5)]
    with run_station(make_settings(tmp_path, espb.url, time_sync=True, ack_timeout_s=2.5)) as st:
        espb.wait_received(lambda x: x.startswith("TIME_SYNC "), timeout=5)
        r = st.http.post("/commands/STOP")
        assert r.status_code == 200 and r.json()["ack"] == "STOP_RECVD", r.text
        sent = [x.split()[0] for x in espb.received if x != "STATUS"]
        assert sent[:2] == ["TIME_SYNC", "STOP"]
        # TIME_SYNC's ACK arriving after STOP's is late, not a failure of anything.
        st.wait_status(lambda b: b["command"] is None, timeout=5)
        assert st.status()["last_command"]["name"] == "STOP"


def test_a_late_ack_of_a_timed_out_command_never_fails_the_next(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.next_behaviours["HOME_MOTOR"] = [Behaviour(ack_delay_s=0.9, exec_s=0.05)]
    with watching(station) as ws:
        r = station.http.post("/commands/HOME_MOTOR")
        assert r.status_code == 504, r.text  # 0.6 s timeout in the harness
        espb.behaviour["GO"] = Behaviour(exec_s=0.2)  # its ACK queued behind the late one
        r = station.http.post("/commands/GO")
        assert r.status_code == 200, r.text
        assert r.json()["ack"] == "GO_RECVD"
        ws.wait_for(lambda e: e["type"] == "log" and "late HOME_RECVD" in e["text"], timeout=5)


def test_a_late_time_sync_ack_never_fails_the_operators_next_command(tmp_path: Path, espb: FakeEspb) -> None:
    espb.next_behaviours["TIME_SYNC"] = [Behaviour(ack_delay_s=2.0, exec_s=0.05)]
    with run_station(make_settings(tmp_path, espb.url, time_sync=True, ack_timeout_s=1.5)) as st:
        st.wait_status(lambda b: (b["clock_sync"]["last"] or {}).get("ok") is False, timeout=8)
        r = st.http.post("/commands/HOME_MOTOR")  # TIME_SYNC_RECVD arrives while it awaits HOME_RECVD
        assert r.status_code == 200, r.text
        assert r.json()["ack"] == "HOME_RECVD"


def test_a_second_stop_while_the_first_winds_down_is_sent_not_refused(tmp_path: Path, espb: FakeEspb) -> None:
    # The float acknowledged the first STOP but reports idle only 2 s later (the syringe stopping):
    # pressing STOP again meanwhile answered 409 "STOP is executing"; now it is sent again. (The
    # scripted ESPB answers in order, so the second ACK follows the first STOP's idle line.)
    espb.next_behaviours["STOP"] = [Behaviour(exec_s=2.0)]
    with run_station(make_settings(tmp_path, espb.url, ack_timeout_s=5.0)) as station:
        station.wait_linked()
        first = station.http.post("/commands/STOP")
        assert first.status_code == 200 and first.json()["ack"] == "STOP_RECVD", first.text
        assert station.status()["command"]["name"] == "STOP"  # still winding down
        second = station.http.post("/commands/STOP")
        assert second.status_code == 200 and second.json()["ack"] == "STOP_RECVD", second.text
        assert [x for x in espb.received if x == "STOP"] == ["STOP", "STOP"]
        station.wait_status(lambda b: b["command"] is None, timeout=5)


def test_stop_jumps_the_queue_of_lines_waiting_to_be_written() -> None:
    """The writer's order: STOP before the operator's lines before the station's own."""
    from float_station.serial_writer import Priority, SerialWriter

    written: list[str] = []
    gate = threading.Event()

    def write(text: str) -> float:
        gate.wait(5)
        written.append(text)
        return time.time()

    async def run() -> None:
        w = SerialWriter(asyncio.get_running_loop(), write)
        futs = [w.submit("STATUS", Priority.AUTO)]
        await asyncio.sleep(0.05)  # the writer holds the first line
        futs += [
            w.submit("STATUS", Priority.AUTO),
            w.submit("STATUS", Priority.AUTO),  # shares the queued poll
            w.submit("DEBUG", Priority.OPERATOR),
            w.submit("STOP", Priority.STOP),
        ]
        gate.set()
        await asyncio.gather(*futs)
        w.stop()

    # On a thread of its own: under make test the browser suite's Playwright may already run a loop
    # in this thread, where asyncio.run refuses to start.
    worker = threading.Thread(target=asyncio.run, args=(run(),))
    worker.start()
    worker.join(10)
    assert written == ["STATUS", "STOP", "DEBUG", "STATUS"]


def test_a_get_never_writes_to_espb_and_the_refresh_is_a_post(
    station: RunningStation, espb: FakeEspb
) -> None:
    """Item 9: a cross-site <img src=".../status?refresh=true"> (a GET, no Origin header) wrote STATUS."""
    station.station.settings.status_poll_s = 3600.0  # no poll of the station's own meanwhile
    time.sleep(0.4)
    start = len(espb.received)
    r = station.http.get("/status", params={"refresh": "true"})
    assert r.status_code == 405 and "POST /api/v1/status/refresh" in r.json()["detail"]
    time.sleep(0.3)
    assert [x for x in espb.received[start:] if x == "STATUS"] == []
    foreign = station.http.post("/status/refresh", headers={"Origin": "http://evil.example"})
    assert foreign.status_code == 403
    r = station.http.post("/status/refresh")
    assert r.status_code == 200 and r.json()["bridge"]["line"] == espb.status_line()
