"""Integration tests: the station with the real embedded float-sim (build/float-sim)."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))

from harness import RunningStation, WsWatcher, run_station  # noqa: E402
from sim_harness import sim_settings  # noqa: E402


@pytest.fixture
def sim_station(tmp_path: Path) -> Iterator[RunningStation]:
    with run_station(sim_settings(tmp_path)) as st:
        st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None, timeout=20)
        yield st


@pytest.fixture
def sim_ws(sim_station: RunningStation) -> Iterator[WsWatcher]:
    w = WsWatcher(sim_station.ws_url)
    w.wait_for(lambda e: e["type"] == "snapshot")
    yield w
    w.close()
