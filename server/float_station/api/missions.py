"""Missions downloaded with LISTENING: list, detail with the MATE verdict, CSV and JSON exports."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import JSONResponse, Response

from .. import access
from ..errors import NoData
from ..export import mission_csv
from .deps import StationDep

router = APIRouter(tags=["missions"])


SQLITE_MAX_INT = 2**63 - 1


def _get(station: Any, mission_id: int) -> dict[str, Any]:
    m = station.store.mission(mission_id) if 0 <= mission_id <= SQLITE_MAX_INT else None
    if m is None:
        ids = [x["id"] for x in station.store.missions()]
        raise NoData(f"no mission {mission_id}; stored missions: {ids or 'none'}")
    return m


@router.get("/missions", summary="Every stored mission, oldest first, with its MATE pass/fail")
def list_missions(station: StationDep) -> list[dict[str, Any]]:
    out = []
    for m in station.store.missions():
        passed = station.verdict(m["id"])["pass"]
        out.append({**m, "mate_pass": passed, "verdict": {"pass": passed}})
    return out


@router.post(
    "/missions/download",
    summary="Send LISTENING (or resume the unfinished download held on disk) and wait until the replay"
    " is stored as a mission",
    responses={404: {"description": "the float has no stored records"}},
)
async def download(
    station: StationDep, timeout_s: float = Query(300.0, gt=0, le=3600, description="give up after this long")
) -> dict[str, Any]:
    return await station.download_mission(timeout_s)


@router.get(
    "/missions/{mission_id:int}", summary="A mission with its records, pre-descent packet and MATE verdict"
)
def get_mission(station: StationDep, mission_id: int) -> dict[str, Any]:
    m = _get(station, mission_id)
    return {**m, "records": station.store.records(mission_id), "verdict": station.verdict(mission_id)}


@router.get("/missions/{mission_id:int}/verdict", summary="The MATE check per profile and requirement")
def get_verdict(station: StationDep, mission_id: int) -> dict[str, Any]:
    _get(station, mission_id)
    return station.verdict(mission_id)


@router.get(
    "/missions/{mission_id:int}.csv",
    summary="The mission as CSV: the spec's columns in order, then any extra keys",
    response_class=Response,
    responses={200: {"content": {"text/csv": {}}}},
)
def get_csv(station: StationDep, mission_id: int) -> Response:
    _get(station, mission_id)
    body = mission_csv(station.store.records(mission_id))
    return Response(
        body,
        media_type="text/csv; charset=utf-8",
        headers={"Content-Disposition": f'attachment; filename="mission-{mission_id}.csv"'},
    )


@router.get("/missions/{mission_id:int}.json", summary="The whole mission as one JSON document")
def get_json(station: StationDep, mission_id: int) -> JSONResponse:
    m = _get(station, mission_id)
    body = {
        "mission": m,
        "records": [r["packet"] for r in station.store.records(mission_id)],
        "verdict": station.verdict(mission_id),
    }
    return JSONResponse(
        body, headers={"Content-Disposition": f'attachment; filename="mission-{mission_id}.json"'}
    )


@router.get("/journal", tags=["journal"], summary="Every serial line received and sent, with timestamps")
def journal(
    station: StationDep,
    request: Request,
    after_id: int = Query(0, ge=0, le=SQLITE_MAX_INT, description="only lines with a larger id"),
    limit: int = Query(
        200,
        ge=1,
        le=5000,
        description="lines per page; watch-only clients get at most 500 (page on with after_id)",
    ),
) -> list[dict[str, Any]]:
    client = request.client.host if request.client else None
    headers = {k.lower(): v for k, v in request.headers.items()}
    if not access.is_operator(station.settings, client, headers):
        limit = min(limit, station.settings.watcher_journal_rows)  # a page costs the station's CPU
    return station.store.journal_lines(after_id, limit)
