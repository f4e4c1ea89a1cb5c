"""Each record's UTC. The float stamps utc_ms on the pre-descent packet once its clock was set
(TIME_SYNC), but a replayed record packet that would not fit a radio frame with it leaves utc_ms out
(mission_log/record.h), and so may the replayed pre-descent record; the pre-descent packet the float
sent live at GO (kept with the mission) always has it. A record's time_s is mission time since the
pre-descent packet, so its UTC is the pre-descent packet's utc_ms plus that time; a record that carries
utc_ms itself keeps its own.
"""

from __future__ import annotations

from typing import Any

from .protocol import is_predescent


def _number(v: Any) -> float | None:
    return float(v) if isinstance(v, int | float) and not isinstance(v, bool) else None


def record_utc_ms(packets: list[dict[str, Any]], live: dict[str, Any] | None = None) -> list[int | None]:
    """UTC in ms for each packet in order (None: no UTC, the float's clock was never set). ``live`` is
    the mission's pre-descent packet as sent at GO: it stands for the last pre-descent record."""
    out: list[int | None] = []
    last_pre = max((i for i, p in enumerate(packets) if is_predescent(p)), default=-1)
    base: tuple[float, float] | None = None  # (utc_ms, time_s) of the last pre-descent packet
    for i, p in enumerate(packets):
        own = _number(p.get("utc_ms"))
        t = _number(p.get("time_s"))
        if is_predescent(p):
            if not own and i == last_pre and live is not None:
                own = _number(live.get("utc_ms"))
            base = (own, t or 0.0) if own else None
        if own:
            out.append(int(own))
        elif base is not None and t is not None:
            out.append(int(round(base[0] + (t - base[1]) * 1000)))
        else:
            out.append(None)
    return out
