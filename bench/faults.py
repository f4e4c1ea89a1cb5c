"""Fault matrix: every command kind and a full mission + download under link loss, bursts and faults.

Over 800 lines, with a reason that is also a debt: the rows' schedule, the command-cycle driver and
the mission rows share one float-sim launcher and one row format. Splitting the driver and the
mission rows into modules of their own is the next clean-up here.

Two kinds of rows:

* command-cycle rows drive an interactive float-sim over its TCP serial port (ESPB's USB line) with
  the station's own command cycle (server/float_station/cycle.py): send one line, wait for the decisive
  reply (the ACK, an `ERR` about it, the float busy or not committed), then for its completion;
  an operator-style retry (a new line, hence a new seq) follows a reported failure. Every kind of
  command runs once per tour (the float held at the waterline, as before a deployment), then GO, a
  resumable LISTENING download, CLEAR_SD and TRY_UPLOAD.
* mission rows run the headless `float-sim run --go` with a fault from the schedule (ESPA reset mid
  mission, serial port closed / link dropped during the download, stuck pressure, battery sag), ESPA's
  safe states (reset under water, Bar02 stuck or failing, TOF dropout, low battery; each with its
  documented safe action and the event phases its log shows) and ESPA resets at random moments.
* rows from the other fault benches beside this file (PRODUCERS): USB cable replugs against the real
  station (bench/faults_serial.py) and the station killed with SIGKILL mid-download
  (bench/faults_station.py), tagged with their `bench`.

The ground truth for "executed" is ESPA's own console: FloatApp prints `# commit NAME seq N` whenever it
commits a command (float-sim forwards it on stderr, stamped with the simulated time). Records lost =
replayable flash rows (pre_descent, judge, event) whose seq the downloader never received. The driver's
timeouts run on the simulated clock (see InteractiveSim), so a slow machine changes no outcome.

Columns: commands = lines sent (operator retries included); committed_once = ACKed and executed once;
reported_failed = ERR / busy / not-committed and not executed; duplicates = a seq executed twice (any
command), or a command run again by a retry after a failure report that was wrong; data_reruns = a
read-only data command (LISTENING, LISTENING_FROM, SEND_PACKAGE: committed on receipt, the data is the
reply) that ran but whose first packet was lost, so nothing told the station it had run and it asked
again, as designed (records are deduplicated by seq; the log is marked downloaded only once STOP_DATA is
delivered); lost_commands = left without a final answer, or ACKed but never executed; records_lost =
flash records never received; recovery_s = command rows: the longest time from a command's first failed
attempt to the ACK (or first packet) of the retry that got through; mission rows: the time the fault
added to a complete download (against the same seed without the fault). Mission rows add ice_contacts,
mate_pass (the MATE verdict from ground truth; for the random resets the number of runs that passed),
safe_action (the documented answer to the fault) and surface_broken; serial rows add reconnects (the
station's own count). Table headers: once = committed_once, failed = reported_failed, dups = duplicates,
reruns = data_reruns, lost = lost_commands, rec_lost = records_lost, mate = mate_pass, reconn = reconnects.

    .venv/bin/python bench/faults.py [--quick] [--json bench/out/faults.json] [--speed 40]
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import csv
import importlib
import json
import os
import queue
import random
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from float_station.contract_gen import MATE, REPLIES
from float_station.cycle import CommandCycle, Phase
from float_station.protocol import COMMANDS_BY_NAME, DOWNLOAD_COMMANDS, parse_line
from float_station.signals import NotCommittedSignal
from float_station.testing import FLASH_CSV, flash_seqs, socket_lines, stop_process

ROOT = Path(__file__).resolve().parents[1]
SIM = Path(os.environ.get("FLOAT_SIM", ROOT / "build" / "float-sim"))
# Committed on the ACK, not awaited: the job is interrupted (STOP) or long.
NO_WAIT = {"SYRINGE_SET 0.3 20", "BALANCE", "TRY_UPLOAD"}
ABORTED = "# LISTENING aborted"  # ESPA's note for a replay it cut (a packet not delivered)
ACK_WAIT_S = 5.0  # simulated seconds an attempt waits for its acceptance reply
# The protocol table's "ack" for commands answered by data instead of an ACK line.
DATA_REPLIES = {REPLIES["ack_is_data"], REPLIES["ack_is_live_packet"]}
COMMIT_RE = re.compile(r"^\[t=([0-9.]+)\] \[espa\] # commit (\w+) seq (\d+)")
STAMP_RE = re.compile(r"^\[t=([0-9.]+)\] ")
# ESPA's note for a replay cut at its first packet (1: the first record; 0: a STOP_DATA with no records)
CUT_EMPTY_RE = re.compile(r"\[espa\] # LISTENING aborted: packet [01] not delivered")
CLOCK_RE = re.compile(r"^\[t=[0-9.]+\] \[espa\] # ESPA ")  # ESPA's console answer to STATUS

# One tour of every command kind (STATUS is a probe, not a command); GO, LISTENING, CLEAR_SD and
# TRY_UPLOAD (its portal suspends ESP-NOW for 300 s) come after it. Params are the defaults, so a tour
# leaves the float as it found it; toggles come in pairs so a double execution shows as a wrong state.
TOUR: list[str] = [
    # The MATE profile (the contract's numbers) with the firmware's default timeouts.
    f"PROFILE_SET {MATE['profiles']} {MATE['deep_target_bottom_m']} {MATE['shallow_target_top_m']}"
    f" {MATE['tolerance_m']} {MATE['hold_s']} 180 120",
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
    "LISTENING_FROM 1",  # the whole log (before the mission: STOP_DATA alone; a replay changes nothing)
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


def data_commands(acks: dict[str, str]) -> set[str]:
    """LISTENING, LISTENING_FROM, SEND_PACKAGE: the protocol table gives them a data reply, no ACK."""
    return {name for name, ack in acks.items() if ack in DATA_REPLIES}


@dataclass
class Attempt:
    line: str
    seq: int
    sent_s: float
    # committed | failed | unanswered (no ACK: the station's ACK timeout reports it failed) |
    # in_flight (ACK seen, completion never: the station would hold it forever)
    outcome: str = "unanswered"
    reply: str = ""
    acked_s: float | None = None  # when the ACK (or a data command's first packet) came


@dataclass
class Logical:
    line: str
    attempts: list[Attempt] = field(default_factory=list)
    first_failure_s: float | None = None
    recovered_s: float | None = None


class InteractiveSim:
    """An interactive float-sim: ESPB's serial line over TCP, ESPA's console (stderr) scanned for commits.

    The driver's clock is the simulation's: float-sim stamps every stderr line `[t=<sim s>]`, and a wait
    that seems over by the scaled wall clock is confirmed by a STATUS typed on ESPA's own console (its
    read-only state line comes back stamped). A sim that falls behind its --speed (a loaded machine) thus
    never makes the driver time out early, as the station's timeouts never expire early on a real float.
    """

    def __init__(self, speed: float, seed: int, sets: list[str], faults: list[str], data_dir: str) -> None:
        args = [str(SIM), "--speed", str(speed), "--seed", str(seed), "--data-dir", data_dir]
        # float-sim paces the UART in wall-clock time: scaled with the speed (up to its 4 Mbaud), the
        # line carries in simulated time what ESPB's 115200 baud carries on the deck, so a bench run's
        # ten samples a second do not queue up ahead of the next ACK at 40x.
        args += ["--baud", str(min(4_000_000, int(115200 * speed)))]
        args += ["--espa-tcp-port", "0"]
        for s in sets:
            args += ["--set", s]
        for f in faults:
            args += ["--fault", f]
        self.speed = speed
        self.data_dir = Path(data_dir)
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert self.proc.stdout is not None and self.proc.stderr is not None
        ready = json.loads(self.proc.stdout.readline())
        self._stamp = (0.0, time.monotonic())  # (sim s of the latest stamped line, wall when read)
        self._stamped = threading.Condition()
        self.commits: list[tuple[float, str, int]] = []
        self.console: list[str] = []
        threading.Thread(target=self._read_stderr, daemon=True).start()
        self.espa_console = socket.create_connection(("127.0.0.1", ready["espa_tcp_port"]), timeout=5)
        threading.Thread(target=self._drain_espa_console, daemon=True).start()
        self.sock = socket.create_connection(("127.0.0.1", ready["tcp_port"]), timeout=5)
        self.sock.settimeout(None)  # the line is silent while the float is under water
        self.lines: queue.Queue[tuple[float, str]] = queue.Queue()
        threading.Thread(target=self._read_serial, daemon=True).start()

    def sim_s(self) -> float:
        """The simulated time now, extrapolated from the latest stamp (exact after sync_clock())."""
        t, wall = self._stamp
        return t + (time.monotonic() - wall) * self.speed

    def sync_clock(self) -> float:
        """Ask ESPA's console for its state line and take the simulated time it is stamped with."""
        with self._stamped:
            before = len(self.console)
            with contextlib.suppress(OSError):
                self.espa_console.sendall(b"STATUS\n")
            end = time.monotonic() + 5.0
            while not any(CLOCK_RE.match(c) for c in self.console[before:]):
                left = end - time.monotonic()
                if left <= 0 or self.proc.poll() is not None:
                    break  # no answer (sim gone): fall back to the extrapolated clock
                self._stamped.wait(left)
        return self.sim_s()

    def _read_stderr(self) -> None:
        assert self.proc.stderr is not None
        for raw in self.proc.stderr:
            line = raw.rstrip("\n")
            with self._stamped:
                self.console.append(line)
                s = STAMP_RE.match(line)
                if s:
                    self._stamp = (float(s.group(1)), time.monotonic())
                self._stamped.notify_all()
            m = COMMIT_RE.match(line)
            if m:
                self.commits.append((float(m.group(1)), m.group(2), int(m.group(3))))

    def _drain_espa_console(self) -> None:
        # its output is on stderr too (stamped); a client that does not read only loses output
        with contextlib.suppress(OSError):
            while self.espa_console.recv(4096):
                pass

    def _read_serial(self) -> None:
        for raw in socket_lines(self.sock):
            text = raw.decode("utf-8", "replace").rstrip("\r")
            if text:
                self.lines.put((self.sim_s(), text))

    def send(self, line: str) -> None:
        self.sock.sendall(line.encode() + b"\n")

    def next_line(self, deadline_sim_s: float) -> tuple[float, str] | None:
        """The next serial line, or None once the simulated clock has passed the deadline."""
        while True:
            wait = (deadline_sim_s - self.sim_s()) / self.speed
            if wait <= 0 and self.sync_clock() >= deadline_sim_s:
                return None
            try:
                return self.lines.get(timeout=max(wait, 0.005))
            except queue.Empty:
                continue

    def close(self) -> None:
        for s in (self.sock, self.espa_console):
            with contextlib.suppress(OSError):
                s.close()
        stop_process(self.proc, 5)


