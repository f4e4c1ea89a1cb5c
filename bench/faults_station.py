"""Process faults at the station: `kill -9` the station in the middle of a download, restart it on the
same database, and check that the download resumes and completes with every record exactly once.

Just over 400 lines: the killable station process, its restarts and the row's accounting.

Real components only: a mission flown by float-sim (headless, into a flash directory), then the
interactive float-sim on that flash, the station as a subprocess (`python -m float_station.cli serve
--serial socket://...`, SQLite on disk). Between them is a byte-for-byte TCP relay standing in for the
USB cable; it can hold the float's lines after the k-th record so that the kill lands at a known
point (k records on disk, the rest not yet received), which makes the run deterministic. After the
kill the float finishes its replay into the void (ESPB delivered every packet over the radio), as it
would with a real ESPB whose station process died; the restarted station resumes by itself from the
records it holds (`LISTENING_FROM <highest seq held + 1>`).

A reference station downloads the same flash (a copy) without any fault; the resumed mission's CSV
must equal it byte for byte.

Row keys: fault, commands (download lines sent to ESPB over all station runs), duplicates (records
stored twice), lost_commands (download left unfinished or a command left in flight), records_lost
(replayable flash rows not in the stored mission), recovery_s (last restart -> the complete mission
stored, station start included), records, download_complete, csv_matches_uninterrupted,
station_start_s (last restart -> the station answers HTTP), notes.

    .venv/bin/python bench/faults_station.py [--quick]     # prints the rows as JSON
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import httpx

from float_station.testing import (
    SIM,
    FloatSim,
    flash_seqs,
    free_port,
    headless_run,
    rows_main,
    socket_lines,
    stop_process,
)

ROOT = Path(__file__).resolve().parents[1]
PYTHON = ROOT / ".venv" / "bin" / "python"
SPEED = 20.0  # the interactive float-sim: boot and homing in a few seconds of wall time
SEED = 7

T = TypeVar("T")


def wait_for(what: str, probe: Callable[[], T | None], timeout_s: float, every_s: float = 0.05) -> T:
    """Poll observable state until it holds; the timeout only keeps a broken run from hanging."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = probe()
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"{what}: not seen within {timeout_s:g} s")
        time.sleep(every_s)


def fly_mission(data_dir: Path, seed: int = SEED) -> dict[str, Any]:
    """A full GO mission flown headless; the float keeps its log as unsent (no download)."""
    args = ["--csv", "none", "--seed", str(seed), "--set", "run.download=false", "--data-dir", str(data_dir)]
    return headless_run(*args)[0]


