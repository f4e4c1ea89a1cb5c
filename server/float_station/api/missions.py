"""Missions downloaded with LISTENING: list, detail with the MATE verdict, CSV and JSON exports."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query
from fastapi.responses import JSONResponse, Response

from ..errors import NoData
from ..export import mission_csv
from ..schemas import DownloadResult, MissionDetail, MissionExport, MissionListItem, Verdict
from ..station import Station
from .deps import SQLITE_MAX_INT, StationDep

router = APIRouter(tags=["missions"])


def _get(station: Station, mission_id: int) -> dict[str, Any]:
    m = station.store.mission(mission_id) if 0 <= mission_id <= SQLITE_MAX_INT else None
    if m is None:
        ids = [x["id"] for x in station.store.missions()]
        raise NoData(f"no mission {mission_id}; stored missions: {ids or 'none'}")
    return m


@router.get("/missions", summary="Every stored mission, oldest first, with its MATE pass/fail")
def list_missions(station: StationDep) -> list[MissionListItem]:
    missions = station.store.missions()
    passes = station.verdicts.passes([m["id"] for m in missions])  # stored once per mission
    items = []
    for m in missions:
        ok = passes[m["id"]]
        items.append(MissionListItem.model_validate({**m, "mate_pass": ok, "verdict": {"pass": ok}}))
    return items


@router.post(
    "/missions/download",
    summary="Send LISTENING (or resume the unfinished download held on disk) and wait until the replay"
    " is stored as a mission",
    responses={404: {"description": "the float has no stored records"}},
    response_model_exclude_unset=True,
)
async def download(
    station: StationDep, timeout_s: float = Query(300.0, gt=0, le=3600, description="give up after this long")
) -> DownloadResult:
    return DownloadResult.model_validate(await station.download_mission(timeout_s))


@router.get(
    "/missions/{mission_id:int}", summary="A mission with its records, pre-descent packet and MATE verdict"
)
def get_mission(station: StationDep, mission_id: int) -> MissionDetail:
    m = _get(station, mission_id)
    return MissionDetail.model_validate(
        {**m, "records": station.store.records(mission_id), "verdict": station.verdict(mission_id)}
    )


@router.get("/missions/{mission_id:int}/verdict", summary="The MATE check per profile and requirement")
def get_verdict(station: StationDep, mission_id: int) -> Verdict:
    _get(station, mission_id)
    return Verdict.model_validate(station.verdict(mission_id))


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


@router.get(
    "/missions/{mission_id:int}.json",
    summary="The whole mission as one JSON document",
    response_model=MissionExport,
)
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
