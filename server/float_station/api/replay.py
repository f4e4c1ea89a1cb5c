"""Replay of a stored mission: the session that recorded it as the typed events the dashboard got live
(replay.py). Read-only, for watchers too; the replay page plays them back without any command."""

from __future__ import annotations

import asyncio
from typing import Any

from fastapi import APIRouter

from ..replay import MAX_LINES, drill_events, events_from_journal, finite, merge, session_window
from .deps import StationDep
from .missions import _get

router = APIRouter(tags=["missions"])

GO_MAX_AGE_S = 3 * 3600.0  # a GO longer before the download than this is another flight's


@router.get(
    "/missions/{mission_id:int}/replay",
    summary="The session that recorded a mission, as the events the dashboard got live (for replay)",
)
async def mission_replay(station: StationDep, mission_id: int) -> dict[str, Any]:
    mission = _get(station, mission_id)
    store = station.store
    loop = asyncio.get_running_loop()
    go = await loop.run_in_executor(None, store.last_sent, "GO", mission["started_at"])
    if go is not None and mission["started_at"] - go > GO_MAX_AGE_S:
        go = None
    start, end = session_window(mission, go)
    rows = await loop.run_in_executor(None, store.journal_span, start, end, MAX_LINES)
    events = await loop.run_in_executor(
        None, events_from_journal, rows, station.rules, station.settings.ack_timeout_s
    )
    sim_store = getattr(station, "sim_store", None)
    drills = sim_store.drills(limit=10_000, since=start, until=end) if sim_store is not None else []
    return finite(
        {
            "mission": {**mission, "mate_pass": station.verdict(mission_id)["pass"]},
            "start": start,
            "end": end,
            "go_at": go,
            "lines": len(rows),
            "truncated": len(rows) >= MAX_LINES,
            "events": merge(events, drill_events(drills)),
        }
    )
