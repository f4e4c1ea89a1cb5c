"""The Simulator panel's routes: fault drills and pace on the embedded float-sim.

Included only when the station runs its embedded float-sim (app.py): with a real ESPB connected these
paths (and /missions/{id}/truth, the ground-truth overlay) answer 404. Every POST needs command rights
like any command (access.py): a watcher on another computer cannot inject a fault. Each drill is
journaled (GET /sim/drills).
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends, Path, Query, Request
from pydantic import BaseModel, ConfigDict, Field

from .. import truth
from ..errors import NoData, answers
from ..sim_control import SimControl
from ..sim_schemas import DrillAnswer, DrillRow, SimState, TruthOverlay
from .deps import StationDep

NOT_EMBEDDED = {404: "the station is not running its embedded float-sim (a real ESPB is connected)"}
router = APIRouter(prefix="/sim", tags=["simulator"], responses=answers(404, why=NOT_EMBEDDED))
missions_router = APIRouter(tags=["simulator"])
# A drill's own answers: float-sim refused it (its reason), float-sim is gone, or it did not answer.
DRILL = answers(
    422,
    503,
    504,
    why={
        422: "float-sim refused the drill (an unknown kind, a value out of its range): its reason",
        503: "float-sim is not running (restarting)",
        504: "float-sim did not answer within 3 s",
    },
)
PORT = {**DRILL, **answers(409, why={409: "the cable is already so (unplugged / plugged in)"})}
KIND = Path(pattern=r"^[a-z_]{1,32}$", description="a fault kind from GET /sim (drills[].kind)")


def get_control(station: StationDep) -> SimControl:
    control: SimControl | None = getattr(station, "sim_control", None)
    if control is None:
        raise NoData("the station is not running its embedded float-sim (a real ESPB is connected)")
    return control


ControlDep = Annotated[SimControl, Depends(get_control)]
# strict: JSON false is no number and 0 no boolean (an int still passes for a float)
_strict = ConfigDict(extra="forbid", allow_inf_nan=False, strict=True)


class FaultBody(BaseModel):
    model_config = _strict
    kind: str = Field(pattern=r"^[a-z_]{1,32}$", description="a fault kind from GET /sim (drills[].kind)")
    duration_s: float = Field(0, ge=0, le=86400, description="seconds of simulated time; 0: until ended")
    value: float | None = Field(
        None, description="for kinds that take one: its meaning and range in GET /sim"
    )


class LossBody(BaseModel):
    model_config = _strict
    rate: float = Field(ge=0, le=1, description="chance each radio attempt is lost, antenna clear")


class SpeedBody(BaseModel):
    model_config = _strict
    speed: float = Field(ge=0.1, le=100, description="simulated seconds per wall-clock second")


class UnplugBody(BaseModel):
    model_config = _strict
    keep_power: bool = Field(False, description="ESPB stays powered (a hub or battery), only the data is cut")


def _client(request: Request) -> str | None:
    return request.client.host if request.client else None


@router.get("", summary="The simulator's state: pace, radio loss, active faults, the drills it knows")
def sim_state(control: ControlDep) -> SimState:
    return SimState.model_validate(control.state())


@router.get("/drills", summary="The drill journal: every drill sent, by whom, and float-sim's answer")
def drills(
    control: ControlDep,
    after_id: int = Query(0, ge=0, le=2**63 - 1),
    limit: int = Query(200, ge=1, le=1000),
) -> list[DrillRow]:
    return [DrillRow.model_validate(d) for d in control.store.drills(after_id, limit)]


@router.post(
    "/faults",
    summary="Start a fault now (radio drop, Bar02 stuck or failing, battery sag, ...)",
    responses=DRILL,
)
async def fault(control: ControlDep, body: FaultBody, request: Request) -> DrillAnswer:
    return DrillAnswer.model_validate(
        await control.fault(body.kind, body.duration_s, body.value, _client(request))
    )


@router.post("/faults/{kind}/end", summary="End the active fault of that kind", responses=DRILL)
async def end_fault(control: ControlDep, request: Request, kind: Annotated[str, KIND]) -> DrillAnswer:
    return DrillAnswer.model_validate(await control.end_fault(kind, _client(request)))


@router.post("/loss", summary="Set the radio's random loss rate", responses=DRILL)
async def loss(control: ControlDep, body: LossBody, request: Request) -> DrillAnswer:
    return DrillAnswer.model_validate(await control.loss(body.rate, _client(request)))


@router.post("/speed", summary="Set the simulator's pace (1 = real time)", responses=DRILL)
async def speed(control: ControlDep, body: SpeedBody, request: Request) -> DrillAnswer:
    return DrillAnswer.model_validate(await control.set_speed(body.speed, _client(request)))


@router.post(
    "/serial/unplug", summary="Pull ESPB's USB cable (the station loses the serial port)", responses=PORT
)
async def unplug(control: ControlDep, request: Request, body: UnplugBody | None = None) -> DrillAnswer:
    return DrillAnswer.model_validate(
        await control.unplug((body or UnplugBody()).keep_power, _client(request))
    )


@router.post("/serial/replug", summary="Plug ESPB's USB cable in again", responses=PORT)
async def replug(control: ControlDep, request: Request) -> DrillAnswer:
    return DrillAnswer.model_validate(await control.replug(_client(request)))


@missions_router.get(
    "/missions/{mission_id:int}/truth",
    summary="float-sim's ground truth for a stored mission (the mission view's overlay)",
    responses=answers(404, why={404: "no such mission, or no embedded float-sim"}),
)
def mission_truth(station: StationDep, control: ControlDep, mission_id: int) -> TruthOverlay:
    mission = station.store.mission(mission_id) if 0 <= mission_id <= 2**63 - 1 else None
    if mission is None:
        raise NoData(f"no mission {mission_id}")
    return TruthOverlay.model_validate(
        truth.overlay(control.store, mission, station.store.records(mission_id))
    )


# With a real ESPB: the same paths answer 404 with the reason (not the dashboard's static files' 405).
absent_router = APIRouter(include_in_schema=False)
NOT_SIMULATED = (
    "no simulator here: the station is connected to a real ESPB (drills and ground truth exist only "
    "on its embedded float-sim)"
)


@absent_router.api_route("/sim", methods=["GET", "POST"])
@absent_router.api_route("/sim/{rest:path}", methods=["GET", "POST"])
@absent_router.api_route("/missions/{mission_id:int}/truth", methods=["GET"])
def not_simulated() -> None:
    raise NoData(NOT_SIMULATED)


def publish_drills(doc: dict[str, Any], control: SimControl | None) -> None:
    """The fault kinds and each one's value range in the document, from the drill list the running
    float-sim printed (its ready line; the panel is built from the same list): a body the document
    calls valid is one float-sim accepts. Without an embedded float-sim the document keeps the
    pattern (and these routes answer 404)."""
    drills = [d for d in (control.sim.ready.get("drills", []) if control is not None else []) if "kind" in d]
    schemas = doc.get("components", {}).get("schemas", {})
    if not drills or "FaultBody" not in schemas:
        return
    body = schemas["FaultBody"]
    props = body.get("properties", {})
    variants = []
    for d in drills:
        rule = d.get("value")
        value: dict[str, Any] = {"type": "null", "description": f"{d['kind']} takes no value"}
        if isinstance(rule, dict):
            number = {"type": "number", "minimum": rule["min"], "maximum": rule["max"]}
            value = {"anyOf": [number, {"type": "null"}], "description": str(rule.get("meaning", ""))}
        variants.append(
            {
                "type": "object",
                "title": d["kind"],
                "properties": {
                    "kind": {"type": "string", "const": d["kind"]},
                    "duration_s": props.get("duration_s", {}),
                    "value": value,
                },
                "required": ["kind"],
                "additionalProperties": False,
            }
        )
    schemas["FaultBody"] = {
        "title": "FaultBody",
        "description": "a fault float-sim knows (GET /sim drills[]), with its value's range",
        "oneOf": variants,
    }
    end = doc.get("paths", {}).get("/api/v1/sim/faults/{kind}/end", {}).get("post", {})
    for param in end.get("parameters", []):
        if param.get("name") == "kind":
            param["schema"] = {"type": "string", "enum": [d["kind"] for d in drills]}
