"""Serial faults: ESPB's USB cable pulled and plugged back 20 times during a mission and during a
download, against the real station (app, Station, SerialLink, SQLite) on float-sim's real pty.

Over 400 lines: the pluggable float-sim, the station rig and the two scenarios with their row, kept
together because every row is judged by the same journal-against-transcript accounting.

float-sim plays the USB device and udev: `unplug` hangs up its pty (the station's reads fail) and drops
the by-id link; `replug` makes a new pty, every other time under a new /dev/pts name (as a replugged
ESP32 may come back as another ttyUSBn), and points the by-id link at it. Its transcript lists every
line of ESPB's output the station's side took off the port, so "nothing journaled is lost" is checked
against what the float's side says it delivered, line for line.

Row columns as bench/faults.py, plus: reconnects = serial reconnections the station counted (status and
WebSocket), recovery_s = the longest time from a replug to the station's link being up again,
journal_missing / journal_extra = transcript lines not journaled / journaled lines the port never
delivered (both 0 when nothing is lost or doubled).

    .venv/bin/python bench/faults_serial.py [--quick]      # prints the rows as JSON
"""

from __future__ import annotations

import json
import queue
import re
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import uvicorn
from websockets.sync.client import connect

from float_station.app import create_app
from float_station.contract_gen import MATE
from float_station.settings import Settings
from float_station.testing import SIM, FloatSim, flash_seqs, free_port, name_the_team, rows_main, stop_process

ROOT = Path(__file__).resolve().parents[1]
# ESPA's console (float-sim's stderr): FloatApp prints this whenever it commits a command.
COMMIT_RE = re.compile(r"^\[t=[0-9.]+\] \[espa\] # commit (\w+) seq (\d+)")
MISSION_SPEED = 40.0  # as fast as the simulated float still flies its mission correctly
# While the cable is being pulled the pool runs slower, so that 20 replugs fit in the mission (a few
# hundred simulated seconds) and in a replay of ~60 records, whatever the machine's pace.
REPLUG_MISSION_SPEED = 10.0
REPLUG_DOWNLOAD_SPEED = 3.0
# The MATE profile (the contract's numbers) with 60 s holds.
LONG_PROFILE = {
    "count": MATE["profiles"],
    "deep_bottom_m": MATE["deep_target_bottom_m"],
    "shallow_top_m": MATE["shallow_target_top_m"],
    "tolerance_m": MATE["tolerance_m"],
    "hold_s": 60,
    "descent_timeout_s": 180,
    "ascent_timeout_s": 120,
}


class PluggableSim:
    """Interactive float-sim whose ESPB port the caller unplugs and replugs (--control-stdin)."""

    def __init__(self, workdir: Path, speed: float) -> None:
        self.by_id = workdir / "by-id"
        self.by_id.mkdir(parents=True, exist_ok=True)
        self.link = self.by_id / "usb-float-sim_ESPB-if00-port0"
        self.transcript = workdir / "espb-transcript.txt"
        self.data_dir = workdir / "sim"
        self.console = workdir / "float-sim.log"  # the pool's event log and ESPA's console
        args = ["--control-stdin", "--pty-link", str(self.link), "--serial-transcript", str(self.transcript)]
        with self.console.open("w") as log:
            self.float_sim = FloatSim(
                *args, speed=speed, data_dir=self.data_dir, quiet=False, stderr=log, stdin=subprocess.PIPE
            )
        self.proc = self.float_sim.proc
        self.ready = self.float_sim.ready
        self._events: queue.Queue[dict[str, Any]] = queue.Queue()
        threading.Thread(target=self._read_events, daemon=True).start()

    def _read_events(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            try:
                self._events.put(json.loads(line))
            except ValueError:
                continue

    def _control(self, line: str, event: str, timeout: float = 10.0) -> dict[str, Any]:
        assert self.proc.stdin is not None
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        deadline = time.monotonic() + timeout
        while True:
            ev = self._events.get(timeout=max(0.01, deadline - time.monotonic()))
            if ev.get("event") == event:
                return ev

    def unplug(self) -> dict[str, Any]:
        return self._control("unplug", "unplugged")

    def replug(self, new_name: bool) -> dict[str, Any]:
        return self._control("replug new" if new_name else "replug", "replugged")

    def set_speed(self, speed: float) -> None:
        self._control(f"speed {speed:g}", "speed")

    def transcript_lines(self) -> list[str]:
        return self.transcript.read_text().splitlines()

    def commits(self) -> list[tuple[str, int]]:
        """(command, seq) of every command ESPA committed, in order."""
        out = []
        for line in self.console.read_text(errors="replace").splitlines():
            m = COMMIT_RE.match(line)
            if m:
                out.append((m.group(1), int(m.group(2))))
        return out

    def flash_seqs(self) -> set[int]:
        """Seq of every replayable row in the float's flash log (what a download must bring)."""
        return flash_seqs(self.data_dir, previous=True)

    def close(self) -> None:
        stop_process(self.proc, 5)


class Events:
    """Every WebSocket event of the station, collected in a thread; ``wait_for`` the first match."""

    def __init__(self, url: str) -> None:
        self.events: list[dict[str, Any]] = []
        self._cond = threading.Condition()
        self._ws = connect(url, max_size=None).__enter__()
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self) -> None:
        try:
            for msg in self._ws:
                with self._cond:
                    self.events.append(json.loads(msg))
                    self._cond.notify_all()
        except Exception:  # noqa: BLE001 - closed at the end of a run
            pass

    def mark(self) -> int:
        with self._cond:
            return len(self.events)

    def wait_for(self, pred: Callable[[dict[str, Any]], bool], start: int = 0, timeout: float = 20.0) -> int:
        """Index of the first event from ``start`` on that matches."""
        deadline = time.monotonic() + timeout
        with self._cond:
            i = start
            while True:
                for j in range(i, len(self.events)):
                    if pred(self.events[j]):
                        return j
                i = len(self.events)
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"no matching station event within {timeout:g} s")
                self._cond.wait(left)

    def of_type(self, t: str) -> list[dict[str, Any]]:
        with self._cond:
            return [e for e in self.events if e.get("type") == t]

    def close(self) -> None:
        self._ws.close()


