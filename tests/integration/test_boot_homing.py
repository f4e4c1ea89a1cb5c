"""At start the real float-sim homes its syringe: the station shows it as the float's boot homing, with
its estimate, and never as "a command this station did not send" (the banner every start used to show),
although it connects after the float has begun (float-sim's first lines go out before the station
is on the line: the float repeats the job every second)."""

from __future__ import annotations

import re
import time

import pytest
from harness import run_station
from sim_harness import needs_sim, sim_settings

pytestmark = [needs_sim, pytest.mark.sim]


def test_the_boot_homing_shows_as_homing_from_start_to_idle(tmp_path) -> None:
    # A slow pace, so the ~25 s homing lasts long enough in wall time to be watched.
    settings = sim_settings(tmp_path, sim_speed=4.0, status_poll_s=0.25)
    with run_station(settings) as st:
        seen_homing = []
        deadline = time.monotonic() + 60
        while True:
            body = st.status()
            bridge = body["bridge"] or {}
            reason = body["consistency"]["reason"] or ""
            if "did not send" in reason:
                j = st.http.get("/journal", params={"limit": 5000}).json()[-30:]
                raise AssertionError("\n".join(f"{x['ts']:.3f} {x['direction']} {x['text']}" for x in j))
            if body["float_job"] is not None:
                seen_homing.append(body["float_job"])
            if bridge.get("state") == "CONNECTED" and body["float_job"] is None and seen_homing:
                break
            assert time.monotonic() < deadline, f"no homing and idle within 60 s; last {body}"
            time.sleep(0.05)
        job = seen_homing[-1]
        assert (job["job"], job["cause"]) == ("homing", "boot")
        assert 15 < job["expect_s"] < 40  # a whole stroke out and back at the homing speed
        assert body["consistency"]["consistent"], body
        texts = [j["text"] for j in st.http.get("/journal", params={"limit": 500}).json()]
        # The begin may have gone out before the station was on the line; the repeats say the same.
        assert any(
            re.fullmatch(r"SIG job job=homing phase=(begin|running) cause=boot .*expect_s=\S+", t)
            for t in texts
        )
        assert "SIG job job=homing phase=end result=done" in texts
