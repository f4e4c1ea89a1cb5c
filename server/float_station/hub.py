"""Fan-out of typed events to WebSocket clients: each event is serialised once, queued per client."""

from __future__ import annotations

import asyncio
import json
import time
from typing import Any


class Subscription:
    def __init__(self, size: int) -> None:
        self.queue: asyncio.Queue[str] = asyncio.Queue(size)
        self.overflowed = False


class Hub:
    def __init__(self, queue_size: int = 5000) -> None:
        self._subs: set[Subscription] = set()
        self._queue_size = queue_size
        self.published = 0

    @property
    def clients(self) -> int:
        return len(self._subs)

    def subscribe(self, first: dict[str, Any] | None = None) -> Subscription:
        """A new client; ``first`` (the snapshot) is queued before any later event."""
        sub = Subscription(self._queue_size)
        if first is not None:
            sub.queue.put_nowait(_encode(first))
        self._subs.add(sub)
        return sub

    def unsubscribe(self, sub: Subscription) -> None:
        self._subs.discard(sub)

    def publish(self, event: dict[str, Any]) -> None:
        self.published += 1
        if not self._subs:
            return
        text = _encode(event)
        for sub in list(self._subs):
            try:
                sub.queue.put_nowait(text)
            except asyncio.QueueFull:
                # A client that cannot keep up is dropped rather than slowing everyone; it reconnects
                # and gets a fresh snapshot (the store keeps everything).
                sub.overflowed = True
                self._subs.discard(sub)


def _encode(event: dict[str, Any]) -> str:
    event.setdefault("ts", time.time())
    return json.dumps(event, separators=(",", ":"))
