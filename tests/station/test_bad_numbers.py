"""Bad numbers (issue 15): rejected with a journaled reason where lines are parsed, read as missing
where stored, and a bad stored mission never breaks the list."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, make_settings, of_type, run_station
from hostile import RECORD, strict_json
from websockets.sync.client import connect

from float_station.store import Store


@pytest.mark.parametrize(
    ("line", "why"),
    [
        ('{"type":"live","depth_m":NaN,"time_s":1.0}', "NaN"),
        ('{"type":"live","depth_m":1e999,"time_s":1.0}', "not a finite number"),
        ('{"type":"live","depth_m":-Infinity,"time_s":1.0}', "-Infinity"),
        ('{"type":"live","depth_m":12345.0,"time_s":1.0}', "outside"),
        ("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 9999999 | RSSI: -60", "BATTERY"),
    ],
)
def test_a_non_finite_or_out_of_range_line_is_rejected_with_a_journaled_reason(
    station: RunningStation, espb: FakeEspb, line: str, why: str
) -> None:
    frames: list[str] = []
    with connect(station.ws_url, open_timeout=5) as ws:
        ws.recv(timeout=5)
        before = station.status()["bridge"]
        espb.send(line)
        espb.send("# after the bad line")
        while True:
            frames.append(ws.recv(timeout=5))  # type: ignore[arg-type]
            if "# after the bad line" in frames[-1] and '"type":"log"' in frames[-1]:
                break
    events = [strict_json(f) for f in frames]  # no bare NaN / Infinity in any frame
    rejected = [e for e in events if e["type"] == "rejected"]
    assert len(rejected) == 1 and why in rejected[0]["reason"] and rejected[0]["text"] == line
    assert not any(e["type"] in ("packet", "record") for e in events)
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    row = next(j for j in journal if j["text"] == line)
    assert why in row["note"]
    if line.startswith("CONNECTED"):
        assert station.status()["bridge"]["battery_mv"] == before["battery_mv"]


def test_a_bad_value_in_a_downloaded_record_is_missing_and_the_record_kept(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.records = [
        RECORD.format(t="0.0", d="0.5", seq=1),
        RECORD.format(t="NaN", d="0.6", seq=2),
        RECORD.format(t="10.0", d="1500", seq=3),  # beyond any pool: that value only is missing
        RECORD.format(t="15.0", d="0.8", seq=4),
    ]
    r = station.http.post("/missions/download", params={"timeout_s": 20})
    assert r.status_code == 200, r.text
    assert r.json()["complete"] and r.json()["record_count"] == 4
    m = station.http.get(f"/missions/{r.json()['id']}").json()
    packets = [rec["packet"] for rec in m["records"]]
    assert [p["seq"] for p in packets] == [1, 2, 3, 4]
    assert packets[1]["time_s"] is None and packets[1]["depth_m"] == 0.6  # the valid depth stays
    assert packets[2]["depth_m"] is None and packets[2]["time_s"] == 10.0  # the valid time stays
    csv_rows = station.http.get(f"/missions/{r.json()['id']}.csv").text.splitlines()
    assert csv_rows[2].split(",")[2:5] == ["", "101.30", "0.6"]
    assert csv_rows[3].split(",")[2:5] == ["10.0", "101.30", ""] and "1500" not in csv_rows[3]
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    note = next(j["note"] for j in journal if '"seq":2' in j["text"])
    assert "NaN" in note and "stored with that value as missing" in note
    assert "1500" in next(j["note"] for j in journal if '"seq":3' in j["text"])


@pytest.mark.parametrize(
    ("reply", "why"),
    [
        ('{"type":"live","company_number":"EX01","time_s":12.0,"depth_m":1500}', "depth_m = 1500"),
        ('{"type":"live","company_number":"EX01","time_s":NaN,"depth_m":0.5}', "NaN"),
    ],
)
def test_a_rejected_live_packet_answers_send_package_with_the_reason(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher, reply: str, why: str
) -> None:
    espb.behaviour["SEND_PACKAGE"] = Behaviour(ack=reply)
    r = station.http.post("/commands/SEND_PACKAGE")
    assert r.status_code == 200, r.text  # the float answered: committed, not a 504
    body = r.json()
    assert body["accepted"] and body["ack"] == "live packet" and why in body["rejected"]
    ack = ws.wait_for(of_type("ack", command="SEND_PACKAGE"))
    assert why in ack["rejected"]  # what the dashboard shows
    assert why in ws.wait_for(of_type("rejected", text=reply))["reason"]


def _store_bad_missions(db: Path) -> None:
    """Missions as an older station stored them: a NaN, an Infinity and 1e999 in SQLite."""
    store = Store(db)
    good = [(1.0 + i, RECORD.format(t=f"{5.0 * i}", d="0.5", seq=i + 1)) for i in range(3)]
    store.add_mission(
        started_at=1.0,
        complete=True,
        records=good,
        predescent=None,
        predescent_live=None,
        predescent_live_at=None,
        port=None,
    )
    bad = [
        (1.0, RECORD.format(t="NaN", d="0.5", seq=1)),
        (2.0, RECORD.format(t="5.0", d="Infinity", seq=2)),
        (3.0, RECORD.format(t="10.0", d="1e999", seq=3)),
    ]
    store.add_mission(
        started_at=2.0,
        complete=True,
        records=bad,
        predescent='{"type":"pre_descent","time_s":NaN}',
        predescent_live=None,
        predescent_live_at=None,
        port=None,
    )
    store.close()
    raw = sqlite3.connect(db).execute("SELECT raw FROM records WHERE mission_id = 2").fetchall()
    assert "NaN" in raw[0][0]  # it really is in SQLite


def test_one_bad_stored_mission_never_breaks_the_list_across_restarts(tmp_path: Path, espb: FakeEspb) -> None:
    db = tmp_path / "station.sqlite3"
    _store_bad_missions(db)
    for _ in range(2):  # and again after a restart
        with run_station(make_settings(tmp_path, espb.url, db_path=db)) as st:
            listed = st.http.get("/missions")
            assert listed.status_code == 200, listed.text
            assert [m["id"] for m in listed.json()] == [1, 2]
            for path in ("/missions/2", "/missions/2/verdict", "/missions/2.csv", "/missions/2.json"):
                r = st.http.get(path)
                assert r.status_code == 200, (path, r.text)
            recs = st.http.get("/missions/2").json()["records"]
            assert recs[0]["packet"]["time_s"] is None and recs[1]["packet"]["depth_m"] is None
            assert recs[2]["packet"]["depth_m"] is None
            assert st.http.get("/missions/2").json()["predescent"]["time_s"] is None
            csv_text = st.http.get("/missions/2.csv").text
            assert "nan" not in csv_text.lower() and "inf" not in csv_text.lower()
            strict_json(st.http.get("/missions/2.json").text)
