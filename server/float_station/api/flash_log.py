"""The float's whole flash log with a stored mission: fetch it over the radio (LOG_FETCH, resumed after
drops; progress on /status and as ``log_fetch`` events) and read what is held. The fit of a mission uses
it when it is there (api/fit.py)."""

from __future__ import annotations

from fastapi import APIRouter, Path, Query

from ..errors import NoData, answers
from ..schemas import FlashLog
from .deps import SQLITE_MAX_INT, StationDep

router = APIRouter(tags=["missions"])


def _check(station: StationDep, mission_id: int) -> None:
    if station.store.mission(mission_id) is None:
        ids = [x["id"] for x in station.store.missions()]
        raise NoData(f"no mission {mission_id}; stored missions: {ids or 'none'}")


@router.post(
    "/missions/{mission_id}/flash-log",
    summary="Fetch the float's whole flash log for this mission over the radio (LOG_FETCH), the 1-Hz "
    "samples included, and keep it with the mission",
    responses=answers(
        404,
        409,
        503,
        504,
        why={
            404: "no such mission, or it holds no record with a seq",
            409: "a command, a download or another fetch is running",
            503: "the serial link to ESPB is down",
            504: "the float did not answer (e.g. under water)",
        },
    ),
)
async def fetch_flash_log(station: StationDep, mission_id: int = Path(ge=1, le=SQLITE_MAX_INT)) -> FlashLog:
    _check(station, mission_id)
    return FlashLog.model_validate(await station.fetch_flash_log(mission_id))


@router.get(
    "/missions/{mission_id}/flash-log",
    summary="The flash log held for this mission (404: never fetched)",
    responses=answers(404, why={404: "no such mission, or its flash log was never fetched"}),
)
def get_flash_log(
    station: StationDep,
    mission_id: int = Path(ge=1, le=SQLITE_MAX_INT),
    packets: bool = Query(False, description="include the rows themselves"),
) -> FlashLog:
    _check(station, mission_id)
    summary = station.flash_logs.summary(mission_id)
    if summary is None:
        raise NoData(f"mission {mission_id}'s flash log was never fetched: POST this path to fetch it")
    if packets:
        summary["packets"] = station.flash_logs.rows(mission_id)
    return FlashLog.model_validate(summary)
