"""The command cycle as the spec's sequence diagrams describe it from the Control Station's side.

One command at a time: sent -> awaiting its acceptance ACK -> executing -> done on FLOAT_IDLE /
FLOAT_IDLE_W_DATA. No ACK in time, a wrong ACK or an ``ERR`` line about this command -> failed, not
committed. An ``ERR`` about another line (``ERR bridge_busy STATUS ...``) or about no
command at all is journaled and shown, and the command goes on waiting for its ACK. Only STOP
may be sent while another command executes (the float polls it even mid-mission); it takes over the
cycle once STOP_RECVD arrives. STOP also preempts a command still awaiting its ACK (the station's own
TIME_SYNC, or the operator's): that one fails as preempted and STOP is sent at once.

Correlated: a command that timed out or was preempted is remembered for a while as unanswered, so its
ACK arriving late is recognised as late (logged: the float did run it) and never taken as a wrong ACK
of the command awaiting its own.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from .protocol import (
    DATA_COMMANDS,
    AckLine,
    CommandSpec,
    DataTotalLine,
    ErrorLine,
    IdleLine,
    Line,
    PacketLine,
    RejectedLine,
    StatusLine,
    StopDataLine,
)
from .signals import BusySignal, NotCommittedSignal

STOP = "STOP"
LATE_ACK_WINDOW_S = 60.0  # how long an unanswered command's ACK is still recognised as its late one


class Phase(StrEnum):
    AWAITING_ACK = "awaiting_ack"
    EXECUTING = "executing"
    DONE = "done"
    FAILED = "failed"


class Busy(RuntimeError):
    """A command is in flight; ``str()`` says which and why the new one must wait."""


@dataclass
class InFlight:
    spec: CommandSpec
    line: str
    sent_at: float
    phase: Phase = Phase.AWAITING_ACK
    ack: str | None = None
    accepted_at: float | None = None
    ended_at: float | None = None
    reason: str | None = None
    # timeout, wrong_ack, busy, link; from ERR lines their result (contract errors: bad_line,
    # bridge_busy, not_delivered, refused), or error for an ERR line outside the grammar
    failure: str | None = None
    # The reply was a packet the station rejected (a NaN, a value out of range): why. The float did
    # answer, so the command is committed all the same.
    rejected: str | None = None
    auto: bool = False  # the station's own (TIME_SYNC): STOP preempts it, it never makes STOP wait
    # Resolved when the command is accepted or fails before acceptance.
    settled: asyncio.Future[InFlight] = field(
        default_factory=lambda: asyncio.get_running_loop().create_future()
    )
    # Resolved when the command is done (idle) or failed.
    finished: asyncio.Future[InFlight] = field(
        default_factory=lambda: asyncio.get_running_loop().create_future()
    )

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.spec.name,
            "line": self.line,
            "phase": str(self.phase),
            "ack": self.ack,
            "started_at": self.sent_at,
            "accepted_at": self.accepted_at,
            "ended_at": self.ended_at,
            "reason": self.reason,
            "failure": self.failure,
            "rejected": self.rejected,
        }


Emit = Callable[[dict[str, Any]], None]


class CommandCycle:
    def __init__(self, emit: Emit, clock: Callable[[], float] = time.time) -> None:
        self._emit = emit
        self._clock = clock
        self.current: InFlight | None = None
        self._interrupted: InFlight | None = None  # the command a pending STOP would end
        self.last: InFlight | None = None
        self._unanswered: list[tuple[str, float]] = []  # (command, sent_at) whose ACK never came
        self.stops_accepted = 0  # STOPs the float acknowledged: a download under way ends at one

    # ---- sending ----------------------------------------------------------------------------------

    def busy_reason(self, spec: CommandSpec) -> str | None:
        cur = self.current
        if cur is None:
            return None
        age = self._clock() - cur.sent_at
        if cur.phase is Phase.AWAITING_ACK and not (spec.name == STOP and cur.spec.name != STOP):
            return (
                f"{cur.spec.name} is awaiting its acceptance reply ({_expected(cur.spec)}) since {age:.1f} s;"
                " one command at a time"
            )
        if spec.name == STOP:  # over an executing command, or a STOP still winding down: sent again
            return None
        return (
            f"{cur.spec.name} is executing (accepted with {cur.ack}); wait for FLOAT_IDLE / "
            "FLOAT_IDLE_W_DATA or send STOP"
        )

    def begin(self, spec: CommandSpec, line: str, *, auto: bool = False) -> InFlight:
        reason = self.busy_reason(spec)
        if reason is not None:
            raise Busy(reason)
        cur = self.current
        if cur is not None and cur.phase is Phase.AWAITING_ACK:  # STOP first: it does not wait
            self._remember_unanswered(cur)
            self._fail(
                cur, "preempted by STOP before its acceptance reply: not known to be committed", "preempted"
            )
        if self.current is not None:  # STOP over an executing command
            self._interrupted = self.current
        self.current = InFlight(spec, line, self._clock(), auto=auto)
        self._publish(self.current)
        return self.current

    def ack_timed_out(self, inflight: InFlight, timeout_s: float) -> None:
        if inflight is self.current and inflight.phase is Phase.AWAITING_ACK:
            self._remember_unanswered(inflight)
            self._fail(
                inflight, f"no {_expected(inflight.spec)} within {timeout_s:g} s: not committed", "timeout"
            )

    def send_failed(self, inflight: InFlight, reason: str) -> None:
        if inflight is self.current and inflight.phase is Phase.AWAITING_ACK:
            self._fail(inflight, reason, "link")

    def link_lost(self) -> None:
        cur = self.current
        if cur is not None and cur.phase is Phase.AWAITING_ACK:
            self._fail(cur, "serial link to ESPB lost before the acceptance reply: not committed", "link")

    # ---- receiving --------------------------------------------------------------------------------

    def on_line(self, ev: Line) -> None:
        cur = self.current
        awaited = cur is not None and cur.phase is Phase.AWAITING_ACK and ev.text == cur.spec.ack
        if isinstance(ev, AckLine) and not awaited and self._late(ev):
            return
        if cur is None:
            return
        if cur.phase is Phase.AWAITING_ACK:
            self._while_awaiting(cur, ev)
        elif cur.phase is Phase.EXECUTING:
            if isinstance(ev, NotCommittedSignal) and ev.command == cur.spec.name:
                # The ACK reached the station but ESPA never learnt it was delivered, so it did not run
                # the command; ESPB says so from ESPA's heartbeat (kFlagNotCommitted).
                reason = f"acknowledged, then the float reports it not committed ({ev.why}): not run"
                self._fail(cur, reason, "not_committed")
            elif isinstance(ev, IdleLine):
                self._finish(cur, f"float reported {ev.text}")
            elif (
                isinstance(ev, StatusLine)
                and ev.status.idle
                and ev.status.link == "CONN_OK"
                and cur.accepted_at is not None
                and ev.ts > cur.accepted_at
            ):
                # ESPB's cached state only returns to idle on an idle message from ESPA, so this
                # catches an idle line lost while the serial link was down.
                self._finish(cur, f"bridge reports {ev.status.state}")

    def _while_awaiting(self, cur: InFlight, ev: Line) -> None:
        spec = cur.spec
        if isinstance(ev, AckLine):
            if ev.text == spec.ack:
                self._accept(cur, ev.text, ev.ts)
            else:
                self._fail(cur, f"wrong ACK: expected {spec.ack}, got {ev.text}; not committed", "wrong_ack")
        elif isinstance(ev, ErrorLine) and ev.command == spec.name:
            self._fail(cur, f"ESPB answered {ev.text!r}: not committed", ev.result or "error")
        elif isinstance(ev, BusySignal) and ev.command == spec.name:
            # ESPA ignores commands while it boots or executes (and says so): fail now, not at timeout.
            self._fail(cur, f"the float is busy ({_busy_text(ev)}): not committed", "busy")
        elif isinstance(ev, NotCommittedSignal) and ev.command == spec.name:
            self._fail(cur, f"the float reports {spec.name} not committed ({ev.why})", "error")
        elif spec.name in DATA_COMMANDS and isinstance(ev, PacketLine | StopDataLine | DataTotalLine):
            self._accept(cur, "STOP_DATA" if isinstance(ev, StopDataLine) else "first data packet", ev.ts)
        elif spec.name == "SEND_PACKAGE" and isinstance(ev, PacketLine):
            self._accept(cur, "live packet", ev.ts)
        elif isinstance(ev, RejectedLine) and ev.packet is not None:
            # The float answered with a packet carrying a value no float can send: that is the reply.
            if spec.name in DATA_COMMANDS:
                self._accept(cur, "first data packet", ev.ts, rejected=ev.reason)
            elif spec.name == "SEND_PACKAGE":
                self._accept(cur, "live packet", ev.ts, rejected=ev.reason)

    # ---- late replies -----------------------------------------------------------------------------

    def _remember_unanswered(self, cur: InFlight) -> None:
        now = self._clock()
        self._unanswered = [u for u in self._unanswered if now - u[1] < LATE_ACK_WINDOW_S][-15:]
        self._unanswered.append((cur.spec.name, cur.sent_at))

    def _late(self, ev: AckLine) -> bool:
        """The ACK of a command that timed out or was preempted: logged as late, never a failure."""
        now = self._clock()
        self._unanswered = [u for u in self._unanswered if now - u[1] < LATE_ACK_WINDOW_S]
        for i, (name, sent_at) in enumerate(self._unanswered):
            if name == ev.command:
                del self._unanswered[i]
                self._emit(
                    {
                        "type": "log",
                        "text": f"# station: late {ev.text} for the {name} sent {now - sent_at:.1f} s ago"
                        " (it had failed as unanswered): the float did receive it",
                        "known": True,
                        "ts": ev.ts,
                    }
                )
                return True
        return False

    # ---- transitions ------------------------------------------------------------------------------

    def _accept(self, cur: InFlight, ack: str, ts: float, rejected: str | None = None) -> None:
        if cur.spec.name == STOP:
            self.stops_accepted += 1  # before the interrupted command is resolved: its waiters see it
        cur.phase = Phase.EXECUTING
        cur.ack = ack
        cur.accepted_at = ts
        cur.rejected = rejected
        ev: dict[str, Any] = {"type": "ack", "command": cur.spec.name, "ack": ack}
        if rejected is not None:
            ev["rejected"] = rejected
        self._emit(ev)
        interrupted, self._interrupted = self._interrupted, None
        if interrupted is not None:
            interrupted.phase = Phase.DONE
            interrupted.ended_at = ts
            interrupted.reason = "interrupted by STOP"
            _resolve(interrupted.finished, interrupted)
            self._publish(interrupted)
        self._publish(cur)
        _resolve(cur.settled, cur)

    def _fail(self, cur: InFlight, reason: str, failure: str) -> None:
        cur.phase = Phase.FAILED
        cur.reason = reason
        cur.failure = failure
        cur.ended_at = self._clock()
        self._publish(cur)
        self.last = cur
        # A failed STOP leaves the command it tried to stop executing.
        self.current, self._interrupted = self._interrupted, None
        _resolve(cur.settled, cur)
        _resolve(cur.finished, cur)

    def _finish(self, cur: InFlight, reason: str) -> None:
        cur.phase = Phase.DONE
        cur.reason = reason
        cur.ended_at = self._clock()
        _resolve(cur.finished, cur)
        self._publish(cur)
        self.last = cur
        self.current = None

    def _publish(self, cur: InFlight) -> None:
        ev: dict[str, Any] = {"type": "command", "command": cur.spec.name, "phase": str(cur.phase)}
        if cur.reason is not None:
            ev["reason"] = cur.reason
        self._emit(ev)


def _busy_text(ev: BusySignal) -> str:
    state = "awaiting the ACK of" if ev.state == "awaiting_ack" else ev.state
    return f"{ev.command} ignored while {state}" + (f" {ev.job}" if ev.job else "")


def _expected(spec: CommandSpec) -> str:
    if spec.name in DATA_COMMANDS:
        return "a data packet or STOP_DATA"
    if spec.name == "SEND_PACKAGE":
        return "live packet"
    return spec.ack


def _resolve(fut: asyncio.Future[InFlight], value: InFlight) -> None:
    if not fut.done():
        fut.set_result(value)
