"""Replay of a stored mission: the session that recorded it as the typed events the dashboard got live
(replay.py). Read-only, for watchers too; the replay page plays them back without any command.

The session is built once in a worker process (within the requester's budget, heavy.py) and kept
gzip-compressed until its journal span changes (replay_cache.py, bounded by bytes). Asking again costs
the station the span query (off the event loop) and the send: the compressed body to a client that
accepts gzip (every browser), 304 to one that names the session's ETag, and for a watcher a charge
against its computer's send budget (send_budget.py; 429 with Retry-After beyond it)."""

from __future__ import annotations

import asyncio
import zlib
from collections.abc import AsyncIterator
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response, StreamingResponse

from ..errors import answers
from ..replay import session_encoded, session_window
from ..replay_cache import Encoded
from ..sim_schemas import ReplaySession
from ..station import Station
from .deps import StationDep, requester
from .missions import NO_MISSION, _get

router = APIRouter(tags=["missions"])

GO_MAX_AGE_S = 3 * 3600.0  # a GO longer before the download than this is another flight's
CHUNK = 256 * 1024  # a body for a client without gzip is inflated this much at a time on the loop


@router.get(
    "/missions/{mission_id:int}/replay",
    summary="The session that recorded a mission, as the events the dashboard got live (for replay)",
    response_model=ReplaySession,  # sent already encoded (kept per session), in this shape
    responses={
        304: {"description": "the session is unchanged since the ETag named in If-None-Match"},
        **NO_MISSION,
        **answers(429, why={429: "a watcher's heavy requests beyond its budget, or too many wrong tokens"}),
    },
)
async def mission_replay(station: StationDep, request: Request, mission_id: int) -> Response:
    client, operator = requester(station, request)
    station.sends.check(client, operator)  # a watcher in debt: 429 before any work
    loop = asyncio.get_running_loop()
    # Every SQLite read of the request in one trip off the loop.
    head, key, drills = await loop.run_in_executor(None, _session_of, station, mission_id)

    async def build() -> Encoded:
        station.heavy.admit(client, operator)  # 429 before any work when beyond the budget
        verdict = await station.verdicts.of_async(mission_id, station.heavy, client, operator)
        full = {**head, "mission": {**head["mission"], "mate_pass": verdict["pass"]}}
        args = (full, str(station.store.path), drills, station.rules, station.settings.ack_timeout_s)
        return await station.heavy.run(client, operator, session_encoded, *args)

    session = await station.replays.get(key, build)
    headers = {"ETag": session.etag, "Cache-Control": "no-cache", "Vary": "Accept-Encoding"}
    if _matches(request.headers.get("if-none-match"), session.etag):
        return Response(status_code=304, headers=headers)
    gzip_ok = accepts_gzip(request.headers.get("accept-encoding", ""))
    station.sends.charge(client, operator, len(session.gzip) if gzip_ok else session.size)
    if gzip_ok:
        headers["Content-Encoding"] = "gzip"
        return Response(session.gzip, media_type="application/json", headers=headers)
    return StreamingResponse(_inflated(session.gzip), media_type="application/json", headers=headers)


def _session_of(station: Station, mission_id: int) -> tuple[dict[str, Any], tuple[Any, ...], list[Any]]:
    """The session's head (mission, window, GO), its cache key (the journal span's lines and last id,
    the drills in it) and its drills; on a worker thread, never the event loop. The head of a stored
    mission never changes (its row, and the GO before it), so it is read once; the span is counted on
    every ask (a session whose tail is still being journaled changes)."""
    store = station.store
    head = station.replays.heads.get(mission_id)
    if head is None:
        mission = _get(station, mission_id)
        go = store.last_sent("GO", mission["started_at"])
        if go is not None and mission["started_at"] - go > GO_MAX_AGE_S:
            go = None
        start, end = session_window(mission, go)
        head = station.replays.keep_head(
            mission_id, {"mission": mission, "start": start, "end": end, "go_at": go}
        )
    start, end = head["start"], head["end"]
    count, last_id = store.journal_span_key(start, end)
    sim_store = station.sim_store
    drills = sim_store.drills(limit=10_000, since=start, until=end) if sim_store is not None else []
    return head, (mission_id, start, count, last_id, len(drills), station.verdicts.judge), drills


def accepts_gzip(accept_encoding: str) -> bool:
    """Whether Accept-Encoding allows gzip (``gzip`` or ``*`` without q=0)."""
    for item in accept_encoding.lower().split(","):
        name, _, params = item.strip().partition(";")
        if name.strip() in ("gzip", "x-gzip", "*"):
            q = params.strip()
            if q.startswith("q="):
                try:
                    return float(q[2:]) > 0
                except ValueError:
                    return False
            return True
    return False


def _matches(if_none_match: str | None, etag: str) -> bool:
    if not if_none_match:
        return False
    tags = [t.strip().removeprefix("W/") for t in if_none_match.split(",")]
    return "*" in tags or etag in tags


async def _inflated(body: bytes) -> AsyncIterator[bytes]:
    """The JSON of a gzip body a piece at a time (the loop never inflates several MB at once)."""
    inflate = zlib.decompressobj(wbits=31)
    data = body
    while data:
        yield inflate.decompress(data, CHUNK)
        data = inflate.unconsumed_tail
        await asyncio.sleep(0)
    rest = inflate.flush()
    if rest:
        yield rest
