"""Watchers never write to ESPB (issue 15): refreshes share one rate-limited STATUS request, and a
forced refresh needs command rights."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import httpx
from fake_espb import FakeEspb
from harness import make_settings, run_station
from hostile import LAN, TOKEN, needs_lan


def _status_lines(espb: FakeEspb, start: int) -> int:
    return sum(1 for line in espb.received[start:] if line == "STATUS")


def test_concurrent_refreshes_share_one_rate_limited_status_request(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(make_settings(tmp_path, espb.url, status_poll_s=3600)) as st:
        st.wait_status(lambda b: b["bridge"] is not None)
        start = len(espb.received)
        t0 = time.monotonic()

        def refresh_loop() -> None:
            with httpx.Client(base_url=st.base + "/api/v1", timeout=10) as c:
                for _ in range(10):
                    assert c.post("/status/refresh").status_code == 200

        threads = [threading.Thread(target=refresh_loop) for _ in range(12)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        elapsed = time.monotonic() - t0
        # 120 refreshes: at most one STATUS line per second (status_refresh_min_s), plus the first.
        assert _status_lines(espb, start) <= int(elapsed / 1.0) + 2  # status_refresh_min_s = 1 s


@needs_lan
def test_a_forced_refresh_needs_command_rights(tmp_path: Path, espb: FakeEspb) -> None:
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0", control_token=TOKEN, status_poll_s=3600)
    with run_station(settings, bind="0.0.0.0") as st:
        st.wait_status(lambda b: b["bridge"] is not None)
        remote = f"http://{LAN}:{settings.http_port}/api/v1"
        start = len(espb.received)
        r = httpx.post(remote + "/status/refresh", timeout=5)
        assert r.status_code == 401 and "need the control token" in r.json()["detail"]
        assert httpx.get(remote + "/status", timeout=5).status_code == 200  # the cached one is open
        # A command from the station's own computer goes down the same line after anything queued.
        assert st.http.post("/commands/DEBUG").status_code == 200
        espb.wait_received(lambda line: line == "DEBUG", start=start)
        assert _status_lines(espb, start) == 0
        r = httpx.post(remote + "/status/refresh", headers={"Authorization": f"Bearer {TOKEN}"})
        assert r.status_code == 200 and _status_lines(espb, start) == 1
