"""Commands: the table, and one typed POST route per command built from it (the /docs reference).

No ``from __future__ import annotations`` here: the route signatures use models built at runtime.
"""

from typing import Annotated, Any

from fastapi import APIRouter
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, create_model

from ..errors import UnknownCommand
from ..protocol import COMMANDS, COMMANDS_BY_NAME, TEXT_RE, CommandSpec, describe_range, table_as_json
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


ERRORS: dict[int | str, dict[str, Any]] = {
    409: {
        "description": "a command is awaiting its ACK or executing (the message names it), or the float "
        "refused it in its current state (ERR float: ..., e.g. emergency stop latched)"
    },
    422: {"description": "a parameter is missing, not a number, or out of range (named, with the range)"},
    502: {"description": "ESPB rejected the line (ERR ...) or a wrong ACK came back: not committed"},
    503: {"description": "the serial link to ESPB is down, or ESPB's queue is full (ERR busy: ...)"},
    504: {
        "description": "no acceptance reply within the timeout, or ESPB could not deliver it to the float "
        "(ERR link: ...): failed and not committed"
    },
}


@router.get("/commands", summary="The command table (names, numbers, ACKs, parameters with ranges)")
def list_commands() -> list[CommandEntry]:
    return [CommandEntry.model_validate(c) for c in table_as_json()]


def _not_bool(value: Any) -> Any:
    # JSON true/false would otherwise pass as 1/0.
    if isinstance(value, bool):
        raise ValueError("a boolean is not a number")
    return value


def _params_model(spec: CommandSpec) -> type[BaseModel]:
    fields: dict[str, Any] = {}
    for p in spec.params:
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
        typ = Annotated[base, BeforeValidator(_not_bool)]
        fields[p.name] = (
            typ,
            Field(ge=p.min, le=p.max, description=f"{describe_range(p)}", json_schema_extra={"unit": p.unit}),
        )
    return create_model(
        f"{spec.name.title().replace('_', '')}Params",
        __config__=ConfigDict(extra="forbid", allow_inf_nan=False, strict=False),
        **fields,
    )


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

    else:

        async def send(station: StationDep, body: body_model | None = None) -> CommandResult:  # type: ignore[valid-type]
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


@router.post("/commands/{name}", summary="Unknown command names answer 404 with the valid names")
async def unknown_command(name: str) -> None:
    raise UnknownCommand(f"unknown command {name!r}; valid commands: {', '.join(COMMANDS_BY_NAME)}")
