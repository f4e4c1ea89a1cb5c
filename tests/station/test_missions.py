"""Missions: each LISTENING download stored in SQLite with its records, exported, kept across restarts."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import crafted
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, make_settings, of_type, run_station

SPEC_HEADER = "company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m"


def _download(station: RunningStation) -> dict:
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 200, r.text
    return r.json()


def test_listening_download_is_stored_as_a_mission(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.records = crafted.mission()
    m = _download(station)
    assert m["complete"] and m["record_count"] == len(espb.records) and m["mate_pass"] is True
    assert m["predescent"]["phase"] == "deployed" and m["company_number"] == "EX01"
    # progress streamed, then the mission event
    prog = ws.wait_for(lambda e: e["type"] == "download" and e["records"] == 10)
    assert prog["state"] == "running" and prog["bytes"] > 0
    ws.wait_for(of_type("download", state="stored"))
    stored = ws.wait_for(of_type("mission"))
    assert stored["mission"]["id"] == m["id"]
    rec = ws.wait_for(of_type("record", seq=1))
    assert rec["packet"]["profile_id"] == 1
    listing = station.http.get("/missions").json()
    assert [x["id"] for x in listing] == [m["id"]] and listing[0]["verdict"] == {
        "pass": True,
        "standard": "MATE 2026",
    }


def test_mission_detail_has_records_and_verdict(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = crafted.mission()
    m = _download(station)
    detail = station.http.get(f"/missions/{m['id']}").json()
    assert [r["raw"] for r in detail["records"]] == espb.records
    assert detail["records"][3]["packet"]["phase"] == "descending" or detail["records"][3]["seq"] == 3
    assert detail["verdict"]["pass"] is True
    assert {p["profile_id"] for p in detail["verdict"]["profiles"]} == {1, 2}
    assert station.http.get(f"/missions/{m['id']}/verdict").json() == detail["verdict"]


def test_csv_bytes_are_the_spec_columns_in_order(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = crafted.mission()
    m = _download(station)
    r = station.http.get(f"/missions/{m['id']}.csv")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    lines = r.content.decode().split("\r\n")
    assert lines[0] == SPEC_HEADER
    # the float's own number formatting survives (35.00 stays 35.00)
    assert lines[1] == "EX01,0,0.00,102.50,0.10,deployed,0.12"
    assert lines[2] == "EX01,1,5.00,106.41,0.50,descending,0.52"
    assert lines[-1] == "" and len(lines) == len(espb.records) + 2
    rows = list(csv.DictReader(io.StringIO(r.text)))
    assert [float(x["time_s"]) for x in rows] == [json.loads(x)["time_s"] for x in espb.records]


def test_csv_keeps_extra_keys_after_the_spec_columns_and_quotes_phases(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.records = [
        '{"company_number":"EX01","profile_id":0,"time_s":0.00,"pressure_kpa":101.30,"depth_m":0.10,'
        '"phase":"deployed","sensor_depth_m":0.12,"syringe_u":0.1210}',
        '{"company_number":"EX01","profile_id":0,"time_s":3.00,"pressure_kpa":101.30,"depth_m":0.10,'
        '"phase":"emergency_stop:remote stop, tof=-1mm","sensor_depth_m":0.12}',
    ]
    m = _download(station)
    text = station.http.get(f"/missions/{m['id']}.csv").text
    assert text.split("\r\n")[0] == SPEC_HEADER + ",syringe_u"
    assert text.split("\r\n")[1].endswith(",0.1210")
    assert '"emergency_stop:remote stop, tof=-1mm"' in text


def test_json_export(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = crafted.mission()
    m = _download(station)
    body = station.http.get(f"/missions/{m['id']}.json").json()
    assert body["mission"]["id"] == m["id"] and len(body["records"]) == len(espb.records)
    assert body["records"][0]["phase"] == "deployed" and body["verdict"]["pass"] is True


def test_same_download_twice_is_not_stored_twice(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = crafted.mission()
    first = _download(station)
    second = _download(station)
    assert second["id"] == first["id"] and second["duplicate"] is True
    assert len(station.http.get("/missions").json()) == 1


def _numbered(records: list[str]) -> list[str]:
    """Records as ESPA replays them: each with its flash-log seq."""
    return [json.dumps({**json.loads(r), "seq": i}, separators=(",", ":")) for i, r in enumerate(records, 1)]


def test_download_cut_short_is_kept_as_incomplete(station: RunningStation, espb: FakeEspb) -> None:
    # The float goes idle without STOP_DATA (link dropped mid-replay): what arrived is not lost.
    cut = Behaviour(ack="", lines=_numbered(crafted.mission())[:5], idle="FLOAT_IDLE_W_DATA")
    espb.behaviour["LISTENING"] = cut
    espb.behaviour["LISTENING_FROM"] = Behaviour(ack="", lines=[], idle="FLOAT_IDLE_W_DATA")
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 200, r.text
    m = r.json()
    assert m["complete"] is False and m["record_count"] == 5 and m["mate_pass"] is False
    # every later attempt resumes after the last record held (the float never gets further here)
    resumed = [x for x in espb.received if x.startswith("LISTENING_FROM ")]
    # ... until the timeout here (or 8 attempts in a row that bring no new record)
    assert espb.received.count("LISTENING") == 1 and m["attempts"] == 1 + len(resumed)
    assert len(resumed) >= 3 and set(resumed) == {"LISTENING_FROM 6"}
    assert len(station.http.get("/missions").json()) == 1  # the same partial replay is kept once


def test_download_is_retried_after_an_aborted_replay(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = _numbered(crafted.mission())
    espb.abort_next_replay_at(7)
    m = station.http.post("/missions/download", params={"timeout_s": 10}).json()
    assert m["complete"] is True and m["attempts"] == 2 and m["record_count"] == len(espb.records)
    # the second attempt asked only for what was missing, and the mission holds each record once
    assert "LISTENING_FROM 8" in espb.received
    seqs = [r["packet"]["seq"] for r in station.http.get(f"/missions/{m['id']}").json()["records"]]
    assert sorted(seqs) == sorted(json.loads(r)["seq"] for r in espb.records) and len(set(seqs)) == len(seqs)
    listing = station.http.get("/missions").json()
    assert [(x["complete"], x["record_count"]) for x in listing] == [(False, 7), (True, len(espb.records))]


def test_empty_flash_log_is_404_no_records(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = []
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 404 and "no stored records" in r.json()["detail"]
    assert station.http.get("/missions").json() == []


def test_unknown_mission_is_404_and_bad_ids_422(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = crafted.mission()
    m = _download(station)
    for path in ("/missions/999", "/missions/999.csv", "/missions/999.json", "/missions/999/verdict"):
        r = station.http.get(path)
        assert r.status_code == 404, path
        assert f"stored missions: [{m['id']}]" in r.json()["detail"]
    assert station.http.get("/missions/abc").status_code == 404
    assert station.http.get(f"/missions/{2**63}").status_code == 404  # beyond SQLite's integers
    assert station.http.get("/journal", params={"after_id": 2**63}).status_code == 422
    assert station.http.post("/missions/download", params={"timeout_s": -1}).status_code == 422


def test_journal_has_every_line_both_ways(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = crafted.mission()[:3]
    _download(station)
    station.wait_status(lambda b: b["command"] is None)
    lines = station.http.get("/journal", params={"limit": 5000}).json()
    tx = [x["text"] for x in lines if x["direction"] == "tx"]
    rx = [x["text"] for x in lines if x["direction"] == "rx"]
    assert "LISTENING" in tx and "STATUS" in tx
    assert espb.records[0] in rx and "STOP_DATA" in rx and "FLOAT_IDLE" in rx
    assert all(a["ts"] <= b["ts"] for a, b in zip(lines, lines[1:], strict=False))
    later = station.http.get("/journal", params={"after_id": lines[-1]["id"]}).json()
    assert all(x["id"] > lines[-1]["id"] for x in later)
    assert station.http.get("/journal", params={"limit": 0}).status_code == 422


def test_missions_and_journal_survive_a_restart(tmp_path: Path, espb: FakeEspb) -> None:
    espb.records = crafted.mission()
    settings = make_settings(tmp_path, espb.url)
    with run_station(settings) as st:
        st.wait_status(lambda b: b["serial"]["connected"])
        m = _download(st)
        csv_before = st.http.get(f"/missions/{m['id']}.csv").content
        n_journal = len(st.http.get("/journal", params={"limit": 5000}).json())
    with run_station(make_settings(tmp_path, espb.url)) as st:
        assert [x["id"] for x in st.http.get("/missions").json()] == [m["id"]]
        assert st.http.get(f"/missions/{m['id']}.csv").content == csv_before
        assert len(st.http.get("/journal", params={"limit": 5000}).json()) >= n_journal


def test_live_pre_descent_packet_is_kept_with_the_next_mission(
    station: RunningStation, espb: FakeEspb
) -> None:
    live = (
        '{"type":"pre_descent","company_number":"EX01","time":"0:00:12 FLOAT","utc_ms":0,"time_s":0.00,'
        '"pressure_kpa":101.33,"depth_m":0.10,"ref":"top","sensor_depth_m":0.12,"mission":1,"seq":0}'
    )
    espb.behaviour["GO"] = Behaviour(lines=[live], exec_s=0.2, idle="FLOAT_IDLE_W_DATA")
    assert station.http.post("/commands/GO").status_code == 200
    station.wait_status(lambda b: b["command"] is None)
    espb.records = crafted.mission()
    m = _download(station)
    assert m["predescent_live"]["time"] == "0:00:12 FLOAT" and m["predescent_live_at"] > m["started_at"] - 60
    assert m["predescent"]["phase"] == "deployed"  # the replay's own first row
    espb.records = crafted.mission()[:-1]
    assert _download(station)["predescent_live"] is None  # not carried into the next mission


def test_a_mission_flown_in_hil_mode_is_marked_hil(station: RunningStation, espb: FakeEspb) -> None:
    """Records of a HIL mission carry "hil": 1 (simulated depth): the stored mission says so, in
    the list, the detail and its CSV; a wet mission's does not."""
    espb.records = crafted.mission()
    wet = _download(station)
    assert wet["hil"] is False
    espb.records = [line[:-1] + ',"hil":1}' for line in crafted.mission()]
    hil = _download(station)
    assert hil["hil"] is True and hil["mate_pass"] is True
    listing = {m["id"]: m["hil"] for m in station.http.get("/missions").json()}
    assert listing == {wet["id"]: False, hil["id"]: True}
    assert station.http.get(f"/missions/{hil['id']}").json()["hil"] is True
    rows = list(csv.DictReader(io.StringIO(station.http.get(f"/missions/{hil['id']}.csv").text)))
    assert rows and all(r["hil"] == "1" for r in rows)
