"""HIL end to end on the PC (issue 17): float-sim on a dry bench (--dry-bench: its float never
enters the pool), ESPA switched to HIL on its own USB console (SIM_ON over --espa-tcp-port), and a
full MATE mission flown through the station in ESPA's on-board copy of the plant. The station marks
it HIL everywhere; DUMP_LOG on ESPA's console parses as the station's CSV export of it."""

from __future__ import annotations

import csv
import io
import re
import socket
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from harness import run_station
from sim_harness import SIM_SPEED, fly_as_team, needs_sim

from float_station.settings import Settings
from float_station.testing import FloatSim

pytestmark = [needs_sim, pytest.mark.sim]


class EspaConsole:
    """ESPA's own USB serial, as float-sim serves it on TCP: lines in, lines out."""

    def __init__(self, port: int) -> None:
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=5)
        self.buf = b""

    def send(self, line: str) -> None:
        self.sock.sendall(line.encode() + b"\r\n")

    def lines_until(self, pred: object, timeout: float = 30.0) -> list[str]:
        """Every line read until one satisfies ``pred`` (included)."""
        deadline = time.monotonic() + timeout
        out: list[str] = []
        while time.monotonic() < deadline:
            while b"\n" in self.buf:
                raw, self.buf = self.buf.split(b"\n", 1)
                line = raw.decode(errors="replace").rstrip("\r")
                out.append(line)
                if pred(line):  # type: ignore[operator]
                    return out
            self.sock.settimeout(max(0.05, deadline - time.monotonic()))
            try:
                chunk = self.sock.recv(65536)
            except TimeoutError:
                continue
            if not chunk:
                break
            self.buf += chunk
        raise AssertionError(f"ESPA console: no matching line within {timeout} s; last: {out[-5:]}")

    def close(self) -> None:
        self.sock.close()


@pytest.fixture
def dry_bench_sim(tmp_path: Path) -> Iterator[dict]:
    args = ("--tcp-port", "0", "--espa-tcp-port", "0", "--dry-bench")
    with FloatSim(*args, speed=SIM_SPEED, data_dir=tmp_path / "sim") as sim:
        yield sim.ready


def test_a_hil_mission_through_the_station_passes_and_is_marked_hil(
    dry_bench_sim: dict, tmp_path: Path
) -> None:
    settings = Settings(
        port=f"socket://127.0.0.1:{dry_bench_sim['tcp_port']}",
        db_path=tmp_path / "station.sqlite3",
        status_poll_s=0.5,
        auto_download=False,  # the test downloads with LISTENING itself
    )
    espa = EspaConsole(dry_bench_sim["espa_tcp_port"])
    try:
        with run_station(settings) as st:
            st.wait_status(
                lambda b: (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA"), timeout=60
            )
            assert st.status()["bridge"]["hil"] is False
            espa.send("SIM_ON")
            espa.lines_until(lambda line: line.startswith("# HIL on: depth is SIMULATED"))
            # The heartbeat's flag reaches ESPB's STATUS line and the station's status.
            body = st.wait_status(lambda b: (b["bridge"] or {}).get("hil") is True, timeout=30)
            # ... | RSSI: -49 | HIL | CFG 74b041c1: the HIL flag, then the float profile's hash
            line = body["bridge"]["line"]
            tail = r" \| HIL( \| CFG [0-9a-f]{8})?( \| CURRENT: -?[0-9]+)?"
            tail += r"( \| CONTRACT [0-9a-f]{8}(/[0-9a-f]{8})?)?$"
            assert re.search(tail, line), line

            fly_as_team(st)
            r = st.http.post("/commands/GO")
            assert r.status_code == 200, r.text
            assert r.json()["ack"] == "GO_RECVD"
            st.wait_status(lambda b: (b["bridge"] or {}).get("state") == "EXECUTING_CMD", timeout=30)
            st.wait_status(
                lambda b: b["command"] is None and (b["bridge"] or {}).get("state") == "CONNECTED_W_DATA",
                timeout=240,
            )
            r = st.http.post("/missions/download", params={"timeout_s": 300}, timeout=320)
            assert r.status_code == 200, r.text
            mission = r.json()
            assert mission["hil"] is True
            assert mission["mate_pass"] is True, st.http.get(f"/missions/{mission['id']}/verdict").json()
            listed = {m["id"]: m for m in st.http.get("/missions").json()}
            assert listed[mission["id"]]["hil"] is True
            detail = st.http.get(f"/missions/{mission['id']}").json()
            assert all(rec["packet"].get("hil") == 1 for rec in detail["records"])
            export = st.http.get(f"/missions/{mission['id']}.csv").text

            # DUMP_LOG: the same columns, and the export's rows among the dump's (which adds the
            # 1-Hz samples a download leaves out).
            espa.send("DUMP_LOG")
            lines = espa.lines_until(lambda line: line.startswith("# DUMP_LOG done"), timeout=60)
    finally:
        espa.close()
    start = next(i for i, line in enumerate(lines) if line.startswith("# DUMP_LOG: the flash log as CSV"))
    dump_csv = [line for line in lines[start + 1 :] if not line.startswith("#")]
    dumped = list(csv.reader(io.StringIO("\r\n".join(dump_csv))))
    exported = list(csv.reader(io.StringIO(export)))
    assert dumped[0] == exported[0], "DUMP_LOG's header is the export's"
    assert "hil" in dumped[0]
    kind = dumped[0].index("kind")
    not_samples = [row for row in dumped[1:] if row[kind] != "sample"]
    # utc_ms: the flash row's own stamp in the dump; in the export the station's derivation from the
    # pre-descent packet and the record's time (utc.py), the same instant to the 0.01 s of time_s.
    utc = dumped[0].index("utc_ms")
    assert [r[:utc] + r[utc + 1 :] for r in not_samples] == [r[:utc] + r[utc + 1 :] for r in exported[1:]]
    for ours, theirs in zip(not_samples, exported[1:], strict=True):
        assert abs(int(ours[utc]) - int(theirs[utc])) <= 20, (ours, theirs)
    assert len(dumped) - 1 > len(exported) - 1, "the dump also has the sample rows"
    assert all(len(row) == len(dumped[0]) for row in dumped)
