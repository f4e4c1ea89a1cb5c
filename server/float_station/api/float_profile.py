"""The float's profile (issue 21): read it (CONFIG_GET), compare the team's file with it, apply the
file (one confirmed action), factory reset (confirmed), export, and the venue presets.

POSTs need command rights like every command; a GET never writes to ESPB (``POST /float/read`` sends
CONFIG_GET; ``?refresh=true`` on a GET answers 405 naming it, like ``GET /status?refresh=true``). Bodies
are the team's file as JSON, read by the station's own parser (profiles/document.py) so a refusal names
the field and what is valid.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import Response

from .. import access
from ..error_answers import CONFIRM_FLAG
from ..errors import Refused, StationError, answers
from ..power import figures as power_figures
from ..profiles import document, venues
from ..profiles.models import (
    FloatAdopted,
    FloatApplied,
    FloatDiff,
    FloatReset,
    FloatState,
    ProfileFields,
    ProfileFile,
)
from ..profiles.schema import FIELDS, VERSION, ProfileError, ProfileField, describe
from ..profiles.service import ProfileRefused
from ..protocol import TEXT_RE
from ..station import Station
from .deps import StationDep

router = APIRouter(tags=["float profile"])

# What a route that talks to the float (CONFIG_GET, the setters, CONFIG_RESET) can answer besides the
# errors every route shares (error_answers.py).
TALKS_TO_FLOAT = answers(
    409,
    502,
    503,
    504,
    why={
        409: "a command is in flight or the float refused a setter (ERR refused NAME ...); nothing more "
        "was sent",
        502: "ESPB rejected a line or a wrong ACK came back",
        503: "the serial link to ESPB is down (nothing was sent)",
        504: "the float did not answer in time (e.g. under water)",
    },
)


def _field_schema(f: ProfileField) -> dict[str, Any]:
    if f.type == "text":
        s: dict[str, Any] = {"type": "string", "minLength": int(f.min), "maxLength": int(f.max)}
        if f.choices:
            s["enum"] = list(f.choices)
        else:
            s["pattern"] = TEXT_RE.pattern
    else:
        s = {"type": "integer" if f.type == "i32" else "number", "minimum": f.min, "maximum": f.max}
    return {**s, "description": f"{describe(f)}: {f.effect}"}


# The file's shape in the document, from the contract's field table: every field with its type and
# range. What no schema states is checked too and answered 422 naming it: the profile's own rules
# across fields (the shallow band above the deep band, u_min below u_max).
FILE_SCHEMA: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["format", "version", "fields"],
    "properties": {
        "format": {"const": document.FORMAT},
        "version": {"const": VERSION},
        "hash": {"type": ["string", "null"], "maxLength": document.MAX_NOTE},
        "venue": {"type": ["string", "null"], "maxLength": document.MAX_NOTE},
        "comment": {"type": ["string", "null"], "maxLength": document.MAX_NOTE},
        "fields": {
            "type": "object",
            "additionalProperties": False,
            "description": "field name -> value; a field left out has the contract's default",
            "properties": {f.name: _field_schema(f) for f in FIELDS},
        },
    },
}

FILE_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {
                "schema": {
                    **FILE_SCHEMA,
                    "description": f'a float-profile file: {{"format": "{document.FORMAT}", '
                    f'"version": {VERSION}, ' + '"fields": {name: value, ...}} '
                    "(GET /api/v1/float/fields lists the fields and ranges)",
                }
            }
        },
    }
}


class ConfirmNeeded(StationError):
    status_code = 400


def _need_command_rights(request: Request, what: str) -> None:
    why = access.refusal(
        request.app.state.station.settings,
        request.method,
        request.url.path,
        request.client.host if request.client else None,
        {k.lower(): v for k, v in request.headers.items()},
        request.app.state.token_guard,
        commands=True,
        arrived_on=(request.scope.get("server") or (None,))[0],
    )
    if why is not None:
        raise Refused(f"{what} needs command rights: {why[1]}", why[0])


async def _file(request: Request) -> document.Profile:
    try:
        return document.parse(await request.body())
    except ProfileError as exc:
        raise ProfileRefused(f"float profile refused, nothing changed: {exc}", field=exc.field) from exc


@router.get("/float/fields", summary="The profile's fields: name, type, range, default, group, how it is set")
def fields() -> ProfileFields:
    return ProfileFields.model_validate(
        {
            "format": document.FORMAT,
            "version": VERSION,
            "fields": [
                {
                    "name": f.name,
                    "type": f.type,
                    "unit": f.unit,
                    "min": f.min,
                    "max": f.max,
                    "default": f.default,
                    "group": f.group,
                    "set_by": f.set_by,
                    "effect": f.effect,
                    "valid": describe(f),
                }
                for f in FIELDS
            ],
            "venues": venues.venues_json(),
        }
    )


class UseReadPost(StationError):
    status_code = 405
    reason = "use_post"

    def __init__(self, route: str) -> None:
        super().__init__(
            f"GET {route} never writes to ESPB: send POST /api/v1/float/read (command rights) to ask the "
            f"float for its profile now (CONFIG_GET); GET {route} answers from the station's last copy"
        )


def _refresh_query(route: str) -> Any:
    return Query(
        False,
        description=f"no longer accepted on GET {route} (a GET never writes to ESPB): "
        "use POST /api/v1/float/read",
        json_schema_extra={"enum": [False]},
        deprecated=True,
    )


REFRESH_IS_POST = answers(
    405, why={405: "refresh=true: a GET never writes to ESPB; POST /api/v1/float/read instead"}
)


@router.get(
    "/float",
    summary="The float's profile (the last CONFIG_GET), the one the station expects, and their differences",
    responses=REFRESH_IS_POST,
)
async def get_float(station: StationDep, refresh: bool = _refresh_query("/api/v1/float")) -> FloatState:
    # A GET never writes to ESPB (a cross-site <img> from the team's browser could otherwise make the
    # station send CONFIG_GET): POST /api/v1/float/read asks the float now. A script still sending the
    # old ?refresh=true is told so, instead of silently getting the old copy as if it were fresh.
    if refresh:
        raise UseReadPost("/api/v1/float")
    return FloatState.model_validate(station.float_profiles.state())


@router.post(
    "/float/read",
    summary="Ask the float for its profile now (CONFIG_GET) and answer as GET /api/v1/float does",
    responses=TALKS_TO_FLOAT,
)
async def read_float(station: StationDep) -> FloatState:
    await station.float_profiles.read()
    return FloatState.model_validate(station.float_profiles.state())


@router.post(
    "/float/diff",
    summary="Compare a profile file with the float's profile (read now with CONFIG_GET)",
    openapi_extra=FILE_BODY,
    responses=TALKS_TO_FLOAT,
)
async def diff(station: StationDep, request: Request) -> FloatDiff:
    target = await _file(request)
    report = await station.float_profiles.read()
    return FloatDiff.model_validate(_diff_body(station, target, report.values, report.hash))


def _diff_body(
    station: Station, target: document.Profile, have: dict[str, Any], have_hash: str
) -> dict[str, Any]:
    cmds = station.float_profiles.plan(target, have)
    return {
        "float_hash": have_hash,
        "file_hash": target.hash,
        "same": have_hash == target.hash,
        "differences": document.differences(have, target.values),
        "commands": [{"command": n, "params": p} for n, p in cmds],
        "stale_file_hash": target.stated_hash is not None and target.stated_hash != target.hash,
    }


@router.post(
    "/float/apply",
    summary="Apply a profile file: the commands that differ, CONFIG_GET verifies the hash (confirm=true)",
    openapi_extra=FILE_BODY,
    responses=TALKS_TO_FLOAT,
)
async def apply(
    station: StationDep,
    request: Request,
    confirm: bool = Query(
        False,
        description="required: apply changes the float's stored profile",
        json_schema_extra=CONFIRM_FLAG,
    ),
) -> FloatApplied:
    target = await _file(request)
    if not confirm:
        raise ConfirmNeeded(
            "apply changes the float's stored profile: send it again with confirm=true "
            "(POST /api/v1/float/diff shows the commands it would send)"
        )
    return FloatApplied.model_validate(await station.float_profiles.apply(target))


@router.post(
    "/float/reset",
    summary="Factory reset: CONFIG_RESET, every field back to its default (confirm=true)",
    responses=TALKS_TO_FLOAT,
)
async def reset(
    station: StationDep,
    confirm: bool = Query(
        False,
        description="required: every field of the float's profile goes back to its default",
        json_schema_extra=CONFIRM_FLAG,
    ),
) -> FloatReset:
    if not confirm:
        raise ConfirmNeeded(
            "factory reset puts every field of the float's stored profile back to its default: "
            "send it again with confirm=true"
        )
    return FloatReset.model_validate(await station.float_profiles.factory_reset())


@router.post(
    "/float/adopt",
    summary="Read the float's profile (CONFIG_GET) and make it the one the station expects (after tuning)",
    responses=TALKS_TO_FLOAT,
)
async def adopt(station: StationDep) -> FloatAdopted:
    after = await station.float_profiles.adopt_float("adopted from the float")
    return FloatAdopted.model_validate({"float": after.as_json(), "expected": not after.experiment})


@router.get(
    "/float/export",
    summary="The float's profile as a file (the last CONFIG_GET; POST /api/v1/float/read reads it now)",
    response_class=Response,
    responses={
        200: {"model": ProfileFile, "description": "a float-profile file"},
        **answers(404, why={404: "no copy of the float's profile yet: POST /api/v1/float/read first"}),
        **REFRESH_IS_POST,
    },
)
async def export(station: StationDep, refresh: bool = _refresh_query("/api/v1/float/export")) -> Response:
    if refresh:
        raise UseReadPost("/api/v1/float/export")
    svc = station.float_profiles
    if svc.float is None:  # a GET never sends CONFIG_GET itself
        raise _NoCopy()
    assert svc.float is not None
    profile = svc.float.profile
    expected, _ = svc.expected()
    if expected is not None and expected.hash == profile.hash:  # the team's notes travel with its profile
        profile = document.Profile(profile.values, venue=expected.venue, comment=expected.comment)
    # DOC-004's figures travel with the float they were measured on (power.py); none before a run.
    latest = power_figures(station.store, 1)["latest"]
    if latest is not None:
        profile = document.Profile(profile.values, venue=profile.venue, comment=profile.comment, power=latest)
    return _file_response(document.dumps(profile), f"float-profile-{svc.float.hash}.json")


@router.get(
    "/float/expected",
    summary="The profile the station expects the float to fly, as a file (404: none yet)",
    response_class=Response,
    responses={
        200: {"model": ProfileFile, "description": "a float-profile file"},
        **answers(404, why={404: "the station expects no profile yet, or its file cannot be read"}),
    },
)
def expected(station: StationDep) -> Response:
    profile, error = station.float_profiles.expected()
    if profile is None:
        raise _NoExpected(error)
    return _file_response(document.dumps(profile), "float-profile-expected.json")


class _NoCopy(StationError):
    status_code = 404

    def __init__(self) -> None:
        super().__init__(
            "the station holds no copy of the float's profile yet: POST /api/v1/float/read asks the float "
            "(CONFIG_GET), then export it"
        )


class _NoExpected(StationError):
    status_code = 404

    def __init__(self, error: str | None) -> None:
        super().__init__(
            f"the station's expected profile cannot be read: {error}"
            if error
            else "the station expects no profile yet: apply the team's file or serve --float-profile FILE"
        )


@router.post(
    "/float/venue",
    summary="A profile file with a venue preset applied (nothing is sent)",
    openapi_extra=FILE_BODY,
    response_class=Response,
    responses={200: {"model": ProfileFile, "description": "the file with the venue's water and targets"}},
)
async def venue(
    request: Request,
    venue: str = Query(description="fresh (a regional pool) or world (World Championship salt water)"),
    temperature_c: float | None = Query(None, description="fresh: the pool's temperature, 0..40 C"),
    sg: float | None = Query(None, description="world: specific gravity, 1..1.05 (default 1.025)"),
    deep_bottom_m: float | None = Query(None, description="regional deep target (float bottom)"),
    shallow_top_m: float | None = Query(None, description="regional shallow target (float top)"),
    tolerance_m: float | None = Query(None, description="regional band half-width"),
) -> Response:
    target = await _file(request)
    try:
        out = venues.apply_venue(
            target,
            venue,
            temperature_c=temperature_c,
            sg=sg,
            deep_bottom_m=deep_bottom_m,
            shallow_top_m=shallow_top_m,
            tolerance_m=tolerance_m,
        )
    except ProfileError as exc:
        raise ProfileRefused(f"venue preset refused: {exc}", field=exc.field) from exc
    return _file_response(document.dumps(out), "float-profile.json")


def _file_response(text: str, filename: str) -> Response:
    return Response(
        text,
        media_type="application/json",
        headers={"Content-Disposition": f'attachment; filename="{filename}"'},
    )
