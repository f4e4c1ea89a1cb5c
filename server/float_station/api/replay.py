"""Replay of a stored mission: the session that recorded it as the typed events the dashboard got live
(replay.py). Read-only, for watchers too; the replay page plays them back without any command.

The events of a session are built once and kept (a few missions) until its journal span changes, so
opening a replay again, or from several laptops, costs the station only the span query."""

from __future__ import annotations

import asyncio
import json
from collections import OrderedDict
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response

from ..replay import MAX_LINES, drill_events, events_from_journal, finite, merge, session_window
from ..sim_schemas import ReplaySession
from .deps import StationDep
from .missions import _get

router = APIRouter(tags=["missions"])

GO_MAX_AGE_S = 3 * 3600.0  # a GO longer before the download than this is another flight's
CACHED_SESSIONS = 4


@router.get(
    "/missions/{mission_id:int}/replay",
    summary="The session that recorded a mission, as the events the dashboard got live (for replay)",
    response_model=ReplaySession,  # sent already encoded (kept per session), in this shape
)
async def mission_replay(station: StationDep, request: Request, mission_id: int) -> Response:
    mission = _get(station, mission_id)
    store = station.store
    loop = asyncio.get_running_loop()
    go = await loop.run_in_executor(None, store.last_sent, "GO", mission["started_at"])
    if go is not None and mission["started_at"] - go > GO_MAX_AGE_S:
        go = None
    start, end = session_window(mission, go)
    rows = await loop.run_in_executor(None, store.journal_span, start, end, MAX_LINES)
    sim_store = getattr(station, "sim_store", None)
    drills = sim_store.drills(limit=10_000, since=start, until=end) if sim_store is not None else []
    # Built once per session and kept (encoded) until its journal span changes.
    cache: OrderedDict[tuple[Any, ...], bytes] | None = getattr(request.app.state, "replay_cache", None)
    if cache is None:
        cache = request.app.state.replay_cache = OrderedDict()
    key = (mission_id, start, len(rows), rows[-1]["id"] if rows else 0, len(drills))
    body = cache.get(key)
    if body is None:
        lines = await loop.run_in_executor(
            None, events_from_journal, rows, station.rules, station.settings.ack_timeout_s
        )
        session = {
            "mission": {**mission, "mate_pass": station.verdict(mission_id)["pass"]},
            "start": start,
            "end": end,
            "go_at": go,
            "lines": len(rows),
            "truncated": len(rows) >= MAX_LINES,
            "events": merge(lines, drill_events(drills)),
        }
        body = json.dumps(finite(session), separators=(",", ":"), allow_nan=False).encode()
        cache[key] = body
        while len(cache) > CACHED_SESSIONS:
            cache.popitem(last=False)
    return Response(body, media_type="application/json")
