"""WebSocket /api/v1/ws: the snapshot first, then typed events for every line both ways."""

from __future__ import annotations

from fake_espb import FakeEspb
from harness import RunningStation, WsWatcher, of_type


def test_new_client_gets_the_current_state_first(station: RunningStation, espb: FakeEspb) -> None:
    espb.battery_mv = 12321
    station.wait_status(lambda b: b["bridge"]["battery_mv"] == 12321)
    w = WsWatcher(station.ws_url)
    try:
        first = w.wait_for(lambda e: True)
        assert first["type"] == "snapshot"
        assert first["bridge"]["battery_mv"] == 12321 and first["serial"]["connected"] is True
        assert set(first) >= {"bridge", "serial", "command", "consistency", "ts"}
    finally:
        w.close()


def test_every_line_is_pushed_as_typed_events(station: RunningStation, espb: FakeEspb, ws: WsWatcher) -> None:
    station.http.post("/commands/DEBUG")
    ws.wait_for(of_type("line", direction="tx", text="DEBUG"))
    ws.wait_for(of_type("line", direction="rx", text="DEBUG_MODE_RECVD"))
    ws.wait_for(of_type("command", command="DEBUG", phase="awaiting_ack"))
    ws.wait_for(of_type("command", command="DEBUG", phase="executing"))
    espb.send("# homing:complete pos=0")
    espb.send("ERR bad_line - line too long")
    espb.send("ESPB initialized successfully")
    assert ws.wait_for(of_type("log", text="# homing:complete pos=0"))["known"] is True
    ws.wait_for(of_type("error", text="ERR bad_line - line too long", result="bad_line"))
    assert ws.wait_for(of_type("log", text="ESPB initialized successfully"))["known"] is False
    # Each STATUS reply is pushed with its line as ESPB sent it. One polled while DEBUG ran says
    # EXECUTING_CMD; once DEBUG is done the scripted ESPB's line stays the same, and a poll brings it.
    ws.wait_for(of_type("command", command="DEBUG", phase="done"))
    now = espb.status_line()
    status = ws.wait_for(lambda e: e["type"] == "status" and e["bridge"]["line"] == now)
    assert status["bridge"]["state"] == now.split(" | ")[0] == "CONNECTED"
    assert all("ts" in e for e in ws.events)


def test_unsolicited_ack_is_marked(station: RunningStation, espb: FakeEspb, ws: WsWatcher) -> None:
    espb.send("SWITCH_AM_RECVD")
    ev = ws.wait_for(of_type("ack", ack="SWITCH_AM_RECVD"))
    assert ev["unsolicited"] is True and ev["command"] == "SWITCH_AUTO_MODE"


def test_many_clients_all_receive_each_event(station: RunningStation, espb: FakeEspb) -> None:
    clients = [WsWatcher(station.ws_url) for _ in range(20)]
    try:
        for c in clients:
            c.wait_for(of_type("snapshot"))
        espb.send("# ping all")
        for c in clients:
            c.wait_for(of_type("log", text="# ping all"))
    finally:
        for c in clients:
            c.close()


def test_a_replayed_predescent_record_after_its_download_is_no_new_mission(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    # A flash-log record (it has "kind") that arrives after its download ended, e.g. cut by a replug:
    # journaled, but not taken for the live pre-descent packet of a mission nobody commanded.
    espb.send('{"company_number":"EX01","profile_id":0,"kind":"pre_descent","seq":1,"phase":"deployed"}')
    espb.send("# after the record")
    ws.wait_for(of_type("log", text="# after the record"))
    assert station.status()["consistency"]["consistent"] is True
    # The live one (sent at GO, "type") still counts as a mission this station did not send.
    espb.send('{"type":"pre_descent","company_number":"EX01","time_s":0.0,"seq":1}')
    espb.send("# after the live packet")
    ws.wait_for(of_type("log", text="# after the live packet"))
    assert "did not send" in (station.status()["consistency"]["reason"] or "")
