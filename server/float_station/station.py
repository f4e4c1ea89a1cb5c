"""The station: owns the serial link and ties line -> journal -> typed event -> store -> REST/WebSocket.

A façade over its parts: the command cycle (cycle.py), downloads (downloads.py), verdicts
(verdicts.py), clock sync (clock_sync.py), the consistency check (consistency.py) and the store; the
routes (api/) reach them through it. Everything here runs on the event loop; the serial reader thread only
posts lines to it.

About 590 lines: the dispatch of each received line and the sending of a command stay in one
file, as both move the same state (the link, ESPB's status, the cycle) on every line; the background
loops it starts are in station_tasks.py.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import threading
import time
from typing import Any

from . import consistency, mate, record_shape, releases, station_tasks
from .auto_download import AutoDownload
from .clock_sync import ClockSync
from .command_result import command_result
from .cycle import CommandCycle, Phase
from .downloads import Downloads
from .errors import CommandBusy, LinkIsDown, NoReply, UnknownCommand
from .flash_log import FlashLogStore
from .float_job import FloatJob
from .heavy import HeavyWork
from .hub import Hub
from .log_fetch import LogFetch
from .power import PowerRuns
from .profiles.service import FloatProfiles
from .protocol import (
    COMMANDS_BY_NAME,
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
from .replay_cache import ReplayCache
from .send_budget import SendBudget
from .serial_link import LinkDown, PortFinder, SerialLink, settle
from .serial_writer import Priority
from .settings import Settings
from .signals import JobSignal, SignalLine
from .sim_control import SimControl
from .sim_process import SimProcess
from .sim_store import SimStore
from .station_log import StationLog
from .store import Store
from .verdicts import Verdicts

log = logging.getLogger(__name__)


class Station:
    def __init__(self, settings: Settings, store: Store, hub: Hub, rules: mate.Rules | None = None) -> None:
        self.settings = settings
        self.store = store
        self.hub = hub
        self.rules = rules or mate.Rules()
        self.verdicts = Verdicts(store, self.rules)
        self.cycle = CommandCycle(self._emit)
        self.heavy = HeavyWork()  # replays, exports: worker processes, a budget per requester
        self.replays = ReplayCache()  # encoded replay sessions, bounded by bytes
        self.sends = SendBudget()  # what watchers may be sent of them, per computer and in all
        self.clock = ClockSync(settings.time_sync, self._time_sync, self._emit)
        self.bridge: BridgeStatus | None = None
        self.float_idle: str | None = None  # last FLOAT_IDLE / FLOAT_IDLE_W_DATA seen
        self.link: SerialLink | None = None
        self.sim: SimProcess | None = None
        self.downloads = Downloads(
            settings,
            store,
            self.verdicts,
            self.cycle,
            self._emit,
            self.send_command,
            lambda: self.link.port if self.link else None,
            self._float_ready,
        )
        self.station_log = StationLog(settings.db_path)  # the station's own notes, beside the journal
        self.auto_download = AutoDownload(
            settings.auto_download, self._ready_with_data, self.downloads.download, self.say, self._emit
        )
        # LOG_FETCH: the float's whole flash log (1-Hz samples included) with a stored mission, for the fit.
        self.flash_logs = FlashLogStore(settings.db_path)
        self.log_fetch = LogFetch(
            settings, self.flash_logs, self.cycle, self._emit, self.send_command, lambda: self.stops_sent
        )
        self.float_profiles = FloatProfiles(self)  # CONFIG_GET / apply / the check before GO (profiles/)
        self.sim_store: SimStore | None = None  # drills and ground truth (embedded float-sim only)
        self.sim_control: SimControl | None = None
        self._unsolicited: str | None = None  # float activity this station did not command
        self.float_job = FloatJob()  # what the float announced it runs on its own (boot homing)
        self.power = PowerRuns(self.store)  # POWER_TEST runs: DOC-004's figures (power.py)
        self._heard_float_at = 0.0  # when the float's own heartbeat last arrived (station clock)
        self._status_waiters: list[asyncio.Future[BridgeStatus]] = []
        self._refresh: asyncio.Future[BridgeStatus] | None = None  # the STATUS request refreshes share
        self._refresh_at = 0.0  # monotonic time it was made
        self._tasks: list[asyncio.Task[None]] = []
        self.stops_sent = 0  # STOP lines begun: a GO held by the checks before it never follows one
        self._operator_waiting = 0  # operators' commands on their way: no command of the station's own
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
            self.sim_store = SimStore(s.db_path)
            self.sim_control = SimControl(self.sim, self.sim_store, self._emit, loop)
            port = await loop.run_in_executor(None, self.sim.start)
        finder = PortFinder(
            port,
            by_id_dir=s.serial_by_id_dir,
            scan_globs=s.serial_scan_globs,
            secret=self.sim.secret if self.sim is not None else None,
        )
        self.link = SerialLink(
            finder, loop, self._on_lines, self._on_link_state, handshake_timeout_s=s.serial_handshake_s
        )
        self.link.start()
        self._tasks = [
            asyncio.create_task(station_tasks.poll_status(self), name="status-poll"),
            asyncio.create_task(station_tasks.flush_journal(self), name="journal-flush"),
        ]
        if self.sim is not None:
            self._tasks.append(asyncio.create_task(station_tasks.watch_sim(self), name="sim-watch"))
        resume = self.downloads.start()
        if resume is not None:
            self._tasks.append(resume)
        if self.sim is not None and s.sim_setup:
            self._tasks.append(
                asyncio.create_task(station_tasks.apply_scenario_setup(self), name="scenario-setup")
            )

    async def stop(self) -> None:
        self.heavy.close()
        auto = self.auto_download.stop()
        if auto is not None:
            self._tasks.append(auto)
        running = self.downloads.stop()
        if running is not None:
            self._tasks.append(running)  # type: ignore[arg-type]
        for t in self._tasks:
            t.cancel()
        for t in self._tasks:
            with contextlib.suppress(asyncio.CancelledError):
                await t
        if self.link is not None:
            # On a thread of its own, not the default pool (busy work there must not hold shutdown).
            done: asyncio.Future[None] = asyncio.get_running_loop().create_future()
            loop = asyncio.get_running_loop()

            def stop_link() -> None:
                assert self.link is not None
                self.link.stop()
                loop.call_soon_threadsafe(settle, done)

            threading.Thread(target=stop_link, name="espb-stop", daemon=True).start()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(done, 3.0)
        self.downloads.end(complete=False)
        if self.sim is not None:
            self.sim.stop()
        if self.sim_control is not None:
            self.sim_control.close()
        if self.sim_store is not None:
            self.sim_store.close()
        self.log_fetch.end(complete=False)
        self.flash_logs.close()
        self.float_profiles.close()
        self.station_log.close()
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
            "simulator": self._simulator() if self.settings.embedded_sim else None,
            "bridge": self.bridge.as_dict() if self.bridge else None,
            "serial": self.serial_state(),
            "command": cur.as_dict() if cur else None,
            "last_command": last.as_dict() if last else None,
            "float_idle": self.float_idle,
            "consistency": self.consistency(),
            "float_job": self.float_job.as_dict(),
            "download": self.downloads.progress(),
            "held_download": self.downloads.held_summary(),
            "log_fetch": self.log_fetch.progress(),
            "clock_sync": self.clock.as_dict(),
            "auto_download": self.auto_download.as_dict(),
            "releases": releases.check(self.bridge),
        }

    def _simulator(self) -> dict[str, Any]:
        speed = self.sim_control.speed if self.sim_control else self.settings.sim_speed
        return {"scenario": self.settings.sim_scenario, "speed": speed}

    def snapshot(self) -> dict[str, Any]:
        return {"type": "snapshot", **self.status_body()}

    def consistency(self) -> dict[str, Any]:
        """Whether ESPB's cached state can be trusted, with the reason when not (consistency.py)."""
        cur = self.cycle.current
        return consistency.judge(
            self.bridge,
            self.cycle.current is not None,
            self._unsolicited,
            self.float_job.explains_executing(time.monotonic()),
            diving=cur is not None and cur.spec.name == "GO" and cur.phase is Phase.EXECUTING,
            heard_since=self.bridge is not None and self._heard_float_at > self.bridge.received_at,
        )

    # ---- events -----------------------------------------------------------------------------------

    def _emit(self, event: dict[str, Any]) -> None:
        kind = event.get("type")
        if kind == "log" and str(event.get("text", "")).startswith("# station:"):
            # The station's own notes go on disk beside the journal: a page opened later shows them.
            event.setdefault("ts", time.time())
            self.station_log.write(event["ts"], event["text"])
        elif kind == "mission":
            self.auto_download.mission_stored(event.get("mission") or {})
        self.hub.publish(event)

    def say(self, text: str) -> None:
        """A note of the station's own in the event log, journaled (station_log.py)."""
        self._emit({"type": "log", "text": f"# station: {text}", "known": True, "ts": time.time()})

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
            # The float replays on while the port is gone: records after the drop would leave a gap,
            # so this part ends here and the resume asks from the last record held.
            self.downloads.end(complete=False)
            self.log_fetch.end(complete=False)
        self._check_consistency()

    async def _probe(self) -> None:
        if self.link is not None:
            with contextlib.suppress(LinkDown):
                await self.link.write_line(STATUS_REQUEST, Priority.AUTO)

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
                    if ev.packet is not None and self.downloads.current is not None:
                        shaped = record_shape.shape(ev.packet, text)
                        note += (
                            f"; {shaped.note}"
                            if shaped.problem
                            else "; the record is stored with that value as missing"
                        )
                elif isinstance(ev, PacketLine) and self.downloads.current is not None:
                    note = record_shape.shape(ev.packet, text).note  # a record: refused or trimmed, why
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
            self.float_job.on_status(ev.status.state == "EXECUTING_CMD", time.monotonic())
            self._emit(
                {
                    "type": "status",
                    "bridge": ev.status.as_dict(),
                    "releases": releases.check(ev.status),
                    "ts": ev.ts,
                }
            )
            waiters, self._status_waiters = self._status_waiters, []
            for w in waiters:
                if not w.done():
                    w.set_result(ev.status)
            if ev.status.idle and ev.status.link == "CONN_OK":
                self._unsolicited = None
                self.float_job.float_idle(time.monotonic())
            elif ev.status.link == "CONN_LOST" or ev.status.state == "UNKNOWN":
                self.clock.reconnected()  # the float may come back rebooted, its clock lost
        elif isinstance(ev, IdleLine):
            self.float_idle = ev.text
            self._heard_float_at = ev.ts
            self._unsolicited = None
            self.float_job.float_idle(time.monotonic())
            self._emit({"type": "idle", "text": ev.text, "has_data": ev.has_data, "ts": ev.ts})
        elif isinstance(ev, PacketLine):
            self._on_packet(ev)
        elif isinstance(ev, StopDataLine):
            self._emit({"type": "stop_data", "ts": ev.ts})
        elif isinstance(ev, DataTotalLine):
            if not self.log_fetch.on_data_total(ev):
                self.downloads.on_data_total(ev)
        elif isinstance(ev, ErrorLine):
            # "command": the command the error is about (None: it names none); only an error about the
            # command awaiting its ACK fails it (cycle.py), any other is shown and journaled only.
            self._emit(
                {"type": "error", "text": ev.text, "result": ev.result, "command": ev.command, "ts": ev.ts}
            )
        elif isinstance(ev, RejectedLine):
            self._emit({"type": "rejected", "text": ev.text, "reason": ev.reason, "ts": ev.ts})
            if ev.packet is not None and self.downloads.current is not None:
                # A replayed record with one bad value: its good values (time, depth) still belong to
                # the mission; stored as received, the bad value reads as missing (store._packet).
                self._on_packet(PacketLine(ev.text, ev.ts, packet=ev.packet))
        elif isinstance(ev, LogLine):
            # Published, not noted: a line from ESPB is journaled as rx already, and one that reads
            # "# station: ..." must never pass for the station's own note in the history.
            self.hub.publish({"type": "log", "text": ev.text, "known": ev.known, "ts": ev.ts})
        elif isinstance(ev, SignalLine):
            if isinstance(ev, JobSignal):
                self.float_job.on_signal(ev)
            self.power.on_signal(ev, self.bridge.config_hash if self.bridge else None)
            self._emit(ev.as_event())  # typed: {"type": "signal", "sig": ..., fields..., "ts"}
        elif isinstance(ev, AckLine) and (cur_before is None or cur_before.phase is not Phase.AWAITING_ACK):
            self._emit(
                {"type": "ack", "command": ev.command, "ack": ev.text, "unsolicited": True, "ts": ev.ts}
            )
        self.cycle.on_line(ev)
        if isinstance(ev, StopDataLine):
            if self.log_fetch.current is not None:
                self.log_fetch.end(complete=True)
            else:
                self.downloads.end(complete=True)
        self.downloads.after_line()  # LISTENING ended or failed without STOP_DATA
        self.log_fetch.after_line()
        self._check_consistency()
        if isinstance(ev, StatusLine | IdleLine):
            self.auto_download.poke()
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
            and not self.downloads.running
            and not self.log_fetch.running
            and not self._operator_waiting
        )

    def _ready_with_data(self) -> bool:
        """Back at the surface holding data, and free for the station's own download."""
        return self._float_ready() and self.bridge is not None and self.bridge.state == "CONNECTED_W_DATA"

    def _on_packet(self, ev: PacketLine) -> None:
        if self.log_fetch.on_packet(ev):
            return  # a row of the flash log (journaled; a 1-Hz sample is no event for every watcher)
        self._emit({"type": "packet", "kind": ev.kind, "packet": ev.packet, "text": ev.text, "ts": ev.ts})
        if self.downloads.on_packet(ev) or ev.kind != "predescent":
            return
        if "kind" in ev.packet:
            # A flash-log record after its download ended, e.g. cut by a replug: it is in the journal,
            # and no sign of a new mission (live ones carry "type", or the seed's "phase").
            return
        self.downloads.on_live_predescent(ev.ts, ev.text)  # sent live at GO
        self.auto_download.mission_started("the float sent its pre-descent packet: a mission began")
        cur = self.cycle.current
        if cur is None or cur.spec.name != "GO":
            self._unsolicited = "the float started a mission this station did not send (Auto Mode?)"

    def _check_consistency(self) -> None:
        c = self.consistency()
        if c != self._consistency:
            self._consistency = c
            self._emit({"type": "consistency", **c})

    # ---- missions -------------------------------------------------------------------------------

    def mission_summary(self, mission_id: int) -> dict[str, Any]:
        return self.downloads.summary(mission_id)

    def verdict(self, mission_id: int) -> dict[str, Any]:
        return self.verdicts.of(mission_id)

    # ---- commands ---------------------------------------------------------------------------------

    def _link(self) -> SerialLink:
        if self.link is None or not self.link.connected:
            raise LinkIsDown("serial link to ESPB is down; nothing was sent")
        return self.link

    async def send_command(
        self,
        name: str,
        params: dict[str, Any] | None = None,
        *,
        force_profile: bool = False,
        force_company: bool = False,
    ) -> dict[str, Any]:
        self._operator_waiting += 1  # the station starts no TIME_SYNC of its own meanwhile
        if name == "STOP":
            self.auto_download.stopped()
        try:
            if name != "STOP":
                await self.clock.settled()  # the station's own TIME_SYNC never makes a command busy
            flying = None
            if name == "GO" and self.cycle.current is None and self.link is not None and self.link.connected:
                # The float's profile against the one the station expects (409 unless force_profile)
                # and its company number (409 while the placeholder, unless force_company); then the
                # clock, so TIME_SYNC stays the last line before GO.
                stops = self.stops_sent
                flying = await self.float_profiles.before_go(force_profile, force_company)
                self._no_stop_since(stops)
                await self.clock.before_go()
                self._no_stop_since(stops)
            result = await self._send_command(name, params)
            if flying is not None:
                self.float_profiles.flown(flying)  # the stored mission will carry it
            if name == "GO":
                self.auto_download.mission_started("GO accepted")
            return result
        finally:
            self._operator_waiting -= 1

    def _no_stop_since(self, stops: int) -> None:
        """GO waits for the station's own checks (CONFIG_GET, STATUS, TIME_SYNC); a STOP the operator
        sent meanwhile is the last word, so the GO is dropped, not sent after it."""
        if self.stops_sent != stops:
            raise CommandBusy(
                "STOP was sent while the station checked the float before GO: GO was not sent; "
                "send GO again when the float is idle"
            )

    async def _time_sync(self, unix_ms: int) -> dict[str, Any]:
        """TIME_SYNC, then wait until the float is idle again so the next command is not busy."""
        if self.downloads.running:
            # Between two resume attempts a command of the station's own would end the download
            # incomplete; GO syncs again anyway.
            raise CommandBusy("a download is running: the clock is set at the next GO")
        body = await self._send_command("TIME_SYNC", {"unix_ms": unix_ms}, auto=True)
        cur = self.cycle.current
        if cur is not None and cur.spec.name == "TIME_SYNC":
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(asyncio.shield(cur.finished), self.settings.ack_timeout_s)
        return body

    async def _send_command(
        self, name: str, params: dict[str, Any] | None = None, *, auto: bool = False
    ) -> dict[str, Any]:
        spec = COMMANDS_BY_NAME.get(name)
        if spec is None:
            raise UnknownCommand(f"unknown command {name!r}; valid commands: {', '.join(COMMANDS_BY_NAME)}")
        line = command_line(spec, params)  # ParamError -> 422
        link = self._link()
        try:
            inflight = self.cycle.begin(spec, line, auto=auto)
        except RuntimeError as exc:
            raise CommandBusy(str(exc)) from exc
        self.downloads.begin(spec.name)
        self.log_fetch.begin(spec.name)
        if spec.name == "STOP":
            self.stops_sent += 1
        priority = Priority.STOP if name == "STOP" else Priority.AUTO if auto else Priority.OPERATOR
        try:
            written_at = await link.write_line(line, priority)
        except LinkDown as exc:
            self.cycle.send_failed(inflight, f"{exc}; not sent")
            self.downloads.end(complete=False)
            self.log_fetch.end(complete=False)
            raise LinkIsDown(str(exc), command=inflight.as_dict()) from exc
        timeout = self.settings.ack_timeout_s
        try:
            # From the moment the line went out: the float's time to answer, not the station's queue.
            left = max(0.0, written_at + timeout - time.time())
            await asyncio.wait_for(asyncio.shield(inflight.settled), left)
        except TimeoutError:
            await link.lines_in()  # an ACK the reader already holds is not timed out
            self.cycle.ack_timed_out(inflight, timeout)
        self.downloads.failed(inflight.phase)
        self.log_fetch.failed(inflight.phase)
        if spec.name == "CLEAR_SD" and inflight.phase in (Phase.EXECUTING, Phase.DONE):
            self.downloads.close_held("the float's log was cleared")
        result = command_result(inflight)  # raises for a failed command
        if spec.name == "TIME_SYNC":
            self.clock.synced(int(inflight.line.split()[1]), inflight.sent_at)  # TIME_SYNC <unix_ms>
        return result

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

    async def download_mission(
        self, timeout_s: float | None = None, attempts: int | None = None
    ) -> dict[str, Any]:
        """LISTENING, then wait until the replay is stored as a mission (downloads.py)."""
        return await self.downloads.download(timeout_s, attempts)

    async def fetch_flash_log(self, mission_id: int) -> dict[str, Any]:
        """LOG_FETCH: the float's whole flash log for a stored mission, kept with it (log_fetch.py)."""
        if self.downloads.running:
            raise CommandBusy("a download is running: fetch the flash log when it is stored")
        return await self.log_fetch.fetch(mission_id, self.store.records(mission_id))


def _consume(task: asyncio.Task[Any]) -> None:
    """A request's outcome is seen even when the caller that started it went away."""
    if not task.cancelled():
        task.exception()