class CycleDriver:
    """An operator at the station: each command through the station's real command cycle (cycle.py),
    spoken directly on ESPB's serial line, retried as a person would after a reported failure."""

    def __init__(self, sim: InteractiveSim, acks: dict[str, str], retries: int) -> None:
        self.sim = sim
        self.acks = acks
        self.retries = retries
        self.next_seq = 1  # ESPB numbers command lines 1, 2, ... from its boot
        # Their reply is the data (no ACK): ESPA commits them on receipt, read-only (see data_commands).
        self.data_commands = data_commands(acks)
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
        """One line sent and its replies read through the station's command cycle (cycle.py): accepted
        (ACK or the data that is the reply), failed (ERR about it, busy, not committed), done (idle).

        The cycle's futures want a running event loop; the bench is plain threads, and under pytest its
        caller's thread may have a loop of its own: each attempt gets a private loop in a worker thread."""
        with ThreadPoolExecutor(1) as worker:
            return worker.submit(asyncio.run, self._attempt_on_loop(line, done_timeout_s)).result()

    async def _attempt_on_loop(self, line: str, done_timeout_s: float) -> Attempt:
        name = line.split()[0]
        # A new cycle each time: the bench's operator retries after a failure, never while the station
        # would refuse; its clock is the simulation's.
        cycle = CommandCycle(lambda _event: None, clock=self.sim.sim_s)
        cur = cycle.begin(COMMANDS_BY_NAME[name], line)
        a = Attempt(line, self.next_seq, self.sim.sim_s())
        self.next_seq += 1
        self.sim.send(line)
        replay = name in DOWNLOAD_COMMANDS
        deadline = self.sim.sim_s() + ACK_WAIT_S
        no_wait = False
        while (got := self.sim.next_line(deadline)) is not None:
            ts, text = got
            self.log.append(text)
            if text.startswith("{") and replay:
                self._record(text)
            before = cur.phase
            if before is Phase.AWAITING_ACK and replay and text.startswith(ABORTED):
                # the float ran it and says the replay was cut before anything that is its reply got through
                a.outcome, a.reply = "aborted", text[:80]
                return a
            ev = parse_line(text, ts)
            if isinstance(ev, NotCommittedSignal) and ev.seq != a.seq:
                continue  # about an earlier command of the same name (TEST_STEPS 400, then -400)
            cycle.on_line(ev)
            if before is Phase.AWAITING_ACK and cur.phase is Phase.EXECUTING:
                a.outcome, a.reply, a.acked_s = "committed", text[:60], ts
                if replay and text == "STOP_DATA":  # nothing to replay from there: the whole answer
                    return a
                deadline = self.sim.sim_s() + done_timeout_s
                if line in NO_WAIT:
                    deadline = self.sim.sim_s() + 1.5  # past ESPA's 1 s ACK-delivery gate
                    no_wait = True
                if name == "SEND_PACKAGE":
                    deadline = self.sim.sim_s() + 2.0  # no completion line once idle already
            elif before is Phase.AWAITING_ACK and cur.phase is Phase.FAILED:
                a.outcome, a.reply = "failed", text[:80]
                if cur.failure == "busy":
                    return a
                # a late ACK after `ERR link` would mean the float got it after all: keep listening
                deadline = self.sim.sim_s() + 2.0
            elif before is Phase.EXECUTING and cur.phase is Phase.FAILED:  # acknowledged, not committed
                a.outcome, a.reply = "failed", text[:80]
                deadline = self.sim.sim_s() + 2.0
            elif (
                before is Phase.EXECUTING and replay and (text == "STOP_DATA" or "LISTENING aborted" in text)
            ):
                a.reply = text[:80]
                return a
            elif before is Phase.EXECUTING and cur.phase is Phase.DONE:
                # done; for a replay without STOP_DATA: cut (its "aborted" note lost in the drop too),
                # as the station's command cycle sees it: ESPA sends heartbeats only when idle
                return a
            elif a.outcome == "failed" and text == cur.spec.ack:
                a.reply += " | late " + text  # station already reported the failure
        if cur.phase is Phase.AWAITING_ACK:
            cycle.ack_timed_out(cur, ACK_WAIT_S)  # "unanswered": the station's ACK timeout fails it
        data_reply = replay or name == "SEND_PACKAGE"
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
                    lg.recovered_s = a.acked_s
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
    sent = committed_once = failed_ok = lost = dup = failed_but_executed = data_reruns = 0
    for lg in drv.logical:
        data = lg.line.split()[0] in drv.data_commands
        executed = 0
        for i, a in enumerate(lg.attempts):
            sent += 1
            n = commits.get(a.seq, 0)
            executed += n
            if n >= 2:
                dup += 1  # one seq executed twice: ESPA's retry check failed, whatever the command
            retried = i + 1 < len(lg.attempts)
            if a.outcome == "committed" and n == 1:
                committed_once += 1
            elif a.outcome == "committed" and n == 0:
                lost += 1  # the station holds an ACK for a command the float never ran
            elif a.outcome in ("failed", "unanswered", "aborted") and n == 0:
                failed_ok += 1  # reported failed (ERR / not committed / ACK timeout) and not run
            elif a.outcome in ("failed", "unanswered", "aborted") and n == 1 and data and retried:
                data_reruns += 1  # ran, but its reply was lost before the first packet: asked again
            elif a.outcome in ("failed", "unanswered", "aborted") and n >= 1:
                failed_but_executed += 1
            elif a.outcome == "in_flight":
                lost += 1
        # a read-only replay asked again because nothing came back: counted in data_reruns above
        asked_again = data and all(a.outcome != "committed" for a in lg.attempts[:-1])
        same_seq_twice = any(commits.get(a.seq, 0) >= 2 for a in lg.attempts)
        if executed >= 2 and not same_seq_twice and not asked_again:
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
        "data_reruns": data_reruns,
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
            # The tour first, while the pool holds the float at the waterline (as a team holds it before
            # the deployment): a bench job that fills the syringe (BALANCE, SYRINGE_SET) cannot sink it
            # out of radio range when the STOP after it meets a fault, and a PID bench cannot leave its
            # antenna at the waterline's edge, where frames pass one way only.
            for _ in range(tours):
                for line in TOUR:
                    drv.run(line, done_timeout_s=90.0)
            if mission:
                drv.run("GO", done_timeout_s=600.0)
                first = len(drv.logical)
                complete = drv.download()
                replays = [a.line for lg in drv.logical[first:] for a in lg.attempts]
                records_lost = len(flash_seqs(sim.data_dir, previous=True) - set(drv.records))
            drv.run("CLEAR_SD")
            drv.run("TRY_UPLOAD")
            drv.wait_idle(2.0)
            sim.sync_clock()  # ESPA's console answers after its last commit line: every one is read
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


