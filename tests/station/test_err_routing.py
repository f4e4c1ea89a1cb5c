"""An ERR fails only the command it names (issue 15): an ERR about another line never fails the command
in flight."""

from __future__ import annotations

import threading

import httpx
import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, of_type


@pytest.mark.parametrize(
    ("unrelated", "expected"),
    [
        ("ERR bridge_busy STATUS bridge queue full, the line was dropped", "bridge_busy"),
        ("ERR bad_line - line too long (120 characters, max 95)", "bad_line"),
        ("ERR GO refused", None),  # outside the grammar (no result): it names no command, whatever it says
        ("ERR refused FOO x", "refused"),  # a subject that is no command
    ],
)
def test_an_err_about_another_line_does_not_fail_the_command_in_flight(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher, unrelated: str, expected: str | None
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
    assert err["result"] == expected
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    assert any(j["text"] == unrelated and j["direction"] == "rx" for j in journal)  # journaled
    assert station.status()["command"]["phase"] == "executing"


def test_an_err_naming_the_command_in_flight_still_fails_it(station: RunningStation, espb: FakeEspb) -> None:
    espb.behaviour["GO"] = Behaviour(ack="ERR refused GO the syringe is not homed; send HOME_MOTOR first")
    r = station.http.post("/commands/GO")
    assert r.status_code == 409 and "not committed" in r.json()["detail"]
