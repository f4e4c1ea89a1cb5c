"""WebSocket /api/v1/ws: a snapshot first, then every typed event."""

from __future__ import annotations

import asyncio
import contextlib

from fastapi import APIRouter, WebSocket, WebSocketDisconnect

from .deps import StationWsDep

router = APIRouter(tags=["websocket"])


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
    try:
        while True:
            await websocket.receive_text()  # the client sends nothing we need; this notices it leaving
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        station.hub.unsubscribe(sub)
        sender.cancel()
        with contextlib.suppress(asyncio.CancelledError, Exception):
            await sender
