"""kill -9 the station during a download and restart it: the download resumes from the records already
on disk and completes, with every flash record exactly once and the same CSV as a download nothing
happened to.

Real components: a mission flown by float-sim, the interactive float-sim on that flash, the station as
its own process (`python -m float_station.cli serve`, SQLite on disk), SIGKILL. A byte-transparent TCP
relay (the USB cable) holds the float's lines after the k-th record so the kill lands with exactly k
records on disk (bench/faults_station.py has the rig). The rules around it (a new mission closes an
unfinished download; nothing is sent while the float is busy) are checked against the scripted ESPB."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "station"))

import crafted  # noqa: E402
import faults_station as rig  # noqa: E402
from fake_espb import Behaviour, FakeEspb  # noqa: E402
from harness import RunningStation, make_settings, run_station  # noqa: E402

needs_sim = pytest.mark.sim
pytestmark = [pytest.mark.timeout(120)]


@pytest.mark.sim
@needs_sim
@pytest.mark.parametrize("kills", [[20], [10, 25]], ids=["killed once", "killed again while resuming"])
def test_a_download_killed_with_sigkill_resumes_after_restart_and_completes(
    tmp_path: Path, kills: list[int]
) -> None:
    run = rig.run_kills(kills, tmp_path, again=True)

    # Each kill landed with exactly the records the relay let through on disk: some, not all.
    held = [sum(kills[: i + 1]) for i in range(len(kills))]
    assert run.held_at_kill == held
    assert held[-1] < len(run.flash)

    m = run.mission
    assert m["complete"] is True
    seqs = [r["packet"]["seq"] for r in run.records]
    assert len(seqs) == len(set(seqs)), "a record stored twice"
    assert seqs == sorted(seqs), "records out of the float's order"
    assert set(seqs) == run.flash, "every replayable flash record, none missing"
    assert len(run.records) == run.reference_records
    assert run.csv == run.reference_csv, "the CSV differs from an uninterrupted download's"

    # One mission, nothing left held: the partial became the mission, it was not stored beside it.
    assert [x["id"] for x in run.missions] == [m["id"]]
    assert run.held_after == 0
    assert run.command_left is None

    # The killed station asked for the whole log; each restarted one resumed by itself from the last
    # record it held (asked again once, to check the float still has that log) and never asked for
    # the whole log again.
    assert run.download_lines[0] == "LISTENING"
    resumed = run.download_lines[1:]
    assert len(resumed) == len(kills)
    for line, n_held in zip(resumed, held, strict=True):
        assert line == f"LISTENING_FROM {seqs[n_held - 1]}"

    # Downloading the whole log again afterwards yields the same mission, not a second one.
    assert run.again["duplicate"] is True and run.again["id"] == m["id"]
    assert run.again["complete"] is True and run.again["verified"] is True


def _numbered(records: list[str]) -> list[str]:
    return [json.dumps({**json.loads(r), "seq": i}, separators=(",", ":")) for i, r in enumerate(records, 1)]


def _hold_partial(st: RunningStation, espb: FakeEspb, n: int) -> None:
    """A download that got n records: the replay ended without STOP_DATA and resuming got no further."""
    espb.records = _numbered(crafted.mission())
    espb.next_behaviours["LISTENING"] = [Behaviour(ack="", lines=espb.records[:n], idle="FLOAT_IDLE_W_DATA")]
    espb.behaviour["LISTENING_FROM"] = Behaviour(ack="", lines=[], idle="FLOAT_IDLE_W_DATA")
    st.http.post("/missions/download", params={"timeout_s": 2})  # gives up: incomplete (200) or 504
    body = st.wait_status(lambda b: b["download"] is None and b["command"] is None)
    assert body["held_download"]["records"] == n and body["held_download"]["last_seq"] == n
    del espb.behaviour["LISTENING_FROM"]  # from now on the float replays what it is asked for


def test_a_restarted_station_waits_for_the_float_to_be_idle_before_resuming(tmp_path: Path) -> None:
    espb = FakeEspb()
    try:
        with run_station(make_settings(tmp_path, espb.url)) as st:
            st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None)
            _hold_partial(st, espb, 5)
        espb.state = "EXECUTING_CMD"  # e.g. still busy with the replay the old station started
        with run_station(make_settings(tmp_path, espb.url)) as st:
            held = st.wait_status(lambda b: b["held_download"] is not None)["held_download"]
            assert held["records"] == 5 and held["last_seq"] == 5
            asked = [x for x in espb.received if x.startswith("LISTENING")]
            start = len(espb.received)
            for _ in range(3):  # three STATUS polls answered "busy": nothing is commanded meanwhile
                espb.wait_received(lambda x: x == "STATUS", start=start)
                start = espb.received.index("STATUS", start) + 1
            assert [x for x in espb.received if x.startswith("LISTENING")] == asked
            espb.state = "CONNECTED_W_DATA"
            st.wait_status(lambda b: b["held_download"] is None and b["download"] is None, timeout=15)
            listing = st.http.get("/missions").json()
            assert [(x["complete"], x["record_count"]) for x in listing] == [
                (False, 5),
                (True, len(espb.records)),
            ]
            assert [x for x in espb.received if x.startswith("LISTENING")][-1] == "LISTENING_FROM 5"
    finally:
        espb.close()


def test_a_new_mission_closes_the_unfinished_download_and_keeps_its_records(tmp_path: Path) -> None:
    espb = FakeEspb()
    try:
        with run_station(make_settings(tmp_path, espb.url)) as st:
            st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None)
            _hold_partial(st, espb, 5)
            live = json.dumps({**json.loads(espb.records[0]), "type": "pre_descent", "seq": 0})
            espb.behaviour["GO"] = Behaviour(lines=[live], exec_s=0.2, idle="FLOAT_IDLE_W_DATA")
            assert st.http.post("/commands/GO").status_code == 200
            st.wait_status(lambda b: b["held_download"] is None and b["command"] is None)
            # the 5 records stay stored (once) as the incomplete mission; the next download is whole
            m = st.http.post("/missions/download", params={"timeout_s": 10}).json()
            assert m["complete"] is True and m["verified"] is True and m["record_count"] == len(espb.records)
            listing = st.http.get("/missions").json()
            assert [(x["complete"], x["record_count"]) for x in listing] == [
                (False, 5),
                (True, len(espb.records)),
            ]
            assert [x for x in espb.received if x.startswith("LISTENING")][-1] == "LISTENING"
    finally:
        espb.close()


def test_a_held_download_is_not_stitched_to_a_log_the_float_no_longer_holds(tmp_path: Path) -> None:
    espb = FakeEspb()
    try:
        with run_station(make_settings(tmp_path, espb.url)) as st:
            st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None)
            _hold_partial(st, espb, 5)
            # Meanwhile the float's log was replaced (a new mission in a fresh file: seqs from 100).
            new_log = [json.dumps({**json.loads(r), "seq": 99 + i}) for i, r in enumerate(espb.records, 1)]
            espb.records = new_log
            m = st.http.post("/missions/download", params={"timeout_s": 10}).json()
            asked = [x for x in espb.received if x.startswith("LISTENING")]
            assert asked[-2:] == ["LISTENING_FROM 5", "LISTENING"], "checked, then the new log whole"
            assert m["complete"] is True and m["verified"] is True
            records = st.http.get(f"/missions/{m['id']}").json()["records"]
            assert [r["raw"] for r in records] == new_log
            listing = st.http.get("/missions").json()
            assert [(x["complete"], x["record_count"]) for x in listing] == [(False, 5), (True, len(new_log))]
            assert st.status()["held_download"] is None
    finally:
        espb.close()
