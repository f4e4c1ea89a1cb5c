"""`float-station wait`: block until the float is idle at the surface, saying what it waits for.

The deck routine's pauses as a command: after a power-up the float homes its syringe (~28 s), after
GO it dives for minutes with the radio silent; the next step (GO, the download) is refused until the
float is idle again. Exit status 0 once idle, 1 on timeout (with the last state seen)."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

IDLE = ("CONNECTED", "CONNECTED_W_DATA")


def idle(status: dict[str, Any]) -> bool:
    """Connected, ESPB idle, no command of ours running and no job the float runs on its own."""
    bridge = status.get("bridge") or {}
    return (
        bool((status.get("serial") or {}).get("connected"))
        and bridge.get("state") in IDLE
        and status.get("command") is None
        and status.get("float_job") is None
    )


def doing(status: dict[str, Any]) -> str:
    """What the float is busy with, in the words the status bar uses."""
    if not (status.get("serial") or {}).get("connected"):
        return "waiting for ESPB's serial port"
    bridge = status.get("bridge")
    if bridge is None:
        return "waiting for ESPB's first STATUS"
    job = status.get("float_job")
    if job:
        return f"the float runs {job.get('job')} ({job.get('cause')}), about {job.get('expect_s') or '?'} s"
    command = status.get("command")
    if command:
        return f"{command.get('name')} {command.get('phase')} (radio silent while the float is under water)"
    return f"ESPB state {bridge.get('state')}"


def wait(get_status: Callable[[], dict[str, Any]], timeout_s: float, poll_s: float = 1.0) -> int:
    t0 = time.monotonic()
    last = ""
    status: dict[str, Any] = {}
    while True:
        status = get_status()
        if idle(status):
            print(f"float idle: {status['bridge']['state']} after {time.monotonic() - t0:.0f} s")
            return 0
        now = doing(status)
        if now != last:
            print(f"{time.monotonic() - t0:4.0f} s  {now}", file=sys.stderr, flush=True)
            last = now
        if time.monotonic() - t0 > timeout_s:
            print(f"float-station wait: not idle after {timeout_s:g} s: {now}", file=sys.stderr)
            return 1
        time.sleep(poll_s)