class Relay:
    """The USB cable between the station and ESPB, as a TCP relay that forwards whole lines both ways.

    ``hold_after(k)``: after the next k JSON packets, the float's lines stop reaching the station (held
    forever: the station will be killed). While no station is connected the float's lines go nowhere,
    as on a USB port nobody has open; a station that connects gets whole lines from then on."""

    def __init__(self, upstream_port: int) -> None:
        self.port = free_port()
        self._up = socket.create_connection(("127.0.0.1", upstream_port), timeout=5)
        self._up.settimeout(None)
        self._listener = socket.create_server(("127.0.0.1", self.port))
        self._lock = threading.Lock()
        self._client: socket.socket | None = None
        self._holding = False
        self._hold_left: int | None = None
        self.held_from = 0  # index in from_float of the first line held back
        self.from_float: list[str] = []  # every line ESPB wrote, forwarded or not
        self.to_float: list[str] = []  # every line a station sent
        threading.Thread(target=self._accept, daemon=True).start()
        threading.Thread(target=self._pump_up, daemon=True).start()

    def hold_after(self, packets: int) -> None:
        with self._lock:
            self._hold_left = packets

    def _accept(self) -> None:
        while True:
            try:
                client, _ = self._listener.accept()
            except OSError:
                return
            with self._lock:
                if self._client is not None:
                    with contextlib.suppress(OSError):
                        self._client.close()
                self._client, self._holding = client, False
            threading.Thread(target=self._pump_down, args=(client,), daemon=True).start()

    def _pump_up(self) -> None:
        """ESPB -> station."""
        for raw in socket_lines(self._up):
            self._from_float(raw + b"\n")

    def _from_float(self, raw: bytes) -> None:
        text = raw.decode("utf-8", "replace").rstrip("\r\n")
        with self._lock:
            self.from_float.append(text)
            client = None if self._holding else self._client
            if client is not None and self._hold_left is not None and text.startswith("{"):
                self._hold_left -= 1
                if self._hold_left <= 0:
                    self._holding, self._hold_left = True, None  # this one still goes through
                    self.held_from = len(self.from_float)
        if client is not None:
            with contextlib.suppress(OSError):
                client.sendall(raw)

    def _pump_down(self, client: socket.socket) -> None:
        """Station -> ESPB."""
        buf = b""
        while True:
            try:
                chunk = client.recv(4096)
            except OSError:
                chunk = b""
            if not chunk:
                with self._lock:
                    if self._client is client:
                        self._client = None
                return
            buf += chunk
            while b"\n" in buf:
                raw, buf = buf.split(b"\n", 1)
                self.to_float.append(raw.decode("utf-8", "replace").rstrip("\r"))
                self._up.sendall(raw + b"\n")

    def close(self) -> None:
        for s in (self._listener, self._up, self._client):
            if s is not None:
                with contextlib.suppress(OSError):
                    s.close()


class StationProcess:
    """`float-station serve` as its own process, on a database file that outlives it: on ESPB's
    ``port``, or (``port`` None) with its embedded float-sim on ``sim_data_dir``."""

    def __init__(self, port: str | None, db: Path, sim_data_dir: Path | None = None) -> None:
        self.http_port = free_port()
        self.db = db
        env = {**os.environ, "PYTHONPATH": str(ROOT / "server")}
        sim = ["--sim-data-dir", str(sim_data_dir), "--sim-binary", str(SIM)]
        where = ["--serial", port] if port else sim
        self.proc = subprocess.Popen(
            [str(PYTHON), "-m", "float_station.cli", "serve", *where, "--db", str(db)]
            + ["--port", str(self.http_port), "--status-poll", "0.5", "--log-level", "warning"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            env=env,
            cwd=ROOT,
        )
        self.api = f"http://127.0.0.1:{self.http_port}/api/v1"
        self.http = httpx.Client(base_url=self.api, timeout=30)
        wait_for("the station's HTTP server", self._up, 30)

    def _up(self) -> bool:
        if self.proc.poll() is not None:
            raise RuntimeError(f"the station exited with rc {self.proc.returncode}")
        try:
            return self.http.get("/status").status_code == 200
        except httpx.HTTPError:
            return False

    def status(self) -> dict[str, Any]:
        return self.http.get("/status").json()

    def bridge_state(self) -> str | None:
        return (self.status().get("bridge") or {}).get("state")

    def kill9(self) -> None:
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=10)
        self.http.close()

    def stop(self) -> None:
        self.http.close()
        stop_process(self.proc, 15)


def held_records(db: Path) -> int:
    """Records of the unfinished download on disk, read as another process would (the WAL is shared)."""
    with contextlib.closing(sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)) as c:
        try:
            return int(c.execute("SELECT count(*) FROM held_records").fetchone()[0])
        except sqlite3.OperationalError:  # the schema is not there yet
            return 0


def complete_mission(st: StationProcess) -> dict[str, Any] | None:
    return next((m for m in st.http.get("/missions").json() if m["complete"]), None)


