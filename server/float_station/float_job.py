"""What the float is doing on its own: the job ESPA announced with ``SIG job`` (signals.py), above all
the boot homing, so the station shows "homing" instead of "a command this station did not send".

The float repeats a running job once a second (``phase=running`` with ``elapsed_s``), so a station
that connects mid-job learns it too. A job ends with its ``phase=end`` signal, or when the float
reports idle (a signal frame can be dropped when the radio queue is full).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .signals import JobSignal


@dataclass(frozen=True)
class Job:
    job: str
    cause: str | None
    since: float  # station clock, UTC seconds
    expect_s: float | None


# The float repeats a running job every second: an EXECUTING_CMD that no job explains is called a
# command this station did not send only after this long (a station that just connected).
GRACE_S = 2.0


class FloatJob:
    def __init__(self) -> None:
        self._executing_since: float | None = None  # monotonic: first STATUS of this EXECUTING_CMD
        self._current: Job | None = None
        # From a job's first signal until the float reports idle: ESPB's cached EXECUTING_CMD can
        # outlast the end signal by a heartbeat, and is the float's own doing all that time.
        self._busy_own = False

    def on_signal(self, ev: JobSignal) -> None:
        if ev.phase == "end":
            if self._current is not None and self._current.job == ev.job:
                self._current = None
            return
        self._busy_own = True
        if ev.phase == "running" and self._current is not None and self._current.job == ev.job:
            return  # the same job still running: keep when it began
        since = ev.ts - (ev.elapsed_s or 0.0)
        self._current = Job(ev.job, ev.cause, since, ev.expect_s)

    def float_idle(self, now: float) -> None:
        self._current = None
        self._busy_own = False
        # ESPB's STATUS cached before the idle line may still say executing: a fresh grace for it.
        if self._executing_since is not None:
            self._executing_since = now

    def on_status(self, executing: bool, now: float) -> None:
        if not executing:
            self._executing_since = None
        elif self._executing_since is None:
            self._executing_since = now

    def explains_executing(self, now: float) -> bool:
        """True while the float's executing state is its own job (not a command it was sent), or too
        new to tell (no job signal could have arrived yet)."""
        recent = self._executing_since is not None and now - self._executing_since < GRACE_S
        return self._busy_own or recent

    def as_dict(self) -> dict[str, Any] | None:
        """``{"job", "cause", "since" (UTC s), "expect_s"}`` of the job in progress, or None."""
        j = self._current
        if j is None:
            return None
        return {"job": j.job, "cause": j.cause, "since": j.since, "expect_s": j.expect_s}
