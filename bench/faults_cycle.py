"""The fault matrix's command-cycle rows: an operator at the station driving an interactive float-sim
over ESPB's serial line with the station's own command cycle (server/float_station/cycle.py). Every
command kind runs once per tour (the float held at the waterline), then GO, a resumable LISTENING
download, CLEAR_SD and TRY_UPLOAD; an operator-style retry (a new line, hence a new seq) follows a
reported failure. Columns: bench/faults.py.
"""

from __future__ import annotations

import asyncio
import json
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from faults_sim import SIM, InteractiveSim

from float_station.contract_gen import MATE, REPLIES
from float_station.cycle import CommandCycle, Phase
from float_station.protocol import COMMANDS_BY_NAME, DOWNLOAD_COMMANDS, parse_line
from float_station.signals import NotCommittedSignal
from float_station.testing import flash_seqs

# Committed on the ACK, not awaited: the job is interrupted (STOP) or long.
NO_WAIT = {"SYRINGE_SET 0.3 20", "BALANCE", "TRY_UPLOAD"}
ABORTED = "# LISTENING aborted"  # ESPA's note for a replay it cut (a packet not delivered)
ACK_WAIT_S = 5.0  # simulated seconds an attempt waits for its acceptance reply
# The protocol table's "ack" for commands answered by data instead of an ACK line.
DATA_REPLIES = {REPLIES["ack_is_data"], REPLIES["ack_is_live_packet"]}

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
                # a late ACK after `ERR not_delivered` would mean the float got it after all: keep listening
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