def headless(sets: list[str], faults: list[str], seed: int | None, data_dir: str) -> tuple[dict, list[str]]:
    args = [str(SIM), "run", "--go", "--csv", "none", "--data-dir", data_dir]
    if seed is not None:  # None: the scenario's own seed
        args += ["--seed", str(seed)]
    for s in sets:
        args += ["--set", s]
    for f in faults:
        args += ["--fault", f]
    out = subprocess.run(args, check=True, capture_output=True, text=True)
    return json.loads(out.stdout), out.stderr.splitlines()


def replays_asked_again(log: list[str]) -> int:
    """Replays the float ran whose first packet was lost (nothing reached the station), followed by another
    replay: the station could not tell them from undelivered commands and asked again (read-only)."""
    n = 0
    cut_empty = False
    for line in log:
        m = COMMIT_RE.match(line)
        if m and m.group(2) in ("LISTENING", "LISTENING_FROM"):
            n += cut_empty
            cut_empty = False
        elif CUT_EMPTY_RE.search(line):
            cut_empty = True
    return n


# Event phases in the log that say how the float answered a fault (firmware's safe actions).
SAFE_PHASES = ("resumed_after_reset", "fault:", "fault_cleared:", "safe_park")


def flash_events(data_dir: Path) -> list[str]:
    """The phases of the flash log's event rows that tell a fault's story, in log order."""
    path = data_dir / FLASH_CSV
    if not path.exists():
        return []
    with path.open(newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("kind") == "event"]
    return [r["phase"] for r in rows if r.get("phase", "").startswith(SAFE_PHASES)]


