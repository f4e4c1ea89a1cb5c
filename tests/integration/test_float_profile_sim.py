"""Issue 21 on float-sim, through the station's REST routes: a float that is not the default (0.80 m x
0.15 m hull, 2 x 100 mL syringes: firmware/sim/scenarios/long_float.json) is configured with
CASCADE_SET / CONFIG_SET, ESPA persists it, and an ESPA reset under water at 60, 120 or 170 s of the
mission still ends in a MATE pass, with the profile read back after the reset the one configured. The
hash ESPA reports (CONFIG_GET, STATUS ``| CFG``) is the one the station computes from the values."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from harness import RunningStation, WsWatcher, run_station, watching
from sim_harness import needs_sim, sim_settings

from float_station import float_profile as fp

pytestmark = [needs_sim, pytest.mark.sim]

SCENARIO = Path(__file__).resolve().parents[2] / "firmware" / "sim" / "scenarios" / "long_float.json"
# What the team measures and enters (as bench/control's population does: a cylinder of D x L, nominal
# added mass 0.15 and C_d 0.9, fresh water): never the scenario's truth.
TEAM_CASCADE = {
    "float_length_m": 0.8,
    "port_top_m": 0.02,
    "port_zero_m": 0.018,
    "kb_mps2": 0.0404,
    "drag_per_m": 0.489,
}
TEAM_CONFIG = {"hull_diameter_m": 0.15, "syringe_ml": 100.0}


@pytest.fixture
def long_float(tmp_path: Path) -> Iterator[tuple[RunningStation, WsWatcher]]:
    settings = sim_settings(tmp_path, sim_args=("--scenario", str(SCENARIO)), sim_scenario="long_float")
    with run_station(settings) as st:
        st.wait_linked(timeout=30)
        with watching(st) as ws:
            yield st, ws


def _idle(st: RunningStation, timeout: float = 120) -> dict[str, Any]:
    return st.wait_status(
        lambda b: (
            b["command"] is None and (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA")
        ),
        timeout,
    )


def _send(st: RunningStation, name: str, params: dict[str, Any] | None = None) -> None:
    _idle(st)
    r = st.http.post(f"/commands/{name}", json={"params": params} if params else None)
    assert r.status_code == 200, r.text
    assert r.json()["accepted"], r.text


def _configure(st: RunningStation) -> None:
    _send(st, "COMPANY_SET", {"company": "EX42"})  # the team's number: GO refuses the placeholder
    for name, value in TEAM_CASCADE.items():
        _send(st, "CASCADE_SET", {"name": name, "value": value})
    for name, value in TEAM_CONFIG.items():
        _send(st, "CONFIG_SET", {"name": name, "value": value})


def _config_get(st: RunningStation, ws: WsWatcher) -> tuple[dict[str, Any], dict[str, Any]]:
    start = len(ws.events)
    _send(st, "CONFIG_GET")
    end = ws.wait_for(
        lambda e: e.get("type") == "packet" and e.get("kind") == "float_profile_end", timeout=30, start=start
    )["packet"]
    values: dict[str, Any] = {}
    for e in ws.events[start:]:
        if e.get("type") == "packet" and e.get("kind") == "float_profile":
            values.update(e["packet"]["fields"])
    return values, end


def _mission_t(st: RunningStation) -> float:
    truth = st.http.get("/sim").json().get("truth") or {}
    return float(truth.get("mission_t_s") or -1.0)


def test_the_hash_espa_reports_is_the_stations_hash_of_the_values(
    long_float: tuple[RunningStation, WsWatcher],
) -> None:
    st, ws = long_float
    _idle(st)
    values, end = _config_get(st, ws)
    assert list(values) == [f.name for f in fp.FIELDS]
    assert end["hash"] == fp.profile_hash(values) == fp.profile_hash(fp.defaults())
    _configure(st)
    values, end = _config_get(st, ws)
    assert end["source"] == "stored" and end["experiment"] is False and end["fields"] == len(fp.FIELDS)
    assert end["hash"] == fp.profile_hash(values) != fp.profile_hash(fp.defaults())
    assert values["float_length_m"] == pytest.approx(0.8) and values["syringe_ml"] == 100
    st.wait_status(lambda b: (b["bridge"] or {}).get("config_hash") == end["hash"], timeout=20)


@pytest.mark.parametrize("reset_at_s", [60.0, 120.0, 170.0])
def test_a_configured_float_passes_mate_with_an_espa_reset_under_water(
    long_float: tuple[RunningStation, WsWatcher], reset_at_s: float
) -> None:
    st, ws = long_float
    _idle(st)
    _configure(st)
    configured, before = _config_get(st, ws)
    _send(st, "GO")
    deadline = time.monotonic() + 120
    while _mission_t(st) < reset_at_s:
        assert time.monotonic() < deadline, "the mission clock never reached the reset"
        time.sleep(0.02)
    r = st.http.post("/sim/faults", json={"kind": "espa_reset"})
    assert r.status_code == 200, r.text
    truth = st.http.get("/sim").json()["truth"]
    assert truth["top_m"] > 0.05, f"the reset is meant under water: {truth}"
    body = st.wait_status(
        lambda b: b["command"] is None and (b["bridge"] or {}).get("state") == "CONNECTED_W_DATA", timeout=240
    )
    assert body["bridge"]["config_hash"] == before["hash"]
    r = st.http.post("/missions/download")
    assert r.status_code == 200, r.text
    mission = r.json()
    assert mission["mate_pass"], f"MATE failed after a reset at {reset_at_s} s: {mission.get('verdict')}"
    after_values, after = _config_get(st, ws)
    assert after["hash"] == before["hash"] and after_values == configured
    assert after["source"] == "stored"
