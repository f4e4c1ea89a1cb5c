"""What watchers may be sent of heavy answers (replays), per computer and in all: token buckets in bytes.

A cached replay costs the station no rebuild, yet each send is still work on its event loop (and on the
laptop's two cores): eight watchers looping over cached replays kept the operator's STOP waiting. So
every heavy answer a watcher receives is charged against its computer's bucket and against the bucket
all watchers share, at least ``min_charge`` bytes per answer (so a small body is a request counted too).
The defaults let one computer have 2 replays a second (8 at once), all watchers 8 a second: far more
than anyone watching a replay asks for. A bucket refills at its rate up to its burst; a send is allowed
while the bucket is not in debt and may take it into debt (one large replay goes out whole), which the
computer then waits out (429 with Retry-After). The operator (this computer, a token holder) is never
charged.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from .heavy import Overloaded

MIB = 1024 * 1024
MAX_TRACKED = 10_000  # watcher addresses remembered; full buckets are forgotten first


@dataclass
class _Bucket:
    level: float
    at: float


class SendBudget:
    def __init__(
        self,
        per_watcher_bytes_s: float = 0.5 * MIB,
        per_watcher_burst: float = 2 * MIB,
        watchers_bytes_s: float = 2 * MIB,
        watchers_burst: float = 8 * MIB,
        min_charge: int = 256 * 1024,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.per_watcher = (per_watcher_bytes_s, per_watcher_burst)
        self.watchers = (watchers_bytes_s, watchers_burst)
        self.min_charge = min_charge
        self._clock = clock
        self._buckets: dict[str, _Bucket] = {}
        self._all = _Bucket(watchers_burst, clock())

    def check(self, client: str, operator: bool) -> None:
        """Raises Overloaded when this watcher may not be sent anything now (before any work)."""
        self.charge(client, operator, 0, spend=False)

    def charge(self, client: str, operator: bool, nbytes: int, *, spend: bool = True) -> None:
        """Charges a watcher for an answer of ``nbytes`` about to be sent; raises Overloaded (429,
        Retry-After) when its computer's bucket or all watchers' is in debt. Operators: never."""
        if operator:
            return
        now = self._clock()
        mine = self._buckets.get(client)
        if mine is None:
            self._forget_full(now)
            mine = self._buckets[client] = _Bucket(self.per_watcher[1], now)
        wait_mine = self._refill(mine, self.per_watcher, now)
        wait_all = self._refill(self._all, self.watchers, now)
        if wait_mine > 0:
            raise Overloaded(
                f"this computer was sent {self.per_watcher[0] / MIB:g} MiB/s of replays already (a"
                " watcher's budget); try again shortly",
                retry_after_s=math.ceil(wait_mine),
            )
        if wait_all > 0:
            raise Overloaded(
                f"watchers were sent {self.watchers[0] / MIB:g} MiB/s of replays already; try again shortly",
                retry_after_s=math.ceil(wait_all),
            )
        if not spend:
            return
        cost = max(nbytes, self.min_charge)
        mine.level -= cost
        self._all.level -= cost

    @staticmethod
    def _refill(bucket: _Bucket, rate_burst: tuple[float, float], now: float) -> float:
        """Refills the bucket to now; the seconds until it is out of debt (0: it may send)."""
        rate, burst = rate_burst
        bucket.level = min(burst, bucket.level + (now - bucket.at) * rate)
        bucket.at = now
        return 0.0 if bucket.level >= 0 else -bucket.level / rate

    def _forget_full(self, now: float) -> None:
        if len(self._buckets) < MAX_TRACKED:
            return
        for client, b in list(self._buckets.items()):
            if self._refill(b, self.per_watcher, now) == 0 and b.level >= self.per_watcher[1]:
                del self._buckets[client]
        while len(self._buckets) >= MAX_TRACKED:  # all in debt: the least recent goes
            del self._buckets[next(iter(self._buckets))]
