"""WebSocket /api/v1/ws: a snapshot first, then every typed event.

Server to client only: it carries no commands, so watching is all it grants, to every client alike
(browsers cannot put the control token in a WebSocket handshake header anyway). Commands go over
REST, where access.py checks who sends them; a client that writes here is told so once.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import time
from typing import Any

from fastapi import APIRouter, WebSocket, WebSocketDisconnect

from .. import events as event_models
from ..access import SCOPE_KEY, is_operator
from ..station import Station
from .deps import StationWsDep

router = APIRouter(tags=["websocket"])

WATCH_ONLY_NOTICE = (
    "this WebSocket only sends events; messages from clients are ignored. Send commands with "
    "POST /api/v1/commands/{NAME} (from another computer with Authorization: Bearer <control token>)"
)


def _over_cap(station: Station, client: str | None, operator: bool) -> str | None:
    """Why one more WebSocket from ``client`` is refused, or None. Watchers share ``ws_total`` slots
    and another computer gets a few of them (a watcher's tabs); the operator (this computer, a token
    holder) has ``ws_total`` slots of its own, so watchers filling theirs never lock the dashboard out."""
    s = station.settings
    if station.hub.clients_of(operator=operator) >= s.ws_total:
        return f"the station serves at most {s.ws_total} WebSockets; try again later"
    if not operator and station.hub.clients_from(client) >= s.ws_per_client:
        return f"at most {s.ws_per_client} WebSockets per computer; close other tabs"
    return None


@router.get(
    "/events.schema.json",
    summary="JSON Schema of every WebSocket event (one model per type, discriminated by type)",
)
def events_schema() -> dict[str, Any]:
    return event_models.schema()


@router.websocket("/ws")
async def events(websocket: WebSocket, station: StationWsDep) -> None:
    await websocket.accept()
    client = websocket.client.host if websocket.client else None
    headers = {k.lower(): v for k, v in websocket.headers.items()}
    # The token was checked once, with the back-off, at the handshake (guard.py): while the back-off
    # runs a token counts as none, so the caps below tell nobody whether it was right.
    operator = is_operator(station.settings, client, headers, checked=websocket.scope.get(SCOPE_KEY))
    full = _over_cap(station, client, operator)
    if full is not None:
        await websocket.close(code=1013, reason=full)  # 1013: try again later
        return
    sub = station.hub.subscribe(station.snapshot(), client, operator)

    async def pump() -> None:
        while True:
            text = await sub.queue.get()
            await websocket.send_text(text)
            if sub.overflowed and sub.queue.empty():
                await websocket.close(code=1013, reason="client too slow; reconnect for a fresh snapshot")
                return

    sender = asyncio.create_task(pump())
    told = False
    try:
        while True:
            message = await websocket.receive()  # text or binary, nothing is acted on
            if message["type"] == "websocket.disconnect":
                break
            if not told:  # once: a client writing in a loop must not fill its own queue with replies
                told = True
                notice = {"type": "notice", "text": WATCH_ONLY_NOTICE, "ts": time.time()}
                with contextlib.suppress(asyncio.QueueFull):
                    sub.queue.put_nowait(json.dumps(notice, separators=(",", ":")))
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        station.hub.unsubscribe(sub)
        sender.cancel()
        with contextlib.suppress(asyncio.CancelledError, Exception):
            await sender
