"""ESPB's USB line grammar: the command table and lines <-> typed events.

Over 400 lines: one parser for every kind of line ESPB prints (replies, packets, STATUS, data
totals, errors, logs), each line type beside the rule that recognises it; signals are in signals.py.

The table, reply strings and STATUS states come from the contract (contract/float_contract.json, as
contract_gen.py); tests/integration/test_protocol_table.py checks that the firmware's
(``float-sim --print-protocol``), this one and the dashboard's (web/src/contract.js) agree.
"""

from __future__ import annotations

import json
import math
import re
import struct
from dataclasses import dataclass, field
from typing import Any, Literal

from . import contract_gen as contract
from .float_profile import fields_set_by

ParamKind = Literal["f32", "i32", "u16", "u64", "text"]
# Text parameters: one token ESPB can carry. Anchored for the schema (Pydantic and OpenAPI search with
# a pattern, they do not match it whole); Python still uses fullmatch (``$`` allows a final newline).
TEXT_RE = re.compile(r"^[A-Za-z0-9_-]+$")

_R = contract.REPLIES
FLOAT_IDLE: str = _R["float_idle"]
FLOAT_IDLE_W_DATA: str = _R["float_idle_w_data"]
STOP_DATA: str = _R["stop_data"]
# The first line of a replay (kDataTotal): DATA_TOTAL <records> <bytes>, what the replay will send.
DATA_TOTAL: str = _R["data_total"]
_DATA_TOTAL_RE = re.compile(rf"^{DATA_TOTAL} (\d{{1,10}}) (\d{{1,10}})$")
ERR_PREFIX: str = _R["err_prefix"]
# The record kinds the station acts on (contract "records"): MATE judges only the judge packets.
RECORD_KINDS: dict[str, str] = contract.RECORD_KINDS
JUDGE_KIND, PRE_DESCENT_KIND = "judge", "pre_descent"
if not {JUDGE_KIND, PRE_DESCENT_KIND} <= RECORD_KINDS.keys():  # a renamed kind fails here, at import
    raise RuntimeError(f"the contract's record kinds {sorted(RECORD_KINDS)} lack judge or pre_descent")
LOG_PREFIX: str = _R["log_prefix"]
STATUS_REQUEST: str = _R["status_request"]
MAX_LINE: int = _R["max_line_len"]  # ESPB's USB line limit (characters, without the newline)
# Pseudo-ACKs of the commands whose reply is data (never seen on the wire).
ACK_IS_DATA: str = _R["ack_is_data"]
ACK_IS_LIVE_PACKET: str = _R["ack_is_live_packet"]


@dataclass(frozen=True)
class ParamSpec:
    name: str
    kind: ParamKind
    min: float
    max: float
    unit: str = ""
    choices: tuple[str, ...] = ()  # text only: the values the float accepts (empty: any valid token)
    slot: int = 0  # index into the frame payload's array of its kind


@dataclass(frozen=True)
class CommandSpec:
    name: str
    number: int
    ack: str
    params: tuple[ParamSpec, ...] = ()
    effect: str = ""
    group: str = ""  # the dashboard panel's section: Mission, Tuning, Bench or Maintenance
    confirm: str = ""  # what a person must agree to before it is sent ("" = no confirmation)
    # Behaviour (the contract's command_fields): how ESPA answers and runs it.
    reply: str = "ack"  # ack | data | live_packet
    runs: str = "instant"  # instant | job | stop
    job: str = ""  # the job it runs as (runs == "job")
    motion: bool = False  # moves the float
    precondition: str = "none"

    @property
    def ack_is_data(self) -> bool:
        return self.reply != "ack"


def _command(c: dict[str, Any]) -> CommandSpec:
    params = tuple(
        ParamSpec(
            p["name"], p["type"], float(p["min"]), float(p["max"]), p["unit"], tuple(p["choices"]), p["slot"]
        )
        for p in c["params"]
    )
    return CommandSpec(
        c["name"],
        c["number"],
        c["ack"],
        params,
        c["effect"],
        group=c["group"],
        confirm=c["confirm"],
        reply=c["reply"],
        runs=c["runs"],
        job=c["job"],
        motion=c["motion"],
        precondition=c["precondition"],
    )


