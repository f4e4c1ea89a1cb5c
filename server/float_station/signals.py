"""Machine signals: ``SIG <type> key=value ...`` lines -> typed events.

The types and their fields are the contract's (``signals`` in contract/float_contract.json: the
firmware's emitters in firmware/lib/protocol/include/protocol/signals.h and the readers here are built
from it); docs/architecture.md describes them for the station's readers::

    line  := "SIG" SP type *(SP key "=" value)     at most 199 characters
    type  := [a-z][a-z0-9_]*
    key   := [a-z][a-z0-9_]*                       each key at most once
    value := 1..32 of A-Z a-z 0-9 _ . + -          numbers are finite decimals (never nan / inf)

A line of that grammar with a type this station knows becomes its typed event; a bad field (missing,
out of range, not a finite number, not one of the choices) rejects the line with the reason (journaled,
shown, acted on by nothing). A grammatical line of a type this station does not know yet (a newer
float) is an :class:`UnknownSignal`: journaled and shown like a log line, never acted on. Keys a type
does not define are ignored, so a newer float may add one. A line that starts with ``SIG`` but breaks
the grammar is rejected.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .contract_gen import SIGNALS as CONTRACT_SIGNALS
from .protocol import COMMANDS_BY_NAME, Line, RejectedLine

SIGNAL_PREFIX: str = CONTRACT_SIGNALS["prefix"]
SIGNAL_MAX: int = CONTRACT_SIGNALS["max_len"]
_NAME = r"[a-z][a-z0-9_]*"
_VALUE = rf"[A-Za-z0-9_.+-]{{1,{CONTRACT_SIGNALS['value_len']}}}"
_LINE_RE = re.compile(rf"SIG (?P<type>{_NAME})(?P<fields>(?: {_NAME}={_VALUE})*)")
_FIELD_RE = re.compile(rf" (?P<key>{_NAME})=(?P<value>{_VALUE})")
_DECIMAL_RE = re.compile(r"[+-]?[0-9]{1,12}(?:\.[0-9]{1,9})?")
_INTEGER_RE = re.compile(r"[+-]?[0-9]{1,12}")
_COMMAND_RE = re.compile(r"[A-Z][A-Z0-9_]{0,31}")


class SignalError(ValueError):
    """A field of a known signal type is missing or not a valid value."""


_BASE_FIELDS = frozenset({"text", "ts", "sig", "fields"})


@dataclass(frozen=True)
class SignalLine(Line):
    """Base of every parsed signal; ``fields`` holds the raw key=value pairs."""

    sig: str = ""
    fields: dict[str, str] = field(default_factory=dict)

    def as_event(self) -> dict[str, Any]:
        """The WebSocket event: ``{"type": "signal", "sig": ..., <typed fields>, "ts": ...}``."""
        return {"type": "signal", "sig": self.sig, **self._typed(), "ts": self.ts}

    def _typed(self) -> dict[str, Any]:
        """The typed fields: every dataclass field a subclass adds."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in _BASE_FIELDS}


@dataclass(frozen=True)
class UnknownSignal(SignalLine):
    """A grammatical signal of a type this station does not know (a newer float): shown, not acted on."""

    def _typed(self) -> dict[str, Any]:
        return {"fields": dict(self.fields)}


@dataclass(frozen=True)
class BusySignal(SignalLine):
    """ESPA ignored ``command`` because it was ``state`` (booting, awaiting_ack, executing) ``job``."""

    command: str = ""
    state: str = ""
    job: str | None = None


@dataclass(frozen=True)
class NotCommittedSignal(SignalLine):
    """``command`` (frame seq ``seq``) did not run although its ACK may have been printed."""

    command: str = ""
    seq: int = 0
    why: str = ""


@dataclass(frozen=True)
class SafeActionSignal(SignalLine):
    """ESPA moved the syringe on its own to keep the float safe (or could not: ``moved`` False)."""

    action: str = ""
    cause: str = ""
    u: float | None = None
    moved: bool = False


@dataclass(frozen=True)
class BenchBeginSignal(SignalLine):
    test: str = ""
    dur_s: float = 0.0
    u: float | None = None
    target_m: float | None = None
    controller: str | None = None


