"""Missions downloaded with LISTENING: list, detail with the MATE verdict, CSV and JSON exports.

Nothing here runs SQLite on the event loop; a verdict not yet stored, the detail with its records and
the exports are built in worker processes within the requester's budget (heavy.py: watchers queue
behind the operator, and beyond their budget get 429 with Retry-After)."""

from __future__ import annotations

import asyncio
from typing import Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import Response

from .. import mission_kind
from ..errors import NoData, answers
from ..mission_work import csv_body, detail_body, json_body, meta_body, sheet_body
from ..profiles.document import mission_profile_file
from ..profiles.models import ProfileFile
from ..schemas import (
    DownloadResult,
    MissionDetail,
    MissionExport,
    MissionListItem,
    MissionMetadata,
    Verdict,
)
from ..sheet import rules_for
from ..station import Station
from .deps import SQLITE_MAX_INT, StationDep, requester

router = APIRouter(tags=["missions"])
NO_MISSION = answers(404, why={404: "no such mission (the message lists the stored ones)"})


def _get(station: Station, mission_id: int) -> dict[str, Any]:
    m = station.store.mission(mission_id) if 0 <= mission_id <= SQLITE_MAX_INT else None
    if m is None:
        ids = [x["id"] for x in station.store.missions()]
        raise NoData(f"no mission {mission_id}; stored missions: {ids or 'none'}")
    return {**m, "profile": station.float_profiles.for_mission(m)}


async def _kinded(
    station: Station, m: dict[str, Any], mate_verdict: dict[str, Any], client: str, operator: bool
) -> dict[str, Any]:
    """The mission's kind, GO time and the verdict by its kind's own standard (mission_kind.py); a fit
    plan's own verdict is judged in a worker like any other."""
    profile = m["profile"]
    kind = mission_kind.kind_of(m, profile)
    plan = None
    if kind == "fit_plan":
        rules = mission_kind.plan_rules(station.verdicts.rules, profile)
        plan = await station.verdicts.under_async(m["id"], rules, station.heavy, client, operator)
    go = mission_kind.go_at(m, profile)
    return {
        "kind": kind,
        "kind_label": mission_kind.KIND_LABELS[kind],
        "go_at": go,
        "go_at_utc": mission_kind.iso_utc(go),
        "judged": mission_kind.judged(kind, mate_verdict, plan),
    }


async def _judged(
    station: Station, request: Request, mission_id: int
) -> tuple[dict[str, Any], tuple[str, bool], dict[str, Any], dict[str, Any]]:
    """A stored mission with who asks, its MATE verdict and its kind, for the routes that build a body
    from them in a worker (429 before any work when the requester is beyond its budget)."""
    m = await _mission(station, mission_id)
    client, operator = requester(station, request)
    station.heavy.admit(client, operator)
    verdict = await station.verdicts.of_async(mission_id, station.heavy, client, operator)
    return m, (client, operator), verdict, await _kinded(station, m, verdict, client, operator)


@router.get(
    "/missions",
    summary="Every stored mission, oldest first, with its kind, GO time and pass/fail by its kind's standard",
)
async def list_missions(station: StationDep, request: Request) -> list[MissionListItem]:
    loop = asyncio.get_running_loop()
    missions, known = await loop.run_in_executor(None, _missions_and_passes, station)
    client, operator = requester(station, request)
    items = []
    for m in missions:
        ok = known.get(m["id"])
        if ok is None:  # not judged by this judge yet: in a worker, once, then stored
            ok = bool((await station.verdicts.of_async(m["id"], station.heavy, client, operator))["pass"])
        m = {**m, "profile": station.float_profiles.for_mission(m)}
        k = await _kinded(station, m, {"pass": ok}, client, operator)
        judged = {**k["judged"], "verdict": None}  # the list is brief: pass/fail and its standard
        items.append(
            MissionListItem.model_validate(
                {
                    **m,
                    **k,
                    "judged": judged,
                    "mate_pass": None if k["kind"] == "fit_plan" else ok,  # a fit plan is no MATE run
                    "verdict": {"pass": judged["pass"], "standard": judged["standard"]},
                }
            )
        )
    return items


def _missions_and_passes(station: Station) -> tuple[list[dict[str, Any]], dict[int, bool]]:
    return station.store.missions(), station.store.verdict_passes(station.verdicts.judge)


async def _mission(station: Station, mission_id: int) -> dict[str, Any]:
    return await asyncio.get_running_loop().run_in_executor(None, _get, station, mission_id)


@router.post(
    "/missions/download",
    summary="Send LISTENING (or resume the unfinished download held on disk) and wait until the replay"
    " is stored as a mission",
    responses=answers(
        404,
        409,
        502,
        503,
        504,
        why={
            404: "the float has no stored records",
            409: "a command or another download is running (GO flies for minutes)",
            503: "the serial link to ESPB is down (e.g. unplugged by a drill)",
            504: "the replay did not finish within timeout_s, or brought nothing",
        },
    ),
    response_model_exclude_unset=True,
)
async def download(
    station: StationDep, timeout_s: float = Query(300.0, gt=0, le=3600, description="give up after this long")
) -> DownloadResult:
    return DownloadResult.model_validate(await station.download_mission(timeout_s))


@router.get(
    "/missions/{mission_id:int}",
    summary="A mission with its records, pre-descent packet and MATE verdict",
    response_model=MissionDetail,  # built in a worker (mission_work.py), in this shape
    responses=NO_MISSION,
)
async def get_mission(station: StationDep, request: Request, mission_id: int) -> Response:
    m, (client, operator), verdict, kinded = await _judged(station, request, mission_id)
    body = await station.heavy.run(
        client, operator, detail_body, str(station.store.path), {**m, **kinded}, verdict
    )
    return Response(body, media_type="application/json")


