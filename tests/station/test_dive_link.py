"""While this station's GO runs, a lost radio link is the water's doing: no alarm, a note that says so.
The same CONN_LOST without a mission of ours stays an alarm."""

from __future__ import annotations

from fake_espb import Behaviour, FakeEspb
from harness import RunningStation


def test_a_silent_radio_during_our_mission_is_expected_not_an_alarm(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.behaviour["GO"] = Behaviour(exec_s=30, idle=None)
    assert station.http.post("/commands/GO").status_code == 200
    espb.conn = "CONN_LOST"
    body = station.wait_status(lambda b: b["bridge"]["link"] == "CONN_LOST", timeout=10)
    c = body["consistency"]
    assert c["consistent"] and c["reason"] is None, c
    assert c["note"] == "radio silent under water (expected while the mission runs)"


def test_a_lost_link_with_no_mission_of_ours_is_still_an_alarm(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.state, espb.conn = "EXECUTING_CMD", "CONN_LOST"
    body = station.wait_status(lambda b: b["bridge"]["link"] == "CONN_LOST", timeout=10)
    c = body["consistency"]
    assert not c["consistent"] and "float link lost (CONN_LOST)" in c["reason"], c
    assert c["note"] is None


def test_the_floats_heartbeat_after_a_lost_link_status_is_not_an_alarm(
    station: RunningStation, espb: FakeEspb
) -> None:
    # The float surfaced and spoke (FLOAT_IDLE_W_DATA ends GO) before ESPB's next STATUS: the last
    # STATUS's CONN_LOST is older than what the float just said.
    espb.behaviour["GO"] = Behaviour(exec_s=30, idle=None)
    assert station.http.post("/commands/GO").status_code == 200
    espb.conn = "CONN_LOST"
    station.wait_status(lambda b: b["bridge"]["link"] == "CONN_LOST", timeout=10)
    espb.answer_status = False  # ESPB's last STATUS stays the latest the station has
    espb.send("FLOAT_IDLE_W_DATA")
    body = station.wait_status(lambda b: b["command"] is None)
    c = body["consistency"]
    assert c["consistent"] and c["note"].startswith("the float is back in radio contact"), c
