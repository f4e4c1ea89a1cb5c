"""Issue 22 item 4: a record has a shape. A downloaded record is a flat object of the flash log's
fields (nesting refused, unknown fields dropped, both journaled), and no stored byte makes a mission
route answer 5xx, also after a restart. Real station, scripted ESPB, SQLite on disk."""

from __future__ import annotations

import json
import sqlite3
import time
from pathlib import Path

import crafted
from fake_espb import FakeEspb
from harness import RunningStation, make_settings, run_station

DEEP = "[" * 700 + "]" * 700


def _download(station: RunningStation) -> dict:
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 200, r.text
    return r.json()


def test_a_nested_record_is_refused_and_an_unknown_field_dropped_both_journaled(
    station: RunningStation, espb: FakeEspb
) -> None:
    good = crafted.mission()
    nested = good[1][:-1] + f',"junk":{DEEP}}}'
    extra = good[2][:-1] + ',"colour":"red"}'
    espb.records = [good[0], nested, extra, *good[3:]]
    m = _download(station)
    detail = station.http.get(f"/missions/{m['id']}").json()
    packets = [r["packet"] for r in detail["records"]]
    assert len(packets) == len(good) - 1, "the nested record is not stored"
    assert all("junk" not in p and "colour" not in p for p in packets)
    assert packets[1]["time_s"] == json.loads(good[2])["time_s"], "the rest of that record is kept"
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    notes = {j["text"][:60]: j.get("note") for j in journal if j["direction"] == "rx"}
    assert "nested" in (notes[nested[:60]] or "")
    assert "colour" in (notes[extra[:60]] or "")


def test_a_deeply_nested_row_in_the_sqlite_file_breaks_no_route_even_after_a_restart(
    tmp_path: Path, espb: FakeEspb
) -> None:
    db = tmp_path / "station.sqlite3"
    espb.records = crafted.mission()
    with run_station(make_settings(tmp_path, espb.url, db_path=db)) as st:
        st.wait_linked()
        mission = _download(st)["id"]
    deep = '{"company_number":"EX01","time_s":1.0,"depth_m":0.5,"phase":"descent","x":' + DEEP + "}"
    con = sqlite3.connect(db)
    with con:
        con.execute(
            "INSERT INTO records (mission_id, seq, received_at, raw) VALUES (?, 999, ?, ?)",
            (mission, time.time(), deep),
        )
        con.execute("UPDATE missions SET predescent_json = ? WHERE id = ?", (DEEP, mission))
        con.execute("UPDATE verdicts SET verdict_json = ? WHERE mission_id = ?", (DEEP, mission))
        row = con.execute("SELECT started_at FROM missions WHERE id = ?", (mission,)).fetchone()
        con.execute("INSERT INTO journal (ts, direction, text) VALUES (?, 'rx', ?)", (row[0] + 0.5, deep))
    con.close()
    routes = (
        "/missions",
        f"/missions/{mission}",
        f"/missions/{mission}/verdict",
        f"/missions/{mission}.csv",
        f"/missions/{mission}.json",
        f"/missions/{mission}/replay",
        "/journal?limit=5000",
        "/status",
    )
    for _ in range(2):  # and again after a restart
        with run_station(make_settings(tmp_path, espb.url, db_path=db)) as st:
            st.wait_linked()
            for path in routes:
                r = st.http.get(path)
                assert r.status_code == 200, (path, r.status_code, r.text[:300])
            recs = st.http.get(f"/missions/{mission}").json()["records"]
            marked = [r for r in recs if r.get("unreadable")]
            assert len(marked) == 1 and "x" in marked[0]["unreadable"]
            assert marked[0]["packet"]["time_s"] == 1.0, "its flat fields are still shown"
