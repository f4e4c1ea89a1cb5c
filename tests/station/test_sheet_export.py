"""The spreadsheet exports (docs/judges-and-csv.md): the sheet CSV read back as a spreadsheet reads it
(Python's csv module), one depth reference per column and an ISO 8601 UTC column; the judge-only CSV
with exactly the judge packets; the metadata beside them; and the mission list's kinds, each judged
by its own standard (a fit-plan mission is not a MATE FAIL)."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
from datetime import datetime
from pathlib import Path

import crafted
import pytest
from fake_espb import FakeEspb
from harness import RunningStation
from profile_float import ProfileFloat

from float_station import contract_gen
from float_station.fit import plan
from float_station.schemas import MissionMetadata

LENGTH = crafted.FLOAT_LENGTH_M
GO_UTC_MS = 1797481140000  # 2026-12-17T...: the float's clock at the pre-descent packet
BOTTOM_PHASES = ("descending", "hold_deep")  # the float's depth_m is the bottom's here (firmware)


def as_float_sends(lines: list[str]) -> list[str]:
    """Crafted records (depth_m = top) as ESPA replays them: explicit top and bottom depths, depth_m
    the bottom's while descending and holding deep, a row kind, the seq, UTC on the pre-descent row."""
    out = []
    for seq, line in enumerate(lines):
        p = json.loads(line)
        top = p["depth_m"]
        bottom = round(top + LENGTH, 2)
        p["depth_m"] = bottom if p["phase"] in BOTTOM_PHASES else top
        p.update(seq=seq, kind="pre_descent" if p["profile_id"] == 0 else "judge")
        p.update(depth_top_m=top, depth_bottom_m=bottom)
        if seq == 0:
            p["utc_ms"] = GO_UTC_MS
        out.append(json.dumps(p))
    return out


def with_event(lines: list[str]) -> list[str]:
    """An event row (a restarted hold) in the middle of profile 1's deep hold: not a judge packet."""
    event = json.loads(lines[6])
    event.update(kind="event", phase="hold_deep:restarted:depth_gap", seq=len(lines))
    return lines[:6] + [json.dumps(event)] + lines[6:]


def download(station: RunningStation) -> dict:
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 200, r.text
    return r.json()


def read_csv(station: RunningStation, path: str) -> list[dict[str, str]]:
    r = station.http.get(path)
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv"), r.text
    text = r.content.decode()
    assert text.splitlines()[0].split(",") == [c["name"] for c in contract_gen.SHEET_COLUMNS]
    return list(csv.DictReader(io.StringIO(text)))


def test_sheet_csv_has_one_reference_per_depth_column_and_utc(
    station: RunningStation, espb: FakeEspb
) -> None:
    espb.records = with_event(as_float_sends(crafted.mission()))
    m = download(station)
    rows = read_csv(station, f"/missions/{m['id']}.sheet.csv")
    sent = [json.loads(r) for r in espb.records]
    assert len(rows) == len(sent)

    for row, p in zip(rows, sent, strict=True):
        # depth_top_m is the top in every row and depth_bottom_m the bottom, whatever depth_m says.
        assert float(row["depth_top_m"]) == p["depth_top_m"]
        assert float(row["depth_bottom_m"]) == pytest.approx(float(row["depth_top_m"]) + LENGTH, abs=0.006)
        # depth_m is the float's own (the MATE line's), and depth_m_ref names its end.
        assert float(row["depth_m"]) == p["depth_m"]
        bottom_end = p["phase"].split(":")[0] in BOTTOM_PHASES
        assert row["depth_m_ref"] == ("bottom" if bottom_end else "top"), row
        # UTC as ISO 8601, read back by the standard parser: the pre-descent's plus mission time.
        at = datetime.fromisoformat(row["utc"])
        assert at.utcoffset() is not None and at.utcoffset().total_seconds() == 0, row["utc"]
        assert round(at.timestamp() * 1000) == GO_UTC_MS + round(p["time_s"] * 1000)

    # The seven packets of each hold are pointed out: 2 profiles x 2 holds x 7, as in the verdict.
    verdict = station.http.get(f"/missions/{m['id']}/verdict").json()
    marked = {(r["hold"], r["hold_packet"], int(r["seq"])) for r in rows if r["hold"]}
    expected = {
        (req["id"].split("_")[0], str(i), e["seq"])
        for prof in verdict["profiles"]
        for req in prof["requirements"]
        if req["id"] in ("deep_hold", "shallow_hold")
        for i, e in enumerate(req["evidence"], start=1)
    }
    assert len(marked) == 28 and marked == expected


