"""Property and API-fuzz tests: the station on the real embedded float-sim (build/float-sim)."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "integration"))

from harness import RunningStation, run_station  # noqa: E402
from sim_harness import sim_settings  # noqa: E402


@pytest.fixture(scope="module")
def sim_station(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RunningStation]:
    """One station per module, wired to a real float-sim over its TCP serial port."""
    tmp = tmp_path_factory.mktemp("station")
    settings = sim_settings(tmp, ack_timeout_s=2.0)
    with run_station(settings) as st:
        st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None, timeout=30)
        yield st