def serial_is(up: bool) -> Callable[[dict[str, Any]], bool]:
    return lambda e: e.get("type") == "serial" and e.get("connected") is up


@dataclass
class Rig:
    sim: PluggableSim
    http: httpx.Client
    events: Events
    recoveries: list[float] = field(default_factory=list)
    names: list[str] = field(default_factory=list)  # the /dev/pts name of every replug

    def status(self) -> dict[str, Any]:
        return self.http.get("/status").json()

    def wait_status(self, pred: Callable[[dict[str, Any]], bool], timeout: float = 30.0) -> dict[str, Any]:
        deadline = time.monotonic() + timeout
        while True:
            body = self.status()
            if pred(body):
                return body
            if time.monotonic() > deadline:
                raise TimeoutError(f"station status never matched; last: {body}")
            time.sleep(0.05)

    def replug_once(self, new_name: bool) -> None:
        """Pull the cable, wait until the station has noticed, plug it back, wait until it is back and
        ESPB's lines flow again."""
        mark = self.events.mark()
        self.sim.unplug()
        down = self.events.wait_for(serial_is(False), mark)
        t = time.monotonic()
        self.names.append(self.sim.replug(new_name)["pty"])
        up = self.events.wait_for(serial_is(True), down)
        self.recoveries.append(time.monotonic() - t)
        self.events.wait_for(lambda e: e.get("type") == "line" and e.get("direction") == "rx", up)

    def journal_rx(self) -> list[str]:
        out: list[str] = []
        after = 0
        while True:
            page = self.http.get("/journal", params={"after_id": after, "limit": 1000}).json()
            if not page:
                return out
            out += [x["text"] for x in page if x["direction"] == "rx"]
            after = page[-1]["id"]

    def fly_mission(self, profile: dict[str, Any] | None) -> None:
        """GO from the surface; returns once the float has taken the mission."""
        self.wait_status(
            lambda b: (
                (b["bridge"] or {}).get("state") in ("CONNECTED", "CONNECTED_W_DATA")
                and (b["bridge"] or {}).get("link") == "CONN_OK"
            ),
            timeout=60,
        )
        if profile is not None:
            r = self.http.post("/commands/PROFILE_SET", json={"params": profile})
            assert r.status_code == 200, r.text
            # its FLOAT_IDLE follows the ACK on the (paced) line: GO only once the float is idle again
            self.wait_status(lambda b: b["command"] is None, timeout=30)
        name_the_team(str(self.http.base_url).rstrip("/"))  # the station refuses GO with EX01
        r = self.http.post("/commands/GO")
        assert r.status_code == 200, r.text

    def wait_back_with_data(self, timeout: float = 180.0) -> None:
        self.wait_status(
            lambda b: (
                (b["bridge"] or {}).get("state") == "CONNECTED_W_DATA"
                and (b["bridge"] or {}).get("link") == "CONN_OK"
                and b["command"] is None
            ),
            timeout=timeout,
        )

    def float_on_mission(self) -> bool:
        """The float has not come back with its data yet (ESPB's latest word)."""
        b = self.status()["bridge"] or {}
        return not (b.get("state") == "CONNECTED_W_DATA" and b.get("link") == "CONN_OK")


