"""The float's whole flash log over the radio (LOG_FETCH) on the real station and the embedded float-sim:
after a mission flown and downloaded, POST /missions/{id}/flash-log keeps every row of that mission, the
1-Hz samples included, exactly as the float's own flash file holds them; cut by a radio drop (the
Simulator panel's drill) it resumes from the next seq and still ends with every row once."""

from __future__ import annotations

import csv
import threading
from pathlib import Path
from typing import Any

import pytest
from harness import RunningStation
from sim_harness import fly_as_team, needs_sim

from float_station.fit import simrun

pytestmark = [needs_sim, pytest.mark.sim, pytest.mark.long_pole(45)]


def _fly_and_download(st: RunningStation) -> dict[str, Any]:
    st.wait_status(lambda b: (b["bridge"] or {}).get("state") == "CONNECTED", timeout=60)
    fly_as_team(st)
    assert st.http.post("/commands/GO", json={"params": {}}).status_code == 200
    st.wait_status(lambda b: (b["bridge"] or {}).get("state") == "CONNECTED_W_DATA", timeout=300)
    r = st.http.post("/missions/download", timeout=300)
    assert r.status_code == 200, r.text
    return r.json()


def _flash_rows(tmp_path: Path, mission: int) -> dict[int, dict[str, str]]:
    """The float's own flash file: its rows of that mission, by seq (what DUMP_LOG would print)."""
    text = (tmp_path / "sim" / simrun.FLASH_CSV).read_text()
    rows = [r for r in csv.DictReader(text.splitlines()) if r.get("seq", "").isdigit()]
    return {int(r["seq"]): r for r in rows if int(r["mission"]) == mission}


def _check_against_flash(st: RunningStation, tmp_path: Path, mission_id: int) -> dict[str, Any]:
    held = st.http.get(f"/missions/{mission_id}/flash-log", params={"packets": "true"}).json()
    packets = held["packets"]
    text = (tmp_path / "sim" / simrun.FLASH_CSV).read_text()
    first = next(r for r in csv.DictReader(text.splitlines()) if r.get("seq") == str(packets[0]["seq"]))
    flash = _flash_rows(tmp_path, int(first["mission"]))
    assert [p["seq"] for p in packets] == sorted(flash), "every row of the mission, once, in order"
    samples = [p for p in packets if p["kind"] == "sample"]
    assert len(samples) > 100, "a MATE mission's 1-Hz samples"
    for p in packets[:: max(1, len(packets) // 25)]:  # the same values as the flash row
        row = flash[p["seq"]]
        assert p["kind"] == row["kind"] and p["time_s"] == pytest.approx(float(row["time_s"]), abs=1e-3)
        assert p["syringe_u"] == pytest.approx(float(row["syringe_u"]), abs=1e-3)
    return held


def test_the_whole_log_comes_over_the_radio_with_the_mission(
    sim_station: RunningStation, tmp_path: Path
) -> None:
    mission = _fly_and_download(sim_station)
    assert sim_station.http.get(f"/missions/{mission['id']}/flash-log").status_code == 404  # not yet fetched
    r = sim_station.http.post(f"/missions/{mission['id']}/flash-log", timeout=300)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["complete"] is True and body["attempts"] == 1
    assert body["rows"] == body["total_records"] > mission["record_count"]
    held = _check_against_flash(sim_station, tmp_path, mission["id"])
    assert held["rows"] == body["rows"]
    # The mission's download is LISTENING's: the fetch changed neither it nor the float's has-data mark.
    assert (
        sim_station.http.get(f"/missions/{mission['id']}").json()["record_count"] == mission["record_count"]
    )
    again = sim_station.http.post(f"/missions/{mission['id']}/flash-log", timeout=60).json()
    assert again["attempts"] == 0 and again["rows"] == body["rows"]  # held whole: nothing sent again
    assert sim_station.http.post("/missions/999/flash-log").status_code == 404


def test_a_radio_drop_mid_fetch_resumes_from_the_next_seq(
    sim_station: RunningStation, tmp_path: Path
) -> None:
    mission = _fly_and_download(sim_station)
    # At half the pool's pace the float sends its rows slower than ESPB's USB carries them, so a drop
    # lands in the middle of the float's replay (at 40 x it has sent them all within a second).
    assert sim_station.http.post("/sim/speed", json={"speed": 0.5}).status_code == 200
    answer: dict[str, Any] = {}

    def fetch() -> None:
        answer["r"] = sim_station.http.post(f"/missions/{mission['id']}/flash-log", timeout=300)

    worker = threading.Thread(target=fetch)
    worker.start()
    at = sim_station.wait_status(lambda b: (b.get("log_fetch") or {}).get("rows", 0) >= 10, timeout=120)
    # Two simulated seconds without radio, ended by float-sim itself: longer than the 300 ms the float
    # retries a row, so its replay ends there; the station asks again from the next seq once it hears
    # the float is idle.
    drop = sim_station.http.post("/sim/faults", json={"kind": "link_drop", "duration_s": 2})
    assert drop.status_code == 200, drop.text
    assert at["log_fetch"]["rows"] < at["log_fetch"]["total_records"] - 100, "the drop would come too late"
    worker.join(timeout=300)
    r = answer["r"]
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["complete"] is True and body["attempts"] >= 2
    _check_against_flash(sim_station, tmp_path, mission["id"])


def _fetch(st: RunningStation) -> dict[str, Any] | None:
    return st.status().get("log_fetch")
