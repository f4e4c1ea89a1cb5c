"""The journal: every serial line received and sent, paged by id."""

from __future__ import annotations

from fastapi import APIRouter, Query, Request

from .. import access
from ..schemas import JournalLine
from .deps import SQLITE_MAX_INT, StationDep

router = APIRouter(tags=["journal"])


@router.get(
    "/journal",
    summary="Every serial line received and sent, with timestamps",
    response_model_exclude_unset=True,  # "note" only on a line the station rejected
)
def journal(
    station: StationDep,
    request: Request,
    after_id: int = Query(0, ge=0, le=SQLITE_MAX_INT, description="only lines with a larger id"),
    limit: int = Query(
        200,
        ge=1,
        le=5000,
        description="lines per page; watch-only clients get at most 500 (page on with after_id)",
    ),
) -> list[JournalLine]:
    client = request.client.host if request.client else None
    headers = {k.lower(): v for k, v in request.headers.items()}
    if not access.is_operator(station.settings, client, headers, checked=request.scope.get(access.SCOPE_KEY)):
        limit = min(limit, station.settings.watcher_journal_rows)  # a page costs the station's CPU
    return [JournalLine.model_validate(row) for row in station.store.journal_lines(after_id, limit)]