def mission_row(
    name: str,
    sets: list[str],
    fault: str | list[str],
    seed: int | None,
    safe_action: str | None = None,
) -> dict:
    """A headless mission with `fault` (one spec or several); times like `@download` are placed by a
    fault-free first pass of the same seed."""
    with tempfile.TemporaryDirectory(prefix="faults-") as d0:
        base, base_log = headless(sets, [], seed, d0)
    specs = [place(f, base, base_log) for f in ([fault] if isinstance(fault, str) else fault)]
    with tempfile.TemporaryDirectory(prefix="faults-") as d:
        rep, log = headless(sets, specs, seed, d)
        have = flash_seqs(Path(d), previous=True)
        events = flash_events(Path(d))
    commits: dict[int, int] = {}
    for line in log:
        m = COMMIT_RE.match(line)
        if m:
            commits[int(m.group(3))] = commits.get(int(m.group(3)), 0) + 1
    p = rep["packets"]
    ev = rep["events"]
    done = ev.get("download_done_s")
    base_done = base["events"].get("download_done_s")
    row = {
        "fault": name,
        "commands": sum(commits.values()),
        "committed_once": sum(1 for n in commits.values() if n == 1),
        "duplicates": sum(1 for n in commits.values() if n >= 2),
        "data_reruns": replays_asked_again(log),
        "lost_commands": 1 if ev.get("gave_up") else 0,
        "records_lost": max(0, len(have) - p["downloaded"]),
        "records": p["downloaded"],
        "record_duplicates_dropped": p["duplicates"],
        "download_complete": bool(p["stop_data"]),
        "fault_spec": " ".join(specs),
        "espa_boots": ev.get("espa_boots"),
        "mate_pass": rep["verdict"]["pass"],
        "ice_contacts": len(rep["ice_contacts"]),
        # the time the fault cost: complete download, against the same seed without the fault
        "recovery_s": round(max(0.0, done - base_done), 2) if done and base_done else None,
    }
    if safe_action is not None:
        row["safe_action"] = safe_action
    if events:
        row["notes"] = events
    return row


