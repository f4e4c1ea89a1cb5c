"""Status: ESPB's cached STATUS line, the serial link, the command in flight, consistency."""

from __future__ import annotations

from fastapi import APIRouter, Query, Request

from .. import access
from ..errors import StationError, answers
from ..schemas import Access, Status
from .deps import StationDep

router = APIRouter(tags=["status"])


class UseRefreshPost(StationError):
    status_code = 405
    reason = "use_post"


@router.get(
    "/status",
    summary="Bridge status, serial link, command in flight and state consistency",
    responses=answers(
        405, why={405: "refresh=true: a GET never writes to ESPB; POST /api/v1/status/refresh instead"}
    ),
)
async def get_status(
    station: StationDep,
    refresh: bool = Query(
        False,
        description="no longer accepted on GET (a GET never writes to ESPB): use POST /api/v1/status/refresh",
        json_schema_extra={"enum": [False]},
        deprecated=True,
    ),
) -> Status:
    if refresh:
        # A GET has no side effects: a cross-site <img src=".../status?refresh=true"> from the team's
        # browser (no Origin header on an image) once wrote STATUS to ESPB.
        raise UseRefreshPost(
            "GET /api/v1/status never writes to ESPB: send POST /api/v1/status/refresh (command rights) "
            "for a fresh STATUS; GET /api/v1/status answers with the status ESPB sent last"
        )
    return Status.model_validate(station.status_body())


@router.post(
    "/status/refresh",
    summary="Send STATUS to ESPB now and answer with its reply (command rights; refreshes within 1 s of "
    "the last one share its answer)",
    responses=answers(
        503,
        504,
        why={503: "the serial link to ESPB is down", 504: "no STATUS reply from ESPB in time"},
    ),
)
async def refresh_status(station: StationDep) -> Status:
    # POST: the access layer checks command rights and the page's Origin like any command, so neither a
    # watcher nor a foreign page can fill ESPB's queue with STATUS lines.
    await station.refresh_status()
    return Status.model_validate(station.status_body())


@router.get(
    "/access",
    responses=answers(429, why={429: "too many wrong tokens from this client: wait Retry-After s"}),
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
            checked=request.scope.get(access.SCOPE_KEY),
        )
    )
