"""Fan-out of typed events to WebSocket clients: each event is serialised once, queued per client."""

from __future__ import annotations

import asyncio
import json
import time
from typing import Any

from .protocol import finite_or_none


class Subscription:
    def __init__(self, size: int, client: str | None = None, operator: bool = False) -> None:
        self.queue: asyncio.Queue[str] = asyncio.Queue(size)
        self.overflowed = False
        self.client = client  # the address it came from, for the per-client cap
        self.operator = operator  # the station's own computer or a token holder: its own pool of slots


class Hub:
    def __init__(self, queue_size: int = 5000) -> None:
        self._subs: set[Subscription] = set()
        self._queue_size = queue_size
        self.published = 0

    @property
    def clients(self) -> int:
        return len(self._subs)

    def clients_from(self, client: str | None) -> int:
        return sum(1 for s in self._subs if s.client == client)

    def clients_of(self, *, operator: bool) -> int:
        return sum(1 for s in self._subs if s.operator == operator)

    def subscribe(
        self, first: dict[str, Any] | None = None, client: str | None = None, operator: bool = False
    ) -> Subscription:
        """A new client; ``first`` (the snapshot) is queued before any later event."""
        sub = Subscription(self._queue_size, client, operator)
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
    """One event as strict JSON: a bare NaN or Infinity, which ``JSON.parse`` rejects, never goes out
    (a non-finite number becomes null)."""
    event.setdefault("ts", time.time())
    try:
        return json.dumps(event, separators=(",", ":"), allow_nan=False)
    except ValueError:
        return json.dumps(finite_or_none(event), separators=(",", ":"), allow_nan=False)