def place(fault: str, base: dict, base_log: list[str]) -> str:
    """A fault spec with its symbolic time (@listening, @download, @mission) made absolute."""
    ev = base["events"]
    if "@listening" in fault:
        # Between ESPB sending LISTENING and ESPA's next tick (5 ms later): the command gets through,
        # ESPA commits it on receipt, and the replay's first packet meets the drop.
        t = next(float(m.group(1)) for m in map(COMMIT_RE.match, base_log) if m and m.group(2) == "LISTENING")
        return fault.replace("@listening", f"@{t - 0.002:.3f}")
    if "@download" in fault:
        start, end = ev["back_with_data_s"], ev["download_done_s"]
        return fault.replace("@download", f"@{start + 0.4 * (end - start):.2f}")
    if "@mission" in fault:
        start = ev["mission_start_s"]
        return fault.replace("@mission", f"@{start + 0.35 * base['mission_time_s']:.2f}")
    return fault


def random_resets_row(runs: int) -> dict:
    """ESPA reset at a random moment of the mission, `runs` times (seed 100+i, reset uniform in 40..260 s):
    how many runs still pass the MATE rules, and how many broke the surface or touched the ice."""
    rng = random.Random(7)
    sets = ["run.go_at_s=25", "run.max_sim_s=900"]
    totals = {"duplicates": 0, "lost_commands": 0, "records_lost": 0, "ice_contacts": 0, "records": 0}
    mate_pass = surface_broken = complete = 0
    worst_s = 0.0
    for i in range(runs):
        at = rng.uniform(40.0, 260.0)
        with tempfile.TemporaryDirectory(prefix="faults-") as d:
            rep, log = headless(sets, [f"espa_reset@{at:.2f}"], 100 + i, d)
            have = flash_seqs(Path(d), previous=True)
        seqs: dict[int, int] = {}
        for m in filter(None, map(COMMIT_RE.match, log)):
            seqs[int(m.group(3))] = seqs.get(int(m.group(3)), 0) + 1
        p, ev, verdict = rep["packets"], rep["events"], rep["verdict"]
        totals["duplicates"] += sum(1 for n in seqs.values() if n >= 2)
        totals["lost_commands"] += 1 if ev.get("gave_up") else 0
        totals["records_lost"] += max(0, len(have) - p["downloaded"])
        totals["ice_contacts"] += len(rep["ice_contacts"])
        totals["records"] += p["downloaded"]
        mate_pass += bool(verdict["pass"])
        complete += bool(p["stop_data"])
        reqs = verdict["requirements"].items()
        surface_broken += any(k.endswith("no_surface_or_ice") and not r["pass"] for k, r in reqs)
        if ev.get("download_done_s") and ev.get("back_with_data_s"):
            worst_s = max(worst_s, ev["download_done_s"] - ev["back_with_data_s"])
    return {
        "fault": f"ESPA reset at random moments x{runs}",
        "commands": runs,  # one mission per run
        **totals,
        "mate_pass": mate_pass,
        "surface_broken": surface_broken,
        "download_complete": complete == runs,
        "recovery_s": None,
        "safe_action": "resumes from the TOF and the persisted surface zero; no blind rise",
        "notes": [f"longest download {worst_s:.1f} s", f"{complete}/{runs} downloads complete"],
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
    # 0.5 s radio drops every 1.5 s from the boot on: the tour, GO and the download run under them, and
    # no replay fits between two (a whole one takes 1.1 s), so only LISTENING_FROM completes the download.
    # A drop that begins just after a replay command got through takes the replay's first packet, its
    # only reply: the float ran it, the station saw silence and asks again. That is counted as
    # data_reruns (read-only, records deduplicated by seq), never as a duplicate; a seq run twice or a
    # non-data command run again by a retry still is.
    drops = [f"link_drop@{5 + 1.5 * k:.1f}:0.5" for k in range(800)]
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
        ("ESPA reset mid-mission", [], "espa_reset@mission", 51),
        ("serial closed 3 s during download", [], "serial_close@download:3", 52),
        ("link drop 30 s during download", [], "link_drop@download:30", 53),
        # placed by the fault-free pass so that it takes the first packet (deterministic: data_reruns 1)
        ("radio drop as the replay starts", [], "link_drop@listening:0.5", 41),
    ]
    if not quick:
        headless_rows += [
            ("ESPA reset during download", [], "espa_reset@download", 54),
            ("Bar02 stuck 5 s mid-mission", [], "pressure_stick@mission:5", 55),
            ("battery sag 1.5 V mid-mission", [], "battery_sag@mission:30:1.5", 56),
            ("link loss 50% + ESPA reset", ["radio.loss_rate=0.5"], "espa_reset@mission", 57),
        ]
    for label, sets, fault, seed in headless_rows:
        rows.append(mission_row(label, sets, fault, seed=seed))
    # ESPA's safe states (default scenario and seed; the mission starts at ~21 s): each row names the
    # documented safe action and must keep the ice untouched; `notes` = the event phases the log shows.
    for label, faults, action in SAFE_STATE_ROWS:
        rows.append(mission_row(label, [], faults, seed=None, safe_action=action))
    rows.append(random_resets_row(6 if quick else 40))
    rows += producer_rows(quick)
    return rows


