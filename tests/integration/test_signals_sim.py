"""Machine signals end to end: float-sim's real ESPA and ESPB emit ``SIG`` lines, the station parses
them by type and publishes typed ``signal`` events (the dashboard's bench chart reads those)."""

from __future__ import annotations

import pytest
from harness import RunningStation, WsWatcher, of_type
from sim_harness import needs_sim

pytestmark = [needs_sim, pytest.mark.sim]


def test_a_bench_run_arrives_as_typed_signals(sim_station: RunningStation, sim_ws: WsWatcher) -> None:
    sim_station.wait_status(lambda b: b["bridge"]["state"] in ("CONNECTED", "CONNECTED_W_DATA"), timeout=20)
    r = sim_station.http.post("/commands/SYRINGE_SET", json={"params": {"u": 0.5, "dur_s": 2}})
    assert r.status_code == 200 and r.json()["ack"] == "SYRINGE_SET_RECVD", r.text
    begin = sim_ws.wait_for(of_type("signal", sig="bench_begin"), timeout=20)
    assert (begin["test"], begin["u"], begin["dur_s"]) == ("SYRINGE_SET", 0.5, 2.0)
    end = sim_ws.wait_for(of_type("signal", sig="bench_end"), timeout=30, start=sim_ws.index_of(begin))
    assert (end["test"], end["result"]) == ("SYRINGE_SET", "done")
    samples = [
        e
        for e in sim_ws.events[sim_ws.index_of(begin) : sim_ws.index_of(end)]
        if e.get("type") == "signal" and e.get("sig") == "bench_sample"
    ]
    # One every 100 ms for 2 s (a frame may be lost on the virtual radio's queue, never invented).
    assert 15 <= len(samples) <= 21, samples
    assert all(isinstance(s["depth_m"], float) and isinstance(s["motor_pos"], int) for s in samples)
    assert [s["t_ms"] for s in samples] == sorted(s["t_ms"] for s in samples)
    sim_station.wait_status(lambda b: b["command"] is None, timeout=20)
    rejected = [e for e in sim_ws.events if e.get("type") == "rejected"]
    assert rejected == [], "every signal the firmware sends passes the station's grammar"
