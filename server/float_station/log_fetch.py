"""The float's whole flash log over the radio, for a stored mission: ``LOG_FETCH <seq>`` from the
mission's first record, every row of that mission kept (flash_log.py; its rows end at the next
mission's pre-descent row when the float's file holds a later one), resumed from the highest seq the
float sent after a radio drop, like a download's LISTENING_FROM (downloads.py), with the float's
DATA_TOTAL as the total. The station calls in on every packet, DATA_TOTAL and STOP_DATA line while a
LOG_FETCH is in flight, and when it starts or ends; progress goes out as ``log_fetch`` events.

One fetch at a time. It is the operator's (or the fit plan's) request, at the surface: the float must
be idle with the radio up, as for any command; STOP ends the float's replay at once and the fetch with
it (the rows held stay, the next fetch resumes)."""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any

from .cycle import CommandCycle, Phase
from .download import record_seq
from .downloads import retry_pause
from .errors import CommandBusy, LinkIsDown, NoData, NoReply
from .flash_log import FlashLogStore
from .protocol import DataTotalLine, PacketLine
from .settings import Settings

COMMAND = "LOG_FETCH"
Emit = Callable[[dict[str, Any]], None]
Send = Callable[[str, dict[str, Any] | None], Awaitable[dict[str, Any]]]


@dataclass
class _Attempt:
    """One LOG_FETCH replay being collected."""

    from_seq: int
    done: asyncio.Future[bool] = field(default_factory=lambda: asyncio.get_running_loop().create_future())
    new_rows: int = 0


@dataclass
class _Fetch:
    mission_id: int
    first_seq: int
    end_seq: int | None = None  # the next mission's pre-descent row: where this mission's rows end
    started: float = field(default_factory=time.time)
    rows: int = 0  # rows of the mission held
    seen_seq: int = 0  # the highest seq the float sent (of any mission)
    total: int | None = None  # rows the whole fetch brings (held before this attempt + its DATA_TOTAL)
    attempts: int = 0
    attempt: _Attempt | None = None

    def progress(self, state: str) -> dict[str, Any]:
        return {
            "type": "log_fetch",
            "state": state,
            "mission_id": self.mission_id,
            "rows": self.rows,
            "total_records": self.total,
            "attempts": self.attempts,
            "elapsed_s": round(time.time() - self.started, 3),
            "ts": time.time(),
        }


