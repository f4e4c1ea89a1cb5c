"""Status: ESPB's cached STATUS line, the serial link, the command in flight, consistency."""

from __future__ import annotations

from fastapi import APIRouter, Query, Request

from .. import access
from ..errors import Refused
from ..schemas import Access, Status
from .deps import StationDep

router = APIRouter(tags=["status"])


@router.get("/status", summary="Bridge status, serial link, command in flight and state consistency")
async def get_status(
    station: StationDep,
    request: Request,
    refresh: bool = Query(
        False,
        description="send STATUS to ESPB now and wait for its reply; needs command rights (it writes to "
        "ESPB), and refreshes within 1 s of the last one share its answer",
    ),
) -> Status:
    if refresh:
        # Writing to the serial port on a watcher's behalf would let watchers fill ESPB's queue and
        # fail the operator's commands; the cached status (polled every few seconds) is theirs.
        why = access.refusal(
            station.settings,
            request.method,
            request.url.path,
            request.client.host if request.client else None,
            {k.lower(): v for k, v in request.headers.items()},
            request.app.state.token_guard,
            commands=True,
            arrived_on=(request.scope.get("server") or (None,))[0],
        )
        if why is not None:
            raise Refused(
                f"refresh=true writes STATUS to ESPB, which needs command rights: {why[1]}; "
                "GET /api/v1/status without refresh answers with the status ESPB sent last",
                why[0],
            )
        await station.refresh_status()
    return Status.model_validate(station.status_body())


@router.get(
    "/access",
    summary="Whether this client may command: local, token or watch-only (send a token to check it)",
)
async def get_access(station: StationDep, request: Request) -> Access:
    headers = {k.lower(): v for k, v in request.headers.items()}
    return Access.model_validate(
        access.control_mode(
            station.settings,
            request.client.host if request.client else None,
            headers,
            request.app.state.token_guard,
        )
    )
