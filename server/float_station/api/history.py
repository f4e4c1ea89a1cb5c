"""The event log so far, for a page opened later: the journal's serial lines without the chatter
(STATUS polls and replies, idle heartbeats) and the station's own notes (station_log.py), merged by
time; the dashboard puts it in front of what its WebSocket brings from then on."""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, Query, Request
from pydantic import Field

from .. import access, contract_gen
from ..schemas import Shape
from .deps import StationDep

router = APIRouter(tags=["journal"])

CHATTER = (str(contract_gen.REPLIES["float_idle"]), str(contract_gen.REPLIES["float_idle_w_data"]))
STATUS_MARK = " | AUTO_MODE_"  # in every STATUS reply of ESPB's (contract STATUS format)


class HistoryEntry(Shape):
    ts: float = Field(description="station clock (unix s)")
    kind: Literal["rx", "tx", "station"] = Field(description="a line received, sent, or the station's note")
    text: str


@router.get("/history", summary="The event log so far: serial lines (no chatter) and the station's notes")
def history(
    station: StationDep,
    request: Request,
    limit: int = Query(300, ge=1, le=2000, description="the newest entries (watch-only: at most 500)"),
) -> list[HistoryEntry]:
    client = request.client.host if request.client else None
    headers = {k.lower(): v for k, v in request.headers.items()}
    if not access.is_operator(station.settings, client, headers, checked=request.scope.get(access.SCOPE_KEY)):
        limit = min(limit, station.settings.watcher_journal_rows)
    rows: list[dict[str, Any]] = [
        {"ts": r["ts"], "kind": r["direction"], "text": r["text"]}
        for r in station.store.journal_tail(limit, CHATTER, STATUS_MARK)
    ]
    rows += [{"ts": n["ts"], "kind": "station", "text": n["text"]} for n in station.station_log.tail(limit)]
    rows.sort(key=lambda r: r["ts"])
    return [HistoryEntry.model_validate(r) for r in rows[-limit:]]
