"""Fault drills on the embedded float-sim: the Simulator panel's commands as control lines, float-sim's
answers, the drill journal and the ground-truth stream.

One drill at a time: a line is written, and the next answer float-sim prints for it (its event, or
``control_error`` saying what was wrong) settles the request. Every drill, accepted or not, is
journaled (sim_store.py) and announced to the dashboards (a ``sim`` event with the panel's state and
a line for the event log). Runs on the event loop; float-sim's events arrive on its reader thread and are
handed over with ``call_soon_threadsafe``.
"""

from __future__ import annotations

import asyncio
import math
import time
from typing import Any

from .errors import NoReply, StationError
from .sim_process import SimError, SimProcess
from .sim_store import SimStore
from .truth import TruthRecorder

REPLY_TIMEOUT_S = 3.0
PORT_EVENTS = {"unplugged", "replugged"}


class DrillRefused(StationError):
    """float-sim refused the drill (a value out of range, an unknown kind): its reason."""

    status_code = 422


class DrillConflict(StationError):
    status_code = 409


class SimUnavailable(StationError):
    status_code = 503


class SimControl:
    def __init__(self, sim: SimProcess, store: SimStore, emit: Any, loop: asyncio.AbstractEventLoop) -> None:
        self.sim = sim
        self.store = store
        self.emit = emit
        self.loop = loop
        self.truth = TruthRecorder(store)
        self._lock = asyncio.Lock()
        self._waiting: tuple[frozenset[str], asyncio.Future[dict[str, Any]]] | None = None
        self.speed = sim.speed
        self.loss_rate: float | None = None  # None: the scenario's own
        self.unplugged = False
        self.active: dict[str, dict[str, Any]] = {}  # windowed faults running, by kind
        self._pid: int | None = None
        sim.on_event = self._from_thread

    # ---- float-sim's events -------------------------------------------------------------------------

    def _from_thread(self, ev: dict[str, Any]) -> None:
        pid = self.sim.proc.pid if self.sim.proc is not None else 0
        self.loop.call_soon_threadsafe(self._on_event, ev, pid, time.time())

    def _on_event(self, ev: dict[str, Any], pid: int, now: float) -> None:
        kind = ev.get("event")
        if pid != self._pid:
            if self._pid is not None:  # a restarted float-sim: pace and faults are the scenario's again
                self.speed, self.loss_rate, self.unplugged, self.active = self.sim.speed, None, False, {}
                self._announce("float-sim restarted: drills and pace back to the scenario's")
            self._pid = pid
        if kind == "truth":
            self.truth.on_truth(ev, pid, now)
            self._expire(ev)
            return
        waiting = self._waiting
        if waiting is not None and (kind in waiting[0] or kind == "control_error") and not waiting[1].done():
            waiting[1].set_result(ev)

    def _expire(self, truth: dict[str, Any]) -> None:
        """A windowed fault with a duration ends by itself in float-sim; the panel follows its clock."""
        t = truth.get("t_s")
        if not isinstance(t, int | float):
            return
        over = [k for k, f in self.active.items() if f.get("ends_at_s") is not None and t >= f["ends_at_s"]]
        for k in over:
            del self.active[k]
        if over:
            self._announce()

    # ---- state --------------------------------------------------------------------------------------

    def state(self) -> dict[str, Any]:
        return {
            "embedded": True,
            "speed": self.speed,
            "loss_rate": self.loss_rate,
            "unplugged": self.unplugged,
            "active_faults": sorted(self.active.values(), key=lambda f: f["kind"]),
            "drills": self.sim.ready.get("drills", []),
            "truth": self.truth.last,
        }

    def _announce(self, text: str | None = None) -> None:
        ev: dict[str, Any] = {"type": "sim", "sim": self.state()}
        if text:
            ev["text"] = f"simulator: {text}"  # the dashboards' event log shows it
        self.emit(ev)

    def kinds(self) -> dict[str, dict[str, Any]]:
        return {d["kind"]: d for d in self.sim.ready.get("drills", []) if isinstance(d, dict) and "kind" in d}

    # ---- drills -------------------------------------------------------------------------------------

    async def _run(self, line: str, expect: set[str], client: str | None) -> dict[str, Any]:
        async with self._lock:
            fut: asyncio.Future[dict[str, Any]] = self.loop.create_future()
            self._waiting = (frozenset(expect), fut)
            try:
                try:
                    await self.loop.run_in_executor(None, self.sim.send, line)
                except SimError as exc:
                    self._journal(line, client, False, {"error": str(exc)})
                    raise SimUnavailable(str(exc)) from exc
                try:
                    reply = await asyncio.wait_for(fut, REPLY_TIMEOUT_S)
                except TimeoutError as exc:
                    self._journal(line, client, False, {"error": "no answer"})
                    raise NoReply(f"float-sim did not answer {line!r} within {REPLY_TIMEOUT_S:g} s") from exc
            finally:
                self._waiting = None
        ok = reply.get("event") != "control_error"
        self._journal(line, client, ok, reply)
        if not ok:
            raise DrillRefused(f"float-sim refused {line!r}: {reply.get('error', 'no reason given')}")
        return reply

    def _journal(self, line: str, client: str | None, ok: bool, reply: dict[str, Any]) -> None:
        self.store.add_drill(time.time(), client, line, ok, reply)

    async def fault(
        self, kind: str, duration_s: float, value: float | None, client: str | None
    ) -> dict[str, Any]:
        spec = self.kinds().get(kind)
        if spec is None:
            raise DrillRefused(f"unknown fault kind {kind!r}; valid: {', '.join(self.kinds())}")
        line = f"fault {kind} {duration_s:g}" + ("" if value is None else f" {value:g}")
        reply = await self._run(line, {"fault"}, client)
        what = f"fault {kind} injected" + (
            f" for {duration_s:g} s" if spec["windowed"] and duration_s else ""
        )
        if spec["windowed"]:
            at = reply.get("at_s")
            self.active[kind] = {
                "kind": kind,
                "since_s": at,
                "duration_s": duration_s or None,
                "ends_at_s": at + duration_s if duration_s and isinstance(at, int | float) else None,
                "value": value,
            }
        self._announce(
            what + ("" if value is None else f" (value {value:g})") + f"; by {client or 'unknown'}"
        )
        return {"reply": reply, "sim": self.state()}

    async def end_fault(self, kind: str, client: str | None) -> dict[str, Any]:
        if kind not in self.kinds():
            raise DrillRefused(f"unknown fault kind {kind!r}; valid: {', '.join(self.kinds())}")
        reply = await self._run(f"fault-end {kind}", {"fault_end"}, client)
        self.active.pop(kind, None)
        self._announce(f"fault {kind} ended ({reply.get('ended', 0)} active); by {client or 'unknown'}")
        return {"reply": reply, "sim": self.state()}

    async def loss(self, rate: float, client: str | None) -> dict[str, Any]:
        reply = await self._run(f"loss {_num(rate)}", {"loss"}, client)
        self.loss_rate = rate
        self._announce(f"radio loss rate set to {rate:g}; by {client or 'unknown'}")
        return {"reply": reply, "sim": self.state()}

    async def set_speed(self, speed: float, client: str | None) -> dict[str, Any]:
        reply = await self._run(f"speed {_num(speed)}", {"speed"}, client)
        self.speed = speed
        self._announce(f"pace set to {speed:g}x; by {client or 'unknown'}")
        return {"reply": reply, "sim": self.state()}

    async def unplug(self, keep_power: bool, client: str | None) -> dict[str, Any]:
        if self.unplugged:
            raise DrillConflict("the serial cable is already unplugged: replug it first")
        reply = await self._run("unplug keep-power" if keep_power else "unplug", PORT_EVENTS, client)
        self.unplugged = True
        self._announce(
            f"serial cable unplugged{' (ESPB kept powered)' if keep_power else ''}; by {client or 'unknown'}"
        )
        return {"reply": reply, "sim": self.state()}

    async def replug(self, client: str | None) -> dict[str, Any]:
        if not self.unplugged:
            raise DrillConflict("the serial cable is plugged in: nothing to replug")
        reply = await self._run("replug", PORT_EVENTS, client)
        self.unplugged = False
        self._announce(f"serial cable plugged in again; by {client or 'unknown'}")
        return {"reply": reply, "sim": self.state()}

    def close(self) -> None:
        self.sim.on_event = None
        self.store.flush()


def _num(value: float) -> str:
    if not math.isfinite(value):
        raise DrillRefused("a drill value must be a finite number")
    return repr(float(value))
