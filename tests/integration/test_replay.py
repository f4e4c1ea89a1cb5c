"""Issue 14 item 6, the station's half: a stored mission's session comes back as the typed events the
dashboard got live (the station's own parser, command cycle and MATE verdict over the journal), with
the drills injected during it, for any client, without writing a line to ESPB."""

from __future__ import annotations

import pytest
from harness import RunningStation, WsWatcher, of_type
from sim_harness import fly_as_team, needs_sim

pytestmark = [needs_sim, pytest.mark.sim]


def test_a_stored_mission_replays_as_its_live_events(sim_station: RunningStation, sim_ws: WsWatcher) -> None:
    sim_station.wait_status(
        lambda b: (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA"), timeout=30
    )
    r = sim_station.http.post("/commands/CONTROLLER_SET", json={"params": {"name": "cascade"}})
    assert r.status_code == 200, r.text
    sim_station.wait_status(lambda b: b["command"] is None)
    fly_as_team(sim_station)
    assert sim_station.http.post("/commands/GO").status_code == 200
    assert (
        sim_station.http.post("/sim/faults", json={"kind": "tof_dropout", "duration_s": 5}).status_code == 200
    )
    sim_ws.wait_for(of_type("command", command="GO", phase="done"), timeout=240)
    mission = sim_station.http.post("/missions/download", params={"timeout_s": 120}).json()
    live_phases = [
        e["phase"] for e in sim_ws.events if e.get("type") == "command" and e.get("command") == "GO"
    ]

    body = sim_station.http.get(f"/missions/{mission['id']}/replay").json()
    events = body["events"]
    assert body["mission"]["id"] == mission["id"] and body["truncated"] is False
    assert body["start"] <= body["go_at"] <= events[-1]["ts"] <= body["end"]
    assert [e["ts"] for e in events] == sorted(e["ts"] for e in events)
    # GO moves through the same phases the live dashboard saw, from the journal alone.
    phases = [e["phase"] for e in events if e["type"] == "command" and e["command"] == "GO"]
    assert phases == live_phases == ["awaiting_ack", "executing", "done"]
    assert any(e["type"] == "packet" and e["kind"] == "predescent" for e in events)
    assert any(e["type"] == "status" for e in events)
    records = [e for e in events if e["type"] == "record"]
    assert len(records) == mission["record_count"]
    final = [e for e in events if e["type"] == "verdict" and not e["provisional"]][-1]
    assert final["verdict"]["pass"] == mission["mate_pass"] is True
    drills = [e["text"] for e in events if e["type"] == "log" and e["text"].startswith("# sim drill")]
    assert drills == ["# sim drill: fault tof_dropout 5"]


def test_replay_of_an_unknown_mission_names_the_stored_ones(sim_station: RunningStation) -> None:
    r = sim_station.http.get("/missions/42/replay")
    assert r.status_code == 404 and "stored missions" in r.json()["detail"]
