"""Fit routes: fit a stored mission's log, follow the job, fetch the plot, apply the proposed
controller settings (CASCADE_SET through the command path), and run the fitting test plan."""

from __future__ import annotations

import asyncio
import math
import re
from typing import Any

from fastapi import APIRouter, Path, Query, Request
from fastapi.responses import Response
from pydantic import BaseModel, Field, field_validator

from .. import truth
from ..contract_gen import SPEC_COLUMNS
from ..errors import StationError, answers
from ..fit import geometry as fit_geometry
from ..fit import log as fitlog
from ..fit import plan, predict
from ..fit.jobs import FitJobs
from ..fit.schemas import FitApplied, FitJobView, FitPlanRun
from ..fit.tune import proposal
from .commands import ERRORS as COMMAND_ERRORS
from .deps import StationDep

router = APIRouter(tags=["fit"])
# The plan's mission takes 2-3 min; GO's own timeouts end it sooner if it goes wrong. No parameter:
# like GO, the route takes no input a client could get wrong.
PLAN_TIMEOUT_S = 900.0
CANNOT_FIT = "the log cannot identify the float: the message says what the fit needs"
NO_JOB = {404: "no such fit job (jobs last for this station session)"}
# The CSV body's syntax (the contract's spec columns first, as every mission CSV writes them); whether
# its rows identify the float is its content, which the fit checks (422 with what it needs).
CSV_HEADER = re.compile("^" + ",".join(SPEC_COLUMNS) + r"(,[A-Za-z0-9_]+)*\r?\n")
CSV_SCHEMA = {
    "type": "string",
    "pattern": CSV_HEADER.pattern,
    "description": "a mission CSV: the header (the spec's columns, then e.g. syringe_u, depth_top_m), "
    "then at least 60 rows at 1 Hz or faster with the float submerged and the syringe moving",
}


class FitRouteError(StationError):
    def __init__(self, detail: str, status_code: int, reason: str | None = None, **extra: Any) -> None:
        super().__init__(detail, **extra)
        self.status_code = status_code
        self.reason = reason


class Geometry(BaseModel, extra="forbid"):
    """What the team measured on deck; a field left out comes from the float profile (the mission's
    own, recorded at its GO; for a CSV the float's current one), else the default float (fit/geometry.py)."""

    length_m: float | None = Field(None, ge=0.3, le=1.2, description="hull length, m (float_length_m)")
    diameter_m: float | None = Field(None, ge=0.03, le=0.5, description="hull outer diameter, m")
    syringe_ml: float | None = Field(
        None, ge=2, le=300, description="one syringe's size, mL, two fitted (the profile's syringe_ml; 60)"
    )
    stroke_ml: float | None = Field(
        None,
        ge=1,
        le=600,
        description="volume a full stroke of both moves, mL, if measured (38.9 for 2 x 60)",
    )
    water_kg_m3: float | None = Field(None, ge=980, le=1050)

    @field_validator("*")
    @classmethod
    def finite(cls, v: float | None) -> float | None:
        if v is not None and not math.isfinite(v):
            raise ValueError("must be a finite number")
        return v


def _truth(station: Any, mission: dict[str, Any]) -> list[tuple[float, float]] | None:
    """float-sim's ground truth of the mission's flight (embedded float-sim only): (time_s, top_m)."""
    if station.sim_store is None:
        return None
    body = truth.overlay(station.sim_store, mission, station.store.records(int(mission["id"])))
    if not body.get("available"):
        return None
    points = body["series"][0]["points"]
    return [(p["t_s"], p["top_m"]) for p in points if p["t_s"] is not None and p["top_m"] is not None]


def _float_profile(station: Any) -> tuple[dict[str, Any] | None, str]:
    report = station.float_profiles.float
    return (report.values, "the float's profile (CONFIG_GET)") if report is not None else (None, "default")


def _jobs(request: Request) -> FitJobs:
    jobs = getattr(request.app.state, "fit_jobs", None)
    if jobs is None:
        jobs = request.app.state.fit_jobs = FitJobs()
    return jobs


def _job(request: Request, job_id: int) -> Any:
    job = _jobs(request).get(job_id)
    if job is None:
        raise FitRouteError(f"no fit job {job_id} (jobs last for this station session)", 404)
    return job


async def _send(
    station: Any, name: str, params: dict[str, Any], idle_timeout_s: float = 10.0
) -> dict[str, Any]:
    """Sends one command and waits until the float is idle again (the next command would be refused
    while this one executes)."""
    reply = await station.send_command(name, params)
    deadline = asyncio.get_running_loop().time() + idle_timeout_s
    while station.status_body().get("command"):
        if asyncio.get_running_loop().time() > deadline:
            raise FitRouteError(f"{name} still executing after {idle_timeout_s:g} s", 504)
        await asyncio.sleep(0.05)
    return reply


