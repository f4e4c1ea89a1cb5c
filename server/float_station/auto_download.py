"""The post-recovery transmission without asking: when the float is back at the surface holding the
data of a mission, the station downloads it by itself (MATE: "made wirelessly and autonomously once
the float is on deck").

Armed by a mission starting (this station's GO accepted, or the float's live pre-descent packet), it
waits until the float is idle with data, linked, and nothing is in flight, then runs the station's
one download (downloads.py: records kept as they arrive, resumed with ``LISTENING_FROM`` after a radio
or serial drop). A download that ends incomplete is tried again the next time the float is ready,
a few rounds at most; then the operator's LISTENING takes over. On by default; the switch
(``serve --no-auto-download``, ``PUT /api/v1/auto-download``, the dashboard's checkbox) and every
decision are journaled in the station's log (station_log.py) and published as ``auto_download``
events, which the dashboard and the judges' page follow.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Awaitable, Callable
from typing import Any

from .errors import StationError

ROUNDS = 3  # downloads that end incomplete before the station leaves it to the operator
ROUND_PAUSE_S = 2.0  # between two rounds: the float's radio settles, the team can step in

Note = Callable[[str], None]  # journals a line of the station's log and shows it
Emit = Callable[[dict[str, Any]], None]


class AutoDownload:
    def __init__(
        self,
        enabled: bool,
        ready_with_data: Callable[[], bool],
        download: Callable[[], Awaitable[dict[str, Any]]],
        note: Note,
        emit: Emit,
    ) -> None:
        self.enabled = enabled
        self._ready_with_data = ready_with_data  # idle with data, linked, nothing in flight
        self._download = download
        self._note = note
        self._emit = emit
        self.armed = False  # a mission started: the next data the float holds is its data
        self.state = "off" if not enabled else "idle"  # idle, waiting, downloading, done, gave_up, off
        self.mission_id: int | None = None
        self.detail = ""
        self._wake = asyncio.Event()
        self._task: asyncio.Task[None] | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "enabled": self.enabled,
            "armed": self.armed,
            "state": self.state,
            "mission_id": self.mission_id,
            "detail": self.detail,
        }

    # ---- what the station tells it ---------------------------------------------------------------

    def set_enabled(self, on: bool, who: str) -> dict[str, Any]:
        if on != self.enabled:
            self.enabled = on
            self._note(f"automatic download switched {'on' if on else 'off'} by {who}")
            if not on:
                self._set("off", "switched off: download with LISTENING")
            else:
                self._set("waiting" if self.armed else "idle", "")
                self._start_if_armed()
        return self.as_dict()

    def mission_started(self, why: str) -> None:
        """GO accepted or the float's live pre-descent packet: its data is to come home."""
        if self.armed:
            return
        self.armed, self.mission_id = True, None
        if self.enabled:
            self._note(f"{why}: its data will be downloaded automatically once the float is back")
            self._set("waiting", "waiting for the float to come back with data")
            self._start_if_armed()

    def stopped(self) -> None:
        """The operator's STOP is the last word: no LISTENING of the station's own follows it."""
        if not self.armed:
            return
        self.armed = False
        task, self._task = self._task, None
        if task is not None and not task.done():
            task.cancel()  # a download already under way ends as STOP ends any download
        if self.enabled:
            self._note("automatic download called off by STOP: download with LISTENING when ready")
            self._set("idle", "called off by STOP")

    def mission_stored(self, mission: dict[str, Any]) -> None:
        """A complete mission was stored, by this loop or the operator's LISTENING: nothing left."""
        if self.armed and mission.get("complete"):
            self.armed, self.mission_id = False, int(mission["id"])
            if self.state != "downloading":  # this loop says so itself when its download returns
                self._set("done", f"mission {mission['id']} downloaded")

    def poke(self) -> None:
        """A STATUS or idle line: the float may be ready now."""
        self._wake.set()

    def stop(self) -> asyncio.Task[None] | None:
        task, self._task = self._task, None
        if task is not None and not task.done():
            task.cancel()
            return task
        return None

    # ---- the loop -----------------------------------------------------------------------------------

    def _start_if_armed(self) -> None:
        if self.enabled and self.armed and (self._task is None or self._task.done()):
            self._task = asyncio.get_running_loop().create_task(self._run(), name="auto-download")

    async def _run(self) -> None:
        rounds = 0
        while self.enabled and self.armed:
            while not self._ready_with_data():
                self._wake.clear()
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(self._wake.wait(), 1.0)
                if not (self.enabled and self.armed):
                    return
            rounds += 1
            self._note(f"the float is back with data: downloading it automatically (round {rounds})")
            self._set("downloading", "the float is back with data: downloading")
            started = time.monotonic()
            try:
                mission = await self._download()
            except StationError as exc:
                mission, why = None, exc.detail
            else:
                why = "it ended incomplete"
            if mission is not None and mission.get("complete"):
                self.armed, self.mission_id = False, int(mission["id"])
                took = time.monotonic() - started
                self._note(
                    f"automatic download done: mission {mission['id']}, {mission.get('record_count')} "
                    f"records in {took:.0f} s"
                )
                self._set(
                    "done", f"mission {mission['id']} downloaded ({mission.get('record_count')} records)"
                )
                return
            if rounds >= ROUNDS:
                self.armed = False
                self._note(
                    f"automatic download gave up after {rounds} rounds ({why}); "
                    "the records held are kept: send LISTENING to continue"
                )
                self._set("gave_up", f"gave up after {rounds} rounds ({why}): send LISTENING to continue")
                return
            self._note(f"automatic download round {rounds}: {why}; trying again when the float is ready")
            self._set("waiting", f"round {rounds}: {why}; trying again")
            await asyncio.sleep(ROUND_PAUSE_S)

    def _set(self, state: str, detail: str) -> None:
        self.state, self.detail = state, detail
        self._emit({"type": "auto_download", **self.as_dict(), "ts": time.time()})
