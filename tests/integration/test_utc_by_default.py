"""Against the real float-sim: a mission flown without anyone sending TIME_SYNC carries UTC in its
pre-descent packet and its records; with the setting off it carries float time."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from harness import RunningStation, WsWatcher, of_type, run_station
from sim_harness import fly_as_team, needs_sim, sim_settings

pytestmark = [needs_sim, pytest.mark.sim]


@pytest.fixture
def watched(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[tuple[RunningStation, WsWatcher]]:
    with run_station(sim_settings(tmp_path, **getattr(request, "param", {}))) as st:
        ws = WsWatcher(st.ws_url)
        try:
            yield st, ws
        finally:
            ws.close()


def _fly(st: RunningStation, ws: WsWatcher) -> dict:
    st.wait_status(
        lambda b: (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA"), timeout=30
    )
    st.wait_status(lambda b: b["command"] is None, timeout=10)
    assert st.http.post("/commands/CONTROLLER_SET", json={"params": {"name": "cascade"}}).status_code == 200
    st.wait_status(lambda b: b["command"] is None, timeout=10)
    fly_as_team(st)
    r = st.http.post("/commands/GO")
    assert r.status_code == 200, r.text
    return ws.wait_for(of_type("packet", kind="predescent"), timeout=30)["packet"]


def test_a_mission_with_no_manual_time_sync_carries_utc(watched: tuple[RunningStation, WsWatcher]) -> None:
    st, ws = watched
    before_ms = time.time() * 1000
    pre = _fly(st, ws)
    assert pre["time"].endswith(" UTC"), pre
    # float-sim runs its clock SIM_SPEED x faster than the wall; the sync itself is this computer's now.
    assert abs(pre["utc_ms"] - before_ms) < 120_000, pre
    sent = [
        j["text"] for j in st.http.get("/journal", params={"limit": 5000}).json() if j["direction"] == "tx"
    ]
    syncs = [i for i, t in enumerate(sent) if t.startswith("TIME_SYNC ")]
    assert syncs and syncs[-1] == sent.index("GO") - 1, "synced right before GO, by the station itself"
    ws.wait_for(of_type("command", command="GO", phase="done"), timeout=240)
    m = st.http.post("/missions/download", params={"timeout_s": 120}).json()
    assert m["complete"] is True
    records = st.http.get(f"/missions/{m['id']}").json()["records"]
    assert records[0]["packet"]["kind"] == "pre_descent"
    assert records[0]["utc_ms"] == pre["utc_ms"], "the pre-descent record's UTC is the live packet's"
    # A record packet too long for a radio frame with utc_ms leaves it out; the station derives it from
    # the pre-descent packet's UTC and the record's mission time, so every record has one.
    utcs = [r["utc_ms"] for r in records]
    assert all(u is not None and u >= pre["utc_ms"] for u in utcs)
    assert utcs == sorted(utcs)
    for r in records:
        if "utc_ms" in r["packet"]:
            assert r["utc_ms"] == r["packet"]["utc_ms"]
    csv_text = st.http.get(f"/missions/{m['id']}.csv").text
    header, *rows = [line.split(",") for line in csv_text.strip().split("\r\n")]
    col = header.index("utc_ms")
    assert all(int(row[col]) > 0 for row in rows)


@pytest.mark.parametrize("watched", [{"time_sync": False}], indirect=True)
def test_with_the_setting_off_the_float_keeps_float_time(watched: tuple[RunningStation, WsWatcher]) -> None:
    st, ws = watched
    pre = _fly(st, ws)
    assert pre["time"].endswith(" FLOAT") and pre["utc_ms"] == 0, pre
    assert st.http.post("/commands/STOP").status_code == 200