SAFE_STATE_ROWS: list[tuple[str, list[str], str]] = [
    ("ESPA reset under water, mid-ascent", ["espa_reset@100"], "resumed from the TOF, no homing"),
    ("Bar02 stuck 10 s on the way up", ["pressure_stick@110:10"], "slow sink, control resumed"),
    (
        "Bar02 reads fail 120 s",
        ["pressure_invalid@65:120", "retrieve@325"],
        "safe park on the bottom; ROV retrieval",
    ),
    ("TOF dropout 30 s while moving", ["tof_dropout@45:30"], "logged; moves within the counted stroke"),
    (
        "battery low mid-dive",
        ["battery_sag@55:500:1.0", "retrieve@325"],
        "safe park on the bottom; ROV retrieval",
    ),
]

# Rows produced by the other fault benches beside this file: (module, function(quick) -> rows).
PRODUCERS = [
    ("faults_serial", "serial_replug_rows"),  # USB cable pulled and plugged back (station reconnects)
    ("faults_station", "station_kill_rows"),  # the station killed with SIGKILL mid-download, restarted
]


def producer_rows(quick: bool) -> list[dict]:
    """The serial and station-process rows, from bench/faults_serial.py and bench/faults_station.py."""
    rows: list[dict] = []
    for module, func in PRODUCERS:
        path = Path(__file__).with_name(f"{module}.py")
        if not path.exists():
            continue  # that bench is not in this tree
        mod = importlib.import_module(module)  # beside this file: on sys.path when run or under pytest
        rows += [{**r, "bench": f"bench/{module}.py"} for r in getattr(mod, func)(quick)]
    return rows


