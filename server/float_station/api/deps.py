"""Dependencies injected into the routes (no module globals)."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request, WebSocket

from ..station import Station


def get_station(request: Request) -> Station:
    return request.app.state.station


def get_station_ws(websocket: WebSocket) -> Station:
    return websocket.app.state.station


SQLITE_MAX_INT = 2**63 - 1  # ids and paging bounds: larger is no SQLite integer

StationDep = Annotated[Station, Depends(get_station)]
StationWsDep = Annotated[Station, Depends(get_station_ws)]
