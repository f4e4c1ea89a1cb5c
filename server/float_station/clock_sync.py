"""UTC without asking: the station sets the float's clock (TIME_SYNC, this computer's clock) when it
first finds the float idle after a (re)connect, and again right before GO, so the pre-descent packet and
every record carry UTC rather than float time. Settings.time_sync (``--no-time-sync``) turns it off.

It is sent like any other command (journaled as a tx line, shown in the event log); a failed sync never
holds up the command that follows it: GO goes ahead with float time and the log says so.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Awaitable, Callable
from typing import Any

from .errors import StationError


class ClockSync:
    def __init__(
        self,
        enabled: bool,
        send: Callable[[int], Awaitable[dict[str, Any]]],
        emit: Callable[[dict[str, Any]], None],
        clock: Callable[[], float] = time.time,
    ) -> None:
        self.enabled = enabled
        self._send = send  # sends TIME_SYNC <unix_ms> and waits until the float is idle again
        self._emit = emit
        self._clock = clock
        self.needed = True  # no sync since the last (re)connect
        self._reconnected_at = 0.0  # the last reconnected(): a sync sent before it does not answer it
        self.last: dict[str, Any] | None = None  # the last attempt: at, ok, unix_ms or reason
        self._task: asyncio.Task[bool] | None = None

    def reconnected(self) -> None:
        """The serial link or the float link came back, or ESPB restarted: the float may have rebooted."""
        self.needed = True
        self._reconnected_at = self._clock()

    def synced(self, unix_ms: int, sent_at: float) -> None:
        """A TIME_SYNC sent at ``sent_at`` (this clock) was accepted: the station's own or one sent by
        hand. If the link dropped and came back while it was in flight, the float may have rebooted
        after taking it, so the (re)connect still asks for a sync of its own."""
        if sent_at >= self._reconnected_at:
            self.needed = False
        self.last = {"at": self._clock(), "ok": True, "unix_ms": unix_ms}

    def float_idle(self) -> None:
        """The float was found idle with nothing in flight: sync now if a (re)connect asks for it."""
        if self.enabled and self.needed and not self.running:
            self._task = asyncio.get_running_loop().create_task(self.sync("after (re)connect"))

    @property
    def running(self) -> bool:
        return self._task is not None and not self._task.done()

    async def settled(self) -> None:
        """Waits for a sync the station started by itself, so an operator's command is not refused as
        busy because of it."""
        task = self._task
        if task is not None and not task.done():
            await asyncio.shield(task)

    async def before_go(self) -> None:
        await self.settled()
        if self.enabled:
            await self.sync("before GO")

    async def sync(self, why: str) -> bool:
        unix_ms = int(self._clock() * 1000)
        self.needed = False  # one attempt per (re)connect; GO tries again anyway
        try:
            await self._send(unix_ms)
        except StationError as exc:
            self.last = {"at": self._clock(), "ok": False, "reason": exc.detail}
            self._log(f"TIME_SYNC {why} failed: {exc.detail}; packets carry float time until a sync succeeds")
            return False
        self.synced(unix_ms, unix_ms / 1000)
        self._log(f"float clock set to UTC {why} (TIME_SYNC {unix_ms})")
        return True

    def as_dict(self) -> dict[str, Any]:
        return {"enabled": self.enabled, "needed": self.needed, "last": self.last}

    def _log(self, text: str) -> None:
        self._emit({"type": "log", "text": f"# station: {text}", "known": True, "ts": self._clock()})
