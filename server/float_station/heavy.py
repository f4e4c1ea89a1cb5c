"""Heavy work (replay rebuilds, exports, verdicts of stored missions) in worker processes, with a budget
per requester, so it never runs on the event loop, never holds the interpreter lock the loop needs, and
never shares a queue with the serial write path.

- CPU-bound functions run in small process pools (spawned, so no lock or thread of the station is
  inherited), ``workers`` jobs at once in all, at a lower CPU priority than the station: the
  operator's at ``WORKER_NICE``, watchers' in processes of their own at the lowest (``WATCHER_NICE``),
  so on a loaded laptop a watcher's rebuild takes only CPU nobody else wants;
- a watcher (another computer without the token) may have ``per_watcher`` job at a time, and all
  watchers together ``watchers_total`` queued or running; beyond that the request answers 429 with
  Retry-After (``Overloaded``);
- the operator's jobs (this computer, a token holder) are never refused and take the next free worker
  before any watcher's: watchers queue behind operators, never the reverse.
"""

from __future__ import annotations

import asyncio
import contextlib
import heapq
import itertools
import multiprocessing
import os
from collections import Counter
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

from .errors import StationError

T = TypeVar("T")


WORKER_NICE = 10  # heavy workers yield the CPU to the station's event loop (and float-sim) on 2 cores
WATCHER_NICE = 19  # watchers' heavy work: the lowest priority there is


def lower_priority(nice: int = WORKER_NICE) -> None:
    """In a worker process: run at a lower CPU priority than the station, so on a loaded laptop the
    scheduler gives the event loop (the operator's STOP) the CPU first."""
    with contextlib.suppress(OSError):
        os.nice(nice)


class Overloaded(StationError):
    """A watcher's heavy request beyond its budget: try again later."""

    status_code = 429

    def __init__(self, detail: str, retry_after_s: int = 2) -> None:
        super().__init__(detail)
        self.headers = {"Retry-After": str(retry_after_s)}


class HeavyWork:
    def __init__(self, workers: int = 2, per_watcher: int = 1, watchers_total: int = 4) -> None:
        self.workers = workers
        self.per_watcher = per_watcher
        self.watchers_total = watchers_total
        self._pools: dict[bool, ProcessPoolExecutor] = {}  # by "is the operator's"
        self._free = workers
        self._waiting: list[tuple[int, int, asyncio.Future[None]]] = []
        self._order = itertools.count()
        self._watchers: Counter[str] = Counter()
        self.done: Counter[str] = Counter()  # jobs finished in a worker, by function name

    def _executor(self, operator: bool) -> ProcessPoolExecutor:
        pool = self._pools.get(operator)
        if pool is None:
            ctx = multiprocessing.get_context("spawn")
            nice = (WORKER_NICE if operator else WATCHER_NICE,)
            pool = ProcessPoolExecutor(
                self.workers, mp_context=ctx, initializer=lower_priority, initargs=nice
            )
            self._pools[operator] = pool
        return pool

    def admit(self, client: str, operator: bool) -> None:
        """Raises Overloaded when a watcher's request is beyond its budget (checked before any work)."""
        if operator:
            return
        if self._watchers[client] >= self.per_watcher:
            raise Overloaded(
                f"this computer already has {self.per_watcher} heavy request (replay, export) under way;"
                " try again when it is done"
            )
        if sum(self._watchers.values()) >= self.watchers_total:
            raise Overloaded(
                f"the station is busy with {self.watchers_total} watchers' heavy requests; try again shortly"
            )

    async def run(self, client: str, operator: bool, fn: Callable[..., T], *args: Any) -> T:
        self.admit(client, operator)
        if not operator:
            self._watchers[client] += 1
        try:
            await self._slot(0 if operator else 1)
            try:
                loop = asyncio.get_running_loop()
                result = await loop.run_in_executor(self._executor(operator), fn, *args)
                self.done[fn.__name__] += 1
                return result
            finally:
                self._release()
        finally:
            if not operator:
                self._watchers[client] -= 1
                if self._watchers[client] <= 0:
                    del self._watchers[client]

    async def _slot(self, rank: int) -> None:
        if self._free > 0 and not self._waiting:
            self._free -= 1
            return
        fut: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        heapq.heappush(self._waiting, (rank, next(self._order), fut))
        try:
            await fut
        except asyncio.CancelledError:
            if fut.done() and not fut.cancelled():
                self._release()  # handed a slot just as the request went away: pass it on
            raise

    def _release(self) -> None:
        while self._waiting:
            _, _, fut = heapq.heappop(self._waiting)
            if not fut.done():
                fut.set_result(None)
                return
        self._free += 1

    def close(self) -> None:
        """Stops the workers at once (a replay half built is just not cached): the station's shutdown
        never waits for heavy work."""
        pools, self._pools = list(self._pools.values()), {}
        for pool in pools:
            processes = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for p in processes:
                p.terminate()