@dataclass(frozen=True)
class BenchSampleSignal(SignalLine):
    """One bench sample: time since the test began, depth (bottom reference; None: no reading), the
    controller's syringe command (None for SYRINGE_SET) and the motor position. The target is the
    run's (bench_begin)."""

    t_ms: int = 0
    depth_m: float | None = None
    u: float | None = None
    motor_pos: int = 0


@dataclass(frozen=True)
class BenchEndSignal(SignalLine):
    test: str = ""
    result: str = ""  # done | aborted
    cause: str | None = None  # stop | tof_guard (aborted only)


@dataclass(frozen=True)
class JobSignal(SignalLine):
    """ESPA began or ended a job, on its own (the boot homing) or for a command: ``phase`` begin (with
    its ``cause`` and ``expect_s``, an upper estimate of its length), running (repeated once a second
    with ``elapsed_s``, for a station that connects mid-job) or end (with its ``result``)."""

    job: str = ""
    phase: str = ""  # begin | running | end
    cause: str | None = None  # boot | command (begin, running)
    elapsed_s: float | None = None  # running only
    expect_s: float | None = None
    result: str | None = None  # done | failed | aborted (end only)


@dataclass(frozen=True)
class PowerBeginSignal(SignalLine):
    """POWER_TEST began: waiting ``wait_s``, then the syringe over ``stroke_u`` and back at the mission
    speed ``speed_hz`` (full steps/s), from and back to ``u`` (docs/power.md)."""

    wait_s: float = 0.0
    stroke_u: float = 0.0
    speed_hz: int = 0
    u: float = 0.0


@dataclass(frozen=True)
class PowerSignal(SignalLine):
    """One POWER_TEST mode's figures (DOC-004): the current's mean and peak, the battery voltage's mean
    and lowest, from ``n`` INA219 samples over ``dur_s``."""

    mode: str = ""  # waiting | filling | emptying
    mean_ma: float = 0.0
    peak_ma: float = 0.0
    mean_mv: int = 0
    min_mv: int = 0
    n: int = 0
    dur_s: float = 0.0


@dataclass(frozen=True)
class PowerEndSignal(SignalLine):
    result: str = ""  # done | aborted
    cause: str | None = None  # stop | tof_guard | timeout | no_reading (aborted only)


# ---- field readers: each takes (key, fields) and returns the typed value or raises SignalError -----

Reader = Callable[[str, dict[str, str]], Any]


def _required(key: str, fields: dict[str, str]) -> str:
    if key not in fields:
        raise SignalError(f"{key} is missing")
    return fields[key]


def command() -> Reader:
    def read(key: str, fields: dict[str, str]) -> str:
        value = _required(key, fields)
        if not _COMMAND_RE.fullmatch(value) or value not in COMMANDS_BY_NAME:
            raise SignalError(f"{key}={value} is not a command of the table")
        return value

    return read


def choice(*choices: str, optional: bool = False) -> Reader:
    def read(key: str, fields: dict[str, str]) -> str | None:
        if optional and key not in fields:
            return None
        value = _required(key, fields)
        if value not in choices:
            raise SignalError(f"{key}={value} is not one of {', '.join(choices)}")
        return value

    return read


def token(optional: bool = False) -> Reader:
    def read(key: str, fields: dict[str, str]) -> str | None:
        if optional and key not in fields:
            return None
        return _required(key, fields)

    return read


def _bounded(
    lo: float, hi: float, pattern: re.Pattern[str], convert: Callable[[str], float], what: str, optional: bool
) -> Reader:
    def read(key: str, fields: dict[str, str]) -> float | None:
        if optional and key not in fields:
            return None
        value = _required(key, fields)
        if not pattern.fullmatch(value):
            raise SignalError(f"{key}={value} is not {what}")
        x = convert(value)
        if not lo <= x <= hi:
            raise SignalError(f"{key}={value} is outside [{_text(lo)}, {_text(hi)}]")
        return x

    return read


def _text(v: float) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def number(lo: float, hi: float, optional: bool = False) -> Reader:
    return _bounded(lo, hi, _DECIMAL_RE, float, "a finite decimal number", optional)


