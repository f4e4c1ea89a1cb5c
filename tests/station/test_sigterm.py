"""Issue 22 item 8: the station stops within 5 s of SIGTERM whatever it is doing (a download waiting
for the rest of its replay, watchers rebuilding replays, WebSockets open), and loses nothing stored:
the records held so far and every journaled line are on disk. `float-station serve` as a process."""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import crafted
import httpx
from fake_espb import Behaviour, FakeEspb
from websockets.sync.client import connect

from float_station.testing import free_port


def test_sigterm_mid_download_and_replays_stops_within_5_s_and_keeps_what_came(
    tmp_path: Path, espb: FakeEspb
) -> None:
    records = crafted.mission()
    espb.records = records
    db = tmp_path / "station.sqlite3"
    port = free_port()
    cmd = [sys.executable, "-m", "float_station.cli", "serve", "--serial", espb.url, "--port", str(port)]
    cmd += ["--db", str(db), "--log-level", "warning", "--no-time-sync"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    base = f"http://127.0.0.1:{port}/api/v1"
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                if httpx.get(base + "/status", timeout=1).json()["bridge"] is not None:
                    break
            except (httpx.HTTPError, ValueError, KeyError, TypeError):
                pass
            assert time.monotonic() < deadline and proc.poll() is None, "the station did not come up"
            time.sleep(0.1)
        first = httpx.post(base + "/missions/download", params={"timeout_s": 20}, timeout=30).json()
        # The next replay sends half its records and then nothing: the download waits for the rest.
        espb.next_behaviours["LISTENING"] = [Behaviour(ack="", lines=records[: len(records) // 2], idle=None)]
        espb.records = []
        busy = [
            threading.Thread(
                target=lambda: httpx.post(base + "/missions/download", params={"timeout_s": 300}, timeout=60)
            )
        ]
        busy += [
            threading.Thread(target=lambda: httpx.get(f"{base}/missions/{first['id']}/replay", timeout=60))
            for _ in range(4)
        ]
        for t in busy:
            t.daemon = True
            t.start()
        ws = connect(f"ws://127.0.0.1:{port}/api/v1/ws", open_timeout=5)
        deadline = time.monotonic() + 10
        while (httpx.get(base + "/status", timeout=5).json().get("download") or {}).get("records", 0) < len(
            records
        ) // 2:
            assert time.monotonic() < deadline, "the download never got under way"
            time.sleep(0.05)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=15)
        took = time.monotonic() - t0
        ws.close()
        assert took <= 5.0, f"the station took {took:.1f} s to stop after SIGTERM"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    con = sqlite3.connect(db)
    held = con.execute("SELECT count(*) FROM held_records").fetchone()[0]
    journaled = con.execute(
        "SELECT count(*) FROM journal WHERE direction = 'rx' AND text LIKE '{%'"
    ).fetchone()[0]
    con.close()
    assert held == len(records) // 2, "every record that came is held for the resume"
    assert journaled >= len(records) + len(records) // 2