COMMANDS: tuple[CommandSpec, ...] = tuple(_command(c) for c in contract.COMMANDS)
# The commands whose reply is data packets then STOP_DATA (the cycle's view of their reply).
DATA_COMMANDS = frozenset(c.name for c in COMMANDS if c.reply == "data")
# The mission's download: LISTENING (the whole log) and LISTENING_FROM (resume from a record seq).
# LOG_FETCH (the whole flash log for the fit, log_fetch.py) is a data reply but no mission download.
DOWNLOAD_COMMANDS = frozenset(c.name for c in COMMANDS if c.reply == "data" and c.job == "replay")
COMMANDS_BY_NAME: dict[str, CommandSpec] = {c.name: c for c in COMMANDS}
ACKS: dict[str, CommandSpec] = {c.ack: c for c in COMMANDS if not c.ack_is_data}


class ParamError(ValueError):
    """A command parameter is missing, of the wrong type, or out of range."""

    def __init__(self, command: str, param: str, message: str) -> None:
        super().__init__(message)
        self.command = command
        self.param = param


def describe_range(p: ParamSpec) -> str:
    def fmt(v: float) -> str:
        return str(int(v)) if p.kind != "f32" or float(v).is_integer() else f"{v:g}"

    if p.kind == "text" and p.choices:
        return "one of " + ", ".join(p.choices)
    if p.kind == "text":
        return f"text of {int(p.min)}..{int(p.max)} characters from A-Z a-z 0-9 _ -"
    kind = "a number" if p.kind == "f32" else "an integer"
    unit = f" {p.unit}" if p.unit else ""
    return f"{kind} in [{fmt(p.min)}, {fmt(p.max)}]{unit}"


def _check_value(spec: CommandSpec, p: ParamSpec, value: Any) -> float | int:
    bad = ParamError(spec.name, p.name, f"{spec.name}: parameter {p.name} must be {describe_range(p)}")
    if p.kind == "text":
        if not isinstance(value, str) or not (p.min <= len(value) <= p.max) or not TEXT_RE.fullmatch(value):
            raise ParamError(spec.name, p.name, f"{bad}; got {value!r}")
        if p.choices and value not in p.choices:
            raise ParamError(spec.name, p.name, f"{bad}; got {value!r}")
        return value  # type: ignore[return-value]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParamError(spec.name, p.name, f"{bad}; got {value!r}")
    if p.kind == "f32":
        if not math.isfinite(value):
            raise ParamError(spec.name, p.name, f"{bad}; got {value!r}")
    elif isinstance(value, float):
        if not value.is_integer():
            raise ParamError(spec.name, p.name, f"{bad}; got {value!r}")
        value = int(value)
    if not (p.min <= value <= p.max):
        raise ParamError(spec.name, p.name, f"{bad}; got {value!r}")
    return value


def _format_value(p: ParamSpec, value: float | int | str) -> str:
    if p.kind == "text":
        return str(value)
    if p.kind == "f32":
        return f32_text(float(value))
    return str(int(value))


def _f32(v: float) -> float:
    return struct.unpack("<f", struct.pack("<f", v))[0]


def f32_text(v: float) -> str:
    """The shortest decimal that ESPB's strtof reads back as the same float32 (ESPA stores f32), so
    lines stay short and the value arrives exactly as the float will hold it."""
    target = _f32(v)
    for digits in range(1, 10):
        shortest = float(f"{target:.{digits}g}")
        if _f32(shortest) == target:
            text = repr(shortest)  # plain notation where Python would use it: 30.0, 0.81373066
            return text[:-2] if text.endswith(".0") else text
    return f"{target:.9g}"


# The commands that write one float-profile field by name: the name must be one they write and the value
# inside that field's own range (the contract's float_profile), before anything reaches the radio.
PROFILE_FIELD_COMMANDS = ("CASCADE_SET", "CASCADE_TRY", "CONFIG_SET")


