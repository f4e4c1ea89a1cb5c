"""The float's whole flash log with a stored mission (LOG_FETCH, log_fetch.py) against a scripted ESPB:
every row of that mission kept once in seq order, another mission's rows left out, a fetch cut without
STOP_DATA resumed from the next seq with the total still right, a complete one never asked again, and
the mission's download untouched."""

from __future__ import annotations

import json
import threading

import crafted
import httpx
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher

MISSION = 3  # the float's own mission number in its rows


def _row(seq: int, mission: int = MISSION, **fields: object) -> str:
    """A replayed row; ``mission`` is the test's own mark (the float's JSON has none)."""
    return json.dumps({**fields, "seq": seq, "mission": mission}, separators=(",", ":"))


def _flash() -> tuple[list[str], list[str]]:
    """(the download's records, the flash log): the records at odd seqs, a 1-Hz sample between each two,
    then a later mission's rows (the rows carry no mission number: its pre-descent row ends ours)."""
    download, flash = [], []
    for i, raw in enumerate(crafted.mission()):
        rec = _row(2 * i + 1, **json.loads(raw))
        download.append(rec)
        flash.append(rec)
        flash.append(_row(2 * i + 2, kind="sample", time_s=i + 0.5, depth_top_m=1.0, syringe_u=0.5))
    n = len(flash)  # a later mission in the same file: its pre-descent row, then its samples
    flash.append(_row(n + 1, mission=MISSION + 1, kind="pre_descent", phase="deployed", time_s=0))
    flash += [_row(n + k + 2, mission=MISSION + 1, kind="sample", time_s=k) for k in range(2)]
    return download, flash


def _total(rows: list[str]) -> str:
    return f"DATA_TOTAL {len(rows)} {sum(len(r) + 2 for r in rows)}"


def test_a_fetch_cut_by_the_radio_resumes_and_keeps_every_row_of_the_mission_once(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    download, flash = _flash()
    espb.records = download
    mission = station.http.post("/missions/download", params={"timeout_s": 10}).json()
    assert station.http.get(f"/missions/{mission['id']}/flash-log").status_code == 404  # never fetched

    cut = 10  # the 11th row was not delivered: the float ends its replay without STOP_DATA
    espb.next_behaviours["LOG_FETCH"] = [
        Behaviour(ack="", lines=[_total(flash), *flash[:cut]], idle="FLOAT_IDLE_W_DATA"),
        Behaviour(ack="", lines=[_total(flash[cut:]), *flash[cut:], "STOP_DATA"], idle="FLOAT_IDLE_W_DATA"),
    ]
    start = len(ws.events)
    r = station.http.post(f"/missions/{mission['id']}/flash-log", timeout=30)
    assert r.status_code == 200, r.text
    body = r.json()
    ours = [json.loads(x) for x in flash if json.loads(x)["mission"] == MISSION]
    assert body["complete"] is True and body["attempts"] == 2
    assert body["rows"] == body["total_records"] == len(ours)
    fetches = [line for line in espb.received if line.startswith("LOG_FETCH")]
    assert fetches == ["LOG_FETCH 1", f"LOG_FETCH {json.loads(flash[cut - 1])['seq'] + 1}"]

    held = station.http.get(f"/missions/{mission['id']}/flash-log", params={"packets": "true"}).json()
    assert [p["seq"] for p in held["packets"]] == [p["seq"] for p in ours]
    assert sum(p.get("kind") == "sample" for p in held["packets"]) == len(download)
    # The mission's download is what LISTENING brought, nothing more.
    assert station.http.get(f"/missions/{mission['id']}").json()["record_count"] == len(download)
    ended = ws.wait_for(lambda e: e["type"] == "log_fetch" and e["state"] == "stored", start=start)
    assert ended["rows"] == len(ours) and ended["mission_id"] == mission["id"]
    assert station.status()["log_fetch"] is None

    again = station.http.post(f"/missions/{mission['id']}/flash-log", timeout=30).json()
    assert again["attempts"] == 0 and again["rows"] == len(ours)
    assert len([line for line in espb.received if line.startswith("LOG_FETCH")]) == 2  # nothing sent again


def test_a_mission_that_does_not_exist_is_refused_with_the_stored_ones(station: RunningStation) -> None:
    r = station.http.post("/missions/77/flash-log")
    assert r.status_code == 404 and "no mission 77" in r.json()["detail"]
    assert station.http.get("/missions/0/flash-log").status_code == 422


def test_the_operators_stop_ends_the_fetch_and_no_log_fetch_follows_it(
    station: RunningStation, espb: FakeEspb
) -> None:
    download, flash = _flash()
    espb.records = download
    mission = station.http.post("/missions/download", params={"timeout_s": 10}).json()
    # The float sends a few rows, then keeps replaying (no idle) until STOP ends its job.
    espb.next_behaviours["LOG_FETCH"] = [Behaviour(ack="", lines=[_total(flash), *flash[:5]], idle=None)]
    answer: dict[str, httpx.Response] = {}
    worker = threading.Thread(
        target=lambda: answer.setdefault(
            "r", httpx.post(f"{station.base}/api/v1/missions/{mission['id']}/flash-log", timeout=30)
        )
    )
    worker.start()
    station.wait_status(lambda b: (b.get("log_fetch") or {}).get("rows") == 5, timeout=10)
    assert station.http.post("/commands/STOP", json={"params": {}}).status_code == 200
    worker.join(timeout=30)
    body = answer["r"].json()
    assert answer["r"].status_code == 200, body
    assert body["stopped"] is True and body["complete"] is False and body["rows"] == 5
    assert [line for line in espb.received if line.startswith("LOG_FETCH")] == ["LOG_FETCH 1"]