class LogFetch:
    def __init__(
        self,
        settings: Settings,
        logs: FlashLogStore,
        cycle: CommandCycle,
        emit: Emit,
        send: Send,
        stops: Callable[[], int],
    ) -> None:
        self.settings = settings
        self._stops = stops  # STOP lines sent so far: after the operator's STOP no LOG_FETCH follows
        self.logs = logs
        self.cycle = cycle
        self._emit = emit
        self._send = send
        self.fetch_: _Fetch | None = None  # the fetch under way
        self.current: _Attempt | None = None  # the replay being collected now
        self._task: asyncio.Task[dict[str, Any]] | None = None

    @property
    def running(self) -> bool:
        return self._task is not None and not self._task.done()

    def progress(self) -> dict[str, Any] | None:
        return self.fetch_.progress("running") if self.fetch_ is not None else None

    # ---- the station's hooks ----------------------------------------------------------------------

    def begin(self, command: str) -> None:
        if command == COMMAND and self.fetch_ is not None and self.fetch_.attempt is not None:
            self.current = self.fetch_.attempt

    def on_data_total(self, ev: DataTotalLine) -> bool:
        f = self.fetch_
        if self.current is None or f is None:
            return False
        # The float counts what it sends from this attempt's seq on (later missions' rows included).
        f.total = f.rows + ev.records
        self._emit(f.progress("running"))
        return True

    def on_packet(self, ev: PacketLine) -> bool:
        """A row of the replay in flight; False when no LOG_FETCH is being collected."""
        f, att = self.fetch_, self.current
        if f is None or att is None:
            return False
        seq = record_seq(ev.text)
        if seq is None:
            return True  # journaled; not a row of the log
        f.seen_seq = max(f.seen_seq, seq)
        if f.end_seq is None and seq > f.first_seq and ev.kind == "predescent":
            f.end_seq = seq  # a later mission begins (the file holds several until one is downloaded)
            self.logs.update(f.mission_id, end_seq=seq)
        if f.end_seq is not None and seq >= f.end_seq:
            if f.total is not None:
                f.total -= 1  # another mission's row: not this mission's log
            return True
        if self.logs.add(f.mission_id, seq, ev.ts, ev.text):
            f.rows += 1
            att.new_rows += 1
        if f.rows % 20 == 0:
            self._emit(f.progress("running"))
        return True

    def end(self, *, complete: bool) -> None:
        att, self.current = self.current, None
        f = self.fetch_
        if att is None or f is None:
            return
        self.logs.update(f.mission_id, last_seq=f.seen_seq, total_records=f.total, complete=int(complete))
        if not att.done.done():
            att.done.set_result(complete)

    def after_line(self) -> None:
        """After every line: a LOG_FETCH that ended or failed without STOP_DATA ends here."""
        cur = self.cycle.current
        if self.current is not None and (cur is None or cur.spec.name != COMMAND):
            self.end(complete=False)

    def failed(self, phase: Phase) -> None:
        if self.current is not None and phase is Phase.FAILED:
            self.end(complete=False)

    # ---- the fetch --------------------------------------------------------------------------------

    async def fetch(self, mission_id: int, records: list[dict[str, Any]]) -> dict[str, Any]:
        """Fetches the stored mission's whole log; its summary (flash_log.FlashLogStore.summary) with
        ``attempts``. ``records``: the mission's stored records (their seq and the float's mission)."""
        if self.running:
            raise CommandBusy("a flash-log fetch is running; wait for it (its progress is on /status)")
        seqs = [s for s in (record_seq(r.get("raw", "")) for r in records) if s is not None and s > 0]
        if not seqs:
            raise NoData(f"mission {mission_id} holds no record with a seq: nothing to fetch the log from")
        self._task = asyncio.create_task(self._fetch(mission_id, min(seqs)), name="log-fetch")
        return await asyncio.shield(self._task)

    async def _fetch(self, mission_id: int, first_seq: int) -> dict[str, Any]:
        held = self.logs.summary(mission_id)
        if held is not None and held["complete"]:
            return {**held, "attempts": 0}
        self.logs.begin(mission_id, first_seq)
        held = self.logs.summary(mission_id) or {}
        f = self.fetch_ = _Fetch(mission_id, first_seq, held.get("end_seq"))
        f.rows = int(held.get("rows") or 0)
        f.seen_seq = int(held.get("last_seq") or first_seq - 1)
        deadline = time.monotonic() + self.settings.download_timeout_s
        stalls = 0
        stops = self._stops()
        try:
            while True:
                f.attempts += 1
                att = f.attempt = _Attempt(max(first_seq, f.seen_seq + 1))
                self._emit(f.progress("running"))
                complete = False
                try:
                    await self._send(COMMAND, {"from_seq": att.from_seq})
                    left = max(0.1, deadline - time.monotonic())
                    try:
                        complete = await asyncio.wait_for(asyncio.shield(att.done), left)
                    except TimeoutError as exc:
                        raise NoReply(
                            f"the flash log did not arrive within {self.settings.download_timeout_s:g} s"
                        ) from exc
                    inflight = self.cycle.current
                    if inflight is not None and inflight.spec.name == COMMAND:
                        with contextlib.suppress(TimeoutError):  # so the next command is not refused
                            await asyncio.wait_for(
                                asyncio.shield(inflight.finished), self.settings.ack_timeout_s
                            )
                except (NoReply, LinkIsDown, CommandBusy):
                    att.new_rows = 0  # not delivered, link down or busy: ask again from the same seq
                if complete:
                    self._emit(f.progress("stored"))
                    return {**(self.logs.summary(mission_id) or {}), "attempts": f.attempts}
                if self._stops() != stops:  # the operator's STOP is the last word: not asked again
                    self._emit(f.progress("incomplete"))
                    return {**(self.logs.summary(mission_id) or {}), "attempts": f.attempts, "stopped": True}
                stalls = 0 if att.new_rows > 0 else stalls + 1
                if stalls >= self.settings.download_attempts or time.monotonic() >= deadline:
                    self._emit(f.progress("incomplete"))
                    return {**(self.logs.summary(mission_id) or {}), "attempts": f.attempts}
                pause = retry_pause(self.settings.download_retry_s)
                await asyncio.sleep(min(pause, max(0.0, deadline - time.monotonic())))
        finally:
            self.end(complete=False)
            self.fetch_ = None
