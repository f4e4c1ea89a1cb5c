"""A LISTENING replay being collected; the station stores it as a mission when it ends."""

from __future__ import annotations

import asyncio
import time
from dataclasses import dataclass, field
from typing import Any


@dataclass
class Download:
    """A LISTENING replay being collected; stored as a mission on STOP_DATA."""

    started_at: float
    records: list[tuple[float, str]] = field(default_factory=list)
    bytes: int = 0
    predescent: str | None = None
    done: asyncio.Future[dict[str, Any]] = field(
        default_factory=lambda: asyncio.get_running_loop().create_future()
    )

    def progress(self, state: str) -> dict[str, Any]:
        return {
            "type": "download",
            "state": state,
            "records": len(self.records),
            "bytes": self.bytes,
            "elapsed_s": round(time.time() - self.started_at, 3),
        }

    def __post_init__(self) -> None:
        self.done.add_done_callback(_consume)


def _consume(fut: asyncio.Future[Any]) -> None:
    """Mark a download's outcome as seen even when no route waits for it."""
    if not fut.cancelled():
        fut.exception()
