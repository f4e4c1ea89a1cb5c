"""LISTENING survives drops, end to end: the real station downloads from the real float-sim while the
radio drops every few seconds; each cut replay resumes with LISTENING_FROM <last seq held + 1> and the
stored mission holds every record of the float's flash log exactly once."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import uvicorn

from float_station.app import create_app
from float_station.settings import Settings
from float_station.testing import FloatSim, flash_seqs, free_port, name_the_team

SPEED = 40
# Radio drops of 0.5 s (longer than ESPA's 300 ms packet retry) every 1.5 s of simulated time, from
# about when the float is back at the surface until long after any download: a whole replay (57
# packets, ~1.2 s) never fits between two drops, so only resuming can complete the log.
DROPS = [f"link_drop@{t:.1f}:0.5" for t in (300 + 1.5 * k for k in range(600))]

pytestmark = [pytest.mark.sim, pytest.mark.timeout(120)]


@pytest.fixture
def rig(tmp_path: Path) -> Iterator[tuple[str, Path]]:
    data = tmp_path / "sim"
    faults = [a for d in DROPS for a in ("--fault", d)]
    sim = FloatSim(*faults, speed=SPEED, data_dir=data, exit_with_parent=False)
    settings = Settings(
        port=sim.url,
        db_path=tmp_path / "station.sqlite3",
        http_port=free_port(),
        status_poll_s=0.5,
        auto_download=False,  # the test asks for the download itself, to count its attempts
    )
    server = uvicorn.Server(
        uvicorn.Config(create_app(settings), host="127.0.0.1", port=settings.http_port, log_level="warning")
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{settings.http_port}/api/v1", data
    finally:
        server.should_exit = True
        thread.join(timeout=15)
        sim.close()


def _wait_state(api: str, prefix: str, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        bridge = httpx.get(api + "/status", timeout=5).json().get("bridge") or {}
        if str(bridge.get("state", "")).startswith(prefix):
            return
        time.sleep(0.1)
    raise AssertionError(f"the float never reported {prefix}")


def test_a_download_cut_by_radio_drops_resumes_until_the_log_is_complete(rig: tuple[str, Path]) -> None:
    api, data = rig
    _wait_state(api, "CONNECTED", 30)
    name_the_team(api)  # the station refuses GO with the placeholder company number
    go = httpx.post(api + "/commands/GO", timeout=10)
    assert go.status_code == 200, go.text
    _wait_state(api, "CONNECTED_W_DATA", 60)  # the mission is flown, the float back at the surface

    r = httpx.post(api + "/missions/download", params={"timeout_s": 90}, timeout=100)
    assert r.status_code == 200, r.text
    mission = r.json()
    assert mission["complete"] is True, mission
    assert mission["attempts"] >= 2, "the drops should have cut at least one replay"

    records = httpx.get(api + f"/missions/{mission['id']}", timeout=10).json()["records"]
    seqs = [rec["packet"]["seq"] for rec in records]
    assert len(seqs) == len(set(seqs)), "a record stored twice"
    assert set(seqs) == flash_seqs(data), "every replayable flash row, none missing"
    sent, after = [], 0
    while page := httpx.get(api + "/journal", params={"after_id": after, "limit": 5000}, timeout=10).json():
        sent += [e["text"] for e in page if e["direction"] != "rx"]
        after = page[-1]["id"]
    assert any(t.startswith("LISTENING_FROM ") for t in sent), "resumed by record range"