def _check_profile_field(spec: CommandSpec, params: dict[str, Any]) -> None:
    if spec.name not in PROFILE_FIELD_COMMANDS:
        return
    fields = fields_set_by(spec.name)
    name = params["name"]
    if name not in fields:
        raise ParamError(
            spec.name,
            "name",
            f"{spec.name}: {name!r} is not a field it sets; valid: {', '.join(fields)}",
        )
    why = fields[name].check(params["value"])
    if why is not None:
        raise ParamError(spec.name, "value", f"{spec.name}: {why}")


def command_line(spec: CommandSpec, params: dict[str, Any] | None) -> str:
    """Validate ``params`` against the table and build the USB line, e.g. ``SYRINGE_SET 0.5 10.0``."""
    params = dict(params or {})
    unknown = sorted(set(params) - {p.name for p in spec.params})
    if unknown:
        valid = ", ".join(p.name for p in spec.params) or "none"
        raise ParamError(
            spec.name, unknown[0], f"{spec.name}: unknown parameter {unknown[0]} (valid parameters: {valid})"
        )
    tokens = [spec.name]
    for p in spec.params:
        if p.name not in params:
            raise ParamError(
                spec.name,
                p.name,
                f"{spec.name}: parameter {p.name} is missing; it must be {describe_range(p)}",
            )
        tokens.append(_format_value(p, _check_value(spec, p, params[p.name])))
    _check_profile_field(spec, params)
    line = " ".join(tokens)
    if len(line) > MAX_LINE:
        raise ParamError(
            spec.name,
            spec.params[-1].name if spec.params else "",
            f"{spec.name}: the line would be {len(line)} characters, ESPB takes at most {MAX_LINE}; "
            "use fewer significant digits",
        )
    return line


# ---- lines -> typed events ------------------------------------------------------------------------

BRIDGE_STATES: dict[str, int | None] = dict(contract.STATUS["states"])

_S = contract.STATUS
_STATUS_RE = re.compile(
    rf"^(?P<state>[A-Z_]+) \| (?P<am>{'|'.join(_S['auto_mode_states'])})"
    rf" \| (?P<conn>{'|'.join(_S['conn_states'])})"
    rf" \| BATTERY: (?P<batt>\d+) \| RSSI: (?P<rssi>-?\d+)(?P<hil>{re.escape(_S['hil_suffix'])})?"
    rf"(?:{re.escape(_S['cfg_suffix'])}(?P<cfg>[0-9a-f]{{8}}))?"
    rf"(?:{re.escape(_S['current_suffix'])}(?P<ma>-?\d{{1,6}}))?"
    rf"(?:{re.escape(_S['contract_suffix'])}(?P<cb>[0-9a-f]{{8}})(?:/(?P<cf>[0-9a-f]{{8}}))?)?$"
)


@dataclass(frozen=True)
class BridgeStatus:
    """ESPB's cached five-field STATUS reply; ``| HIL`` appended while the float runs in HIL mode
    (its depth is simulated: firmware kFlagSimulated), then ``| CFG <8 hex>``: the hash of the float
    profile ESPA flies (float_profile.py), then ``| CURRENT: <mA>``: the float's current draw (INA219,
    docs/power.md), then ``| CONTRACT <bridge>[/<float>]``: the contract hashes ESPB and ESPA were
    built from (releases.py); each None from an ESPB or ESPA that does not send it (an older release)."""

    state: str
    state_number: int | None
    auto_mode: bool
    link: str  # CONN_OK or CONN_LOST
    battery_mv: int
    rssi_dbm: int
    line: str
    received_at: float
    hil: bool = False
    config_hash: str | None = None
    current_ma: int | None = None
    bridge_contract: str | None = None
    float_contract: str | None = None

    @property
    def idle(self) -> bool:
        return self.state in ("CONNECTED", "CONNECTED_W_DATA")

    def as_dict(self) -> dict[str, Any]:
        return {
            "state": self.state,
            "state_number": self.state_number,
            "auto_mode": self.auto_mode,
            "link": self.link,
            "battery_mv": self.battery_mv,
            "rssi_dbm": self.rssi_dbm,
            "line": self.line,
            "received_at": self.received_at,
            "hil": self.hil,
            "config_hash": self.config_hash,
            "bridge_contract": self.bridge_contract,
            "float_contract": self.float_contract,
            "current_ma": self.current_ma,
        }