def test_judge_csv_has_exactly_the_judge_packets(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = with_event(as_float_sends(crafted.mission()))
    m = download(station)
    rows = read_csv(station, f"/missions/{m['id']}.judge.csv")
    sent = [json.loads(r) for r in espb.records]
    judge_seqs = [i for i, p in enumerate(sent) if p["kind"] == "judge" and p["profile_id"] >= 1]
    assert [int(r["seq"]) for r in rows] == judge_seqs  # no pre-descent row, no event row
    assert all(r["kind"] == "judge" for r in rows)
    min_packets = station.http.get(f"/missions/{m['id']}/verdict").json()["requirements"][0]
    assert min_packets["detail"].startswith(f"{len(rows)} judge packets")
    everything = read_csv(station, f"/missions/{m['id']}.sheet.csv")
    assert [r for r in everything if int(r["seq"]) in judge_seqs] == rows  # the same rows, same cells


def fly(st: RunningStation, espb: FakeEspb, records: list[str]) -> dict:
    st.wait_status(lambda b: b["command"] is None)
    r = st.http.post("/commands/COMPANY_SET", json={"params": {"company": "EX42"}})  # GO refuses EX01
    assert r.status_code == 200, r.text
    st.wait_status(lambda b: b["command"] is None)
    r = st.http.post("/commands/GO")
    assert r.status_code == 200, r.text
    st.wait_status(lambda b: b["command"] is None)
    espb.records = records
    return download(st)


def plan_mission() -> list[str]:
    """The fitting test plan's flight: one profile, 5 packets (20 s) at 2.4 m bottom and 0.9 m top."""
    p = plan.PLAN_PROFILE_PARAMS
    deep = [p["deep_bottom_m"] - LENGTH + d for d in (0.03, -0.02, 0.0, 0.04, -0.01)]
    shallow = [p["shallow_top_m"] + d for d in (0.02, -0.03, 0.0, 0.01, -0.02)]
    lines, _ = crafted.profile(1, 5.0, deep=deep, shallow=shallow)
    return [crafted.record(0, 0.0, 0.10, "deployed"), *lines]


def test_a_fit_plan_mission_is_judged_by_the_plan_not_listed_as_a_mate_fail(
    st: RunningStation, espb: FakeEspb, pf: ProfileFloat
) -> None:
    r = st.http.post("/commands/PROFILE_SET", json={"params": plan.PLAN_PROFILE_PARAMS})
    assert r.status_code == 200, r.text
    fit = fly(st, espb, plan_mission())
    assert st.http.get(f"/missions/{fit['id']}/verdict").json()["pass"] is False  # by MATE: one profile

    r = st.http.post("/commands/PROFILE_SET", json={"params": plan.MATE_PROFILE_PARAMS})
    assert r.status_code == 200, r.text
    mate = fly(st, espb, crafted.mission())

    listed = {m["id"]: m for m in st.http.get("/missions").json()}
    f, m = listed[fit["id"]], listed[mate["id"]]
    assert (f["kind"], f["kind_label"]) == ("fit_plan", "fit test plan")
    assert f["mate_pass"] is None  # not a MATE run: no MATE pass/fail in the list
    assert f["verdict"] == {"pass": True, "standard": "fit test plan"}
    assert f["judged"]["summary"] == "plan flown"
    assert (m["kind"], m["mate_pass"]) == ("mate_run", True)
    assert m["verdict"] == {"pass": True, "standard": "MATE 2026"}
    for item in (f, m):  # the GO time in UTC, from the GO the station recorded
        assert item["go_at_utc"].endswith("Z")
        assert datetime.fromisoformat(item["go_at_utc"]).timestamp() == pytest.approx(item["go_at"], abs=1)
        assert item["go_at"] <= item["started_at"]

    # The shell's list says the same (float-station missions).
    cli = [str(Path(sys.executable).parent / "float-station"), "missions", "--url", st.base]
    lines = subprocess.run(cli, capture_output=True, text=True, timeout=60, check=True).stdout.splitlines()
    assert lines[0].startswith(f"{fit['id']}\t") and "\tfit test plan: plan flown\t" in lines[0], lines
    assert "MATE FAIL" not in lines[0] and lines[0].endswith(f"\tGO {f['go_at_utc']}")
    assert "\tMATE PASS\t" in lines[1] and "\tMATE run\t" in lines[1], lines

    # The detail carries the plan's own verdict: its one profile and its 5-packet holds.
    detail = st.http.get(f"/missions/{fit['id']}").json()
    assert detail["kind"] == "fit_plan" and detail["judged"]["pass"] is True
    holds = {r["id"]: r for r in detail["judged"]["verdict"]["profiles"][0]["requirements"]}
    assert len(holds["deep_hold"]["evidence"]) == 5 and len(holds["shallow_hold"]["evidence"]) == 5

    # The metadata names the kind, the profile's offsets and the bands for the sensor.
    meta = st.http.get(f"/missions/{mate['id']}.meta.json").json()
    MissionMetadata.model_validate(meta)  # the shape /openapi.json publishes
    assert meta["kind"] == "mate_run" and meta["company_number"] == pf.values["company"]
    port = pf.values["port_top_m"]
    assert meta["sensor"]["port_below_top_m"] == port and meta["sensor"]["float_length_m"] == LENGTH
    shallow = meta["sensor"]["shallow_band_top"]
    assert shallow["sensor_lo_m"] == pytest.approx(shallow["lo_m"] + port, abs=1e-3)
    assert [c["name"] for c in meta["columns"]] == [c["name"] for c in contract_gen.SHEET_COLUMNS]
    assert st.http.get(meta["files"]["judge_csv"].removeprefix("/api/v1")).status_code == 200
