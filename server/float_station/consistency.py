"""Whether ESPB's cached state can be trusted, and why not when it cannot.

The seed's Auto Mode warning: a float that auto-commits a profile on connection loss cannot deliver
its ACK, so ESPB keeps showing idle while it dives; only CONN_LOST reveals it.
"""

from __future__ import annotations

from typing import Any

from .protocol import BridgeStatus


def judge(b: BridgeStatus | None, command_in_flight: bool, unsolicited: str | None) -> dict[str, Any]:
    """``unsolicited``: float activity the station did not command, if it saw any."""
    reason = None
    auto_mode_risk = False
    if b is None:
        reason = "no STATUS reply from ESPB yet"
    elif b.state == "UNKNOWN":
        reason = "ESPB has not heard from the float since it booted"
    elif b.state == "STATUS_ERROR" or b.state_number is None:
        reason = f"ESPB reports an invalid state ({b.state})"
    elif b.link == "CONN_LOST" and b.idle:
        reason = f"ESPB shows {b.state} but the float link is lost (CONN_LOST): the state may be stale"
        if b.auto_mode:
            auto_mode_risk = True
            reason += (
                "; Auto Mode is on, so the float may be running an auto-committed profile whose ACK"
                " could not be delivered"
            )
    elif b.link == "CONN_LOST":
        reason = f"float link lost (CONN_LOST); {b.state} is the last state ESPB heard"
    elif b.state == "EXECUTING_CMD" and not command_in_flight:
        reason = (
            "the float is executing a command this station did not send (Auto Mode, or a station restart)"
        )
    if reason is None and unsolicited:
        reason = unsolicited
    return {"consistent": reason is None, "reason": reason, "auto_mode_risk": auto_mode_risk}