@dataclass(frozen=True)
class Line:
    """Base of every event parsed from one received line."""

    text: str
    ts: float


@dataclass(frozen=True)
class StatusLine(Line):
    status: BridgeStatus = field(default=None)  # type: ignore[assignment]


@dataclass(frozen=True)
class IdleLine(Line):
    has_data: bool = False


@dataclass(frozen=True)
class AckLine(Line):
    command: str = ""


@dataclass(frozen=True)
class PacketLine(Line):
    """A JSON packet from ESPA: a live snapshot, the pre-descent packet or a stored record."""

    packet: dict[str, Any] = field(default_factory=dict)

    @property
    def kind(self) -> str:
        """``live``, ``predescent``, ``record`` (a flash-log row) or the packet's own ``type``."""
        p = self.packet
        typ = str(p.get("type", ""))
        phase = str(p.get("phase", ""))
        if typ == "live" or phase == "live":
            return "live"
        if is_predescent(p):
            return "predescent"
        return typ or "record"


def is_predescent(p: dict[str, Any]) -> bool:
    """The pre-descent packet: sent live at GO ("type"), replayed from the log ("kind"), or the seed's
    ("phase": "deployed")."""
    return (
        p.get("type") == PRE_DESCENT_KIND or p.get("kind") == PRE_DESCENT_KIND or p.get("phase") == "deployed"
    )


@dataclass(frozen=True)
class StopDataLine(Line):
    pass


@dataclass(frozen=True)
class DataTotalLine(Line):
    """A replay's announced total: its record packets and their bytes on USB (line endings included)."""

    records: int = 0
    bytes: int = 0


@dataclass(frozen=True)
class ErrorLine(Line):
    """An ``ERR <result> <subject> <detail>`` line (contract ``errors``, parse_error): ``result`` one of
    ERROR_RESULTS (None for a line outside the grammar), ``command`` the command (or STATUS) it is
    about (None: it names none), ``detail`` the sentence for a person."""

    result: str | None = None
    command: str | None = None
    detail: str = ""


@dataclass(frozen=True)
class RejectedLine(Line):
    """A line in ESPB's grammar carrying a value no float can send (NaN, infinity, out of range):
    journaled with ``reason``, shown, and never turned into a status or live packet. ``packet``: for a
    JSON object, the object with each bad value as missing (None): a reply all the same (SEND_PACKAGE
    is answered, LISTENING has started), and in a download a record whose good values are kept."""

    reason: str = ""
    packet: dict[str, Any] | None = None


@dataclass(frozen=True)
class LogLine(Line):
    """A ``# `` log line, or any line the grammar does not know (boot prints): shown, never dropped."""

    known: bool = True


