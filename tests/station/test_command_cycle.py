"""The command cycle rules from the Control Station's side, against a scripted ESPB over real TCP."""

from __future__ import annotations

import threading

import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, of_type


def test_go_is_accepted_executes_and_ends_on_float_idle(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.behaviour["GO"] = Behaviour(exec_s=0.3, idle="FLOAT_IDLE_W_DATA")
    r = station.http.post("/commands/GO")
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["ack"] == "GO_RECVD" and body["accepted"] and body["phase"] == "executing"
    assert body["line"] == "GO"
    espb.wait_received(lambda line: line == "GO")
    ack = ws.wait_for(of_type("ack", command="GO", ack="GO_RECVD"))
    done = ws.wait_for(of_type("command", command="GO", phase="done"), start=ws.index_of(ack))
    idle = ws.wait_for(of_type("idle", text="FLOAT_IDLE_W_DATA"))
    assert idle["has_data"] is True
    assert ws.index_of(idle) < ws.index_of(done)
    st = station.status()
    assert st["command"] is None and st["last_command"]["phase"] == "done"
    assert st["float_idle"] == "FLOAT_IDLE_W_DATA"


def test_second_command_while_executing_is_409_naming_the_first(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.behaviour["GO"] = Behaviour(exec_s=30, idle=None)
    assert station.http.post("/commands/GO").status_code == 200
    r = station.http.post("/commands/BALANCE")
    assert r.status_code == 409
    assert "GO is executing" in r.json()["detail"] and "FLOAT_IDLE" in r.json()["detail"]
    assert "BALANCE" not in espb.received


def test_command_while_awaiting_ack_is_409(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["HOME_MOTOR"] = Behaviour(ack_delay_s=0.4)
    results: dict[str, int] = {}
    t = threading.Thread(
        target=lambda: results.update(home=station.http.post("/commands/HOME_MOTOR").status_code)
    )
    t.start()
    espb.wait_received(lambda line: line == "HOME_MOTOR")
    r = station.http.post("/commands/GO")
    t.join()
    assert r.status_code == 409
    assert "HOME_MOTOR is awaiting its acceptance reply (HOME_RECVD)" in r.json()["detail"]
    assert results["home"] == 200


def test_stop_is_allowed_while_a_command_executes(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.behaviour["GO"] = Behaviour(exec_s=30, idle=None)
    assert station.http.post("/commands/GO").status_code == 200
    r = station.http.post("/commands/STOP")
    assert r.status_code == 200 and r.json()["ack"] == "STOP_RECVD"
    ws.wait_for(
        lambda e: (
            e.get("type") == "command" and e["command"] == "GO" and e.get("reason") == "interrupted by STOP"
        )
    )
    ws.wait_for(of_type("command", command="STOP", phase="done"))
    assert station.status()["command"] is None


def test_no_ack_in_time_is_504_failed_and_not_committed(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.behaviour["BALANCE"] = Behaviour(ack=None)
    r = station.http.post("/commands/BALANCE")
    assert r.status_code == 504
    detail = r.json()["detail"]
    assert "no CMD3_RECVD within 0.6 s" in detail and "not committed" in detail
    assert r.json()["command"]["phase"] == "failed"
    ws.wait_for(of_type("command", command="BALANCE", phase="failed"))
    st = station.status()
    assert st["command"] is None and st["last_command"]["failure"] == "timeout"
    # The cycle is free again: the next command goes out.
    assert station.http.post("/commands/DEBUG").status_code == 200


def test_wrong_ack_is_502_and_not_committed(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["CLEAR_SD"] = Behaviour(ack="CMD3_RECVD")
    r = station.http.post("/commands/CLEAR_SD")
    assert r.status_code == 502
    assert "wrong ACK: expected CMD4_RECVD, got CMD3_RECVD" in r.json()["detail"]
    assert station.status()["command"] is None


def test_err_line_is_502_with_espb_text(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["GO"] = Behaviour(ack="ERR bad_line GO takes no parameters")
    r = station.http.post("/commands/GO")
    assert r.status_code == 502
    assert "ERR bad_line GO takes no parameters" in r.json()["detail"]
    assert station.status()["last_command"]["failure"] == "bad_line"


@pytest.mark.parametrize(
    ("err", "status", "failure"),
    [
        (
            "ERR refused GO emergency stop latched (remote stop); send HOME_MOTOR first",
            409,
            "refused",
        ),
        ("ERR not_delivered GO not delivered to the float", 504, "not_delivered"),
        ("ERR bridge_busy GO bridge queue full, the line was dropped", 503, "bridge_busy"),
    ],
)
def test_err_kinds_map_to_their_status(
    station: RunningStation, espb: FakeEspb, err: str, status: int, failure: str
) -> None:
    espb.behaviour["GO"] = Behaviour(ack=err, idle=None)
    r = station.http.post("/commands/GO")
    assert r.status_code == status and err in r.json()["detail"]
    assert station.status()["last_command"]["failure"] == failure


def test_send_package_live_packet_is_the_acceptance(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    r = station.http.post("/commands/SEND_PACKAGE")
    assert r.status_code == 200 and r.json()["ack"] == "live packet"
    pkt = ws.wait_for(of_type("packet", kind="live"))
    assert pkt["packet"]["phase"] == "live"


def test_unknown_command_is_404_listing_valid_names(station: RunningStation) -> None:
    r = station.http.post("/commands/FLY")
    assert r.status_code == 404
    assert (
        "'FLY'" in r.json()["detail"]
        and "GO" in r.json()["detail"]
        and "SURFACE_OFFSET" in r.json()["detail"]
    )


def test_status_is_polled_on_the_configured_period(station: RunningStation, espb: FakeEspb) -> None:
    first = len([x for x in espb.received if x == "STATUS"])
    n = len(espb.received)
    espb.wait_received(lambda line: line == "STATUS", start=n)
    n = len(espb.received)
    espb.wait_received(lambda line: line == "STATUS", start=n, timeout=2)
    assert len([x for x in espb.received if x == "STATUS"]) >= first + 2


def test_conn_lost_is_surfaced(station: RunningStation, espb: FakeEspb, ws: WsWatcher) -> None:
    espb.state, espb.conn = "EXECUTING_CMD", "CONN_LOST"
    ev = ws.wait_for(lambda e: e["type"] == "status" and e["bridge"]["link"] == "CONN_LOST")
    assert ev["bridge"]["state"] == "EXECUTING_CMD"
    st = station.wait_status(lambda b: b["bridge"]["link"] == "CONN_LOST")
    assert st["consistency"]["consistent"] is False and "CONN_LOST" in st["consistency"]["reason"]


def test_auto_mode_inconsistency_is_detected_and_shown(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    # The seed's warning: an auto-committed profile cannot deliver its ACK, ESPB keeps showing idle.
    espb.state, espb.auto_mode, espb.conn = "CONNECTED", True, "CONN_LOST"
    ev = ws.wait_for(lambda e: e["type"] == "consistency" and e["auto_mode_risk"])
    assert "Auto Mode is on" in ev["reason"] and "stale" in ev["reason"]
    st = station.wait_status(lambda b: b["consistency"]["auto_mode_risk"])
    assert st["bridge"]["auto_mode"] is True
    # Consistency returns with the float's heartbeat at the surface.
    espb.conn = "CONN_OK"
    espb.send("FLOAT_IDLE_W_DATA")
    ws.wait_for(lambda e: e["type"] == "consistency" and e["consistent"])


def test_float_activity_the_station_did_not_send_is_flagged(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.send(
        '{"company_number":"EX01","profile_id":0,"time_s":0.00,"pressure_kpa":102.50,"depth_m":0.10,"phase":"deployed","sensor_depth_m":0.12}'
    )
    ev = ws.wait_for(lambda e: e["type"] == "consistency" and not e["consistent"])
    assert "did not send" in ev["reason"]


def test_refresh_status_sends_status_and_returns_the_reply(station: RunningStation, espb: FakeEspb) -> None:
    espb.battery_mv = 11800
    r = station.http.post("/status/refresh")
    assert r.status_code == 200
    assert r.json()["bridge"]["battery_mv"] == 11800
    assert r.json()["bridge"]["line"] == espb.status_line()


def test_refresh_status_without_reply_is_504(station: RunningStation, espb: FakeEspb) -> None:
    espb.answer_status = False
    r = station.http.post("/status/refresh")
    assert r.status_code == 504 and "no STATUS reply" in r.json()["detail"]


def test_bad_query_is_422(station: RunningStation) -> None:
    r = station.http.get("/status", params={"refresh": "perhaps"})
    assert r.status_code == 422 and "refresh" in r.json()["detail"]


def test_float_busy_signal_fails_at_once_with_409(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["GO"] = Behaviour(
        ack="# busy: ignored GO while booting", lines=["SIG busy cmd=GO state=booting"], idle=None
    )
    r = station.http.post("/commands/GO")
    assert r.status_code == 409
    assert "the float is busy (GO ignored while booting)" in r.json()["detail"]
    assert station.status()["last_command"]["failure"] == "busy"


def test_busy_prose_alone_is_only_a_log_line(station: RunningStation, espb: FakeEspb) -> None:
    # An older float says it only in words: journaled and shown, the station does not read English;
    # the command ends at its ACK timeout (not committed), as for any missing reply.
    espb.behaviour["BALANCE"] = Behaviour(ack="# busy: ignored BALANCE while booting", idle=None)
    r = station.http.post("/commands/BALANCE")
    assert r.status_code == 504 and "not committed" in r.json()["detail"]
    assert station.status()["last_command"]["failure"] == "timeout"


def test_not_committed_signal_before_the_ack_is_502(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["GO"] = Behaviour(ack="SIG not_committed cmd=GO seq=1 why=ack_undelivered", idle=None)
    r = station.http.post("/commands/GO")
    assert r.status_code == 502 and "GO not committed (ack_undelivered)" in r.json()["detail"]


def test_a_malformed_signal_is_rejected_with_its_reason_and_fails_nothing(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.behaviour["GO"] = Behaviour(
        ack="GO_RECVD",
        lines=["SIG busy cmd=GO state=sleeping", "SIG not_committed cmd=GO seq=x why=superseded"],
    )
    r = station.http.post("/commands/GO")
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD"
    bad = ws.wait_for(of_type("rejected", text="SIG busy cmd=GO state=sleeping"))
    assert "state=sleeping is not one of booting, awaiting_ack, executing" in bad["reason"]
    bad = ws.wait_for(of_type("rejected", text="SIG not_committed cmd=GO seq=x why=superseded"))
    assert "seq=x is not an integer" in bad["reason"]
    station.wait_status(lambda b: b["command"] is None)
    assert station.status()["last_command"]["phase"] == "done"


def test_not_committed_after_the_ack_fails_the_command(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    # ESPB printed the ACK, then learnt from ESPA's heartbeat that ESPA never confirmed its delivery and
    # did not run the command: the station must not report it done.
    espb.behaviour["TEST_FREQ"] = Behaviour(
        lines=[
            "# TEST_FREQ not committed: the float got no delivery report for its ACK",
            "SIG not_committed cmd=TEST_FREQ seq=1 why=no_delivery_report",
        ],
        exec_s=0.3,
    )
    r = station.http.post("/commands/TEST_FREQ", json={"params": {"freq": 800}})
    # 200 with the ACK, or already 502 when the notice came in the same read as the ACK.
    assert r.status_code in (200, 502), r.text
    ws.wait_for(of_type("ack", command="TEST_FREQ", ack="TEST_FREQ_RECVD"))
    failed = ws.wait_for(of_type("command", command="TEST_FREQ", phase="failed"))
    assert "not run" in failed["reason"]
    last = station.status()["last_command"]
    assert last["phase"] == "failed" and last["failure"] == "not_committed"


def test_other_commands_busy_lines_do_not_fail_this_one(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["GO"] = Behaviour(ack="GO_RECVD", lines=[], ack_delay_s=0.2)
    espb.send("# busy: ignored BALANCE while executing GO")
    espb.send("SIG busy cmd=BALANCE state=executing job=GO")
    r = station.http.post("/commands/GO")
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD"
