"""The WebSocket events: one pydantic model per ``type``, and their union discriminated by ``type``.

The station publishes these (Hub, /api/v1/ws); GET /api/v1/events.schema.json serves the union as JSON
Schema, and docs/events.schema.json is that document as committed: a test keeps the two equal, and the
dashboard's unit tests (web/test/events.test.js) check store.js handles what it says.
`python -m float_station.events` prints it.
"""

from __future__ import annotations

import dataclasses
import json
import typing
from typing import Annotated, Any, Literal, Union

from pydantic import Discriminator, Field, Tag, TypeAdapter, create_model

from .schemas import (
    AutoDownloadState,
    Bridge,
    ClockSync,
    Command,
    Consistency,
    DownloadProgress,
    FloatJob,
    HeldDownload,
    LogFetchProgress,
    MissionSummary,
    Packet,
    Releases,
    Serial,
    Shape,
    Simulator,
    Verdict,
)
from .signals import _BASE_FIELDS, SIGNALS, SignalLine
from .sim_schemas import SimState


class Event(Shape):
    ts: float = Field(description="station clock (unix s) when it happened; set on publishing if absent")


class Snapshot(Event):
    """First on every connection: the whole status (as GET /api/v1/status)."""

    type: Literal["snapshot"]
    bridge: Bridge | None
    serial: Serial
    command: Command | None
    last_command: Command | None
    float_idle: str | None
    consistency: Consistency
    float_job: FloatJob | None
    download: DownloadProgress | None
    held_download: HeldDownload | None
    log_fetch: LogFetchProgress | None = None
    clock_sync: ClockSync
    simulator: Simulator | None
    auto_download: AutoDownloadState
    releases: Releases


class StatusEvent(Event):
    """ESPB answered STATUS; ``releases``: the station's check of the contract hashes it carried."""

    type: Literal["status"]
    bridge: Bridge
    releases: Releases


class LineEvent(Event):
    """One serial line, received (rx) or written (tx); journaled before this is sent."""

    type: Literal["line"]
    direction: Literal["rx", "tx"]
    text: str


class IdleEvent(Event):
    type: Literal["idle"]
    text: str = Field(description="FLOAT_IDLE or FLOAT_IDLE_W_DATA")
    has_data: bool


class PacketEvent(Event):
    """A JSON packet from the float: live, a command's reply, or a replayed record."""

    type: Literal["packet"]
    kind: str = Field(description="predescent, judge, event, profile, cascade_params, ...")
    packet: Packet
    text: str


class RecordEvent(Event):
    """A replayed record kept by the download in progress."""

    type: Literal["record"]
    seq: int = Field(description="its place in the download")
    packet: Packet
    utc_ms: int | None


class StopDataEvent(Event):
    type: Literal["stop_data"]


class DownloadEvent(DownloadProgress):
    """A download's progress changed (a record, DATA_TOTAL) or it ended (stored, incomplete, ...)."""

    type: Literal["download"]
    ts: float


class LogFetchEvent(LogFetchProgress):
    """A flash-log fetch (LOG_FETCH) progressed or ended: stored (complete) or incomplete."""

    type: Literal["log_fetch"]
    ts: float


class VerdictEvent(Event):
    """The station's verdict on the records of the download so far (the judges' view)."""

    type: Literal["verdict"]
    provisional: bool
    verdict: Verdict


class MissionEvent(Event):
    """A download was stored as a mission."""

    type: Literal["mission"]
    mission: MissionSummary
    duplicate: bool


class ErrorEvent(Event):
    """An ERR line: ``ERR <result> <subject> <detail>`` (contract ``errors``)."""

    type: Literal["error"]
    text: str = Field(description="ESPB's ERR line")
    result: str | None = Field(
        None,
        description="bad_line, bridge_busy, not_delivered or refused (None: a line outside the grammar)",
    )
    command: str | None = Field(description="the command it is about (None: it names none)")


class RejectedEvent(Event):
    """A line the station rejected (a NaN, a value out of range); it is journaled with the reason."""

    type: Literal["rejected"]
    text: str
    reason: str


class LogEvent(Event):
    """A log line of the float or ESPB (``# ...``), or the station's own (``# station: ...``)."""

    type: Literal["log"]
    text: str
    known: bool = Field(description="a line the station knows the meaning of")


