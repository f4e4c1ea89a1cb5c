"""The station: owns the serial link and ties line -> journal -> typed event -> store -> REST/WebSocket.

Everything here runs on the event loop; the serial reader thread only posts lines to it.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import time
from typing import Any

from . import mate
from .clock_sync import ClockSync
from .cycle import CommandCycle, InFlight, Phase
from .download import Download, LogChanged
from .errors import CommandBusy, LinkIsDown, NoData, NoReply, Rejected, StationError, UnknownCommand
from .hub import Hub
from .protocol import (
    COMMANDS_BY_NAME,
    DOWNLOAD_COMMANDS,
    STATUS_REQUEST,
    AckLine,
    BridgeStatus,
    DataTotalLine,
    ErrorLine,
    IdleLine,
    Line,
    LogLine,
    PacketLine,
    RejectedLine,
    StatusLine,
    StopDataLine,
    command_line,
    parse_line,
)
from .serial_link import LinkDown, PortFinder, SerialLink
from .settings import Settings
from .sim_process import SimProcess
from .store import Store
from .utc import record_utc_ms

log = logging.getLogger(__name__)


class Station:
    def __init__(self, settings: Settings, store: Store, hub: Hub, rules: mate.Rules | None = None) -> None:
        self.settings = settings
        self.store = store
        self.hub = hub
        self.rules = rules or mate.Rules()
        self.cycle = CommandCycle(self._emit)
        self.clock = ClockSync(settings.time_sync, self._time_sync, self._emit)
        self.bridge: BridgeStatus | None = None
        self.float_idle: str | None = None  # last FLOAT_IDLE / FLOAT_IDLE_W_DATA seen
        self.link: SerialLink | None = None
        self.sim: SimProcess | None = None
        self.download: Download | None = None
        self._last_download: Download | None = None
        self._resume: Download | None = None  # records a LISTENING_FROM continues
        self._held: Download | None = None  # an unfinished download (also on disk) the next one resumes
        self._download_task: asyncio.Task[dict[str, Any]] | None = None
        self._live_predescent: tuple[float, str] | None = None
        self._unsolicited: str | None = None  # float activity this station did not command
        self._status_waiters: list[asyncio.Future[BridgeStatus]] = []
        self._refresh: asyncio.Future[BridgeStatus] | None = None  # the STATUS request refreshes share
        self._refresh_at = 0.0  # monotonic time it was made
        self._tasks: list[asyncio.Task[None]] = []
        self._probes: set[asyncio.Task[None]] = set()
        self.lines_rx = 0  # lines received and dispatched (journal, events) since start
        self.lines_tx = 0
        self._consistency: dict[str, Any] = {}
        # Serial link history, so a dropped and re-found ESPB shows as such (counted since start).
        self.serial_ups = 0
        self.serial_downs = 0
        self.serial_last_up_at: float | None = None
        self.serial_last_down_at: float | None = None

    # ---- lifecycle --------------------------------------------------------------------------------

    async def start(self) -> None:
        loop = asyncio.get_running_loop()
        s = self.settings
        port = s.port
        if port is None:
            data_dir = s.sim_data_dir or s.db_path.parent / "sim"
            self.sim = SimProcess(s.sim_binary, speed=s.sim_speed, data_dir=data_dir, extra=s.sim_args)
            port = await loop.run_in_executor(None, self.sim.start)
        finder = PortFinder(port, by_id_dir=s.serial_by_id_dir, scan_globs=s.serial_scan_globs)
        self.link = SerialLink(
            finder, loop, self._on_lines, self._on_link_state, handshake_timeout_s=s.serial_handshake_s
        )
        self.link.start()
        self._tasks = [
            asyncio.create_task(self._poll_status(), name="status-poll"),
            asyncio.create_task(self._flush_journal(), name="journal-flush"),
        ]
        if self.sim is not None:
            self._tasks.append(asyncio.create_task(self._watch_sim(), name="sim-watch"))
        self._held = self._load_held()
        if self._held is not None:
            self._tasks.append(asyncio.create_task(self._resume_held(), name="download-resume"))

    async def stop(self) -> None:
        if self._download_task is not None and not self._download_task.done():
            self._download_task.cancel()
            self._tasks.append(self._download_task)
        for t in self._tasks:
            t.cancel()
        for t in self._tasks:
            with contextlib.suppress(asyncio.CancelledError):
                await t
        if self.link is not None:
            await asyncio.get_running_loop().run_in_executor(None, self.link.stop)
        if self.download is not None:
            self._end_download(complete=False)
        if self.sim is not None:
            self.sim.stop()
        self.store.flush()

    async def _poll_status(self) -> None:
        while True:
            if self.link is not None and self.link.connected:
                with contextlib.suppress(LinkDown):
                    await self.link.write_line(STATUS_REQUEST)
            await asyncio.sleep(self.settings.status_poll_s)

    async def _watch_sim(self) -> None:
        """The embedded float-sim is part of the station: if it dies, say so and start it again."""
        assert self.sim is not None
        while True:
            await asyncio.sleep(0.5)
            proc = self.sim.proc
            if proc is None or proc.poll() is None:
                continue
            self._emit(
                {
                    "type": "log",
                    "text": f"# station: float-sim exited (rc {proc.returncode}); restarting",
                    "known": True,
                }
            )
            try:
                url = await asyncio.get_running_loop().run_in_executor(None, self.sim.start)
            except Exception as exc:  # noqa: BLE001 - keep watching; the message says what failed
                self._emit(
                    {"type": "log", "text": f"# station: float-sim restart failed: {exc}", "known": True}
                )
                await asyncio.sleep(5)
                continue
            if self.link is not None:
                self.link.finder.port = url

    async def _flush_journal(self) -> None:
        while True:
            await asyncio.sleep(self.settings.journal_flush_s)
            self.store.flush()

    # ---- state ------------------------------------------------------------------------------------

    def serial_state(self, connected: bool | None = None) -> dict[str, Any]:
        link = self.link
        up = bool(link and link.connected) if connected is None else connected
        return {
            "connected": up,
            # reconnecting: the port went away and the link is looking for ESPB again
            "state": "connected" if up else ("reconnecting" if self.serial_ups else "connecting"),
            "port": link.port if link and link.port else (link.finder.port if link else None),
            "embedded_sim": self.sim is not None,
            "lines_rx": self.lines_rx,
            "lines_tx": self.lines_tx,
            "disconnects": self.serial_downs,
            "reconnects": max(0, self.serial_ups - 1),
            "last_disconnect_at": self.serial_last_down_at,
            "last_connect_at": self.serial_last_up_at,
        }

    def status_body(self) -> dict[str, Any]:
        cur = self.cycle.current
        last = self.cycle.last
        return {
            "simulator": {"scenario": self.settings.sim_scenario} if self.settings.embedded_sim else None,
            "bridge": self.bridge.as_dict() if self.bridge else None,
            "serial": self.serial_state(),
            "command": cur.as_dict() if cur else None,
            "last_command": last.as_dict() if last else None,
            "float_idle": self.float_idle,
            "consistency": self.consistency(),
            "download": self.download.progress("running") if self.download else None,
            "held_download": self._held_summary(),
            "clock_sync": self.clock.as_dict(),
        }

    def _held_summary(self) -> dict[str, Any] | None:
        """An unfinished download the next one resumes (e.g. left by a station that was killed)."""
        held = self._held
        if held is None or self.download is not None:
            return None
        return {
            "records": len(held.records),
            "last_seq": max(held.seqs, default=None),
            "started_at": held.started_at,
        }

    def snapshot(self) -> dict[str, Any]:
        return {"type": "snapshot", **self.status_body()}

    def consistency(self) -> dict[str, Any]:
        """Whether ESPB's cached state can be trusted, with the reason when not (the seed's Auto Mode
        warning: a float that auto-commits a profile on connection loss cannot deliver its ACK, so ESPB
        keeps showing idle while it dives; only CONN_LOST reveals it)."""
        b = self.bridge
        reason = None
        auto_mode_risk = False
        if b is None:
            reason = "no STATUS reply from ESPB yet"
        elif b.state == "UNKNOWN":
            reason = "ESPB has not heard from the float since it booted"
        elif b.state == "STATUS_ERROR" or b.state_number is None:
            reason = f"ESPB reports an invalid state ({b.state})"
        elif b.link == "CONN_LOST" and b.idle:
            reason = f"ESPB shows {b.state} but the float link is lost (CONN_LOST): the state may be stale"
            if b.auto_mode:
                auto_mode_risk = True
                reason += (
                    "; Auto Mode is on, so the float may be running an auto-committed profile whose ACK"
                    " could not be delivered"
                )
        elif b.link == "CONN_LOST":
            reason = f"float link lost (CONN_LOST); {b.state} is the last state ESPB heard"
        elif b.state == "EXECUTING_CMD" and self.cycle.current is None:
            reason = (
                "the float is executing a command this station did not send (Auto Mode, or a station restart)"
            )
        if reason is None and self._unsolicited:
            reason = self._unsolicited
        return {"consistent": reason is None, "reason": reason, "auto_mode_risk": auto_mode_risk}

    # ---- events -----------------------------------------------------------------------------------

    def _emit(self, event: dict[str, Any]) -> None:
        self.hub.publish(event)

    def _on_link_state(self, up: bool, port: str | None) -> None:
        now = time.time()
        if up:
            self.serial_ups += 1
            self.clock.reconnected()
            self.serial_last_up_at = now
        else:
            self.serial_downs += 1
            self.serial_last_down_at = now
        self._emit({"type": "serial", **self.serial_state(up), "port": port, "ts": now})
        if up:
            # The STATUS handshake: learn ESPB's state now rather than at the next poll.
            task = asyncio.get_running_loop().create_task(self._probe())
            self._probes.add(task)
            task.add_done_callback(self._probes.discard)
        else:
            self.cycle.link_lost()
            if self.download is not None:
                # The float replays on while the port is gone: records after the drop would leave a
                # gap, so this part ends here and the resume asks from the last record held.
                self._end_download(complete=False)
        self._check_consistency()

    async def _probe(self) -> None:
        if self.link is not None:
            with contextlib.suppress(LinkDown):
                await self.link.write_line(STATUS_REQUEST)

    def _on_lines(self, batch: list[tuple[str, str, float]]) -> None:
        for direction, text, ts in batch:
            if direction == "rx":
                self.lines_rx += 1
            else:
                self.lines_tx += 1
            ev: Line | None = None
            note: str | None = None
            try:
                ev = parse_line(text, ts) if direction == "rx" else None
                if isinstance(ev, RejectedLine):
                    note = ev.reason
                    if ev.packet is not None and self.download is not None:
                        note += "; the record is stored with that value as missing"
            except Exception:  # never lose the line: it is journaled below, unparsed
                log.exception("could not parse line %r", text[:200])
                note = "the station could not parse this line"
            self.store.journal(ts, direction, text, note)
            self._emit({"type": "line", "direction": direction, "text": text, "ts": ts})
            if ev is not None:
                try:
                    self._dispatch(ev)
                except Exception:  # one bad line must not cost the rest of the batch; it is journaled
                    log.exception("could not handle line %r", text[:200])

    def _dispatch(self, ev: Line) -> None:
        cur_before = self.cycle.current
        if isinstance(ev, StatusLine):
            self.bridge = ev.status
            self._emit({"type": "status", "bridge": ev.status.as_dict(), "ts": ev.ts})
            waiters, self._status_waiters = self._status_waiters, []
            for w in waiters:
                if not w.done():
                    w.set_result(ev.status)
            if ev.status.idle and ev.status.link == "CONN_OK":
                self._unsolicited = None
            elif ev.status.link == "CONN_LOST" or ev.status.state == "UNKNOWN":
                self.clock.reconnected()  # the float may come back rebooted, its clock lost
        elif isinstance(ev, IdleLine):
            self.float_idle = ev.text
            self._unsolicited = None
            self._emit({"type": "idle", "text": ev.text, "has_data": ev.has_data, "ts": ev.ts})
        elif isinstance(ev, PacketLine):
            self._on_packet(ev)
        elif isinstance(ev, StopDataLine):
            self._emit({"type": "stop_data", "ts": ev.ts})
        elif isinstance(ev, DataTotalLine):
            if self.download is not None and not self.download.log_changed:
                self.download.announce(ev.ts, ev.records, ev.bytes)
                self._emit(self.download.progress("running"))
        elif isinstance(ev, ErrorLine):
            # "command": the command the error is about (None: it names none); only an error about the
            # command awaiting its ACK fails it (cycle.py), any other is shown and journaled only.
            self._emit({"type": "error", "text": ev.text, "command": ev.command, "ts": ev.ts})
        elif isinstance(ev, RejectedLine):
            self._emit({"type": "rejected", "text": ev.text, "reason": ev.reason, "ts": ev.ts})
            if ev.packet is not None and self.download is not None:
                # A replayed record with one bad value: its good values (time, depth) still belong to
                # the mission; stored as received, the bad value reads as missing (store._packet).
                self._on_packet(PacketLine(ev.text, ev.ts, packet=ev.packet))
        elif isinstance(ev, LogLine):
            self._emit({"type": "log", "text": ev.text, "known": ev.known, "ts": ev.ts})
        elif isinstance(ev, AckLine) and (cur_before is None or cur_before.phase is not Phase.AWAITING_ACK):
            self._emit(
                {"type": "ack", "command": ev.command, "ack": ev.text, "unsolicited": True, "ts": ev.ts}
            )
        self.cycle.on_line(ev)
        if isinstance(ev, StopDataLine) and self.download is not None:
            self._end_download(complete=True)
        cur = self.cycle.current
        if self.download is not None and (cur is None or cur.spec.name not in DOWNLOAD_COMMANDS):
            self._end_download(complete=False)  # LISTENING ended or failed without STOP_DATA
        self._check_consistency()
        if isinstance(ev, StatusLine | IdleLine) and self._float_ready():
            self.clock.float_idle()

    def _float_ready(self) -> bool:
        """Idle, linked and nothing of this station's in flight: free for a command of its own."""
        b = self.bridge
        return (
            b is not None
            and b.idle
            and b.link == "CONN_OK"
            and self.cycle.current is None
            and self.download is None
            and (self._download_task is None or self._download_task.done())
        )

    def _on_packet(self, ev: PacketLine) -> None:
        kind = ev.kind
        dl = self.download
        self._emit({"type": "packet", "kind": kind, "packet": ev.packet, "text": ev.text, "ts": ev.ts})
        if dl is not None:
            if dl.log_changed:
                return  # the rest of a replay of another log: not part of this download
            if dl.unconfirmed:
                asked = dl.next_seq()
                dl.log_changed = not dl.confirms(ev.text)
                dl.unconfirmed = False
                self._emit(
                    {
                        "type": "log",
                        "text": "# station: the float's log changed since the download was interrupted"
                        f" (seq {asked} is not the record held); its held records are kept"
                        " as an incomplete mission and the new log is downloaded whole"
                        if dl.log_changed
                        else "# station: the float still holds the interrupted download's log; resuming",
                        "known": True,
                        "ts": ev.ts,
                    }
                )
                return  # the record asked again only to check; it is held already
            if not dl.add(ev.ts, ev.text):
                self._emit(
                    {
                        "type": "log",
                        "text": f"# station: record seq {ev.packet.get('seq')} is already held; "
                        "not stored twice",
                        "known": True,
                        "ts": ev.ts,
                    }
                )
                return
            self.store.hold_record(ev.ts, ev.text)  # on disk before anything else sees it
            if kind == "predescent" and dl.predescent is None:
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
            # The judges' view follows the holds as they arrive: the station's verdict on what is held.
            packets = [json.loads(raw) for _, raw in dl.records]
            self._emit({"type": "verdict", "provisional": True, "verdict": mate.verdict(packets, self.rules)})
        elif kind == "predescent":
            if "kind" in ev.packet:
                # A flash-log record after its download ended, e.g. cut by a replug: it is in the
                # journal, and no sign of a new mission (live ones carry "type", or the seed's "phase").
                return
            self._close_held("the float started a new mission")  # sent live at GO
            self._live_predescent = (ev.ts, ev.text)
            cur = self.cycle.current
            if cur is None or cur.spec.name != "GO":
                self._unsolicited = "the float started a mission this station did not send (Auto Mode?)"

    def _record_utc(self, dl: Download, packet: dict[str, Any]) -> int | None:
        """A record's UTC as utc.py derives it: its own, or the pre-descent packet's plus its time."""
        pre = json.loads(dl.predescent) if dl.predescent else None
        live = json.loads(self._live_predescent[1]) if self._live_predescent else None
        if pre is None:
            return record_utc_ms([packet], live)[0]
        return record_utc_ms([pre, packet], live)[1]

    def _check_consistency(self) -> None:
        c = self.consistency()
        if c != self._consistency:
            self._consistency = c
            self._emit({"type": "consistency", **c})

    # ---- downloads --------------------------------------------------------------------------------

    def _end_download(self, *, complete: bool) -> None:
        dl, self.download = self.download, None
        if dl is None:
            return
        if dl.log_changed or (complete and dl.unconfirmed):  # unconfirmed at STOP_DATA: the record is gone
            self._close_held("the float's log changed since the download was interrupted")
            self._emit(dl.progress("failed"))
            if not dl.done.done():
                dl.done.set_exception(LogChanged("the float's log is not the one the held records came from"))
            return
        if not dl.records:
            self.store.release_held()
            self._held = None
            self._emit(dl.progress("empty" if complete else "failed"))
            if not dl.done.done():
                dl.done.set_exception(
                    NoData("the float has no stored records (STOP_DATA came first)")
                    if complete
                    else NoReply("LISTENING ended without any data or STOP_DATA")
                )
            return
        live = self._live_predescent
        if complete:
            self._live_predescent = None  # belongs to this mission
        mission_id, duplicate = self.store.add_mission(
            started_at=dl.started_at,
            complete=complete,
            records=dl.records,
            predescent=dl.predescent,
            predescent_live=live[1] if live else None,
            predescent_live_at=live[0] if live else None,
            port=self.link.port if self.link else None,
            release_held=complete,  # an incomplete one stays held: the next download resumes it
        )
        self._held = None if complete else dl
        try:
            summary = self.mission_summary(mission_id)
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
        if not dl.done.done():
            dl.done.set_result({**summary, "duplicate": duplicate, "verified": complete and dl.in_order()})

    def _load_held(self) -> Download | None:
        """The download a killed (or stopped) station left unfinished, from the store."""
        held = self.store.held()
        if held is None:
            return None
        started_at, records = held
        if not records:
            self.store.release_held()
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

    def _close_held(self, why: str) -> None:
        """The held download can no longer be resumed (a new mission or a fresh replay of the whole log
        begins): keep its records as an incomplete mission rather than lose them."""
        held = self.store.held()
        self._held = None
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
            port=self.link.port if self.link else None,
            release_held=True,
        )
        self._emit(
            {
                "type": "log",
                "text": f"# station: unfinished download ({len(records)} records) kept as incomplete"
                f" mission {mission_id}: {why}",
                "known": True,
            }
        )
        if not duplicate:
            self._emit({"type": "mission", "mission": self.mission_summary(mission_id), "duplicate": False})

    async def _resume_held(self) -> None:
        """A download the station was killed in the middle of finishes by itself: the team started it
        and expects it done. It waits until ESPB shows the float idle with the radio up and no command
        in flight (never commanding a float that is busy, under water or out of range)."""
        while self._held is not None:
            b, link = self.bridge, self.link
            ready = link is not None and link.connected and b is not None and b.idle and b.link == "CONN_OK"
            if ready and self.cycle.current is None and self.download is None:
                n = len(self._held.records)
                self._emit(
                    {
                        "type": "log",
                        "text": f"# station: resuming the unfinished download ({n} records held)",
                        "known": True,
                    }
                )
                try:
                    await self.download_mission()
                except StationError as exc:
                    self._emit(
                        {
                            "type": "log",
                            "text": f"# station: resuming the download failed: {exc.detail}; "
                            "the records stay held for the next download",
                            "known": True,
                        }
                    )
                return
            await asyncio.sleep(0.2)

    def mission_summary(self, mission_id: int) -> dict[str, Any]:
        m = self.store.mission(mission_id)
        if m is None:
            raise KeyError(mission_id)
        v = self.verdict(mission_id)
        return {**m, "mate_pass": v["pass"]}

    def verdict(self, mission_id: int) -> dict[str, Any]:
        return mate.verdict([r["packet"] for r in self.store.records(mission_id)], self.rules)

    # ---- commands ---------------------------------------------------------------------------------

    def _link(self) -> SerialLink:
        if self.link is None or not self.link.connected:
            raise LinkIsDown("serial link to ESPB is down; nothing was sent")
        return self.link

    async def send_command(self, name: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        if name != "STOP":
            await self.clock.settled()  # the station's own TIME_SYNC never makes a command busy
        if name == "GO" and self.cycle.current is None and self.link is not None and self.link.connected:
            await self.clock.before_go()
        return await self._send_command(name, params)

    async def _time_sync(self, unix_ms: int) -> dict[str, Any]:
        """TIME_SYNC, then wait until the float is idle again so the next command is not busy."""
        if self.download is not None or (self._download_task is not None and not self._download_task.done()):
            # Between two resume attempts a command of the station's own would end the download
            # incomplete; GO syncs again anyway.
            raise CommandBusy("a download is running: the clock is set at the next GO")
        body = await self._send_command("TIME_SYNC", {"unix_ms": unix_ms})
        cur = self.cycle.current
        if cur is not None and cur.spec.name == "TIME_SYNC":
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(asyncio.shield(cur.finished), self.settings.ack_timeout_s)
        return body

    async def _send_command(self, name: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        spec = COMMANDS_BY_NAME.get(name)
        if spec is None:
            raise UnknownCommand(f"unknown command {name!r}; valid commands: {', '.join(COMMANDS_BY_NAME)}")
        line = command_line(spec, params)  # ParamError -> 422
        link = self._link()
        try:
            inflight = self.cycle.begin(spec, line)
        except RuntimeError as exc:
            raise CommandBusy(str(exc)) from exc
        if spec.name in DOWNLOAD_COMMANDS:
            # A resumed replay (LISTENING_FROM) continues the records this station already holds (on
            # disk too); any other replay is a new download.
            prior, self._resume = self._resume, None
            if prior is None:
                self._close_held("a new replay of the float's log began")
                self.store.hold_begin(time.time())
            self.download = self._last_download = Download(
                started_at=prior.started_at if prior else time.time(),
                records=list(prior.records) if prior else [],
                bytes=prior.bytes if prior else 0,
                predescent=prior.predescent if prior else None,
                unconfirmed=prior.unconfirmed if prior else False,
            )
        try:
            await link.write_line(line)
        except LinkDown as exc:
            self.cycle.send_failed(inflight, f"{exc}; not sent")
            self._end_download(complete=False)
            raise LinkIsDown(str(exc), command=inflight.as_dict()) from exc
        timeout = self.settings.ack_timeout_s
        try:
            await asyncio.wait_for(asyncio.shield(inflight.settled), timeout)
        except TimeoutError:
            self.cycle.ack_timed_out(inflight, timeout)
        if self.download is not None and inflight.phase is Phase.FAILED:
            self._end_download(complete=False)
        if spec.name == "CLEAR_SD" and inflight.phase in (Phase.EXECUTING, Phase.DONE):
            self._close_held("the float's log was cleared")
        result = self._result(inflight)  # raises for a failed command
        if spec.name == "TIME_SYNC":
            self.clock.synced(int(inflight.line.split()[1]))  # the line as sent: TIME_SYNC <unix_ms>
        return result

    def _result(self, inflight: InFlight) -> dict[str, Any]:
        body = {
            "command": inflight.spec.name,
            "line": inflight.line,
            "ack": inflight.ack,
            "accepted": inflight.phase in (Phase.EXECUTING, Phase.DONE),
            "phase": str(inflight.phase),
            "reason": inflight.reason,
            "rejected": inflight.rejected,  # the reply packet was rejected: why (its line is journaled)
            "elapsed_ms": round(
                ((inflight.accepted_at or inflight.ended_at or time.time()) - inflight.sent_at) * 1000
            ),
        }
        if inflight.phase is Phase.FAILED:
            err = {
                "timeout": NoReply,
                "not_delivered": NoReply,
                "link": LinkIsDown,
                "bridge_busy": LinkIsDown,
                "busy": CommandBusy,
                "refused": CommandBusy,
            }.get(inflight.failure or "", Rejected)
            raise err(f"{inflight.spec.name} failed: {inflight.reason}", command=body)
        return body

    async def refresh_status(self) -> BridgeStatus:
        """A fresh STATUS from ESPB, written at most once per ``status_refresh_min_s`` on anyone's
        behalf: concurrent callers share one request, and a caller within that interval of the last
        request gets its answer (or its error) without another line going to ESPB."""
        task = self._refresh
        stale = time.monotonic() - self._refresh_at >= self.settings.status_refresh_min_s
        if task is None or (task.done() and stale):
            self._refresh_at = time.monotonic()
            task = self._refresh = asyncio.ensure_future(self._request_status())
            task.add_done_callback(_consume)
        return await asyncio.shield(task)

    async def _request_status(self) -> BridgeStatus:
        """Send STATUS now and wait for ESPB's reply."""
        link = self._link()
        fut: asyncio.Future[BridgeStatus] = asyncio.get_running_loop().create_future()
        self._status_waiters.append(fut)
        try:
            await link.write_line(STATUS_REQUEST)
        except LinkDown as exc:
            raise LinkIsDown(str(exc)) from exc
        try:
            return await asyncio.wait_for(fut, self.settings.status_timeout_s)
        except TimeoutError as exc:
            raise NoReply(f"no STATUS reply from ESPB within {self.settings.status_timeout_s:g} s") from exc

    async def download_mission(self, timeout_s: float | None = None, attempts: int = 8) -> dict[str, Any]:
        """LISTENING, then wait until the replay is stored as a mission and the float is idle again.

        One download at a time: a second request (the dashboard while the station resumes one by
        itself after a restart) waits for the one running and gets its result."""
        task = self._download_task
        if task is None or task.done():
            task = self._download_task = asyncio.create_task(
                self._download(timeout_s, attempts), name="download"
            )
            task.add_done_callback(_consume)
        return await asyncio.shield(task)

    async def _download(self, timeout_s: float | None, attempts: int) -> dict[str, Any]:
        """A replay cut short (a packet not delivered: the float keeps its data and says so) is stored
        as an incomplete mission and the download resumes with ``LISTENING_FROM <last seq held + 1>``
        for as long as attempts bring new records, giving up after ``attempts`` attempts in a row that
        brought none (or at the timeout); the complete mission holds the records of every attempt.
        An unfinished download left by an earlier run of the station (killed mid-download) is resumed
        the same way."""
        timeout_s = timeout_s or self.settings.download_timeout_s
        deadline = time.monotonic() + timeout_s
        held: Download | None = self._held
        if held is not None:
            held.unconfirmed = True  # time has passed: check the float still holds the same log
        attempt = stalls = 0
        while True:
            attempt += 1
            before = len(held.records) if held is not None else 0
            next_seq = held.next_seq() if held is not None else None
            try:
                if next_seq is None:
                    await self.send_command("LISTENING")
                else:
                    self._resume = held
                    try:
                        await self.send_command("LISTENING_FROM", {"from_seq": next_seq})
                    finally:
                        self._resume = None
            except (NoReply, LinkIsDown, CommandBusy):
                # Not delivered (radio drop), link down or float busy: the records held so far are kept
                # and the next attempt asks again from the same seq.
                stalls += 1
                if stalls >= attempts or time.monotonic() >= deadline:
                    if held is not None and held.done.done() and held.done.exception() is None:
                        return {**held.done.result(), "attempts": attempt}  # the part held, stored
                    raise
                await asyncio.sleep(min(1.0, max(0.0, deadline - time.monotonic())))
                continue
            dl, inflight = self._last_download, self.cycle.current
            assert dl is not None
            left = max(0.1, deadline - time.monotonic())
            mission: dict[str, Any] | None = None
            try:
                mission = await asyncio.wait_for(asyncio.shield(dl.done), left)
            except TimeoutError as exc:
                raise NoReply(f"download not finished within {timeout_s:g} s") from exc
            except LogChanged:
                pass  # the held records are kept as an incomplete mission; download the new log whole
            if inflight is not None and inflight.spec.name in DOWNLOAD_COMMANDS:
                # So that the next command (or attempt) is not refused as busy.
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(asyncio.shield(inflight.finished), self.settings.ack_timeout_s)
            if mission is None:
                held, stalls = None, 0
                continue
            stalls = 0 if len(dl.records) > before else stalls + 1
            if mission["complete"] or stalls >= attempts or time.monotonic() >= deadline:
                return {**mission, "attempts": attempt}
            held = dl


def _consume(task: asyncio.Task[Any]) -> None:
    """A download's outcome is seen even when the request that started it went away."""
    if not task.cancelled():
        task.exception()
