"""Encoded replay sessions kept for the next asker, bounded by the bytes they hold (not by a count).

A session is kept gzip-compressed (a replay's JSON shrinks about 25 times: 3.7 MB to 146 KB for 3000
records) with the ETag of its content, from the moment its build starts (one build however many ask
at once) until its journal span changes or the cache needs the room: least recently used first. A
count of sessions was a trap: watchers cycling over more missions than the count missed every time
and rebuilt every session again and again.
"""

from __future__ import annotations

import asyncio
import functools
from collections import OrderedDict
from collections.abc import Awaitable, Callable, Hashable
from dataclasses import dataclass
from typing import Any

MAX_BYTES = 64 * 1024 * 1024  # compressed sessions kept: about 450 replays of a 3000-record mission
MAX_HEADS = 10_000  # missions whose session head (row, window, GO) is remembered


@dataclass(frozen=True)
class Encoded:
    """A session as sent: its gzip body, the size of the JSON it holds, and its ETag (of the content)."""

    gzip: bytes
    size: int
    etag: str


class ReplayCache:
    def __init__(self, max_bytes: int = MAX_BYTES) -> None:
        self.max_bytes = max_bytes
        self.bytes = 0
        self.builds = 0  # sessions built since start (what a test of "built once" counts)
        self._entries: OrderedDict[Hashable, asyncio.Future[Encoded]] = OrderedDict()
        self.heads: dict[int, dict[str, Any]] = {}  # per mission: what its session is (never changes)

    def keep_head(self, mission_id: int, head: dict[str, Any]) -> dict[str, Any]:
        if len(self.heads) >= MAX_HEADS:
            self.heads.clear()
        self.heads[mission_id] = head
        return head

    def __len__(self) -> int:
        return len(self._entries)

    async def get(self, key: Hashable, build: Callable[[], Awaitable[Encoded]]) -> Encoded:
        """The session under ``key``; ``build`` runs only when no session is kept or being built for it
        (a failed or cancelled build is tried again by the next asker). ``build`` raising before it
        starts (a watcher beyond its budget) leaves nothing behind."""
        fut = self._entries.get(key)
        if fut is None or (fut.done() and (fut.cancelled() or fut.exception() is not None)):
            if fut is not None:
                self._drop(key)
            fut = asyncio.ensure_future(build())
            self.builds += 1
            fut.add_done_callback(functools.partial(self._built, key))
            self._entries[key] = fut
        else:
            self._entries.move_to_end(key)
        return await asyncio.shield(fut)

    def _built(self, key: Hashable, fut: asyncio.Future[Encoded]) -> None:
        if fut.cancelled() or fut.exception() is not None:
            if self._entries.get(key) is fut:
                del self._entries[key]
            return
        if self._entries.get(key) is not fut:
            return  # forgotten meanwhile
        self.bytes += len(fut.result().gzip)
        # Least recently used first, never the session just built (one larger than the budget is still
        # answered, then dropped by the next).
        while self.bytes > self.max_bytes and len(self._entries) > 1:
            oldest = next(iter(self._entries))
            if oldest == key:
                self._entries.move_to_end(key)
                oldest = next(iter(self._entries))
            self._drop(oldest)

    def _drop(self, key: Hashable) -> None:
        fut = self._entries.pop(key, None)
        if fut is not None and fut.done() and not fut.cancelled() and fut.exception() is None:
            self.bytes -= len(fut.result().gzip)
