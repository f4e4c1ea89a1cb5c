"""ESP32 core log lines on ESPB's protocol line. ESPB is built with the core's log off
(platformio.ini: -DCORE_DEBUG_LEVEL=0), but a board flashed with logging on, or a core that prints
regardless (a panic, a driver error), puts `[   123][I][esp32-hal.c:42] message` lines between the
replies. The station journals each as a log line and never takes one for a reply, even when its
message contains reply text (an ACK, ERR, a status line, a JSON packet or a busy notice)."""

from __future__ import annotations

import crafted
import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, of_type

from float_station import protocol as p

CORE_LOG_LINES = [
    "[   123][I][esp32-hal.c:42] message",
    "[  5120][E][esp32-hal-i2c.c:123] i2cRead(): ERR timeout",
    "[  5121][W][WiFiGeneric.cpp:952] _eventCallback(): GO_RECVD",
    "[  5122][D][esp32-hal-uart.c:9] EXECUTING_CMD | AUTO_MODE_YES | CONN_LOST | BATTERY: 1 | RSSI: -1",
    '[  5123][V][esp32-hal-misc.c:7] {"company_number":"EX01","profile_id":1,"depth_m":9.99}',
    "[  5124][I][esp32-hal.c:42] # busy: ignored GO while booting",
    "[  5125][E][esp32-hal.c:42] STOP_DATA",
]


@pytest.mark.parametrize("line", CORE_LOG_LINES)
def test_a_core_log_line_is_an_unknown_log_line(line: str) -> None:
    ev = p.parse_line(line, 1.0)
    assert isinstance(ev, p.LogLine) and not ev.known and ev.text == line


def _rx_journal(station: RunningStation) -> list[str]:
    lines = station.http.get("/journal", params={"limit": 5000}).json()
    return [x["text"] for x in lines if x["direction"] == "rx"]


def test_core_log_lines_before_the_ack_are_journaled_and_not_taken_for_it(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.behaviour["GO"] = Behaviour(ack=CORE_LOG_LINES[0], lines=[*CORE_LOG_LINES[1:], "GO_RECVD"])
    r = station.http.post("/commands/GO")
    assert r.status_code == 200, r.text
    assert r.json()["ack"] == "GO_RECVD"  # the real ACK, not the log line that mentions it
    for line in CORE_LOG_LINES:
        assert ws.wait_for(of_type("log", text=line))["known"] is False
    station.wait_status(lambda b: b["command"] is None)
    rx = _rx_journal(station)
    assert all(line in rx for line in CORE_LOG_LINES)
    # the status-looking line never became ESPB's state (battery 1 mV, link lost)
    bridge = station.status()["bridge"]
    assert bridge["battery_mv"] == espb.battery_mv and bridge["link"] == "CONN_OK"


def test_a_core_log_line_alone_does_not_acknowledge_a_command(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.behaviour["GO"] = Behaviour(ack="[  5121][W][WiFiGeneric.cpp:952] GO_RECVD", idle=None)
    r = station.http.post("/commands/GO")
    assert r.status_code == 504, r.text  # no acceptance reply within the ACK timeout
    assert station.status()["last_command"]["failure"] == "timeout"


def test_core_log_lines_inside_a_download_are_not_records(station: RunningStation, espb: FakeEspb) -> None:
    mission = crafted.mission()
    espb.records = [mission[0], CORE_LOG_LINES[4], *mission[1:10], CORE_LOG_LINES[6], *mission[10:]]
    r = station.http.post("/missions/download", params={"timeout_s": 30})
    assert r.status_code == 200, r.text
    m = r.json()
    assert m["complete"] and m["record_count"] == len(mission) and m["mate_pass"] is True
    detail = station.http.get(f"/missions/{m['id']}").json()
    assert all(rec.get("depth_m") != 9.99 for rec in detail["records"])
    rx = _rx_journal(station)
    assert CORE_LOG_LINES[4] in rx and CORE_LOG_LINES[6] in rx
