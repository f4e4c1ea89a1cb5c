"""Whether ESPB's cached state can be trusted, and why not when it cannot.

The seed's Auto Mode warning: a float that auto-commits a profile on connection loss cannot deliver
its ACK, so ESPB keeps showing idle while it dives; only CONN_LOST reveals it.
"""

from __future__ import annotations

from typing import Any

from .protocol import BridgeStatus


def judge(
    b: BridgeStatus | None,
    command_in_flight: bool,
    unsolicited: str | None,
    own_job: bool = False,
    diving: bool = False,
    heard_since: bool = False,
) -> dict[str, Any]:
    """``unsolicited``: float activity the station did not command, if it saw any; ``own_job``: the
    float announced a job of its own (the boot homing, float_job.py), so executing is expected;
    ``diving``: this station's GO is executing, so a lost link is the water's doing, not a fault;
    ``heard_since``: the float's own heartbeat came after ESPB's last STATUS, so a CONN_LOST in that
    STATUS is already past (the float surfaced; ESPB's link probe follows within a poll)."""
    reason = None
    note = None
    auto_mode_risk = False
    if b is None:
        reason = "no STATUS reply from ESPB yet"
    elif own_job and b.link == "CONN_OK" and b.state in ("UNKNOWN", "EXECUTING_CMD"):
        pass  # the float said what it runs (its first heartbeat may still be on its way)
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
    elif b.link == "CONN_LOST" and diving:
        note = "radio silent under water (expected while the mission runs)"
    elif b.link == "CONN_LOST" and heard_since:
        note = "the float is back in radio contact; ESPB's link state follows at its next STATUS"
    elif b.link == "CONN_LOST":
        reason = f"float link lost (CONN_LOST); {b.state} is the last state ESPB heard"
    elif b.state == "EXECUTING_CMD" and not command_in_flight:
        reason = (
            "the float is executing a command this station did not send (Auto Mode, or a station restart)"
        )
    if reason is None and unsolicited:
        reason = unsolicited
    return {"consistent": reason is None, "reason": reason, "auto_mode_risk": auto_mode_risk, "note": note}
