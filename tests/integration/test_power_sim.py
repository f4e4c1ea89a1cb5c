"""DOC-004 power figures end to end: POWER_TEST runs on float-sim's real ESPA (its INA219 reads the
simulated float's current draw, firmware/sim/world/src/power.cpp), the figures travel as signals
through ESPB and the station, are stored, served by REST and exported with the float profile. Each
mode's figures must agree within 5 % with the currents of the model float-sim was configured with
(``float-sim --print-power-model`` for the same options), for the default float and for another one."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import pytest
from harness import RunningStation, of_type, run_station, watching
from sim_harness import SIM, needs_sim, sim_settings

pytestmark = [needs_sim, pytest.mark.sim]

TOLERANCE = 0.05
# Another float: a weaker current limit, stiffer plungers, a hungrier board, a tired battery.
OTHER_FLOAT = (
    "--set", "power.phase_current_a=0.7",
    "--set", "power.plunger_friction_n=40",
    "--set", "power.boards_a=0.090",
    "--set", "battery.internal_ohm=0.4",
)  # fmt: skip


def model(sim_args: tuple[str, ...]) -> dict[str, Any]:
    out = subprocess.run(
        [str(SIM), *sim_args, "--print-power-model"], check=True, capture_output=True, text=True, timeout=10
    )
    return json.loads(out.stdout)


def within(measured: float, expected: float) -> bool:
    return abs(measured - expected) <= TOLERANCE * abs(expected)


def run_power_test(st: RunningStation, wait_s: float = 3.0, stroke_u: float = 0.3) -> dict[str, Any]:
    st.wait_status(lambda b: b["bridge"] is not None and b["bridge"]["state"] == "CONNECTED", timeout=30)
    with watching(st) as ws:
        r = st.http.post("/commands/POWER_TEST", json={"params": {"wait_s": wait_s, "stroke_u": stroke_u}})
        assert r.status_code == 200 and r.json()["ack"] == "POWER_TEST_RECVD", r.text
        begin = ws.wait_for(of_type("signal", sig="power_begin"), timeout=30)
        end = ws.wait_for(of_type("signal", sig="power_end"), timeout=60, start=ws.index_of(begin))
        assert (end["result"], end["cause"]) == ("done", None), end
        rejected = [e for e in ws.events if e.get("type") == "rejected"]
        assert rejected == [], "every power signal passes the station's grammar"
    st.wait_status(lambda b: b["command"] is None, timeout=20)
    body = st.http.get("/float/power").json()
    assert body["latest"] is not None, body
    return body


def check_against_model(body: dict[str, Any], m: dict[str, Any]) -> dict[str, dict[str, Any]]:
    latest = body["latest"]
    assert latest["setup"]["speed_hz"] == m["speed_hz"], "the legs ran at the mission speed the model assumed"
    rows = {r["mode"]: r for r in latest["table"]}
    assert list(rows) == ["waiting", "buoyancy_change", "filling", "emptying"]
    for mode in ("waiting", "filling", "emptying"):
        want = m[mode]["current_a"]
        got = rows[mode]
        assert within(got["mean_a"], want), (mode, "mean", got, want)
        assert within(got["peak_a"], want), (mode, "peak", got, want)
        assert within(got["mean_v"], m[mode]["volts"]), (mode, "volts", got, m[mode])
        assert got["min_v"] <= got["mean_v"]
    both = rows["buoyancy_change"]
    assert both["peak_a"] == max(rows["filling"]["peak_a"], rows["emptying"]["peak_a"])
    lo, hi = sorted((m["filling"]["current_a"], m["emptying"]["current_a"]))
    assert lo * (1 - TOLERANCE) <= both["mean_a"] <= hi * (1 + TOLERANCE)
    return rows


def test_the_default_float_measures_what_its_model_draws(sim_station: RunningStation) -> None:
    m = model(())
    body = run_power_test(sim_station)
    rows = check_against_model(body, m)
    assert rows["filling"]["mean_a"] > 2 * rows["waiting"]["mean_a"], "the stepper dominates"

    # The idle heartbeat carries the current too, and ESPB's STATUS shows it. ESPB caches the last
    # heartbeat's reading, so the first STATUS after the run may still be one taken while the stepper
    # finished its stroke (CI saw 245 mA once): what must come is the float at rest, the waiting draw.
    def at_rest(b: dict[str, Any]) -> bool:
        ma = (b["bridge"] or {}).get("current_ma")
        return ma is not None and within(ma / 1000.0, m["waiting"]["current_a"])

    sim_station.wait_status(at_rest, timeout=20)
    # Exported with the float's profile: the same table.
    assert sim_station.http.post("/float/read").status_code == 200
    exported = json.loads(sim_station.http.get("/float/export").text)
    assert exported["power"]["table"] == body["latest"]["table"]
    assert exported["power"]["config_hash"] == exported["hash"], "measured on the profile it exports"


def test_another_float_measures_what_its_own_model_draws(tmp_path: Path) -> None:
    m = model(OTHER_FLOAT)
    default = model(())
    assert m["waiting"]["current_a"] != pytest.approx(default["waiting"]["current_a"], rel=0.1)
    assert m["emptying"]["current_a"] > m["filling"]["current_a"], (
        "the water's pressure loads the emptying leg"
    )
    with run_station(sim_settings(tmp_path, sim_args=OTHER_FLOAT)) as st:
        st.wait_linked(timeout=20)
        check_against_model(run_power_test(st, wait_s=2.0, stroke_u=0.4), m)


def test_stop_mid_leg_ends_the_run_and_keeps_the_last_complete_table(sim_station: RunningStation) -> None:
    sim_station.wait_status(
        lambda b: b["bridge"] is not None and b["bridge"]["state"] == "CONNECTED", timeout=30
    )
    with watching(sim_station) as ws:
        r = sim_station.http.post("/commands/POWER_TEST", json={"params": {"wait_s": 2.0, "stroke_u": 0.9}})
        assert r.status_code == 200, r.text
        waiting = ws.wait_for(of_type("signal", sig="power", mode="waiting"), timeout=30)
        stop = sim_station.http.post("/commands/STOP", json={"params": {}})
        assert stop.status_code == 200, stop.text
        end = ws.wait_for(of_type("signal", sig="power_end"), timeout=30, start=ws.index_of(waiting))
        assert (end["result"], end["cause"]) == ("aborted", "stop")
        later = [
            e for e in ws.events[ws.index_of(end) :] if e.get("type") == "signal" and e.get("sig") == "power"
        ]
        assert later == [], "nothing measured after STOP"
    body = sim_station.http.get("/float/power").json()
    assert body["latest"] is None, "an aborted run is not DOC-004's table"
    assert [r["result"] for r in body["runs"]] == ["aborted"]
    assert [row["mode"] for row in body["runs"][0]["table"]] == ["waiting"]
