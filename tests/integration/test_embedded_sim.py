"""The walking skeleton and the full mission path against the real float-sim."""

from __future__ import annotations

import csv
import io

import pytest
from harness import RunningStation, WsWatcher, of_type
from sim_harness import fly_as_team, needs_sim

from float_station.contract_gen import CONTRACT_HASH

pytestmark = [needs_sim, pytest.mark.sim]

SPEC_HEADER = "company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m"


def _idle(e: dict) -> bool:
    return e.get("type") == "idle"


def test_go_over_rest_then_go_recvd_and_idle_on_the_websocket(
    sim_station: RunningStation, sim_ws: WsWatcher
) -> None:
    sim_station.wait_status(lambda b: b["bridge"]["state"] in ("CONNECTED", "CONNECTED_W_DATA"), timeout=20)
    fly_as_team(sim_station)
    r = sim_station.http.post("/commands/GO")
    assert r.status_code == 200, r.text
    assert r.json()["ack"] == "GO_RECVD" and r.json()["accepted"] is True
    ack = sim_ws.wait_for(of_type("ack", command="GO", ack="GO_RECVD"))
    idle = sim_ws.wait_for(_idle, timeout=120, start=sim_ws.index_of(ack))
    assert idle["text"] in ("FLOAT_IDLE", "FLOAT_IDLE_W_DATA")
    sim_ws.wait_for(of_type("command", command="GO", phase="done"), start=sim_ws.index_of(ack))
    st = sim_station.wait_status(lambda b: b["command"] is None)
    assert st["last_command"]["name"] == "GO"


def test_status_line_from_the_simulated_bridge(sim_station: RunningStation) -> None:
    r = sim_station.http.post("/status/refresh")
    assert r.status_code == 200
    bridge = r.json()["bridge"]
    assert bridge["line"].split(" | ")[3].startswith("BATTERY: "), bridge["line"]
    assert bridge["state"] in ("UNKNOWN", "CONNECTED", "CONNECTED_W_DATA", "EXECUTING_CMD")
    assert bridge["bridge_contract"] == CONTRACT_HASH, bridge["line"]


def test_float_bridge_and_station_of_one_build_agree(sim_station: RunningStation) -> None:
    """float-sim's ESPA and ESPB are built from this checkout's contract: once a heartbeat has carried
    the float's hash, the station says all three agree."""
    st = sim_station.wait_status(lambda b: (b["bridge"] or {}).get("float_contract") is not None, timeout=30)
    assert st["bridge"]["line"].endswith(f" | CONTRACT {CONTRACT_HASH}/{CONTRACT_HASH}"), st["bridge"]["line"]
    assert st["releases"]["agree"] is True, st["releases"]


def test_busy_while_go_executes(sim_station: RunningStation) -> None:
    sim_station.wait_status(lambda b: b["bridge"]["state"] in ("CONNECTED", "CONNECTED_W_DATA"), timeout=20)
    fly_as_team(sim_station)
    assert sim_station.http.post("/commands/GO").status_code == 200
    r = sim_station.http.post("/commands/BALANCE")
    assert r.status_code == 409 and "GO is executing" in r.json()["detail"]


def test_mission_go_profiles_recovery_listening_csv_mate_pass(
    sim_station: RunningStation, sim_ws: WsWatcher
) -> None:
    sim_station.wait_status(lambda b: b["bridge"]["state"] in ("CONNECTED", "CONNECTED_W_DATA"), timeout=20)
    # The seed's PID gains leave the simulated float at the surface (sim.md); the cascade controller
    # is the one that flies the MATE profile.
    r = sim_station.http.post("/commands/CONTROLLER_SET", json={"params": {"name": "cascade"}})
    assert r.status_code == 200 and r.json()["ack"] == "CONTROLLER_SET_RECVD", r.text
    sim_station.wait_status(lambda b: b["command"] is None)
    fly_as_team(sim_station)
    assert sim_station.http.post("/commands/GO").status_code == 200
    done = sim_ws.wait_for(of_type("command", command="GO", phase="done"), timeout=240)
    assert "FLOAT_IDLE" in done["reason"] or "idle" in done["reason"]
    r = sim_station.http.post("/missions/download", params={"timeout_s": 120})
    assert r.status_code == 200, r.text
    m = r.json()
    assert m["complete"] is True and m["record_count"] >= 20
    sim_ws.wait_for(of_type("download", state="stored"))
    verdict = sim_station.http.get(f"/missions/{m['id']}/verdict").json()
    assert verdict["pass"] is True, verdict
    text = sim_station.http.get(f"/missions/{m['id']}.csv").text
    assert text.split("\r\n")[0].startswith(SPEC_HEADER)
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == m["record_count"]
    assert {r["profile_id"] for r in rows} >= {"1", "2"}
    assert rows[0]["kind"] == "pre_descent" and m["predescent"]["kind"] == "pre_descent"
    for p in verdict["profiles"]:
        assert {r["id"]: r["pass"] for r in p["requirements"]} == {
            "deep_hold": True,
            "shallow_hold": True,
            "no_surface_breach": True,
        }


def test_station_restarts_a_dead_float_sim_and_reconnects(
    sim_station: RunningStation, sim_ws: WsWatcher
) -> None:
    sim = sim_station.station.sim
    old_port = sim.ready["tcp_port"]
    sim.proc.kill()  # the serial peer goes away
    down = sim_ws.wait_for(of_type("serial", connected=False), timeout=10)
    sim_ws.wait_for(lambda e: e["type"] == "log" and "float-sim exited" in e["text"], timeout=10)
    up = sim_ws.wait_for(of_type("serial", connected=True), timeout=30, start=sim_ws.index_of(down))
    assert up["port"] != f"socket://127.0.0.1:{old_port}"
    # The new float boots, homes, then ESPB forwards its first idle heartbeat.
    sim_ws.wait_for(_idle, timeout=60, start=sim_ws.index_of(up))
    fly_as_team(sim_station)
    r = sim_station.http.post("/commands/GO")
    assert r.status_code == 200 and r.json()["ack"] == "GO_RECVD", r.text
