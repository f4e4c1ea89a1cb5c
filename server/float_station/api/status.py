"""Status: ESPB's cached STATUS line, the serial link, the command in flight, consistency."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query

from .deps import StationDep

router = APIRouter(tags=["status"])


@router.get("/status", summary="Bridge status, serial link, command in flight and state consistency")
async def get_status(
    station: StationDep,
    refresh: bool = Query(False, description="send STATUS to ESPB now and wait for its reply"),
) -> dict[str, Any]:
    if refresh:
        await station.refresh_status()
    return station.status_body()