@dataclass
class KillRun:
    """One run: download, kill -9 after each count of records in ``kills``, restart, until complete."""

    kills: list[int]
    work: Path
    seed: int = SEED
    flash: set[int] = field(default_factory=set)
    mission: dict[str, Any] = field(default_factory=dict)
    records: list[dict[str, Any]] = field(default_factory=list)
    csv: bytes = b""
    missions: list[dict[str, Any]] = field(default_factory=list)
    held_at_kill: list[int] = field(default_factory=list)
    download_lines: list[str] = field(default_factory=list)
    recovery_s: float = 0.0
    command_left: dict[str, Any] | None = None
    held_after: int = 0
    reference_csv: bytes = b""
    reference_records: int = 0
    serving_s: float = 0.0  # last restart -> the station answers HTTP (part of recovery_s)
    again: dict[str, Any] = field(default_factory=dict)  # a whole-log download after the resumed one


def reference_download(flash_dir: Path, db: Path) -> tuple[bytes, int]:
    """The same flash downloaded by a station nothing happens to: the CSV to compare with."""
    sim = FloatSim("--tcp-port", "0", speed=SPEED, data_dir=flash_dir)
    st = StationProcess(sim.url, db)
    try:
        wait_for("the float idle with data", lambda: st.bridge_state() == "CONNECTED_W_DATA", 60)
        m = st.http.post("/missions/download", params={"timeout_s": 60}, timeout=70).json()
        assert m["complete"], m
        return st.http.get(f"/missions/{m['id']}.csv").content, int(m["record_count"])
    finally:
        st.stop()
        sim.close()


def _collect(run: KillRun, st: StationProcess, restarted: float) -> None:
    """Wait for the resumed download to complete and keep what the station then serves."""
    run.mission = wait_for("the resumed download complete", lambda: complete_mission(st), 120)
    run.recovery_s = round(time.monotonic() - restarted, 3)
    wait_for("the command cycle idle", lambda: st.status()["command"] is None, 30)
    run.command_left = st.status()["command"]
    run.records = st.http.get(f"/missions/{run.mission['id']}").json()["records"]
    run.csv = st.http.get(f"/missions/{run.mission['id']}.csv").content
    run.missions = st.http.get("/missions").json()
    run.held_after = held_records(st.db)


def fly_with_reference(run: KillRun) -> Path:
    """Flies the mission into run.work/flash and downloads a copy of it with an undisturbed station,
    the reference the killed station's result must equal. Returns the flash directory."""
    flown = run.work / "flash"
    fly_mission(flown, run.seed)
    shutil.copytree(flown, run.work / "flash-ref")
    run.flash = flash_seqs(flown)
    run.reference_csv, run.reference_records = reference_download(
        run.work / "flash-ref", run.work / "ref.sqlite3"
    )
    return flown


def run_kills(kills: list[int], work: Path, seed: int = SEED, again: bool = False) -> KillRun:
    run = KillRun(kills=kills, work=work, seed=seed)
    flown = fly_with_reference(run)

    db = work / "station.sqlite3"
    sim = FloatSim("--tcp-port", "0", speed=SPEED, data_dir=flown)
    relay = Relay(sim.tcp_port)
    st = StationProcess(f"socket://127.0.0.1:{relay.port}", db)
    try:
        wait_for("the float idle with data", lambda: st.bridge_state() == "CONNECTED_W_DATA", 60)
        target, restarted = 0, time.monotonic()
        for i, k in enumerate(kills):
            target += k
            # A resumed replay starts with the last record held, asked again as a check: one more.
            relay.hold_after(k if i == 0 else k + 1)
            if i == 0:  # the team starts the download; the restarted stations resume it themselves
                threading.Thread(target=_post_download, args=(st.api,), daemon=True).start()
            wait_for(f"{target} records on disk", lambda t=target: held_records(db) >= t, 60)
            run.held_at_kill.append(held_records(db))
            st.kill9()
            # The float finishes its replay into the void (or ends it) and goes idle: then restart.
            wait_for(
                "the float idle after the replay",
                lambda: any(x.startswith("FLOAT_IDLE") for x in relay.from_float[relay.held_from :]),
                60,
            )
            restarted = time.monotonic()
            st = StationProcess(f"socket://127.0.0.1:{relay.port}", db)
            run.serving_s = round(time.monotonic() - restarted, 3)
        _collect(run, st, restarted)
        run.download_lines = [x for x in relay.to_float if x.startswith("LISTENING")]
        if again:
            run.again = st.http.post("/missions/download", params={"timeout_s": 60}, timeout=70).json()
    finally:
        st.stop()
        relay.close()
        sim.close()
    return run


