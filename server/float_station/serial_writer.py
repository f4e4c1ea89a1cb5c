"""The serial write path: one thread of its own that writes ESPB's lines in priority order.

Nothing else shares it (not the default thread pool, where replay rebuilds, fits and store reads
queue), so a line waits only for the lines ahead of it on the wire. STOP goes first, then the
operator's commands, then the station's own lines (STATUS polls, TIME_SYNC); a STATUS poll already
waiting is not queued twice. Each write resolves its future with the time the bytes were written, so
the ACK timeout measures the float from that moment, not the station's load.
"""

from __future__ import annotations

import asyncio
import contextlib
import heapq
import itertools
import threading
from collections.abc import Callable
from enum import IntEnum


class Priority(IntEnum):
    STOP = 0  # the operator's STOP: before anything else queued
    OPERATOR = 1  # a command someone asked for
    AUTO = 2  # the station's own: STATUS polls, TIME_SYNC


WriteBlocking = Callable[[str], float]  # writes one line, returns when it was written (or raises)


class SerialWriter:
    def __init__(self, loop: asyncio.AbstractEventLoop, write: WriteBlocking) -> None:
        self._loop = loop
        self._write = write
        self._cond = threading.Condition()
        self._queue: list[tuple[int, int, str, asyncio.Future[float]]] = []
        self._order = itertools.count()
        self._stopped = False
        self._thread = threading.Thread(target=self._run, name="espb-writer", daemon=True)
        self._thread.start()

    def submit(self, text: str, priority: Priority) -> asyncio.Future[float]:
        """Queue one line; the future resolves (on the loop) with the time it was written."""
        with self._cond:
            if self._stopped:
                raise RuntimeError("the serial writer is stopped")
            if priority is Priority.AUTO:
                for p, _, queued, waiting in self._queue:
                    if p == priority and queued == text and not waiting.done():
                        return waiting  # a poll already waiting answers this one too
            fut: asyncio.Future[float] = self._loop.create_future()
            heapq.heappush(self._queue, (int(priority), next(self._order), text, fut))
            self._cond.notify()
        return fut

    def stop(self) -> None:
        with self._cond:
            self._stopped = True
            self._cond.notify()
        self._thread.join(timeout=1.2)  # a write blocks at most serial_link.WRITE_TIMEOUT_S

    def _run(self) -> None:
        while True:
            with self._cond:
                while not self._queue and not self._stopped:
                    self._cond.wait()
                if self._stopped:
                    pending, self._queue = self._queue, []
                    for *_, fut in pending:
                        self._settle(fut, None, RuntimeError("the station is stopping; not sent"))
                    return
                _, _, text, fut = heapq.heappop(self._queue)
            try:
                ts = self._write(text)
            except Exception as exc:  # noqa: BLE001 - handed to the waiting coroutine
                self._settle(fut, None, exc)
            else:
                self._settle(fut, ts, None)

    def _settle(self, fut: asyncio.Future[float], ts: float | None, exc: BaseException | None) -> None:
        def apply() -> None:
            if fut.done():
                return
            if exc is not None:
                fut.set_exception(exc)
            else:
                fut.set_result(ts)  # type: ignore[arg-type]

        with contextlib.suppress(RuntimeError):  # the loop closed during shutdown
            self._loop.call_soon_threadsafe(apply)
