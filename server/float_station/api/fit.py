"""Fit routes: fit a stored mission's log, follow the job, fetch the plot, apply the proposed
controller settings (CASCADE_SET through the command path), and run the fitting test plan."""

from __future__ import annotations

import asyncio
import math
from typing import Any

from fastapi import APIRouter, Path, Query, Request
from fastapi.responses import Response
from pydantic import BaseModel, Field, field_validator

from ..errors import StationError
from ..fit import log as fitlog
from ..fit import model, plan
from ..fit.jobs import FitJobs
from ..fit.schemas import FitApplied, FitJobView, FitPlanRun
from ..fit.tune import proposal
from .deps import StationDep

router = APIRouter(tags=["fit"])
# The plan's mission takes 2-3 min; GO's own timeouts end it sooner if it goes wrong. No parameter:
# like GO, the route takes no input a client could get wrong.
PLAN_TIMEOUT_S = 900.0


class FitRouteError(StationError):
    def __init__(self, detail: str, status_code: int) -> None:
        super().__init__(detail)
        self.status_code = status_code


class Geometry(BaseModel, extra="forbid"):
    """What the team measured on deck (defaults: the default float)."""

    length_m: float = Field(0.60, ge=0.3, le=1.2)
    diameter_m: float = Field(0.10, ge=0.05, le=0.3)
    syringe_ml: float = Field(38.9, ge=2, le=300)
    water_kg_m3: float = Field(997.0, ge=980, le=1050)

    @field_validator("*")
    @classmethod
    def finite(cls, v: float) -> float:
        if not math.isfinite(v):
            raise ValueError("must be a finite number")
        return v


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


@router.post("/fit/missions/{mission_id}", summary="Fit float-sim's plant to a stored mission's log")
async def fit_mission(
    station: StationDep,
    request: Request,
    mission_id: int = Path(ge=1, le=2**62),
    geometry: Geometry | None = None,
) -> FitJobView:
    if station.store.mission(mission_id) is None:
        raise FitRouteError(f"no mission {mission_id}", 404)
    geo = model.FloatGeometry(**(geometry or Geometry()).model_dump())
    records = station.store.records(mission_id)
    lg = fitlog.from_records(records, f"mission_{mission_id}", geo.water_kg_m3)
    try:
        job = _jobs(request).start(lg, geo)
    except fitlog.FitDataError as exc:
        raise FitRouteError(str(exc), 422) from exc
    return FitJobView.model_validate(job.as_dict())


@router.post(
    "/fit/csv",
    summary="Fit float-sim's plant to a mission CSV in the body (DUMP_LOG output, an export)",
    openapi_extra={"requestBody": {"content": {"text/csv": {"schema": {"type": "string"}}}}},
)
async def fit_csv(
    request: Request,
    length_m: float = Query(0.60, ge=0.3, le=1.2),
    diameter_m: float = Query(0.10, ge=0.05, le=0.3),
    syringe_ml: float = Query(38.9, ge=2, le=300),
    water_kg_m3: float = Query(997.0, ge=980, le=1050),
    name: str = Query("upload", max_length=60, pattern=r"^[A-Za-z0-9_.-]+$"),
) -> FitJobView:
    geo = Geometry(length_m=length_m, diameter_m=diameter_m, syringe_ml=syringe_ml, water_kg_m3=water_kg_m3)
    text = (await request.body()).decode("utf-8", errors="replace")
    try:
        lg = fitlog.from_csv_text(text, name, geo.water_kg_m3)
        job = _jobs(request).start(lg, model.FloatGeometry(**geo.model_dump()))
    except fitlog.FitDataError as exc:
        raise FitRouteError(str(exc), 422) from exc
    return FitJobView.model_validate(job.as_dict())


@router.get("/fit/jobs/{job_id}", summary="A fit's progress, and when done its report and scenario")
def fit_job(request: Request, job_id: int = Path(ge=1, le=2**62)) -> FitJobView:
    return FitJobView.model_validate(_job(request, job_id).as_dict())


@router.get(
    "/fit/jobs/{job_id}/plot.png",
    summary="Measured vs refitted trace",
    response_class=Response,
    responses={200: {"content": {"image/png": {}}, "description": "the plot, PNG"}},
)
def fit_plot(request: Request, job_id: int = Path(ge=1, le=2**62)) -> Response:
    job = _job(request, job_id)
    if job.png is None:
        raise FitRouteError(f"fit job {job_id} is {job.state}: no plot", 409)
    return Response(job.png, media_type="image/png")


@router.post("/fit/jobs/{job_id}/apply", summary="Send the fit's controller settings (CASCADE_SET)")
async def fit_apply(station: StationDep, request: Request, job_id: int = Path(ge=1, le=2**62)) -> FitApplied:
    job = _job(request, job_id)
    if job.result is None:
        raise FitRouteError(f"fit job {job_id} is {job.state}: nothing to apply", 409)
    replies = []
    for s in proposal(job.result):
        r = await _send(station, "CASCADE_SET", {"name": s["name"], "value": s["value"]})
        replies.append({"name": s["name"], "value": s["value"], "ack": r.get("ack")})
    note = "CASCADE_SET is RAM only until ESPA reboots"
    return FitApplied.model_validate({"applied": replies, "persisted": False, "note": note})


@router.post("/fit/plan", summary="Run the fitting test plan: PROFILE_SET, GO, download, profile back")
async def fit_plan(station: StationDep) -> FitPlanRun:
    await _send(station, "PROFILE_SET", dict(plan.PLAN_PROFILE_PARAMS))
    for line in plan.PLAN_CASCADE:
        _, name, value = line.split()
        await _send(station, "CASCADE_SET", {"name": name, "value": float(value)})
    try:
        await station.send_command("GO", {})
        deadline = asyncio.get_running_loop().time() + PLAN_TIMEOUT_S
        while station.status_body().get("command"):
            if asyncio.get_running_loop().time() > deadline:
                raise FitRouteError(f"the test plan's mission did not end within {PLAN_TIMEOUT_S:g} s", 504)
            await asyncio.sleep(1.0)
        mission = await station.download_mission()
    finally:
        await _send(station, "PROFILE_SET", dict(plan.MATE_PROFILE_PARAMS))
        for line in plan.PLAN_RESTORE:
            _, name, value = line.split()
            await _send(station, "CASCADE_SET", {"name": name, "value": float(value)})
    restored = plan.MATE_PROFILE_PARAMS
    return FitPlanRun.model_validate(
        {"mission": mission, "profile_restored": restored, "next": plan.NEXT_STEP}
    )