@router.get(
    "/missions/{mission_id:int}/verdict",
    summary="The MATE check per profile and requirement",
    responses=NO_MISSION,
)
async def get_verdict(station: StationDep, request: Request, mission_id: int) -> Verdict:
    await _mission(station, mission_id)
    client, operator = requester(station, request)
    return Verdict.model_validate(
        await station.verdicts.of_async(mission_id, station.heavy, client, operator)
    )


@router.get(
    "/missions/{mission_id:int}.csv",
    summary="The mission as CSV: the spec's columns in order, then any extra keys",
    response_class=Response,
    responses={200: {"content": {"text/csv": {"schema": {"type": "string"}}}}, **NO_MISSION},
)
async def get_csv(station: StationDep, request: Request, mission_id: int) -> Response:
    m = await _mission(station, mission_id)
    client, operator = requester(station, request)
    body = await station.heavy.run(client, operator, csv_body, str(station.store.path), mission_id)
    headers = {"Content-Disposition": f'attachment; filename="mission-{mission_id}.csv"'}
    # Its float profile is the sidecar file (docs/station-guide.md: the CSV keeps the spec's columns).
    if m["profile"] is not None and m["profile"]["fields"]:
        headers["Link"] = f'</api/v1/missions/{mission_id}.profile.json>; rel="describedby"'
        headers["X-Float-Profile-Hash"] = str(m["profile"]["hash"])
    return Response(body, media_type="text/csv; charset=utf-8", headers=headers)


async def _sheet(station: Station, request: Request, mission_id: int, judge_only: bool) -> Response:
    m, (client, operator), verdict, kinded = await _judged(station, request, mission_id)
    verdict = kinded["judged"]["verdict"] or verdict  # a fit plan's holds are its own
    rules = rules_for(station.verdicts.rules, m["profile"])
    body = await station.heavy.run(
        client, operator, sheet_body, str(station.store.path), mission_id, verdict, rules, judge_only
    )
    name = f"mission-{mission_id}-{'judge' if judge_only else 'sheet'}.csv"
    headers = {
        "Content-Disposition": f'attachment; filename="{name}"',
        "Link": f'</api/v1/missions/{mission_id}.meta.json>; rel="describedby"',
    }
    return Response(body, media_type="text/csv; charset=utf-8", headers=headers)


SHEET = {200: {"content": {"text/csv": {"schema": {"type": "string"}}}}, **NO_MISSION}


@router.get(
    "/missions/{mission_id:int}.sheet.csv",
    summary="The mission as a CSV to graph in a spreadsheet: one depth reference per column, UTC as"
    " ISO 8601, the seven packets of each hold marked (columns: contract csv.sheet_columns)",
    response_class=Response,
    responses=SHEET,
)
async def get_sheet_csv(station: StationDep, request: Request, mission_id: int) -> Response:
    return await _sheet(station, request, mission_id, judge_only=False)


@router.get(
    "/missions/{mission_id:int}.judge.csv",
    summary="The judge packets only (the 5-s packets the MATE verdict counts), in the sheet's columns",
    response_class=Response,
    responses=SHEET,
)
async def get_judge_csv(station: StationDep, request: Request, mission_id: int) -> Response:
    return await _sheet(station, request, mission_id, judge_only=True)


@router.get(
    "/missions/{mission_id:int}.meta.json",
    summary="The sheet's metadata: kind, GO time, float profile, sensor offsets and bands, the columns",
    response_model=MissionMetadata,  # built in a worker (mission_work.py), in this shape
    responses=NO_MISSION,
)
async def get_metadata(station: StationDep, request: Request, mission_id: int) -> Response:
    m, (client, operator), verdict, kinded = await _judged(station, request, mission_id)
    rules = rules_for(station.verdicts.rules, m["profile"])
    body = await station.heavy.run(
        client, operator, meta_body, str(station.store.path), m, verdict, rules, kinded
    )
    return Response(
        body,
        media_type="application/json",
        headers={"Content-Disposition": f'attachment; filename="mission-{mission_id}.meta.json"'},
    )


@router.get(
    "/missions/{mission_id:int}.profile.json",
    summary="The float profile the mission flew with, as a float-profile file (the CSV's sidecar)",
    response_class=Response,
    responses={
        200: {"model": ProfileFile, "description": "a float-profile file"},
        404: {"description": "no profile known"},
    },
)
def get_profile(station: StationDep, mission_id: int) -> Response:
    m = _get(station, mission_id)
    body = mission_profile_file(mission_id, m["profile"])
    if body is None:
        raise NoData(
            f"mission {mission_id} has no known float profile: this station saw no GO before it, or the "
            "float's profile could not be read at GO"
        )
    return Response(
        body,
        media_type="application/json",
        headers={"Content-Disposition": f'attachment; filename="mission-{mission_id}.profile.json"'},
    )


@router.get(
    "/missions/{mission_id:int}.json",
    summary="The whole mission as one JSON document",
    response_model=MissionExport,  # built in a worker (mission_work.py), in this shape
    responses=NO_MISSION,
)
async def get_json(station: StationDep, request: Request, mission_id: int) -> Response:
    m = await _mission(station, mission_id)
    client, operator = requester(station, request)
    station.heavy.admit(client, operator)  # 429 before any work when beyond the budget
    verdict = await station.verdicts.of_async(mission_id, station.heavy, client, operator)
    body = await station.heavy.run(client, operator, json_body, str(station.store.path), m, verdict)
    return Response(
        body,
        media_type="application/json",
        headers={"Content-Disposition": f'attachment; filename="mission-{mission_id}.json"'},
    )
