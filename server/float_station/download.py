"""A LISTENING replay being collected; the station stores it as a mission when it ends.

Its records are also written to the store as they arrive (Store.hold_record), so a download survives
the station being killed and the next one resumes from the highest record seq held.

A download resumed after a pause (a restart, or a later Download) first asks again for the highest
record it holds: the float sending back that very record proves its log is the one the records came
from; any other answer means the log changed meanwhile (cleared, or a new mission in a fresh file), and
the held records are kept as an incomplete mission instead of being stitched to another log.
"""

from __future__ import annotations

import asyncio
import json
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
    seqs: set[int] = field(default_factory=set)  # flash-log seqs held, to drop a record replayed twice
    unconfirmed: bool = False  # resumed after a pause: the float must first send back the last record
    log_changed: bool = False  # it did not: this replay is of another log and is not kept
    # What the whole download will hold once complete, from the float's DATA_TOTAL (None: an older float
    # that announces none), and when it came, for the ETA.
    total_records: int | None = None
    total_bytes: int | None = None
    total_at: float = 0.0
    bytes_at_total: int = 0

    def __post_init__(self) -> None:
        self.done.add_done_callback(_consume)
        self.seqs = {s for s in (record_seq(raw) for _, raw in self.records) if s is not None}

    def add(self, ts: float, raw: str) -> bool:
        """Keep one replayed record; False when its seq is already held (not kept twice)."""
        seq = record_seq(raw)
        if seq is not None:
            if seq in self.seqs:
                return False
            self.seqs.add(seq)
        self.records.append((ts, raw))
        self.bytes += len(raw) + 2
        return True

    def next_seq(self) -> int | None:
        """The seq a resumed replay starts at: one past the highest held, or the highest itself while
        unconfirmed (None: start from the top)."""
        positive = [s for s in self.seqs if s > 0]
        if not positive:
            return None
        return max(positive) + (0 if self.unconfirmed else 1)

    def confirms(self, raw: str) -> bool:
        """Whether the first record of a resumed replay is the highest one held, unchanged."""
        seq = record_seq(raw)
        if seq is None or seq != self.next_seq():
            return False
        for _, held in reversed(self.records):
            if record_seq(held) == seq:
                return _same_packet(held, raw)
        return False

    def in_order(self) -> bool:
        """Every record carries a seq and they strictly increase: no record twice, none out of place."""
        seqs = [record_seq(raw) for _, raw in self.records]
        known = [s for s in seqs if s is not None]
        return len(known) == len(seqs) and all(a < b for a, b in zip(known, known[1:], strict=False))

    def announce(self, ts: float, records: int, nbytes: int) -> None:
        """The float's DATA_TOTAL for this replay: with the records already held, the download's total.

        A resumed replay re-sends the highest record held first only to prove its log is unchanged; it is
        not kept again, so it does not count."""
        again = self.next_seq() if self.unconfirmed else None
        if again is not None:
            held = next((raw for _, raw in reversed(self.records) if record_seq(raw) == again), None)
            if held is not None and records > 0:
                records -= 1
                nbytes = max(0, nbytes - (len(held) + 2))
        self.total_records = len(self.records) + records
        self.total_bytes = self.bytes + nbytes
        self.total_at = ts
        self.bytes_at_total = self.bytes

    def eta_s(self, now: float) -> float | None:
        """Seconds until the announced total is reached, at this replay's byte rate so far."""
        if self.total_bytes is None:
            return None
        got = self.bytes - self.bytes_at_total
        left = self.total_bytes - self.bytes
        if left <= 0:
            return 0.0
        if got <= 0 or now <= self.total_at:
            return None
        return round(left * (now - self.total_at) / got, 1)

    def progress(self, state: str) -> dict[str, Any]:
        now = time.time()
        return {
            "type": "download",
            "state": state,
            "records": len(self.records),
            "bytes": self.bytes,
            "total_records": self.total_records,
            "total_bytes": self.total_bytes,
            "eta_s": self.eta_s(now) if state == "running" else None,
            "elapsed_s": round(now - self.started_at, 3),
        }


def record_seq(raw: str) -> int | None:
    """The flash-log seq of a replayed record (None if it carries none)."""
    try:
        seq = json.loads(raw).get("seq")
    except (ValueError, AttributeError):
        return None
    return seq if isinstance(seq, int) and not isinstance(seq, bool) else None


def _same_packet(a: str, b: str) -> bool:
    try:
        return bool(json.loads(a) == json.loads(b))
    except ValueError:
        return a == b


class LogChanged(Exception):
    """The float's log is no longer the one the held records came from."""


def _consume(fut: asyncio.Future[Any]) -> None:
    """Mark a download's outcome as seen even when no route waits for it."""
    if not fut.cancelled():
        fut.exception()
