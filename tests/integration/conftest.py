"""Integration tests: the station with the real embedded float-sim (build/float-sim)."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))

from harness import RunningStation, WsWatcher, run_station, watching  # noqa: E402
from sim_harness import sim_settings  # noqa: E402


@pytest.fixture
def sim_station(tmp_path: Path) -> Iterator[RunningStation]:
    settings = sim_settings(tmp_path)
    with run_station(settings) as st:
        st.wait_linked(timeout=20)
        yield st


@pytest.fixture
def sim_ws(sim_station: RunningStation) -> Iterator[WsWatcher]:
    with watching(sim_station) as w:
        yield w