# (row key, header, width)
COLUMNS = [
    ("fault", "fault", 34),
    ("commands", "commands", 8),
    ("committed_once", "once", 5),
    ("reported_failed", "failed", 6),
    ("duplicates", "dups", 4),
    ("data_reruns", "reruns", 6),
    ("lost_commands", "lost", 4),
    ("records", "records", 7),
    ("records_lost", "rec_lost", 8),
    ("recovery_s", "recovery_s", 10),
    ("ice_contacts", "ice", 3),
    ("mate_pass", "mate", 4),
    ("reconnects", "reconn", 6),
]


def cell(v: object) -> str:
    if v is None or v == "":
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return str(v)


def table(rows: list[dict]) -> str:
    """Fault x outcome, one line per row, then each row's documented safe action (if it has one)."""
    cols = [(c, h, max(w, *(len(r["fault"]) for r in rows)) if c == "fault" else w) for c, h, w in COLUMNS]
    head = " ".join(f"{h:>{w}}" if i else f"{h:<{w}}" for i, (_, h, w) in enumerate(cols))
    out = [head, "-" * len(head)]
    for r in rows:
        cells = [f"{cell(r.get(c)):{'<' if i == 0 else '>'}{w}}" for i, (c, _, w) in enumerate(cols)]
        out.append(" ".join(cells))
    actions = [f"  {r['fault']}: {r['safe_action']}" for r in rows if r.get("safe_action")]
    if actions:
        out += ["", "safe actions:", *actions]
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
        return 1  # `make faults` fails: the issue wants every row at 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
