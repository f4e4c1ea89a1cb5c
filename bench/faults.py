"""Fault matrix: every command kind and a full mission + download under link loss, bursts and faults.

Two kinds of rows:

* command-cycle rows drive an interactive float-sim over its TCP serial port (ESPB's USB line) with a
  station-equivalent command cycle: send one line, wait for the decisive reply (the ACK, an `ERR`, a
  `# busy: ignored X` or `# X not committed` log line), then for the float's completion (FLOAT_IDLE*);
  an operator-style retry (a new line, hence a new seq) follows a reported failure. Every kind of
  command runs once per tour, then GO, a resumable LISTENING download and CLEAR_SD.
* mission rows run the headless `float-sim run --go` with a fault from the schedule (ESPA reset mid
  mission, serial port closed / link dropped during the download, stuck pressure, battery sag).

The ground truth for "executed" is ESPA's own console: FloatApp prints `# commit NAME seq N` whenever it
commits a command (float-sim forwards it on stderr). Records lost = replayable flash rows (pre_descent,
judge, event) whose seq the downloader never received.

Columns: commands = lines sent (operator retries included); committed_once = ACKed and executed once;
reported_failed = ERR / busy / not-committed and not executed; duplicates = a seq executed twice, or a
command run again by a retry after a failure report that was wrong; lost_commands = left without a
final answer, or ACKed but never executed; records_lost = flash records never received; recovery_s =
command rows: the longest time from a command's first failed attempt to its committed retry; mission
rows: the time the fault added to a complete download (against the same seed without the fault).

    .venv/bin/python bench/faults.py [--quick] [--json bench/out/faults.json] [--speed 40]
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import os
import queue
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIM = Path(os.environ.get("FLOAT_SIM", ROOT / "build" / "float-sim"))
FLASH_CSV = Path("flash") / "mission" / "current_profile.csv"
REPLAYED_KINDS = {"pre_descent", "judge", "event"}
# Committed on the ACK, not awaited: the job is interrupted (STOP) or long.
NO_WAIT = {"SYRINGE_SET 0.3 20", "BALANCE", "TRY_UPLOAD"}
COMMIT_RE = re.compile(r"^\[t=([0-9.]+)\] \[espa\] # commit (\w+) seq (\d+)")

# One tour of every command kind (STATUS is a probe, not a command); GO and LISTENING come before it,
# CLEAR_SD and TRY_UPLOAD (its portal suspends ESP-NOW for 300 s) after it. Params are the defaults, so a tour
# leaves the float as it found it; toggles come in pairs so a double execution shows as a wrong state.
TOUR: list[str] = [
    "PROFILE_SET 2 2.5 0.4 0.33 30 180 120",
    "PROFILE_GET",
    "TIME_SYNC 1800000000000",
    "COMPANY_SET EX01",
    "CONTROLLER_SET cascade",
    "PARAMS 0.17 0 0",
    "PARAMS_EXT 50 0.25",
    "TEST_FREQ 800",
    "SURFACE_OFFSET 0.1",
    "DEBUG",
    "DEBUG",
    "SWITCH_AUTO_MODE",
    "SWITCH_AUTO_MODE",
    "SEND_PACKAGE",
    "LISTENING_FROM 1",  # the whole log again (already downloaded: a replay changes nothing)
    "TEST_STEPS 400",
    "TEST_STEPS -400",
    "SYRINGE_SET 0.5 2",
    "SYRINGE_SET 0.3 20",  # not awaited: STOP interrupts it (0.3: buoyant, the float stays in range)
    "STOP",
    "HOME_MOTOR",
    "BALANCE",  # not awaited: held at the waterline it never reaches +5 kPa
    "STOP",
    "HOME_MOTOR",
    # The PID benches with the seed PID and a target above the waterline keep the float in radio range
    # (the cascade's ice guard would take it under, and a bench job ends where it is).
    "CONTROLLER_SET pid",
    "PID_HOLD 0.3 2",
    "PID_STEP 0.3",
    "CONTROLLER_SET cascade",
]


def load_protocol() -> dict[str, str]:
    out = subprocess.run([str(SIM), "--print-protocol"], check=True, capture_output=True, text=True)
    return {c["name"]: c["ack"] for c in json.loads(out.stdout)["commands"]}


@dataclass
class Attempt:
    line: str
    seq: int
    sent_s: float
    # committed | failed | unanswered (no ACK: the station's ACK timeout reports it failed) |
    # in_flight (ACK seen, completion never: the station would hold it forever)
    outcome: str = "unanswered"
    reply: str = ""


@dataclass
class Logical:
    line: str
    attempts: list[Attempt] = field(default_factory=list)
    first_failure_s: float | None = None
    recovered_s: float | None = None


class InteractiveSim:
    """An interactive float-sim: ESPB's serial line over TCP, ESPA's console (stderr) scanned for commits."""

    def __init__(self, speed: float, seed: int, sets: list[str], faults: list[str], data_dir: str) -> None:
        args = [str(SIM), "--speed", str(speed), "--seed", str(seed), "--data-dir", data_dir]
        for s in sets:
            args += ["--set", s]
        for f in faults:
            args += ["--fault", f]
        self.speed = speed
        self.data_dir = Path(data_dir)
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert self.proc.stdout is not None and self.proc.stderr is not None
        ready = json.loads(self.proc.stdout.readline())
        self.t0 = time.monotonic()
        self.commits: list[tuple[float, str, int]] = []
        self.console: list[str] = []
        threading.Thread(target=self._read_stderr, daemon=True).start()
        self.sock = socket.create_connection(("127.0.0.1", ready["tcp_port"]), timeout=5)
        self.sock.settimeout(None)  # the line is silent while the float is under water
        self.lines: queue.Queue[tuple[float, str]] = queue.Queue()
        threading.Thread(target=self._read_serial, daemon=True).start()

    def sim_s(self) -> float:
        return (time.monotonic() - self.t0) * self.speed

    def _read_stderr(self) -> None:
        assert self.proc.stderr is not None
        for raw in self.proc.stderr:
            line = raw.rstrip("\n")
            self.console.append(line)
            m = COMMIT_RE.match(line)
            if m:
                self.commits.append((float(m.group(1)), m.group(2), int(m.group(3))))

    def _read_serial(self) -> None:
        buf = b""
        while True:
            try:
                chunk = self.sock.recv(4096)
            except OSError:
                return
            if not chunk:
                return
            buf += chunk
            while b"\n" in buf:
                raw, buf = buf.split(b"\n", 1)
                text = raw.decode("utf-8", "replace").rstrip("\r")
                if text:
                    self.lines.put((self.sim_s(), text))

    def send(self, line: str) -> None:
        self.sock.sendall(line.encode() + b"\n")

    def next_line(self, deadline_sim_s: float) -> tuple[float, str] | None:
        wait = (deadline_sim_s - self.sim_s()) / self.speed
        if wait <= 0:
            return None
        try:
            return self.lines.get(timeout=wait)
        except queue.Empty:
            return None

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.sock.close()
        self.proc.terminate()
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def flash_seqs(data_dir: Path) -> set[int]:
    path = data_dir / FLASH_CSV
    seqs: set[int] = set()
    for name in (path, path.with_name(path.name + ".prev")):
        if not name.exists():
            continue
        with name.open(newline="") as f:
            for row in csv.DictReader(f):
                if row.get("kind") in REPLAYED_KINDS and (row.get("seq") or "").isdigit():
                    seqs.add(int(row["seq"]))
    return seqs


class CycleDriver:
    """The station's command cycle, spoken directly on ESPB's serial line."""

    def __init__(self, sim: InteractiveSim, acks: dict[str, str], retries: int) -> None:
        self.sim = sim
        self.acks = acks
        self.retries = retries
        self.next_seq = 1  # ESPB numbers command lines 1, 2, ... from its boot
        self.logical: list[Logical] = []
        self.records: dict[int, str] = {}
        self.log: list[str] = []

    def wait_idle(self, timeout_s: float) -> bool:
        deadline = self.sim.sim_s() + timeout_s
        while (got := self.sim.next_line(deadline)) is not None:
            self.log.append(got[1])
            if got[1].startswith("FLOAT_IDLE"):
                return True
        return False

    def _attempt(self, line: str, done_timeout_s: float) -> Attempt:
        name = line.split()[0]
        ack = self.acks[name]
        a = Attempt(line, self.next_seq, self.sim.sim_s())
        self.next_seq += 1
        self.sim.send(line)
        replay = name in ("LISTENING", "LISTENING_FROM")
        data_reply = replay or name == "SEND_PACKAGE"
        deadline = self.sim.sim_s() + 5.0
        acked = False
        no_wait = False
        while (got := self.sim.next_line(deadline)) is not None:
            _, text = got
            self.log.append(text)
            if text.startswith("{") and replay:
                self._record(text)
            if not acked:
                is_data = text.startswith("{") and not text.startswith('{"type":"pre')
                if text == ack or (data_reply and is_data):
                    acked = True
                    a.outcome, a.reply = "committed", text[:60]
                    deadline = self.sim.sim_s() + done_timeout_s
                    if line in NO_WAIT:
                        deadline = self.sim.sim_s() + 1.5  # past ESPA's 1 s ACK-delivery gate
                        no_wait = True
                    if name == "SEND_PACKAGE":
                        deadline = self.sim.sim_s() + 2.0  # no completion line once idle already
                    continue
                if text.startswith("ERR") or text == f"# busy: ignored {name} while booting":
                    a.outcome, a.reply = "failed", text[:80]
                    # a late ACK after `ERR link` would mean the float got it after all: keep listening
                    deadline = self.sim.sim_s() + 2.0
                    continue
                if text.startswith(f"# busy: ignored {name}"):
                    a.outcome, a.reply = "failed", text[:80]
                    return a
            else:
                if text.startswith(f"# {name} not committed"):
                    a.outcome, a.reply = "failed", text[:80]
                    deadline = self.sim.sim_s() + 2.0
                    continue
                if replay and (text == "STOP_DATA" or text.startswith("# LISTENING aborted")):
                    a.reply = text[:80]
                    return a
                if text.startswith("FLOAT_IDLE") and not replay:
                    return a
            if a.outcome == "failed" and text == ack:
                a.reply += " | late " + text  # station already reported the failure
        if a.outcome == "committed" and not no_wait and not data_reply:
            # ACK seen but never the completion: still "in flight" for the station
            a.outcome = "in_flight" if not self._idle_now() else a.outcome
        return a

    def _idle_now(self) -> bool:
        self.sim.send("STATUS")
        deadline = self.sim.sim_s() + 3.0
        while (got := self.sim.next_line(deadline)) is not None:
            self.log.append(got[1])
            if " | " in got[1] and "BATTERY" in got[1]:
                return got[1].startswith("CONNECTED")
        return False

    def _record(self, text: str) -> None:
        try:
            rec = json.loads(text)
        except json.JSONDecodeError:
            return
        if isinstance(rec, dict) and isinstance(rec.get("seq"), int) and "kind" in rec:
            self.records[rec["seq"]] = text

    def run(self, line: str, done_timeout_s: float = 60.0) -> Logical:
        lg = Logical(line)
        self.logical.append(lg)
        for _ in range(self.retries + 1):
            a = self._attempt(line, done_timeout_s)
            lg.attempts.append(a)
            if a.outcome == "committed":
                if lg.first_failure_s is not None:
                    lg.recovered_s = self.sim.sim_s()
                return lg
            if lg.first_failure_s is None:
                lg.first_failure_s = a.sent_s
            self.wait_idle(1.0)  # let a busy float settle before the operator retries
        return lg

    def download(self, tries: int = 8) -> bool:
        """LISTENING, then LISTENING_FROM <last seq held + 1> after a cut replay, until STOP_DATA."""
        for _ in range(tries):
            line = f"LISTENING_FROM {max(self.records) + 1}" if self.records else "LISTENING"
            lg = self.run(line, done_timeout_s=120.0)
            if lg.attempts[-1].reply == "STOP_DATA":
                return True
        return False


def score(sim: InteractiveSim, drv: CycleDriver) -> dict:
    commits: dict[int, int] = {}
    for _, _, seq in sim.commits:
        commits[seq] = commits.get(seq, 0) + 1
    sent = committed_once = failed_ok = lost = dup = failed_but_executed = 0
    for lg in drv.logical:
        executed = 0
        for a in lg.attempts:
            sent += 1
            n = commits.get(a.seq, 0)
            executed += n
            if n >= 2:
                dup += 1
            if a.outcome == "committed" and n == 1:
                committed_once += 1
            elif a.outcome == "committed" and n == 0:
                lost += 1  # the station holds an ACK for a command the float never ran
            elif a.outcome in ("failed", "unanswered") and n == 0:
                failed_ok += 1  # reported failed (ERR / not committed / ACK timeout) and not run
            elif a.outcome in ("failed", "unanswered") and n >= 1:
                failed_but_executed += 1
            elif a.outcome == "in_flight":
                lost += 1
        if executed >= 2 and not any(commits.get(a.seq, 0) >= 2 for a in lg.attempts):
            dup += 1  # a retry after a wrong failure report ran the command again
    sent_seqs = {a.seq for lg in drv.logical for a in lg.attempts}
    phantom = sum(1 for s in commits if s not in sent_seqs and s != 0)
    recov = [lg.recovered_s - lg.first_failure_s for lg in drv.logical if lg.recovered_s is not None]
    unrecovered = sum(1 for lg in drv.logical if lg.attempts[-1].outcome != "committed")
    return {
        "commands": sent,
        "committed_once": committed_once,
        "reported_failed": failed_ok,
        "failed_but_executed": failed_but_executed,
        "duplicates": dup,
        "lost_commands": lost,
        "phantom_commits": phantom,
        "gave_up": unrecovered,
        "recovery_s": round(max(recov), 2) if recov else 0.0,
    }


def cycle_row(
    name: str,
    sets: list[str],
    seed: int,
    speed: float,
    tours: int,
    mission: bool,
    fault_specs: list[str] | None = None,
) -> dict:
    acks = load_protocol()
    with tempfile.TemporaryDirectory(prefix="faults-") as d:
        sim = InteractiveSim(speed, seed, sets, fault_specs or [], d)
        try:
            drv = CycleDriver(sim, acks, retries=8)
            drv.wait_idle(60.0)  # boot: zeroing + homing
            complete = True
            records_lost = 0
            replays: list[str] = []
            if mission:  # first, from a fresh boot: the bench commands below move the syringe
                drv.run("GO", done_timeout_s=600.0)
                first = len(drv.logical)
                complete = drv.download()
                replays = [a.line for lg in drv.logical[first:] for a in lg.attempts]
                records_lost = len(flash_seqs(sim.data_dir) - set(drv.records))
            for _ in range(tours):
                for line in TOUR:
                    drv.run(line, done_timeout_s=90.0)
            drv.run("CLEAR_SD")
            drv.run("TRY_UPLOAD")
            drv.wait_idle(2.0)
            time.sleep(0.5)  # let the stderr reader catch up with ESPA's last commit lines
            row = {"fault": name, **score(sim, drv), "records_lost": records_lost}
            row["records"] = len(drv.records)
            commits = {seq for _, _, seq in sim.commits}
            row["notes"] = [
                f"{lg.line}: "
                + "; ".join(f"{a.outcome}{'+ran' if a.seq in commits else ''} {a.reply}" for a in lg.attempts)
                for lg in drv.logical
                if len(lg.attempts) > 1
                or lg.attempts[0].outcome != "committed"
                or lg.attempts[0].seq not in commits
            ]
            row["download_complete"] = complete
            row["download_lines"] = replays  # LISTENING, then LISTENING_FROM n after each cut replay
            return row
        finally:
            sim.close()


def headless(sets: list[str], faults: list[str], seed: int, data_dir: str) -> tuple[dict, list[str]]:
    args = [str(SIM), "run", "--go", "--csv", "none", "--seed", str(seed), "--data-dir", data_dir]
    for s in sets:
        args += ["--set", s]
    for f in faults:
        args += ["--fault", f]
    out = subprocess.run(args, check=True, capture_output=True, text=True)
    return json.loads(out.stdout), out.stderr.splitlines()


def mission_row(name: str, sets: list[str], fault: str, seed: int) -> dict:
    """A headless mission with `fault`; times like `@download+2` are placed by a fault-free first pass."""
    with tempfile.TemporaryDirectory(prefix="faults-") as d0:
        base, _ = headless(sets, [], seed, d0)
    ev = base["events"]
    spec = fault
    if "@download" in fault:
        start, end = ev["back_with_data_s"], ev["download_done_s"]
        spec = fault.replace("@download", f"@{start + 0.4 * (end - start):.2f}")
    elif "@mission" in fault:
        start = ev["mission_start_s"]
        spec = fault.replace("@mission", f"@{start + 0.35 * base['mission_time_s']:.2f}")
    with tempfile.TemporaryDirectory(prefix="faults-") as d:
        rep, log = headless(sets, [spec], seed, d)
        have = flash_seqs(Path(d))
    commits: dict[int, int] = {}
    for line in log:
        m = COMMIT_RE.match(line)
        if m:
            commits[int(m.group(3))] = commits.get(int(m.group(3)), 0) + 1
    p = rep["packets"]
    ev = rep["events"]
    done = ev.get("download_done_s")
    base_done = base["events"].get("download_done_s")
    return {
        "fault": name,
        "commands": sum(commits.values()),
        "committed_once": sum(1 for n in commits.values() if n == 1),
        "duplicates": sum(1 for n in commits.values() if n >= 2),
        "lost_commands": 1 if ev.get("gave_up") else 0,
        "records_lost": max(0, len(have) - p["downloaded"]),
        "records": p["downloaded"],
        "record_duplicates_dropped": p["duplicates"],
        "download_complete": bool(p["stop_data"]),
        "fault_spec": spec,
        "espa_boots": ev.get("espa_boots"),
        "verdict_pass": rep["verdict"]["pass"],
        "ice_contacts": len(rep["ice_contacts"]),
        # the time the fault cost: complete download, against the same seed without the fault
        "recovery_s": round(max(0.0, done - base_done), 2) if done and base_done else None,
    }


LOSS = [0.0, 0.10, 0.30, 0.50]


def matrix(quick: bool, speed: float) -> list[dict]:
    rows: list[dict] = []
    tours = 1
    losses = [0.0, 0.30] if quick else LOSS
    for i, loss in enumerate(losses):
        rows.append(
            cycle_row(
                f"link loss {int(loss * 100)}%",
                [f"radio.loss_rate={loss}"],
                seed=11 + i,
                speed=speed,
                tours=tours,
                mission=True,
            )
        )
    if not quick:  # the sim's MAC retries hide most loss; without them every frame loss reaches the app
        rows.append(
            cycle_row(
                "loss 50%, no MAC retries",
                ["radio.loss_rate=0.5", "radio.mac_retries=0"],
                seed=19,
                speed=speed,
                tours=tours,
                mission=True,
            )
        )
    bursts = (
        [("bursts 12/min x 1 s", 12, 1.0)]
        if quick
        else [
            ("bursts 12/min x 1 s", 12, 1.0),
            ("bursts 4/min x 5 s", 4, 5.0),
            ("loss 30% + bursts 6/min x 2 s", 6, 2.0),
        ]
    )
    for j, (label, per_min, mean_s) in enumerate(bursts):
        sets = [f"radio.burst_per_min={per_min}", f"radio.burst_mean_s={mean_s}"]
        if label.startswith("loss 30%"):
            sets.append("radio.loss_rate=0.3")
        rows.append(cycle_row(label, sets, seed=31 + j, speed=speed, tours=tours, mission=True))
    # 0.5 s radio drops every 1.5 s from about the float's return: no replay fits between two drops, so
    # only LISTENING_FROM completes the download (and every command of the tour meets drops too)
    # Full run only: its schedule is in simulated time while the driver waits in wall time, so how a
    # drop meets a replay depends on the machine's pace. A replay whose first data packet is lost is
    # re-run by the retry (idempotent, deduplicated by record seq) and then counts as a duplicate
    # execution here. tests/faults/test_download_resume.py checks the resume itself.
    if not quick:
        drops = [f"link_drop@{250 + 1.5 * k:.1f}:0.5" for k in range(600)]
        rows.append(
            cycle_row(
                "radio drops 0.5 s every 1.5 s",
                [],
                seed=41,
                speed=speed,
                tours=tours,
                mission=True,
                fault_specs=drops,
            )
        )
    headless_rows = [
        ("ESPA reset mid-mission", [], "espa_reset@mission"),
        ("serial closed 3 s during download", [], "serial_close@download:3"),
        ("link drop 30 s during download", [], "link_drop@download:30"),
    ]
    if not quick:
        headless_rows += [
            ("ESPA reset during download", [], "espa_reset@download"),
            ("Bar02 stuck 5 s mid-mission", [], "pressure_stick@mission:5"),
            ("battery sag 1.5 V mid-mission", [], "battery_sag@mission:30:1.5"),
            ("link loss 50% + ESPA reset", ["radio.loss_rate=0.5"], "espa_reset@mission"),
        ]
    for k, (label, sets, fault) in enumerate(headless_rows):
        rows.append(mission_row(label, sets, fault, seed=51 + k))
    return rows


COLUMNS = [
    ("fault", 34),
    ("commands", 8),
    ("committed_once", 9),
    ("reported_failed", 8),
    ("duplicates", 5),
    ("lost_commands", 5),
    ("records", 7),
    ("records_lost", 7),
    ("recovery_s", 9),
]


def table(rows: list[dict]) -> str:
    head = " ".join(f"{c[:w]:>{w}}" if i else f"{c:<{w}}" for i, (c, w) in enumerate(COLUMNS))
    out = [head, "-" * len(head)]
    for r in rows:
        cells = []
        for i, (c, w) in enumerate(COLUMNS):
            v = r.get(c, "")
            v = "-" if v is None or v == "" else v
            cells.append(f"{v!s:<{w}}" if i == 0 else f"{v!s:>{w}}")
        out.append(" ".join(cells))
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer rows (the pytest's subset)")
    ap.add_argument("--speed", type=float, default=40.0, help="interactive float-sim speed factor")
    ap.add_argument("--json", default=str(ROOT / "bench" / "out" / "faults.json"))
    a = ap.parse_args()
    if not SIM.exists():
        print(f"error: {SIM} not found; run `make build` first", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    rows = matrix(a.quick, a.speed)
    print(table(rows))
    print(f"({len(rows)} rows in {time.monotonic() - t0:.1f} s wall)")
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(rows, indent=1) + "\n")
    print(f"wrote {a.json}")
    bad = [r["fault"] for r in rows if r["duplicates"] or r["records_lost"] or r["lost_commands"]]
    if bad:
        print("rows with duplicates, lost commands or lost records: " + ", ".join(bad))
    return 0


if __name__ == "__main__":
    sys.exit(main())
