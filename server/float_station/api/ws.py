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

from fastapi import APIRouter, WebSocket, WebSocketDisconnect

from .deps import StationWsDep

router = APIRouter(tags=["websocket"])

WATCH_ONLY_NOTICE = (
    "this WebSocket only sends events; messages from clients are ignored. Send commands with "
    "POST /api/v1/commands/{NAME} (from another computer with Authorization: Bearer <control token>)"
)


@router.websocket("/ws")
async def events(websocket: WebSocket, station: StationWsDep) -> None:
    await websocket.accept()
    sub = station.hub.subscribe(station.snapshot())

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