@contextmanager
def rig(workdir: Path, speed: float = MISSION_SPEED, find_by: str = "by-id") -> Iterator[Rig]:
    """float-sim with a pluggable port and the real station on it. ``find_by="by-id"``: the station is
    given the /dev/pts name (as a user gives /dev/ttyUSB0) and finds ESPB again by its by-id link;
    ``"handshake"``: it is given the link but knows no by-id directory, so after each replug it must
    recognise ESPB by the STATUS handshake."""
    if not SIM.exists():
        raise FileNotFoundError(f"{SIM} not found; run `cmake --build build` first")
    sim = PluggableSim(workdir, speed)
    by_handshake = find_by == "handshake"
    settings = Settings(
        port=str(sim.link) if by_handshake else sim.ready["pty"],
        db_path=workdir / "station.sqlite3",
        http_port=free_port(),
        serial_by_id_dir=str(workdir / "no-by-id" if by_handshake else sim.by_id),
        serial_scan_globs=(),
        serial_handshake_s=0.6,
        status_poll_s=0.5,
        journal_flush_s=0.05,
        # The rows count the bench's own commands against ESPA's commit log, line by line: the
        # station's automatic TIME_SYNC after every reconnect (tests/station/test_clock_sync.py,
        # tests/integration/test_utc_by_default.py) would add commands of its own for replugs to cut.
        time_sync=False,
        auto_download=False,  # likewise: the bench downloads with LISTENING itself
    )
    server = uvicorn.Server(
        uvicorn.Config(create_app(settings), host="127.0.0.1", port=settings.http_port, log_level="warning")
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    http = events = None
    try:
        deadline = time.monotonic() + 20
        while not server.started:
            if time.monotonic() > deadline or not thread.is_alive():
                raise RuntimeError("station did not start")
            time.sleep(0.01)
        http = httpx.Client(base_url=f"http://127.0.0.1:{settings.http_port}/api/v1", timeout=120)
        events = Events(f"ws://127.0.0.1:{settings.http_port}/api/v1/ws")
        r = Rig(sim, http, events)
        r.wait_status(lambda b: b["serial"]["connected"])
        yield r
    finally:
        if events is not None:
            events.close()
        if http is not None:
            http.close()
        server.should_exit = True
        thread.join(timeout=15)
        sim.close()


def _journal_and_transcript(r: Rig, settle_s: float = 5.0) -> tuple[Counter[str], Counter[str], Counter[str]]:
    """The journal read before float-sim's transcript, the transcript, and the journal once more after.

    The station keeps polling STATUS while the row is read, so its replies go on arriving: a line the
    port delivers between two reads is in one and not the other. Every journaled line must have been
    delivered (the journal before against the transcript after it), and every delivered line must be
    journaled (the transcript against a journal read after it, once the station has read its port)."""
    before = Counter(r.journal_rx())
    delivered = Counter(r.sim.transcript_lines())
    deadline = time.monotonic() + settle_s
    after = Counter(r.journal_rx())
    while delivered - after and time.monotonic() < deadline:
        time.sleep(0.1)
        after = Counter(r.journal_rx())
    return before, delivered, after


def _observe(r: Rig, fault: str, cycles: int, mission: dict[str, Any] | None, notes: list[str]) -> dict:
    """The row, from the station's own reports against the float's side of the port."""
    status = r.status()["serial"]
    serial = r.events.of_type("serial")
    first_down = next((i for i, e in enumerate(serial) if e.get("connected") is False), len(serial))
    ws_down = sum(1 for e in serial if e.get("connected") is False)
    ws_up = sum(1 for e in serial[first_down:] if e.get("connected") is True)  # reconnections only
    journal, delivered, journal_after = _journal_and_transcript(r)
    flash = r.sim.flash_seqs()
    seqs = [rec["packet"].get("seq") for rec in (mission or {}).get("records", [])]
    # Commands: the station's attempts (its command events) against ESPA's commits.
    attempts: list[list[str]] = []
    for e in r.events.of_type("command"):
        if e.get("phase") == "awaiting_ack" or not attempts:
            attempts.append([e.get("command", ""), e.get("phase", "")])
        else:
            attempts[-1][1] = e.get("phase", "")
    commits = r.sim.commits()
    accepted = Counter(name for name, phase in attempts if phase in ("executing", "done"))
    ran = Counter(name for name, _ in commits)
    left_in_flight = sum(1 for _, phase in attempts if phase in ("awaiting_ack", "executing"))
    records_lost = len(set(flash) - set(seqs))
    record_dups = len(seqs) - len(set(seqs))
    return {
        "fault": fault,
        "commands": len(attempts),
        "committed": len(commits),
        # a command run more often than the station had it accepted (by name: ESPB, powered by the
        # USB cable, reboots on every replug and numbers its frames from 1 again, so a seq repeats
        # across boots without anything running twice), a record stored twice, or a line journaled
        # more often than delivered
        "duplicates": sum(max(0, n - accepted[name]) for name, n in ran.items())
        + record_dups
        + sum(max(0, n - delivered[t]) for t, n in journal.items() if delivered[t]),
        # accepted by the station but never run, or never settled
        "lost_commands": sum(max(0, n - ran[name]) for name, n in accepted.items()) + left_in_flight,
        "records_lost": records_lost,
        "recovery_s": round(max(r.recoveries), 2) if r.recoveries else None,
        "records": len(seqs),
        "download_complete": bool(mission and mission.get("complete")),
        "reconnects": status["reconnects"],
        "replugs": cycles,
        "disconnects": status["disconnects"],
        "ws_serial_down": ws_down,
        "ws_serial_up": ws_up,
        # replugs that came back under another /dev/pts name than the one they left
        "new_names": sum(1 for a, b in zip([r.sim.ready["pty"], *r.names], r.names, strict=False) if a != b),
        "journal_lines": sum(journal.values()),
        "journal_missing": sum((delivered - journal_after).values()),
        "journal_extra": sum((journal - delivered).values()),
        "flash_records": len(flash),
        "notes": notes,
    }


def _download(r: Rig) -> dict[str, Any]:
    resp = r.http.post("/missions/download", timeout=300)
    assert resp.status_code == 200, resp.text
    return r.http.get(f"/missions/{resp.json()['id']}").json()


Inspect = Callable[[Rig], None]  # a test's look at the rig before it is taken down


def replug_during_mission(
    workdir: Path, cycles: int = 20, inspect: Inspect | None = None, find_by: str = "by-id"
) -> dict:
    """Replugs while the float is on its mission; afterwards the whole log is downloaded."""
    with rig(workdir, find_by=find_by) as r:
        r.fly_mission(LONG_PROFILE)
        r.sim.set_speed(REPLUG_MISSION_SPEED)
        for i in range(cycles):
            r.replug_once(new_name=i % 2 == 0)
        notes = [] if r.float_on_mission() else ["the float was back before the last replug"]
        r.sim.set_speed(MISSION_SPEED)
        r.wait_back_with_data()
        mission = _download(r)
        if inspect is not None:
            inspect(r)
        how = "" if find_by == "by-id" else f" (found by {find_by})"
        return _observe(r, f"serial unplug/replug x{cycles} during mission{how}", cycles, mission, notes)


def replug_during_download(workdir: Path, cycles: int = 20, inspect: Inspect | None = None) -> dict:
    """Replugs while LISTENING replays the log, each after a record has arrived since the last one;
    the station resumes with LISTENING_FROM until the log is complete."""
    with rig(workdir) as r:
        r.fly_mission(None)
        r.wait_back_with_data()
        r.sim.set_speed(REPLUG_DOWNLOAD_SPEED)
        result: dict[str, Any] = {}

        def download() -> None:
            result["response"] = r.http.post("/missions/download", timeout=300)

        mark = r.events.mark()
        t = threading.Thread(target=download, daemon=True)
        t.start()
        notes: list[str] = []
        done = 0
        for i in range(cycles):
            try:
                mark = r.events.wait_for(lambda e: e.get("type") == "record", mark, timeout=30) + 1
            except TimeoutError:
                notes.append(f"no record arrived before replug {i + 1}")
                break
            if not t.is_alive():
                notes.append(f"the download finished after {i} replugs")
                break
            r.replug_once(new_name=i % 2 == 0)
            # Records that arrived before the cable was pulled must not trigger the next replug: the
            # next one waits for a record of the replay resumed after this replug.
            mark = r.events.mark()
            done += 1
        t.join(timeout=300)
        resp = result.get("response")
        mission = None
        if resp is not None and resp.status_code == 200:
            mission = r.http.get(f"/missions/{resp.json()['id']}").json()
            attempts = resp.json().get("attempts")
            notes.append(f"download attempts: {attempts}")
        else:
            notes.append(f"download failed: {resp.text if resp is not None else 'no answer'}")
        if inspect is not None:
            inspect(r)
        return _observe(r, f"serial unplug/replug x{cycles} during download", done, mission, notes)


def serial_replug_rows(quick: bool) -> list[dict]:
    """Fault-matrix rows: 20 replugs during a mission and during a download (quick: 5 each)."""
    cycles = 5 if quick else 20
    rows = []
    for scenario in (replug_during_mission, replug_during_download):
        with tempfile.TemporaryDirectory(prefix="faults-serial-") as d:
            rows.append(scenario(Path(d), cycles))
    return rows


def main() -> int:
    return rows_main(__doc__.split("\n\n")[0], serial_replug_rows, "5 replugs per row instead of 20")


if __name__ == "__main__":
    sys.exit(main())