def integer(lo: int, hi: int, optional: bool = False) -> Reader:
    return _bounded(lo, hi, _INTEGER_RE, int, "an integer", optional)


def flag() -> Reader:
    def read(key: str, fields: dict[str, str]) -> bool:
        return choice("0", "1")(key, fields) == "1"

    return read


def _reader(f: dict[str, Any]) -> Reader:
    """The reader of one contract field (kind, choices, range, optional)."""
    optional = bool(f.get("optional", False))
    kind = f["kind"]
    if kind == "command":
        return command()
    if kind == "choice":
        return choice(*f["choices"], optional=optional)
    if kind == "token":
        return token(optional=optional)
    if kind == "number":
        return number(float(f["min"]), float(f["max"]), optional=optional)
    if kind == "integer":
        return integer(int(f["min"]), int(f["max"]), optional=optional)
    if kind == "flag":
        return flag()
    raise ValueError(f"contract signal field {f['name']}: unknown kind {kind!r}")


# The event class of each type the contract lists; its fields are the contract's, in its names.
_EVENTS: dict[str, type[SignalLine]] = {
    "busy": BusySignal,
    "not_committed": NotCommittedSignal,
    "safe_action": SafeActionSignal,
    "bench_begin": BenchBeginSignal,
    "bench_sample": BenchSampleSignal,
    "bench_end": BenchEndSignal,
    "power_begin": PowerBeginSignal,
    "power": PowerSignal,
    "power_end": PowerEndSignal,
    "job": JobSignal,
}


def _build() -> dict[str, tuple[type[SignalLine], dict[str, tuple[str, Reader]]]]:
    """type -> (event class, {field of the class: (wire key, reader)}), from the contract; a type
    without its class or a class whose fields are not the contract's fails at import, not on the deck."""
    out: dict[str, tuple[type[SignalLine], dict[str, tuple[str, Reader]]]] = {}
    types: dict[str, Any] = CONTRACT_SIGNALS["types"]
    if set(types) != set(_EVENTS):
        raise RuntimeError(f"signal types: the contract has {sorted(types)}, signals.py {sorted(_EVENTS)}")
    for sig, t in types.items():
        cls = _EVENTS[sig]
        names = [f["name"] for f in t["fields"]]
        typed = [f.name for f in dataclasses.fields(cls) if f.name not in _BASE_FIELDS]
        if names != typed:
            raise RuntimeError(f"signal {sig}: the contract's fields {names}, {cls.__name__}'s {typed}")
        out[sig] = (cls, {f["name"]: (f.get("key", f["name"]), _reader(f)) for f in t["fields"]})
    return out


SIGNALS = _build()


def is_signal(text: str) -> bool:
    return text.startswith(SIGNAL_PREFIX) or text == "SIG"


def parse_signal(text: str, ts: float) -> SignalLine | RejectedLine:
    """One ``SIG`` line -> its typed event, an :class:`UnknownSignal`, or a RejectedLine saying why."""
    if len(text) > SIGNAL_MAX:
        return RejectedLine(text, ts, reason=f"signal rejected: {len(text)} characters, at most {SIGNAL_MAX}")
    m = _LINE_RE.fullmatch(text)
    if m is None:
        return RejectedLine(
            text,
            ts,
            reason="signal rejected: not of the grammar SIG <type> key=value ... (type and keys a-z 0-9 _, "
            "values 1..32 of A-Z a-z 0-9 _ . + -, one space between fields)",
        )
    fields: dict[str, str] = {}
    for f in _FIELD_RE.finditer(m["fields"]):
        if f["key"] in fields:
            return RejectedLine(text, ts, reason=f"signal rejected: {f['key']} appears twice")
        fields[f["key"]] = f["value"]
    sig = m["type"]
    known = SIGNALS.get(sig)
    if known is None:
        return UnknownSignal(text, ts, sig=sig, fields=fields)
    cls, spec = known
    try:
        values = {name: reader(key, fields) for name, (key, reader) in spec.items()}
    except SignalError as exc:
        return RejectedLine(text, ts, reason=f"signal rejected: {sig}: {exc}")
    return cls(text, ts, sig=sig, fields=fields, **values)