@router.post(
    "/fit/missions/{mission_id}",
    summary="Fit float-sim's plant to a stored mission's log",
    responses=answers(404, 422, why={404: "no such mission", 422: CANNOT_FIT}),
)
async def fit_mission(
    station: StationDep,
    request: Request,
    mission_id: int = Path(ge=1, le=2**62),
    geometry: Geometry | None = None,
) -> FitJobView:
    m = station.store.mission(mission_id)
    if m is None:
        raise FitRouteError(f"no mission {mission_id}", 404)
    flown = (station.float_profiles.for_mission(m) or {}).get("fields")
    profile, where = (flown, "the mission's float profile") if flown else _float_profile(station)
    geo, account = fit_geometry.resolve((geometry or Geometry()).model_dump(), profile, where)
    # The whole flash log fetched over the radio (LOG_FETCH) has the 1-Hz samples; the download only
    # the judge packets, which the fit refuses with what it needs.
    rows = station.flash_logs.rows(mission_id)
    if rows:
        lg = fitlog.from_rows(rows, f"mission_{mission_id}", geo.water_kg_m3)
    else:
        lg = fitlog.from_records(station.store.records(mission_id), f"mission_{mission_id}", geo.water_kg_m3)
    # The twin then flies the mission as the float did (its profile at GO), beside the measured trace.
    flown_lines = predict.flown_setup(flown) if flown else None
    try:
        job = _jobs(request).start(lg, geo, account, flown_lines, _truth(station, m))
    except fitlog.FitDataError as exc:
        raise FitRouteError(str(exc), 422) from exc
    return FitJobView.model_validate(job.as_dict())


@router.post(
    "/fit/csv",
    summary="Fit float-sim's plant to a mission CSV in the body (DUMP_LOG output, an export)",
    openapi_extra={"requestBody": {"required": True, "content": {"text/csv": {"schema": CSV_SCHEMA}}}},
    responses=answers(422, why={422: CANNOT_FIT}),
)
async def fit_csv(
    station: StationDep,
    request: Request,
    length_m: float | None = Query(None, ge=0.3, le=1.2),
    diameter_m: float | None = Query(None, ge=0.03, le=0.5),
    syringe_ml: float | None = Query(None, ge=2, le=300),
    stroke_ml: float | None = Query(None, ge=1, le=600),
    water_kg_m3: float | None = Query(None, ge=980, le=1050),
    name: str = Query("upload", max_length=60, pattern=r"^[A-Za-z0-9_.-]+$"),
) -> FitJobView:
    entered = Geometry(
        length_m=length_m,
        diameter_m=diameter_m,
        syringe_ml=syringe_ml,
        stroke_ml=stroke_ml,
        water_kg_m3=water_kg_m3,
    )
    geo, account = fit_geometry.resolve(entered.model_dump(), *_float_profile(station))
    text = (await request.body()).decode("utf-8", errors="replace")
    if not CSV_HEADER.match(text):
        raise FitRouteError(
            f"not a mission CSV: its first line must be the header {','.join(SPEC_COLUMNS)} "
            "(then any other columns), as the station's export, the float's flash CSV and DUMP_LOG write it",
            422,
            reason="csv_header",
            field="body",
            valid={"pattern": CSV_HEADER.pattern},
        )
    try:
        lg = fitlog.from_csv_text(text, name, geo.water_kg_m3)
        job = _jobs(request).start(lg, geo, account)
    except fitlog.FitDataError as exc:
        raise FitRouteError(str(exc), 422) from exc
    return FitJobView.model_validate(job.as_dict())


@router.get(
    "/fit/jobs/{job_id}",
    summary="A fit's progress, and when done its report and scenario",
    responses=answers(404, why=NO_JOB),
)
def fit_job(request: Request, job_id: int = Path(ge=1, le=2**62)) -> FitJobView:
    return FitJobView.model_validate(_job(request, job_id).as_dict())


@router.get(
    "/fit/jobs/{job_id}/plot.png",
    summary="Measured vs refitted trace",
    response_class=Response,
    responses={
        200: {
            "content": {"image/png": {"schema": {"type": "string", "format": "binary"}}},
            "description": "PNG",
        },
        **answers(404, 409, why={**NO_JOB, 409: "the fit is still running or failed: no plot"}),
    },
)
def fit_plot(request: Request, job_id: int = Path(ge=1, le=2**62)) -> Response:
    job = _job(request, job_id)
    if job.png is None:
        raise FitRouteError(f"fit job {job_id} is {job.state}: no plot", 409)
    return Response(job.png, media_type="image/png")


