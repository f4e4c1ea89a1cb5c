"""The post-recovery transmission without asking (auto_download.py): once the float is back with
the data of a mission this station started, the station downloads it by itself, journals what it
did, resumes after a radio or serial drop, and can be switched off and on."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import crafted
import httpx
import pytest
from fake_espb import Behaviour, FakeEspb
from harness import RunningStation, WsWatcher, make_settings, of_type, run_station, watching

from float_station.store import Store


def _numbered(records: list[str]) -> list[str]:
    return [json.dumps({**json.loads(r), "seq": i}, separators=(",", ":")) for i, r in enumerate(records, 1)]


@pytest.fixture
def auto(tmp_path: Path, espb: FakeEspb) -> Iterator[tuple[RunningStation, WsWatcher]]:
    espb.records = _numbered(crafted.mission())
    # The mission ends with the float back at the surface, idle and holding its data.
    espb.behaviour["GO"] = Behaviour(exec_s=0.3, idle="FLOAT_IDLE_W_DATA")
    with run_station(make_settings(tmp_path, espb.url, auto_download=True)) as st:
        st.wait_linked()
        with watching(st) as ws:
            yield st, ws


def _notes(st: RunningStation) -> list[str]:
    return [h["text"] for h in st.http.get("/history").json() if h["kind"] == "station"]


def test_the_float_back_with_data_is_downloaded_without_asking(
    auto: tuple[RunningStation, WsWatcher], espb: FakeEspb
) -> None:
    st, ws = auto
    assert st.status()["auto_download"]["enabled"] is True
    assert st.http.post("/commands/GO").status_code == 200
    ws.wait_for(of_type("auto_download", state="waiting"))
    ws.wait_for(of_type("auto_download", state="downloading"), timeout=10)
    done = ws.wait_for(of_type("auto_download", state="done"), timeout=20)
    mission = st.http.get(f"/missions/{done['mission_id']}").json()
    assert mission["complete"] and mission["record_count"] == len(espb.records)
    assert espb.received.count("LISTENING") == 1  # sent by the station itself, once
    notes = _notes(st)
    assert any("GO accepted: its data will be downloaded automatically" in n for n in notes), notes
    assert any(f"automatic download done: mission {done['mission_id']}" in n for n in notes), notes
    # the journal holds the LISTENING it sent; the station's log what it decided, both on disk
    assert "LISTENING" in [h["text"] for h in st.http.get("/history").json() if h["kind"] == "tx"]
    assert st.status()["auto_download"]["state"] == "done"


def test_switched_off_it_waits_for_the_operator_and_switched_on_it_downloads(
    auto: tuple[RunningStation, WsWatcher], espb: FakeEspb
) -> None:
    st, ws = auto
    r = st.http.put("/auto-download", json={"enabled": False})
    assert r.status_code == 200 and r.json()["enabled"] is False
    assert st.http.put("/auto-download", json={"enabled": "no"}).status_code == 422
    assert st.http.post("/commands/GO").status_code == 200
    st.wait_status(lambda b: b["bridge"]["state"] == "CONNECTED_W_DATA" and b["command"] is None)
    # Three STATUS polls with the float ready and holding data: the station sent no LISTENING.
    seen = len(espb.received)
    for _ in range(3):
        espb.wait_received(lambda x: x == "STATUS", start=seen)
        seen = len(espb.received)
    assert "LISTENING" not in espb.received
    assert st.status()["auto_download"] == {
        "enabled": False,
        "armed": True,
        "state": "off",
        "mission_id": None,
        "detail": "switched off: download with LISTENING",
    }
    st.http.put("/auto-download", json={"enabled": True})
    done = ws.wait_for(of_type("auto_download", state="done"), timeout=20)
    assert st.http.get(f"/missions/{done['mission_id']}").json()["complete"]
    notes = _notes(st)
    assert any("automatic download switched off by a request from 127.0.0.1" in n for n in notes), notes
    assert any("automatic download switched on" in n for n in notes), notes


def test_a_radio_drop_mid_download_resumes_from_the_last_record_held(
    auto: tuple[RunningStation, WsWatcher], espb: FakeEspb
) -> None:
    st, ws = auto
    espb.abort_next_replay_at(7)
    assert st.http.post("/commands/GO").status_code == 200
    done = ws.wait_for(of_type("auto_download", state="done"), timeout=30)
    assert "LISTENING_FROM 8" in espb.received and espb.received.count("LISTENING") == 1
    m = st.http.get(f"/missions/{done['mission_id']}").json()
    assert m["complete"] and len({r["packet"]["seq"] for r in m["records"]}) == len(espb.records)


def test_a_serial_drop_mid_download_resumes_once_espb_is_back(
    auto: tuple[RunningStation, WsWatcher], espb: FakeEspb
) -> None:
    st, ws = auto
    # The replay stops after 7 records and the USB cable is pulled.
    espb.next_behaviours["LISTENING"] = [Behaviour(ack="", lines=espb.records[:7], idle=None)]
    assert st.http.post("/commands/GO").status_code == 200
    ws.wait_for(lambda e: e.get("type") == "record" and e.get("seq") == 6, timeout=20)
    espb.go_away()
    ws.wait_for(of_type("serial", connected=False))
    espb.state = "CONNECTED_W_DATA"  # the float kept its data
    espb.come_back()
    done = ws.wait_for(of_type("auto_download", state="done"), timeout=40)
    assert "LISTENING_FROM 8" in espb.received
    m = st.http.get(f"/missions/{done['mission_id']}").json()
    assert m["complete"] and m["record_count"] == len(espb.records)


def test_stop_calls_the_automatic_download_off(
    auto: tuple[RunningStation, WsWatcher], espb: FakeEspb
) -> None:
    st, ws = auto
    espb.behaviour["GO"] = Behaviour(exec_s=5.0, idle="FLOAT_IDLE_W_DATA")  # still under way at the STOP
    assert st.http.post("/commands/GO").status_code == 200
    ws.wait_for(of_type("auto_download", state="waiting"))
    st.http.post("/commands/STOP")  # whatever the scripted ESPB answers (it is busy with GO here)
    off = ws.wait_for(of_type("auto_download", state="idle", detail="called off by STOP"))
    assert off["armed"] is False
    assert any("automatic download called off by STOP" in n for n in _notes(st))


def test_stop_mid_download_ends_it_with_the_records_kept_and_no_listening_of_its_own(
    auto: tuple[RunningStation, WsWatcher], espb: FakeEspb
) -> None:
    st, ws = auto
    # The replay brings 7 records, then the radio goes quiet: the operator pulls the float with STOP.
    espb.next_behaviours["LISTENING"] = [Behaviour(ack="", lines=espb.records[:7], idle=None)]
    espb.behaviour["STOP"] = Behaviour(idle="FLOAT_IDLE_W_DATA")  # still holding its data
    assert st.http.post("/commands/GO").status_code == 200
    ws.wait_for(lambda e: e.get("type") == "record" and e.get("seq") == 6, timeout=20)
    assert st.http.post("/commands/STOP").status_code == 200
    ended = ws.wait_for(lambda e: e.get("type") == "log" and "STOP ended the download" in e["text"])
    assert "7 records kept as incomplete mission" in ended["text"]
    st.wait_status(lambda b: b["bridge"]["state"] == "CONNECTED_W_DATA" and b["command"] is None)
    # Three STATUS polls with the float idle, linked and holding data: STOP was the last word.
    seen = len(espb.received)
    for _ in range(3):
        espb.wait_received(lambda x: x == "STATUS", start=seen)
        seen = len(espb.received)
    assert not [x for x in espb.received if x.startswith("LISTENING_FROM")], espb.received
    assert st.status()["auto_download"]["state"] == "idle"
    kept = st.http.get("/missions").json()
    assert [(m["complete"], m["record_count"]) for m in kept] == [(False, 7)]
    # The operator's LISTENING continues where the STOP left it (from the last record held, asked again
    # to check the float still holds the same log).
    r = st.http.post("/missions/download", params={"timeout_s": 20})
    assert r.status_code == 200, r.text
    assert espb.received[-1] == "LISTENING_FROM 7" and r.json()["complete"] is True
    assert r.json()["record_count"] == len(espb.records) and "stopped" not in r.json()


def test_stop_mid_download_answers_the_operators_download_with_the_part_kept(
    tmp_path: Path, espb: FakeEspb
) -> None:
    espb.behaviour["STOP"] = Behaviour(idle="FLOAT_IDLE_W_DATA")
    stop, r = _stop_the_operators_download(tmp_path, espb)
    assert stop == 200 and r.status_code == 200, r.text
    body = r.json()
    assert body["stopped"] is True and body["complete"] is False and body["record_count"] == 5
    assert not [x for x in espb.received if x.startswith("LISTENING_FROM")], espb.received


def _stop_the_operators_download(tmp_path: Path, espb: FakeEspb) -> tuple[int, httpx.Response]:
    """The operator's download of a float whose replay goes quiet after 5 records, and a STOP sent
    once 5 have come (ESPB's answer to STOP is the test's): the STOP's status and the download's answer."""
    espb.records = _numbered(crafted.mission())
    espb.behaviour["LISTENING"] = Behaviour(ack="", lines=espb.records[:5], idle=None)
    espb.state = "CONNECTED_W_DATA"
    with run_station(make_settings(tmp_path, espb.url)) as st, watching(st) as ws:
        st.wait_linked()
        with ThreadPoolExecutor(1) as pool:
            answer = pool.submit(st.http.post, "/missions/download", params={"timeout_s": 30})
            ws.wait_for(lambda e: e.get("type") == "record" and e.get("seq") == 4, timeout=20)
            stop = st.http.post("/commands/STOP").status_code
            return stop, answer.result(timeout=40)


def test_a_stop_the_float_never_acknowledged_leaves_the_download_to_resume(
    tmp_path: Path, espb: FakeEspb
) -> None:
    """Only a STOP the float took ends a download: one that timed out (the radio lost it) changed
    nothing on the float, so the station resumes the replay as after any cut."""
    # No STOP_RECVD (the station's ACK timeout fails the STOP); the cut replay then ends idle with data.
    espb.behaviour["STOP"] = Behaviour(ack="", exec_s=1.5, idle="FLOAT_IDLE_W_DATA")
    stop, r = _stop_the_operators_download(tmp_path, espb)
    assert stop == 504, "no ACK: the STOP failed, not committed"
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["complete"] is True and "stopped" not in body, body
    assert any(x.startswith("LISTENING_FROM") for x in espb.received), espb.received


def test_a_stop_before_the_station_resumes_a_held_download_leaves_it_to_the_operator(
    tmp_path: Path, espb: FakeEspb
) -> None:
    """A station restarted mid-download resumes it by itself once the float is free, unless the
    operator sent STOP meanwhile: the records stay held and the operator's LISTENING continues them."""
    espb.records = _numbered(crafted.mission())
    settings = make_settings(tmp_path, espb.url)
    store = Store(settings.db_path)  # what a station killed mid-download left behind
    store.hold_begin(time.time())
    for record in espb.records[:5]:
        store.hold_record(time.time(), record)
    store.close()
    espb.state = "EXECUTING_CMD"  # the float is busy: the station waits before it resumes
    espb.behaviour["STOP"] = Behaviour(idle="FLOAT_IDLE_W_DATA")
    with run_station(settings) as st, watching(st) as ws:
        st.wait_linked()
        assert st.status()["held_download"]["records"] == 5
        assert st.http.post("/commands/STOP").status_code == 200
        ws.wait_for(lambda e: e.get("type") == "log" and "not resumed by itself" in e["text"])
        st.wait_status(lambda b: b["bridge"]["state"] == "CONNECTED_W_DATA" and b["command"] is None)
        seen = len(espb.received)
        for _ in range(3):  # three polls with the float free: the station sends nothing of its own
            espb.wait_received(lambda x: x == "STATUS", start=seen)
            seen = len(espb.received)
        assert not [x for x in espb.received if x.startswith("LISTENING")], espb.received
        assert st.status()["held_download"]["records"] == 5
