"""A replay's announced total (DATA_TOTAL <records> <bytes>): parsed, carried in the download progress
over REST and the WebSocket with an ETA, counted right across a resume, and absent from an older float."""

from __future__ import annotations

import asyncio
import json
import threading
import time

import crafted
import httpx
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher

from float_station.download import Download
from float_station.protocol import DataTotalLine, LogLine, parse_line


def _numbered(records: list[str]) -> list[str]:
    return [json.dumps({**json.loads(r), "seq": i}, separators=(",", ":")) for i, r in enumerate(records, 1)]


def test_data_total_line_parses_and_a_malformed_one_stays_a_log_line() -> None:
    ev = parse_line("DATA_TOTAL 57 13104", 1.0)
    assert isinstance(ev, DataTotalLine) and (ev.records, ev.bytes) == (57, 13104)
    for bad in ("DATA_TOTAL", "DATA_TOTAL 5", "DATA_TOTAL -1 3", "DATA_TOTAL 5 x", "DATA_TOTAL 1 2 3"):
        assert isinstance(parse_line(bad, 1.0), LogLine), bad


def test_progress_carries_the_total_and_reaches_rest_and_the_websocket(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.records = _numbered(crafted.mission())
    espb.announce_total = True
    size = sum(len(r) + 2 for r in espb.records)
    start = len(ws.events)
    r = station.http.post("/missions/download", params={"timeout_s": 10})
    assert r.status_code == 200, r.text
    assert r.json()["record_count"] == len(espb.records)
    first = ws.wait_for(lambda e: e["type"] == "download" and e.get("total_records") is not None, start=start)
    assert first["total_records"] == len(espb.records) and first["total_bytes"] == size
    last = ws.wait_for(
        lambda e: e["type"] == "download" and e["state"] == "running" and e["records"] == len(espb.records),
        start=start,
    )
    assert last["bytes"] == size and last["eta_s"] == 0.0
    assert ws.wait_for(lambda e: e["type"] == "download" and e["state"] == "stored", start=start)[
        "total_records"
    ] == len(espb.records)


def test_rest_status_shows_the_total_while_the_download_runs(station: RunningStation, espb: FakeEspb) -> None:
    records = _numbered(crafted.mission())
    size = sum(len(r) + 2 for r in records)
    # The float announces 2x the records but sends half, then stalls: the status shows n / N meanwhile.
    espb.behaviour["LISTENING"] = Behaviour(
        ack="", lines=[f"DATA_TOTAL {len(records)} {size}", *records[:5]], idle=None
    )
    waiter = threading.Thread(
        target=lambda: httpx.post(
            f"{station.base}/api/v1/missions/download", params={"timeout_s": 2}, timeout=10
        ),
        daemon=True,
    )
    waiter.start()
    body = station.wait_status(lambda b: (b["download"] or {}).get("records") == 5, timeout=5)
    dl = body["download"]
    assert dl["total_records"] == len(records) and dl["total_bytes"] == size
    assert dl["bytes"] == sum(len(r) + 2 for r in records[:5])
    waiter.join(10)  # the download times out (the float never finishes); its records stay held


def test_an_older_float_without_a_total_still_downloads(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.records = _numbered(crafted.mission())
    start = len(ws.events)
    m = station.http.post("/missions/download", params={"timeout_s": 10}).json()
    assert m["complete"] and m["record_count"] == len(espb.records)
    prog = ws.wait_for(lambda e: e["type"] == "download" and e["state"] == "stored", start=start)
    assert prog["total_records"] is None and prog["total_bytes"] is None


def test_a_resumed_download_totals_the_records_held_plus_the_rest(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    espb.records = _numbered(crafted.mission())
    espb.announce_total = True
    total = len(espb.records)
    size = sum(len(r) + 2 for r in espb.records)
    espb.next_behaviours["LISTENING"] = [
        Behaviour(ack="", lines=[f"DATA_TOTAL {total} {size}", *espb.records[:7]], idle="FLOAT_IDLE_W_DATA")
    ]
    start = len(ws.events)
    m = station.http.post("/missions/download", params={"timeout_s": 10}).json()
    assert m["complete"] and m["attempts"] == 2
    resumed = ws.wait_for(
        lambda e: (
            e["type"] == "download"
            and e["state"] == "running"
            and e["records"] == 7
            and e["total_records"] == total
        ),
        start=start,
    )
    assert resumed["total_bytes"] == size  # 7 held + the 8th.. announced by LISTENING_FROM 8


def _download(started_at: float) -> Download:
    """A Download outside the station: its done future on a loop of its own (none runs here)."""
    return Download(started_at=started_at, done=asyncio.new_event_loop().create_future())


def test_announce_does_not_count_the_record_a_resume_sends_back_to_check() -> None:
    dl = _download(time.time())
    records = _numbered(crafted.mission())
    for r in records[:4]:
        dl.add(1.0, r)
    dl.unconfirmed = True  # the float will send seq 4 again first, only to prove its log is unchanged
    rest = records[3:]
    dl.announce(2.0, len(rest), sum(len(r) + 2 for r in rest))
    assert dl.total_records == len(records)
    assert dl.total_bytes == sum(len(r) + 2 for r in records)
    dl.done.get_loop().close()


def test_eta_follows_the_byte_rate_since_the_total() -> None:
    dl = _download(0.0)
    dl.announce(10.0, 4, 400)
    assert dl.eta_s(11.0) is None  # nothing received yet: no rate
    dl.add(11.0, "x" * 98)  # 100 bytes with the line ending
    assert dl.eta_s(12.0) == 6.0  # 100 B in 2 s, 300 B left
    for _ in range(3):
        dl.add(13.0, "x" * 98)
    assert dl.eta_s(14.0) == 0.0
    dl.done.get_loop().close()


def test_each_record_event_carries_its_utc_and_a_provisional_verdict(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher
) -> None:
    records = [json.loads(r) for r in _numbered(crafted.mission())]
    records[0]["utc_ms"] = 1_800_000_000_000  # the pre-descent packet of a float whose clock was set
    espb.records = [json.dumps(r, separators=(",", ":")) for r in records]
    start = len(ws.events)
    m = station.http.post("/missions/download", params={"timeout_s": 10}).json()
    assert m["complete"] and m["mate_pass"] is True
    ws.wait_for(lambda e: e["type"] == "mission", start=start)  # published after every record event
    events = ws.events[start:]
    got = [e for e in events if e["type"] == "record"]
    assert len(got) == len(records)
    for e, r in zip(got, records, strict=True):
        assert e["utc_ms"] == 1_800_000_000_000 + round((r["time_s"] - records[0]["time_s"]) * 1000)
    verdicts = [e for e in events if e["type"] == "verdict"]
    # Judged again as records arrive in amortised O(1) each (every record while there are few, then
    # each time they grew by 1/16), and once more on the last one.
    assert 0 < len(verdicts) <= len(records) and all(v["provisional"] for v in verdicts)
    assert verdicts[0]["verdict"]["pass"] is False and verdicts[-1]["verdict"]["pass"] is True
    stored = station.http.get(f"/missions/{m['id']}/verdict").json()

    def judged(reqs: list[dict]) -> list[dict]:  # REST fills absent optional keys with null
        return [{k: v for k, v in r.items() if v is not None} for r in reqs]

    assert judged(verdicts[-1]["verdict"]["requirements"]) == judged(stored["requirements"]), "all judged"
    detail = station.http.get(f"/missions/{m['id']}").json()["records"]
    assert [r["utc_ms"] for r in detail] == [e["utc_ms"] for e in got]  # REST agrees with the events
