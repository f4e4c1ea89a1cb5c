"""Whether float, bridge and station were built from the same contract (issue 25).

Each side carries the hash of contract/float_contract.json it was generated from: the station
`contract_gen.CONTRACT_HASH`, ESPB its own in every STATUS line (` | CONTRACT <8 hex>`), ESPA its own
in the heartbeat, which ESPB adds behind a slash. A command table, a range or a reply string that
differs between releases fails in ways no single message explains (a command number meaning another
command, an ACK the station does not know), so the station says plainly which side differs."""

from __future__ import annotations

from typing import Any

from .contract_gen import CONTRACT_HASH
from .protocol import BridgeStatus


def check(bridge: BridgeStatus | None) -> dict[str, Any]:
    """{station, bridge, float, agree, detail}: agree is True when both boards reported this
    station's hash, False when one reported another, None while a side has not reported one."""
    b = bridge.bridge_contract if bridge else None
    f = bridge.float_contract if bridge else None
    out: dict[str, Any] = {"station": CONTRACT_HASH, "bridge": b, "float": f}
    if bridge is None:
        return {**out, "agree": None, "detail": "no STATUS from ESPB yet"}
    sides = (("ESPB", b), ("the float (ESPA)", f))
    wrong = [f"{name} runs contract {h}" for name, h in sides if h not in (None, CONTRACT_HASH)]
    if wrong:
        detail = (
            "; ".join(wrong)
            + f", this station {CONTRACT_HASH}: they were built from another release, so commands, ranges or "
            "replies may differ. Flash both boards from this checkout (docs/boards.md) or run the station "
            "of their release"
        )
        return {**out, "agree": False, "detail": detail}
    if b is None:
        return {**out, "agree": None, "detail": "ESPB does not report its contract (an older release)"}
    if f is None:
        why = "the float has not reported its contract (no heartbeat yet, or an older release)"
        return {**out, "agree": None, "detail": why}
    return {**out, "agree": True, "detail": f"float, ESPB and station all run contract {CONTRACT_HASH}"}