def parse_line(text: str, ts: float) -> Line:
    if text in (FLOAT_IDLE, FLOAT_IDLE_W_DATA):
        return IdleLine(text, ts, has_data=text == FLOAT_IDLE_W_DATA)
    if text == STOP_DATA:
        return StopDataLine(text, ts)
    if m := _DATA_TOTAL_RE.match(text):
        return DataTotalLine(text, ts, records=int(m[1]), bytes=int(m[2]))
    if text in ACKS:
        return AckLine(text, ts, command=ACKS[text].name)
    if text.startswith(ERR_PREFIX) or text == "ERR":
        return parse_error(text, ts)
    if text.startswith("SIG"):
        from .signals import is_signal, parse_signal  # signals.py builds on this module's Line types

        if is_signal(text):
            return parse_signal(text, ts)
    if text.startswith("{"):
        try:
            obj = json.loads(text, parse_constant=_no_constant)
        except _NonFinite as exc:
            return RejectedLine(
                text,
                ts,
                reason=f"packet rejected: {exc} is not a number a float can send",
                packet=_as_missing(text),
            )
        except (ValueError, RecursionError):  # not JSON, or nested deeper than the parser goes
            obj = None
        if isinstance(obj, dict):
            why = packet_problem(obj)
            if why is not None:
                return RejectedLine(text, ts, reason=f"packet rejected: {why}", packet=finite_or_none(obj))
            return PacketLine(text, ts, packet=obj)
    m = _STATUS_RE.match(text)
    if m:
        battery, rssi = int(m["batt"]), int(m["rssi"])
        current = None if m["ma"] is None else int(m["ma"])
        if not (0 <= battery <= BATTERY_MV_MAX and RSSI_DBM_MIN <= rssi <= RSSI_DBM_MAX):
            return RejectedLine(
                text,
                ts,
                reason=f"STATUS rejected: BATTERY must be 0..{BATTERY_MV_MAX} mV and RSSI "
                f"{RSSI_DBM_MIN}..{RSSI_DBM_MAX} dBm; got {_clip(m['batt'])} and {_clip(m['rssi'])}",
            )
        if current is not None and abs(current) > CURRENT_MA_MAX:
            return RejectedLine(
                text,
                ts,
                reason=f"STATUS rejected: CURRENT must be within +-{CURRENT_MA_MAX} mA; got {current}",
            )
        state = m["state"]
        status = BridgeStatus(
            state=state,
            state_number=BRIDGE_STATES.get(state),
            auto_mode=m["am"] == _S["auto_mode_states"][0],
            link=m["conn"],
            battery_mv=battery,
            rssi_dbm=rssi,
            line=text,
            received_at=ts,
            hil=m["hil"] is not None,
            config_hash=m["cfg"],
            current_ma=current,
            bridge_contract=m["cb"],
            float_contract=m["cf"],
        )
        return StatusLine(text, ts, status=status)
    return LogLine(text, ts, known=text.startswith(LOG_PREFIX) or text == "#")


# ---- ERR lines ---------------------------------------------------------------------------------------
# ERR <result> <subject> <detail>, the same from ESPB and ESPA (firmware/lib/protocol/error_line.h):
# result one of the contract's ERROR_RESULTS, subject a command, STATUS or ERROR_NO_SUBJECT. Only the
# first three tokens are data; the detail is never parsed.
ERROR_RESULTS: dict[str, str] = contract.ERROR_RESULTS
ERROR_NO_SUBJECT: str = contract.ERROR_NO_SUBJECT


def parse_error(text: str, ts: float) -> ErrorLine:
    """An ERR line's result, subject and detail; a line outside the grammar keeps its text, no result."""
    parts = text.split(" ", 3)
    result = parts[1] if len(parts) > 2 and parts[1] in ERROR_RESULTS else None
    if result is None:
        return ErrorLine(text, ts, detail=text[len(ERR_PREFIX) :])
    subject = parts[2]
    command = subject if subject in COMMANDS_BY_NAME or subject == STATUS_REQUEST else None
    return ErrorLine(text, ts, result=result, command=command, detail=parts[3] if len(parts) > 3 else "")


# ---- values a float can send ------------------------------------------------------------------------
# ESPB's STATUS fields: battery_mv is a uint16_t, RSSI an 8-bit dBm (protocol/status_line.h).
BATTERY_MV_MAX = 65535
# The float's current (STATUS ' | CURRENT: <mA>'): the INA219 reads +-3.2 A; the rules' fuse is 5 A.
CURRENT_MA_MAX = 10000
RSSI_DBM_MIN, RSSI_DBM_MAX = -128, 127
# No packet field is larger than a UTC time in milliseconds (TIME_SYNC allows up to 4.1e12); beyond
# this a value is garbage, and a float64 stops holding integers exactly near 9e15.
PACKET_NUMBER_MAX = 1e15
# The judge columns have physical bounds far wider than the pool (4 m deep, a 2-bar sensor), so only
# a broken sensor or a corrupted line falls outside them.
PACKET_LIMITS: dict[str, tuple[float, float]] = {
    "depth_m": (-100.0, 1000.0),
    "depth_top_m": (-100.0, 1000.0),
    "depth_bottom_m": (-100.0, 1000.0),
    "sensor_depth_m": (-100.0, 1000.0),
    "pressure_kpa": (-1000.0, 100000.0),
    "time_s": (-1.0, 1e10),
    "profile_id": (-1.0, 1000.0),
}