class AckEvent(Event):
    """A command was accepted (its ACK, or the data that is its reply); or an ACK nobody waited for."""

    type: Literal["ack"]
    command: str | None
    ack: str
    rejected: str | None = Field(None, description="the reply packet was rejected: why")
    unsolicited: bool = Field(False, description="no command of this station was awaiting it")


class CommandEvent(Event):
    """A command of the station's cycle changed phase."""

    type: Literal["command"]
    command: str
    phase: Literal["awaiting_ack", "executing", "done", "failed"]
    reason: str | None = None


class ConsistencyEvent(Consistency, Event):
    type: Literal["consistency"]


class SerialEvent(Serial, Event):
    """The serial link to ESPB came up or went down."""

    type: Literal["serial"]


class NoticeEvent(Event):
    """Told once to a client that writes to the WebSocket: it only sends events."""

    type: Literal["notice"]
    text: str


class SimEvent(Event):
    """A drill or pace change on the embedded float-sim (Simulator panel)."""

    type: Literal["sim"]
    sim: SimState
    text: str | None = None


class AutoDownloadEvent(AutoDownloadState, Event):
    """The automatic download changed state: armed by a mission, downloading, done, gave up, switched."""

    type: Literal["auto_download"]


def _signal_event(sig: str, line: type[SignalLine]) -> Any:
    """The event of one signal type, its fields those of its parser's dataclass (signals.py)."""
    hints = typing.get_type_hints(line)
    typed = {f.name: (hints[f.name], ...) for f in dataclasses.fields(line) if f.name not in _BASE_FIELDS}
    model = create_model(  # type: ignore[call-overload]
        f"{line.__name__}Event",
        __base__=Event,
        __doc__=line.__doc__,
        type=(Literal["signal"], ...),
        sig=(Literal[sig], ...),
        **typed,
    )
    return Annotated[model, Tag(sig)]


class UnknownSignalEvent(Event):
    """A grammatical signal of a type this station does not know (a newer float): shown, not acted on."""

    type: Literal["signal"]
    sig: str
    fields: dict[str, str]


def _signal_kind(raw: Any) -> str:
    sig = raw.get("sig") if isinstance(raw, dict) else getattr(raw, "sig", None)
    return sig if sig in SIGNALS else "unknown"


# A machine signal (SIG <type> key=value ...): one model per signal type, told apart by ``sig``.
# (mypy cannot read a Union built at import time from the parser's table: hence its ignores.)
SignalEvent = Annotated[  # type: ignore[valid-type]
    Union[  # noqa: UP007 (a tuple of types, built from the parser's table)
        tuple(_signal_event(sig, line) for sig, (line, _) in SIGNALS.items())
        + (Annotated[UnknownSignalEvent, Tag("unknown")],)
    ],
    Discriminator(_signal_kind),
]

AnyEvent = Annotated[
    Snapshot
    | StatusEvent
    | LineEvent
    | IdleEvent
    | PacketEvent
    | RecordEvent
    | StopDataEvent
    | DownloadEvent
    | LogFetchEvent
    | VerdictEvent
    | MissionEvent
    | ErrorEvent
    | RejectedEvent
    | LogEvent
    | AckEvent
    | CommandEvent
    | ConsistencyEvent
    | SerialEvent
    | NoticeEvent
    | SimEvent
    | AutoDownloadEvent
    | SignalEvent,  # type: ignore[valid-type]
    Field(discriminator="type"),
]

EVENTS: TypeAdapter[Any] = TypeAdapter(AnyEvent)


def schema() -> dict[str, Any]:
    """The JSON Schema of every event (a oneOf discriminated by ``type``)."""
    doc = EVENTS.json_schema(by_alias=True)
    # The signal types sit one level down (told apart by "sig"): named, so each mapping is a reference.
    mapping = doc["discriminator"]["mapping"]
    doc["$defs"]["SignalEvent"] = {"oneOf": mapping["signal"]["oneOf"], "description": "SIG <type> key=value"}
    mapping["signal"] = "#/$defs/SignalEvent"
    doc["oneOf"] = [d for d in doc["oneOf"] if "oneOf" not in d] + [{"$ref": "#/$defs/SignalEvent"}]
    doc["title"] = "Float Station WebSocket events"
    doc["$comment"] = "Made by `python -m float_station.events`; served at GET /api/v1/events.schema.json"
    return doc


def event_types() -> list[str]:
    """Every ``type`` an event may have."""
    return sorted(schema()["discriminator"]["mapping"])


if __name__ == "__main__":
    print(json.dumps(schema(), indent=2, sort_keys=True))