def run_embedded_kill(k: int, work: Path, seed: int = SEED) -> KillRun:
    """The station with its embedded float-sim (the default setup), killed with SIGKILL once k records
    are on disk: the float-sim dies with it (--exit-with-parent) and the restarted station boots a new
    one on the same flash. No relay here, so the kill point is only as exact as polling SQLite every
    5 ms during a replay at real speed (a record every ~20 ms); `held_at_kill` says where it landed."""
    run = KillRun(kills=[k], work=work, seed=seed)
    flown = fly_with_reference(run)
    db = work / "station.sqlite3"
    st = StationProcess(None, db, sim_data_dir=flown)
    try:
        wait_for("the float idle with data", lambda: st.bridge_state() == "CONNECTED_W_DATA", 90)
        threading.Thread(target=_post_download, args=(st.api,), daemon=True).start()
        wait_for(f"{k} records on disk", lambda: held_records(db) >= k, 60, every_s=0.005)
        st.kill9()
        run.held_at_kill.append(held_records(db))
        restarted = time.monotonic()
        st = StationProcess(None, db, sim_data_dir=flown)
        run.serving_s = round(time.monotonic() - restarted, 3)
        _collect(run, st, restarted)
        journal = st.http.get("/journal", params={"limit": 5000}).json()
        run.download_lines = [
            x["text"] for x in journal if x["direction"] == "tx" and x["text"].startswith("LISTENING")
        ]
    finally:
        st.stop()
    return run


def _post_download(api: str) -> None:
    # Killed mid-request: the connection drops, as for a dashboard whose station died.
    with contextlib.suppress(httpx.HTTPError):
        httpx.post(api + "/missions/download", params={"timeout_s": 120}, timeout=130)


def row(name: str, run: KillRun, note: str = "") -> dict[str, Any]:
    seqs = [r["packet"].get("seq") for r in run.records]
    stored = set(seqs)
    complete = bool(run.mission.get("complete"))
    return {
        "fault": name,
        "commands": len(run.download_lines),
        "duplicates": len(seqs) - len(stored),
        "lost_commands": 0 if complete and run.command_left is None else 1,
        "records_lost": len(run.flash - stored),
        "recovery_s": run.recovery_s,
        "records": len(run.records),
        "download_complete": complete,
        "csv_matches_uninterrupted": run.csv == run.reference_csv,
        "station_start_s": run.serving_s,
        "notes": (
            f"killed with {run.held_at_kill} records on disk; lines {run.download_lines}; "
            f"CSV {'==' if run.csv == run.reference_csv else '!='} uninterrupted download; "
            f"{len(run.missions)} mission(s) stored{note}"
        ),
    }


@contextlib.contextmanager
def _workdir() -> Iterator[Path]:
    d = tempfile.mkdtemp(prefix="faults-station-")
    try:
        yield Path(d)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def station_kill_rows(quick: bool) -> list[dict[str, Any]]:
    """Fault-matrix rows: the station killed with SIGKILL during a download, then restarted."""
    cases = [("station kill -9 during download", [20])]
    if not quick:
        cases.append(("station kill -9 twice during download", [10, 25]))
    rows = []
    for name, kills in cases:
        with _workdir() as work:
            rows.append(row(name, run_kills(kills, work)))
    if not quick:  # ~50 s: the float boots (homing) at real speed twice
        with _workdir() as work:
            run = run_embedded_kill(20, work)
            note = "; recovery_s includes the new float-sim's boot and homing at real speed"
            rows.append(row("station kill -9 during download (embedded float-sim)", run, note))
    return rows


def main() -> int:
    return rows_main(__doc__, station_kill_rows, "one kill only")


if __name__ == "__main__":
    raise SystemExit(main())
