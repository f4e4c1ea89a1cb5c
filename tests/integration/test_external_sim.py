"""The station drives a float-sim it did not start, exactly as a real ESPB: over the pty that
float-sim prints (a serial device path) and over its TCP socket (a pyserial socket:// URL)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from harness import run_station
from sim_harness import SIM_SPEED, fly_as_team, needs_sim

from float_station.settings import Settings
from float_station.testing import FloatSim

pytestmark = [needs_sim, pytest.mark.sim]


@pytest.fixture
def external_sim(tmp_path: Path) -> Iterator[dict]:
    with FloatSim("--tcp-port", "0", speed=SIM_SPEED, data_dir=tmp_path / "sim") as sim:
        yield sim.ready


@pytest.mark.parametrize("via", ["pty", "tcp"])
def test_go_through_an_external_float_sim(external_sim: dict, tmp_path: Path, via: str) -> None:
    port = external_sim["pty"] if via == "pty" else f"socket://127.0.0.1:{external_sim['tcp_port']}"
    settings = Settings(port=port, db_path=tmp_path / "station.sqlite3", status_poll_s=0.5)
    with run_station(settings) as st:
        body = st.wait_status(
            lambda b: (
                b["serial"]["connected"]
                and (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA")
            ),
            timeout=30,
        )
        assert body["serial"]["port"] == port
        fly_as_team(st)
        r = st.http.post("/commands/GO")
        assert r.status_code == 200, r.text
        assert r.json()["ack"] == "GO_RECVD"
