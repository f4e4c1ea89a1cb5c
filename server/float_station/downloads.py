"""The download manager: LISTENING replays collected into missions, resumed across drops and restarts.

Just over 400 lines: resuming, confirming the held log and storing the mission are one state machine
over the same fields; split, each part would reach into the others'.

It owns all download state. The one source of truth for an unfinished download is the store's held
download (written record by record as the replay arrives, so it survives the station being killed);
in memory there is only the replay being collected now (``current``). A replay cut short (a packet not
delivered: the float keeps its data and says so) is stored as an incomplete mission and stays held; the
next attempt asks ``LISTENING_FROM <last seq held + 1>`` and continues it. The station calls in on
every packet, DATA_TOTAL and STOP_DATA line, and when a replay command starts or ends.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import random
import time
from collections.abc import Awaitable, Callable
from typing import Any

from . import record_shape
from .cycle import CommandCycle, Phase
from .download import Download, LogChanged
from .errors import CommandBusy, LinkIsDown, NoData, NoReply, StationError
from .protocol import DOWNLOAD_COMMANDS, DataTotalLine, PacketLine, parse_line
from .settings import Settings
from .store import Store
from .utc import record_utc_ms
from .verdicts import Provisional, Verdicts

log = logging.getLogger(__name__)

Emit = Callable[[dict[str, Any]], None]
Send = Callable[[str, dict[str, Any] | None], Awaitable[dict[str, Any]]]


class Downloads:
    def __init__(
        self,
        settings: Settings,
        store: Store,
        verdicts: Verdicts,
        cycle: CommandCycle,
        emit: Emit,
        send: Send,
        port: Callable[[], str | None],
        float_ready: Callable[[], bool],
    ) -> None:
        self.settings = settings
        self.store = store
        self.verdicts = verdicts
        self.cycle = cycle
        self._emit = emit
        self._send = send  # the station's send_command
        self._port = port  # the serial port the missions came in on
        self._float_ready = float_ready  # idle, linked, nothing in flight: free for a command
        self.current: Download | None = None  # the replay being collected
        self._started: Download | None = None  # the one the last replay command began
        self._resume: Download | None = None  # what the next LISTENING_FROM continues
        self._task: asyncio.Task[dict[str, Any]] | None = None
        self.live_predescent: tuple[float, str] | None = None  # sent live at GO: the next mission's
        # What the download route answers when every attempt to resume the held part fails: that part's
        # stored mission (the records themselves are the store's held download).
        self._part_result: dict[str, Any] | None = None
        self._provisional = Provisional(verdicts.rules)  # the verdict on what ``current`` holds

    # ---- state ------------------------------------------------------------------------------------

    @property
    def running(self) -> bool:
        """A replay is being collected, or a download (with its resume attempts) is under way."""
        return self.current is not None or (self._task is not None and not self._task.done())

    def progress(self) -> dict[str, Any] | None:
        return self.current.progress("running") if self.current else None

    def held(self) -> Download | None:
        """The unfinished download in the store (left by an attempt cut short, or a killed station)."""
        held = self.store.held()
        if held is None:
            return None
        started_at, records = held
        if not records:
            return None
        predescent = None
        for ts, raw in records:
            ev = parse_line(raw, ts)
            if isinstance(ev, PacketLine) and ev.kind == "predescent":
                predescent = raw
                break
        return Download(
            started_at=started_at,
            records=list(records),
            bytes=sum(len(raw) + 2 for _, raw in records),
            predescent=predescent,
        )

    def held_summary(self) -> dict[str, Any] | None:
        """An unfinished download the next one resumes (e.g. left by a station that was killed)."""
        if self.current is not None:
            return None
        return self.store.held_summary()

    def summary(self, mission_id: int) -> dict[str, Any]:
        m = self.store.mission(mission_id)
        if m is None:
            raise KeyError(mission_id)
        return {**m, "mate_pass": self.verdicts.of(mission_id)["pass"]}

    # ---- lifecycle --------------------------------------------------------------------------------

    def start(self) -> asyncio.Task[None] | None:
        """A download a killed station left unfinished resumes by itself (None: there is none)."""
        held = self.store.held()
        if held is not None and not held[1]:
            self.store.release_held()
        if self.held() is None:
            return None
        return asyncio.create_task(self._resume_held(), name="download-resume")

    def _stopped_since(self, stops: int) -> bool:
        """The float acknowledged a STOP since ``stops`` (cycle.stops_accepted). A STOP ends the replay
        under way (``after_line``) and the download loop with it: the records held are kept, and no
        LISTENING_FROM of the station's own follows. A STOP that failed (not delivered, no ACK) ends
        nothing: the loop resumes as after any cut replay."""
        return self.cycle.stops_accepted != stops

    def stop(self) -> asyncio.Task[dict[str, Any]] | None:
        """Cancels a download under way; returns its task to await."""
        task = self._task
        if task is not None and not task.done():
            task.cancel()
            return task
        return None

    # ---- a replay command starts and ends ---------------------------------------------------------

    def begin(self, command: str) -> None:
        """A replay command is about to be written: a resumed replay (LISTENING_FROM from the download
        loop) continues the records held; any other replay is a new download."""
        if command not in DOWNLOAD_COMMANDS:
            return
        prior, self._resume = self._resume, None
        if prior is None:
            self.close_held("a new replay of the float's log began")
            self.store.hold_begin(time.time())
        if prior is None:
            self._provisional = Provisional(self.verdicts.rules)
        elif len(self._provisional.packets) != len(prior.records):  # else: it holds these already
            held = [record_shape.read(raw)[0] or {} for _, raw in prior.records]
            self._provisional = Provisional(self.verdicts.rules, held)
        self.current = self._started = Download(
            started_at=prior.started_at if prior else time.time(),
            records=list(prior.records) if prior else [],
            bytes=prior.bytes if prior else 0,
            predescent=prior.predescent if prior else None,
            unconfirmed=prior.unconfirmed if prior else False,
        )

    def after_line(self) -> None:
        """After every line: a replay whose command ended or failed without STOP_DATA ends here."""
        cur = self.cycle.current
        if self.current is not None and (cur is None or cur.spec.name not in DOWNLOAD_COMMANDS):
            self.end(complete=False)

    def on_data_total(self, ev: DataTotalLine) -> None:
        if self.current is not None and not self.current.log_changed:
            self.current.announce(ev.ts, ev.records, ev.bytes)
            self._emit(self.current.progress("running"))

    def on_packet(self, ev: PacketLine) -> bool:
        """A packet while a replay runs is one of its records; False when no replay runs."""
        dl = self.current
        if dl is None:
            return False
        if dl.log_changed:
            return True  # the rest of a replay of another log: not part of this download
        if dl.unconfirmed:
            asked = dl.next_seq()
            dl.log_changed = not dl.confirms(ev.text)
            dl.unconfirmed = False
            self._log(
                "the float's log changed since the download was interrupted"
                f" (seq {asked} is not the record held); its held records are kept"
                " as an incomplete mission and the new log is downloaded whole"
                if dl.log_changed
                else "the float still holds the interrupted download's log; resuming",
                ev.ts,
            )
            return True  # the record asked again only to check; it is held already
        shaped = record_shape.shape(ev.packet, ev.text)
        if shaped.packet is None:
            self._log(f"a replayed line was not stored: {shaped.note}", ev.ts)
            return True
        if shaped.dropped:
            ev = PacketLine(shaped.raw, ev.ts, packet=shaped.packet)
        if not dl.add(ev.ts, ev.text):
            self._log(f"record seq {ev.packet.get('seq')} is already held; not stored twice", ev.ts)
            return True
        self.store.hold_record(ev.ts, ev.text)  # on disk before anything else sees it
        if ev.kind == "predescent" and dl.predescent is None:
            dl.predescent = ev.text
        self._emit(
            {
                "type": "record",
                "seq": len(dl.records) - 1,
                "packet": ev.packet,
                "utc_ms": self._record_utc(dl, ev.packet),
                "ts": ev.ts,
            }
        )
        self._emit(dl.progress("running"))
        # The judges' view follows the holds as they arrive: the station's verdict on what is held,
        # judged again in amortised O(1) per record (verdicts.Provisional).
        judged = self._provisional.add(ev.packet)
        if judged is not None:
            self._emit({"type": "verdict", "provisional": True, "verdict": judged})
        return True

    def on_live_predescent(self, ts: float, text: str) -> None:
        """The pre-descent packet sent live at GO: a new mission starts."""
        self.close_held("the float started a new mission")
        self.live_predescent = (ts, text)

    def _record_utc(self, dl: Download, packet: dict[str, Any]) -> int | None:
        """A record's UTC as utc.py derives it: its own, or the pre-descent packet's plus its time."""
        pre = json.loads(dl.predescent) if dl.predescent else None
        live = json.loads(self.live_predescent[1]) if self.live_predescent else None
        if pre is None:
            return record_utc_ms([packet], live)[0]
        return record_utc_ms([pre, packet], live)[1]

    def end(self, *, complete: bool) -> None:
        """The replay ends: stored as a mission (incomplete ones stay held for the next attempt)."""
        dl, self.current = self.current, None
        if dl is None:
            return
        if self._provisional.stale and not dl.log_changed:  # the judges' view ends on every record held
            self._emit({"type": "verdict", "provisional": True, "verdict": self._provisional.final()})
        if dl.log_changed or (complete and dl.unconfirmed):  # unconfirmed at STOP_DATA: the record is gone
            self.close_held("the float's log changed since the download was interrupted")
            self._emit(dl.progress("failed"))
            if not dl.done.done():
                dl.done.set_exception(LogChanged("the float's log is not the one the held records came from"))
            return
        if not dl.records:
            self.store.release_held()
            self._part_result = None
            self._emit(dl.progress("empty" if complete else "failed"))
            if not dl.done.done():
                dl.done.set_exception(
                    NoData("the float has no stored records (STOP_DATA came first)")
                    if complete
                    else NoReply("LISTENING ended without any data or STOP_DATA")
                )
            return
        live = self.live_predescent
        if complete:
            self.live_predescent = None  # belongs to this mission
        mission_id, duplicate = self.store.add_mission(
            started_at=dl.started_at,
            complete=complete,
            records=dl.records,
            predescent=dl.predescent,
            predescent_live=live[1] if live else None,
            predescent_live_at=live[0] if live else None,
            port=self._port(),
            simulated=self.settings.embedded_sim,
            release_held=complete,  # an incomplete one stays held: the next download resumes it
        )
        try:
            if not duplicate and not complete and not self._provisional.stale:
                # A part cut short (by STOP, a drop): the verdict already judged on exactly these
                # records, so a STOP mid-download does not judge thousands of records again on the loop.
                self.store.save_verdict(mission_id, self.verdicts.judge, self._provisional.final())
            elif not duplicate:
                self.verdicts.judge_mission(mission_id)  # its verdict, once, now its records are stored
            summary = self.summary(mission_id)
        except Exception:  # the mission is stored: whoever waits for it must hear so, not time out
            log.exception("mission %s stored, but its summary failed", mission_id)
            summary = {
                "id": mission_id,
                "complete": complete,
                "record_count": len(dl.records),
                "mate_pass": None,
            }
        self._emit(dl.progress("stored" if complete else "incomplete"))
        self._emit({"type": "mission", "mission": summary, "duplicate": duplicate})
        result = {**summary, "duplicate": duplicate, "verified": complete and dl.in_order()}
        self._part_result = None if complete else result
        if not dl.done.done():
            dl.done.set_result(result)

    def close_held(self, why: str) -> None:
        """The held download can no longer be resumed (a new mission or a fresh replay of the whole log
        begins): keep its records as an incomplete mission rather than lose them."""
        held = self.store.held()
        self._part_result = None
        if held is None:
            return
        started_at, records = held
        if not records:
            self.store.release_held()
            return
        mission_id, duplicate = self.store.add_mission(
            started_at=started_at,
            complete=False,
            records=records,
            predescent=None,
            predescent_live=None,
            predescent_live_at=None,
            port=self._port(),
            simulated=self.settings.embedded_sim,
            release_held=True,
        )
        self._log(
            f"unfinished download ({len(records)} records) kept as incomplete mission {mission_id}: {why}"
        )
        if not duplicate:
            self.verdicts.judge_mission(mission_id)
            self._emit({"type": "mission", "mission": self.summary(mission_id), "duplicate": False})

    def _log(self, text: str, ts: float | None = None) -> None:
        ev: dict[str, Any] = {"type": "log", "text": f"# station: {text}", "known": True}
        if ts is not None:
            ev["ts"] = ts
        self._emit(ev)

    # ---- the download loop ------------------------------------------------------------------------

    async def _resume_held(self) -> None:
        """A download the station was killed in the middle of finishes by itself: the team started it
        and expects it done. It waits until ESPB shows the float idle with the radio up and no command
        in flight (never commanding a float that is busy, under water or out of range)."""
        stops = self.cycle.stops_accepted
        while (held := self.held()) is not None:
            if self._stopped_since(stops):  # the operator's STOP is the last word here too
                self._log("STOP: the unfinished download is not resumed by itself; LISTENING continues it")
                return
            if self._float_ready():
                self._log(f"resuming the unfinished download ({len(held.records)} records held)")
                try:
                    await self.download()
                except StationError as exc:
                    self._log(
                        f"resuming the download failed: {exc.detail}; "
                        "the records stay held for the next download"
                    )
                return
            await asyncio.sleep(0.2)

    async def download(self, timeout_s: float | None = None, attempts: int | None = None) -> dict[str, Any]:
        """LISTENING, then wait until the replay is stored as a mission and the float is idle again.

        One download at a time: a second request (the dashboard while the station resumes one by
        itself after a restart) waits for the one running and gets its result."""
        task = self._task
        if task is None or task.done():
            task = self._task = asyncio.create_task(
                self._download(timeout_s, attempts or self.settings.download_attempts), name="download"
            )
            task.add_done_callback(_consume)
        return await asyncio.shield(task)

    async def _download(self, timeout_s: float | None, attempts: int) -> dict[str, Any]:
        """A replay cut short is stored as an incomplete mission and the download resumes with
        ``LISTENING_FROM <last seq held + 1>`` for as long as attempts bring new records, giving up after
        ``attempts`` attempts in a row that brought none (or at the timeout); the complete mission holds
        the records of every attempt. An unfinished download left by an earlier run of the station
        (killed mid-download) is resumed the same way."""
        timeout_s = timeout_s or self.settings.download_timeout_s
        deadline = time.monotonic() + timeout_s
        held = self.held()
        if held is not None:
            held.unconfirmed = True  # time has passed: check the float still holds the same log
        attempt = stalls = 0
        stops = self.cycle.stops_accepted
        while True:
            if self._stopped_since(stops):
                return self._ended_by_stop(held, attempt)
            attempt += 1
            before = len(held.records) if held is not None else 0
            next_seq = held.next_seq() if held is not None else None
            try:
                if next_seq is None:
                    await self._send("LISTENING", None)
                else:
                    self._resume = held
                    try:
                        await self._send("LISTENING_FROM", {"from_seq": next_seq})
                    finally:
                        self._resume = None
            except (NoReply, LinkIsDown, CommandBusy):
                # Not delivered (radio drop), link down or float busy: the records held so far are kept
                # and the next attempt asks again from the same seq.
                stalls += 1
                if stalls >= attempts or time.monotonic() >= deadline:
                    part = self._stored_part(held)
                    if part is not None:
                        return {**part, "attempts": attempt}  # the part held, stored
                    raise
                pause = retry_pause(self.settings.download_retry_s)
                await asyncio.sleep(min(pause, max(0.0, deadline - time.monotonic())))
                continue
            dl, inflight = self._started, self.cycle.current
            assert dl is not None
            left = max(0.1, deadline - time.monotonic())
            mission: dict[str, Any] | None = None
            try:
                mission = await asyncio.wait_for(asyncio.shield(dl.done), left)
            except TimeoutError as exc:
                raise NoReply(f"download not finished within {timeout_s:g} s") from exc
            except NoReply:
                if self._stopped_since(stops):
                    return self._ended_by_stop(None, attempt)
                raise
            except LogChanged:
                pass  # the held records are kept as an incomplete mission; download the new log whole
            if inflight is not None and inflight.spec.name in DOWNLOAD_COMMANDS:
                # So that the next command (or attempt) is not refused as busy.
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(asyncio.shield(inflight.finished), self.settings.ack_timeout_s)
            if mission is None:
                held, stalls = None, 0
                continue
            if self._stopped_since(stops) and not mission["complete"]:
                return self._ended_by_stop(dl, attempt)
            stalls = 0 if len(dl.records) > before else stalls + 1
            if mission["complete"] or stalls >= attempts or time.monotonic() >= deadline:
                return {**mission, "attempts": attempt}
            held = dl

    def _stored_part(self, held: Download | None) -> dict[str, Any] | None:
        """The incomplete mission the part ``held`` was stored as (None: none, or not stored yet)."""
        if held is None:
            return None
        if held.done.done() and held.done.exception() is None:
            return dict(held.done.result())
        return self._part_result

    def _ended_by_stop(self, held: Download | None, attempt: int) -> dict[str, Any]:
        """What a download ended by STOP answers: the part stored so far (an incomplete mission, still
        held so that LISTENING continues it), or 409 when nothing had come yet."""
        part = self._stored_part(held) or self._part_result
        if part is None:
            self._log("STOP ended the download before any record of this replay came")
            raise CommandBusy(
                "STOP ended the download before any record of this replay came (records held before "
                "stay kept): send LISTENING when the float is idle"
            )
        self._log(
            f"STOP ended the download: {part.get('record_count')} records kept as incomplete mission "
            f"{part['id']}; LISTENING continues from the next record"
        )
        return {**part, "attempts": attempt, "stopped": True}

    def failed(self, phase: Phase) -> None:
        """The replay command failed (not delivered, timed out, refused): this part ends here."""
        if self.current is not None and phase is Phase.FAILED:
            self.end(complete=False)


def retry_pause(base_s: float) -> float:
    """The pause before asking again after a command was not delivered: ``base_s`` give or take half.

    Never a fixed interval: radio trouble is often periodic (a drop every 1.5 s in the fault test, a
    pump or a neighbour's transmitter on the deck), and a fixed pause that is near a multiple of its
    period lands every retry in the same phase of it, so each attempt is lost like the first (the
    fault test's 1.0 s pause plus a 12 ms round trip was 27 periods of its drops at --speed 40).
    """
    return base_s * random.uniform(0.5, 1.5)


def _consume(task: asyncio.Task[Any]) -> None:
    """A download's outcome is seen even when the request that started it went away."""
    if not task.cancelled():
        task.exception()
