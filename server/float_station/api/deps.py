"""Dependencies injected into the routes (no module globals)."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request, WebSocket

from ..access import SCOPE_KEY, is_operator
from ..station import Station


def get_station(request: Request) -> Station:
    return request.app.state.station


def get_station_ws(websocket: WebSocket) -> Station:
    return websocket.app.state.station


SQLITE_MAX_INT = 2**63 - 1  # ids and paging bounds: larger is no SQLite integer

StationDep = Annotated[Station, Depends(get_station)]
StationWsDep = Annotated[Station, Depends(get_station_ws)]


def requester(station: Station, request: Request) -> tuple[str, bool]:
    """Who asks (their address) and whether they are the operator (this computer, a token holder):
    whose budget heavy work is counted against (heavy.py, send_budget.py)."""
    client = request.client.host if request.client else ""
    headers = {k.lower(): v for k, v in request.headers.items()}
    return client, is_operator(station.settings, client, headers, checked=request.scope.get(SCOPE_KEY))
