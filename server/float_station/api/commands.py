"""Commands: the table, and one typed POST route per command built from it (the /docs reference).

No ``from __future__ import annotations`` here: the route signatures use models built at runtime.
"""

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, create_model

from ..errors import UnknownCommand, answers
from ..float_profile import fields_set_by
from ..protocol import (
    COMMANDS,
    COMMANDS_BY_NAME,
    PROFILE_FIELD_COMMANDS,
    TEXT_RE,
    CommandSpec,
    describe_range,
    table_as_json,
)
from ..schemas import CommandEntry
from .deps import StationDep

router = APIRouter(tags=["commands"])


class CommandResult(BaseModel):
    command: str = Field(description="the command name")
    line: str = Field(description="the line sent to ESPB")
    ack: str | None = Field(description="the acceptance reply (ACK string, or the data that is the reply)")
    accepted: bool
    phase: str = Field(description="awaiting_ack, executing, done or failed")
    reason: str | None = None
    rejected: str | None = Field(
        None, description="the reply packet held a value no float can send (NaN, out of range): why"
    )
    elapsed_ms: int = Field(description="from writing the line to the acceptance reply")


# A command's own error answers (error_answers.py adds those every route shares: 401/403/422/...).
ERRORS = answers(
    409,
    502,
    503,
    504,
    why={
        409: "a command is awaiting its ACK or executing (the message names it; GO and the other jobs "
        "run for minutes, so a script sending while one runs gets this), a download is running, or the "
        "float refused it in its current state (ERR refused NAME ..., e.g. emergency stop latched); GO: the "
        "float's profile is not the one the station expects (the fields that differ; force_profile=true "
        "flies it); GO: the float's company number is still the placeholder EX01 (COMPANY_SET first; "
        "force_company=true flies it)",
        502: "ESPB rejected the line (ERR bad_line NAME ...) or a wrong ACK came back: not committed",
        503: "the serial link to ESPB is down (e.g. a drill holds ESPB unplugged: nothing was sent), "
        "or ESPB's queue is full (ERR bridge_busy NAME ...)",
        504: "no acceptance reply within the timeout, or ESPB could not deliver it to the float "
        "(ERR not_delivered NAME ...): failed and not committed",
    },
)


@router.get("/commands", summary="The command table (names, numbers, ACKs, parameters with ranges)")
def list_commands() -> list[CommandEntry]:
    return [CommandEntry.model_validate(c) for c in table_as_json()]


def _not_bool(value: Any) -> Any:
    # JSON true/false would otherwise pass as 1/0.
    if isinstance(value, bool):
        raise ValueError("a boolean is not a number")
    return value


def _one_of_fields(command: str) -> dict[str, Any]:
    """name=value commands (CASCADE_SET, CASCADE_TRY, CONFIG_SET): in the document, one variant per
    float-profile field the command writes, with that field's own range. The route checks the same
    (protocol._check_profile_field) and names the field and its range in its 422."""
    variants = []
    for f in fields_set_by(command).values():
        value: dict[str, Any] = {"type": "integer" if f.type == "i32" else "number"}
        value |= {"minimum": f.min, "maximum": f.max, "description": f"{f.describe_range()}: {f.effect}"}
        variants.append(
            {
                "type": "object",
                "additionalProperties": False,
                "required": ["name", "value"],
                "properties": {"name": {"const": f.name}, "value": value},
            }
        )
    return {"oneOf": variants}


def _params_model(spec: CommandSpec) -> type[BaseModel]:
    if spec.name in PROFILE_FIELD_COMMANDS:
        variants = _one_of_fields(spec.name)

        def document(schema: dict[str, Any]) -> None:
            schema.clear()
            schema.update(variants)

        config = ConfigDict(extra="forbid", allow_inf_nan=False, strict=False, json_schema_extra=document)
    else:
        config = ConfigDict(extra="forbid", allow_inf_nan=False, strict=False)
    fields: dict[str, Any] = {}
    for p in spec.params:
        if p.kind == "text" and p.choices:  # the contract's choices (CONTROLLER_SET name): an enum
            fields[p.name] = (Literal[p.choices], Field(description=describe_range(p)))  # type: ignore[valid-type]
            continue
        if p.kind == "text":
            field = Field(
                min_length=int(p.min),
                max_length=int(p.max),
                pattern=TEXT_RE.pattern,
                description=describe_range(p),
            )
            fields[p.name] = (str, field)
            continue
        base: type = float if p.kind == "f32" else int
        typ = Annotated[base, BeforeValidator(_not_bool)]  # type: ignore[valid-type]  # float or int
        fields[p.name] = (
            typ,
            Field(ge=p.min, le=p.max, description=f"{describe_range(p)}", json_schema_extra={"unit": p.unit}),
        )
    return create_model(f"{spec.name.title().replace('_', '')}Params", __config__=config, **fields)


def _add_route(spec: CommandSpec) -> None:
    params_model = _params_model(spec)
    body_model = create_model(
        f"{spec.name.title().replace('_', '')}Body",
        __config__=ConfigDict(extra="forbid"),
        params=(params_model, ...) if spec.params else (params_model, Field(default_factory=params_model)),
    )
    ack = "the data it returns" if spec.ack_is_data else spec.ack
    description = f"{spec.effect}. ESPA command {spec.number}; acceptance reply: {ack}."
    if spec.params:

        async def send(station: StationDep, body: body_model) -> CommandResult:  # type: ignore[valid-type]
            params = body.params.model_dump()  # type: ignore[attr-defined]
            return CommandResult.model_validate(await station.send_command(spec.name, params))

    elif spec.name == "GO":
        # GO checks the float's profile first (profiles/service.py): 409 naming the fields that differ.
        async def send(  # type: ignore[misc]  # one route function per command
            station: StationDep,
            body: body_model | None = None,  # type: ignore[valid-type]
            force_profile: bool = Query(
                False,
                description="fly even though the float's profile (its STATUS / CONFIG_GET hash) is not the "
                "one the station expects; without it such a GO is refused with 409 naming the fields",
            ),
            force_company: bool = Query(
                False,
                description="fly although the float's company number is the placeholder (MATE's example "
                "EX01, the factory default); without it such a GO is refused with 409 saying how to set it",
            ),
        ) -> CommandResult:
            return CommandResult.model_validate(
                await station.send_command(
                    spec.name, {}, force_profile=force_profile, force_company=force_company
                )
            )

    else:

        async def send(station: StationDep, body: body_model | None = None) -> CommandResult:  # type: ignore[valid-type,misc]
            return CommandResult.model_validate(await station.send_command(spec.name, {}))

    router.add_api_route(
        f"/commands/{spec.name}",
        send,
        methods=["POST"],
        response_model=CommandResult,
        summary=f"{spec.name}" + "".join(f" {p.name}" for p in spec.params),
        description=description,
        responses=ERRORS,
        name=f"command_{spec.name}",
    )


for _spec in COMMANDS:
    _add_route(_spec)


@router.post(
    "/commands/{name}",
    summary="Unknown command names answer 404 with the valid names",
    include_in_schema=False,  # not an operation: each command has its own route above
    responses=answers(404, why={404: "no such command (the message lists the valid names)"}),
)
async def unknown_command(name: str) -> None:
    raise UnknownCommand(f"unknown command {name!r}; valid commands: {', '.join(COMMANDS_BY_NAME)}")
