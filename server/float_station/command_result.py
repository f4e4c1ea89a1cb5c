"""A command's REST answer from its cycle state, and the error a failed one raises (its HTTP status)."""

from __future__ import annotations

import time
from typing import Any

from .cycle import InFlight, Phase
from .errors import CommandBusy, LinkIsDown, NoReply, Rejected, StationError

# How a failed command's failure (cycle.py) answers over REST; any other: 502 Rejected.
_ERRORS: dict[str, type[StationError]] = {
    "timeout": NoReply,
    "not_delivered": NoReply,
    "link": LinkIsDown,
    "bridge_busy": LinkIsDown,
    "busy": CommandBusy,
    "refused": CommandBusy,
    "preempted": CommandBusy,  # STOP was sent before its ACK came
}


def command_result(inflight: InFlight) -> dict[str, Any]:
    """The answer for a command once accepted (or failed); raises the StationError of a failed one."""
    body = {
        "command": inflight.spec.name,
        "line": inflight.line,
        "ack": inflight.ack,
        "accepted": inflight.phase in (Phase.EXECUTING, Phase.DONE),
        "phase": str(inflight.phase),
        "reason": inflight.reason,
        "rejected": inflight.rejected,  # the reply packet was rejected: why (its line is journaled)
        "elapsed_ms": round(
            ((inflight.accepted_at or inflight.ended_at or time.time()) - inflight.sent_at) * 1000
        ),
    }
    if inflight.phase is Phase.FAILED:
        err = _ERRORS.get(inflight.failure or "", Rejected)
        raise err(f"{inflight.spec.name} failed: {inflight.reason}", command=body)
    return body
