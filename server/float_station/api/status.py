"""Status: ESPB's cached STATUS line, the serial link, the command in flight, consistency."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query, Request

from .. import access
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


@router.get(
    "/access",
    summary="Whether this client may command: local, token or watch-only (send a token to check it)",
)
async def get_access(station: StationDep, request: Request) -> dict[str, Any]:
    headers = {k.lower(): v for k, v in request.headers.items()}
    return access.control_mode(station.settings, request.client.host if request.client else None, headers)