class _NonFinite(ValueError):
    pass


def _no_constant(name: str) -> Any:
    raise _NonFinite(name)


def _as_missing(text: str) -> dict[str, Any] | None:
    """A JSON object holding NaN / Infinity literals, with those values as missing (None)."""
    try:
        obj = json.loads(text, parse_constant=lambda _: None)
    except (ValueError, RecursionError):
        return None
    return finite_or_none(obj) if isinstance(obj, dict) else None


def _clip(text: str, limit: int = 24) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def packet_problem(packet: Any, path: str = "") -> str | None:
    """Why a decoded packet holds a number no float can send, or None. ``json.loads`` turns 1e999 into
    infinity, so finiteness is checked here too, not only the NaN/Infinity literals."""
    if isinstance(packet, dict):
        for key, value in packet.items():
            why = packet_problem(value, f"{path}.{key}" if path else str(key))
            if why is not None:
                return why
        return None
    if isinstance(packet, list):
        for i, value in enumerate(packet):
            why = packet_problem(value, f"{path}[{i}]")
            if why is not None:
                return why
        return None
    if isinstance(packet, bool) or not isinstance(packet, int | float):
        return None
    if not math.isfinite(packet):
        return f"{path} is {packet!r}, not a finite number"
    if abs(packet) > PACKET_NUMBER_MAX:
        return f"{path} = {_clip(repr(packet))} is beyond +/-{PACKET_NUMBER_MAX:g}"
    lo, hi = PACKET_LIMITS.get(path, (-math.inf, math.inf))
    if not lo <= packet <= hi:
        return f"{path} = {packet!r} is outside [{lo:g}, {hi:g}]"
    return None


def current_phase(packet: dict[str, Any]) -> dict[str, Any]:
    """The packet with a phase label older firmware wrote (``hold_2_5m``, ``hold_40cm``, also as the
    head of an event such as ``hold_2_5m:held``) read as today's (``hold_deep``, ``hold_shallow``):
    missions stored before the rename read like new ones, and nothing stored is rewritten."""
    phase = packet.get("phase")
    if not isinstance(phase, str):
        return packet
    head, sep, tail = phase.partition(":")
    new = contract.LEGACY_PHASES.get(head)
    return packet if new is None else {**packet, "phase": new + sep + tail}


def finite_or_none(value: Any, path: str = "") -> Any:
    """The value with every number ``packet_problem`` would reject replaced by None (missing): what
    the store hands out for a bad value an older station wrote."""
    if isinstance(value, dict):
        return {k: finite_or_none(v, f"{path}.{k}" if path else str(k)) for k, v in value.items()}
    if isinstance(value, list):
        return [finite_or_none(v, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, int | float) and packet_problem(value, path) is not None:
        return None
    return value


def table_as_json(*, behaviour: bool = False) -> list[dict[str, Any]]:
    """The command table as served by GET /api/v1/commands; ``behaviour``: also each parameter's slot
    and how the float answers and runs the command (compared with float-sim's and the dashboard's)."""
    out = []
    for c in COMMANDS:
        params = []
        for p in c.params:
            param = {
                "name": p.name,
                "kind": p.kind,
                "min": p.min,
                "max": p.max,
                "unit": p.unit,
                "choices": list(p.choices),
            }
            if behaviour:
                param["slot"] = p.slot
            params.append(param)
        entry: dict[str, Any] = {
            "name": c.name,
            "number": c.number,
            "ack": c.ack,
            "params": params,
            "effect": c.effect,
            "group": c.group,
            "confirm": c.confirm,
        }
        if behaviour:
            entry |= {
                "reply": c.reply,
                "runs": c.runs,
                "job": c.job,
                "motion": c.motion,
                "precondition": c.precondition,
            }
        out.append(entry)
    return out