@router.post(
    "/fit/jobs/{job_id}/apply",
    summary="Send the fit's controller settings (CASCADE_SET)",
    responses={**COMMAND_ERRORS, **answers(404, why=NO_JOB)},
)
async def fit_apply(station: StationDep, request: Request, job_id: int = Path(ge=1, le=2**62)) -> FitApplied:
    job = _job(request, job_id)
    if job.result is None:
        raise FitRouteError(f"fit job {job_id} is {job.state}: nothing to apply", 409)
    replies = []
    for s in proposal(job.result):
        r = await _send(station, "CASCADE_SET", {"name": s["name"], "value": s["value"]})
        replies.append({"name": s["name"], "value": s["value"], "ack": r.get("ack")})
    # CASCADE_SET persists on the float: what it flies now is what the station expects from now on.
    persisted, note = await _adopt(station, f"fit job {job_id}'s controller settings")
    return FitApplied.model_validate({"applied": replies, "persisted": persisted, "note": note})


async def _adopt(station: Any, what: str) -> tuple[bool, str]:
    try:
        after = await station.float_profiles.adopt_float(what)
    except StationError as exc:
        return False, f"sent, but the float's profile could not be read back ({exc.detail})"
    if after.experiment:
        return False, f"sent, but the float flies a RAM-only experiment (CASCADE_TRY): hash {after.hash}"
    return True, (
        f"written to the float's stored profile (hash {after.hash}, survives an ESPA reset); "
        "the station expects this profile from now on"
    )


async def _float_settings(station: Any) -> tuple[dict[str, Any], dict[str, float]]:
    """The float's own mission profile and the controller settings the plan changes (CONFIG_GET), to
    put back afterwards; the MATE mission and the defaults when its profile cannot be read."""
    profile = dict(plan.MATE_PROFILE_PARAMS)
    cascade = {}
    for line in plan.PLAN_RESTORE:
        _, name, value = line.split()
        cascade[name] = float(value)
    try:
        values = (await station.float_profiles.read()).values
    except StationError:
        return profile, cascade
    for name in profile:
        if isinstance(values.get(name), int | float):
            profile[name] = values[name]
    for name in cascade:
        if isinstance(values.get(name), int | float):
            cascade[name] = float(values[name])
    return profile, cascade


@router.post(
    "/fit/plan",
    summary="Run the fitting test plan: PROFILE_SET, GO, download, profile back",
    responses={**COMMAND_ERRORS, **answers(404, why={404: "the mission brought no records"})},
)
async def fit_plan(station: StationDep) -> FitPlanRun:
    stops = station.stops_sent
    # What the plan changes goes back to what this float had (a team's float is not the default one).
    restore_profile, restore_cascade = await _float_settings(station)
    await _send(station, "PROFILE_SET", dict(plan.PLAN_PROFILE_PARAMS))
    try:
        for line in plan.PLAN_CASCADE:
            _, name, value = line.split()
            await _send(station, "CASCADE_SET", {"name": name, "value": float(value)})
        if station.stops_sent != stops:  # the operator's STOP is the last word: no GO after it
            raise FitRouteError("STOP was sent during the test plan: its mission was not started", 409)
        # A test flight, not the MATE run: it flies with the placeholder company number too.
        await station.send_command("GO", {}, force_company=True)
        deadline = asyncio.get_running_loop().time() + PLAN_TIMEOUT_S
        while station.status_body().get("command"):
            if asyncio.get_running_loop().time() > deadline:
                raise FitRouteError(f"the test plan's mission did not end within {PLAN_TIMEOUT_S:g} s", 504)
            await asyncio.sleep(1.0)
        mission = await station.download_mission()
        # At the surface: the whole log over the radio, the 1-Hz samples the fit needs (LOG_FETCH).
        flash_log = await station.fetch_flash_log(int(mission["id"]))
    finally:
        await _send(station, "PROFILE_SET", restore_profile)
        for setting, own in restore_cascade.items():
            await _send(station, "CASCADE_SET", {"name": setting, "value": own})
    restored = {**restore_profile, **restore_cascade}
    return FitPlanRun.model_validate(
        {
            "mission": mission,
            "flash_log": flash_log,
            "profile_restored": restored,
            "next": plan.next_step(mission),
        }
    )
