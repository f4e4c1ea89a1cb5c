"""The shape of a downloaded record: a flat JSON object of the flash log's fields, of bounded size.

A record is what ESPA replays from its flash CSV (contract csv.flash_columns, crc excepted; plus
``ref``, the optional depth-reference label mission_log/record.cpp writes). Anything else about it
is decided here, once, for the download (what is stored) and for the store's reader (what is shown):

- a nested value (an object or a list) refuses the record: no float writes one, and a deep one once
  broke every read of the mission it was stored in;
- an unknown field is dropped (and the journal says which), the rest of the record kept;
- a text value is at most MAX_TEXT characters, and a record at most MAX_FIELDS fields.
"""

from __future__ import annotations

import json
from typing import Any

from . import contract_gen as contract

RECORD_FIELDS = frozenset(contract.FLASH_COLUMNS) - {"crc"} | {"ref"}
MAX_TEXT = 160  # longer than any phase label with its event text (emergency_stop:remote stop, ...)
MAX_FIELDS = 64
MAX_RAW_CHARS = 4096  # the serial reader's own line limit


class Shaped:
    """A record as the station keeps it: ``packet`` (None: refused, ``problem`` says why), the
    fields dropped, and ``raw``: the line to store (re-encoded when a field was dropped)."""

    def __init__(self, packet: dict[str, Any] | None, raw: str, problem: str | None, dropped: list[str]):
        self.packet = packet
        self.raw = raw
        self.problem = problem
        self.dropped = dropped

    @property
    def note(self) -> str | None:
        """What the journal says about the line, or None when it was taken as it came."""
        if self.problem is not None:
            return f"record refused: {self.problem}"
        if self.dropped:
            return f"record kept without unknown field(s) {', '.join(self.dropped)[:200]}"
        return None


def shape(packet: Any, raw: str) -> Shaped:
    """The record a decoded packet makes (see the module's rules)."""
    if not isinstance(packet, dict):
        return Shaped(None, raw, "not a JSON object", [])
    if len(packet) > MAX_FIELDS or len(raw) > MAX_RAW_CHARS:
        return Shaped(None, raw, f"more than {MAX_FIELDS} fields or {MAX_RAW_CHARS} characters", [])
    kept: dict[str, Any] = {}
    dropped: list[str] = []
    for key, value in packet.items():
        if isinstance(value, dict | list):
            return Shaped(None, raw, f"field {str(key)[:40]!r} is nested (a record is a flat object)", [])
        if isinstance(value, str) and len(value) > MAX_TEXT:
            return Shaped(None, raw, f"field {str(key)[:40]!r} is longer than {MAX_TEXT} characters", [])
        if key in RECORD_FIELDS:
            kept[key] = value
        else:
            dropped.append(str(key)[:40])
    if dropped:
        raw = json.dumps(kept, separators=(",", ":"), allow_nan=True)
    return Shaped(kept, raw, None, dropped)


def flat(packet: dict[str, Any]) -> dict[str, Any]:
    """The packet's flat fields only (what a replay shows of a line the download would refuse)."""
    return {
        str(k): v
        for k, v in list(packet.items())[:MAX_FIELDS]
        if not isinstance(v, dict | list) and not (isinstance(v, str) and len(v) > MAX_TEXT)
    }


def read(raw: str | None) -> tuple[dict[str, Any] | None, str | None]:
    """A stored line as a flat object, never raising: (its flat fields, why it is marked) - nested
    or oversized values of a row stored before these rules are left out and named."""
    if not raw:
        return None, "empty"
    try:
        obj = json.loads(raw)
    except (ValueError, RecursionError, TypeError):
        return None, "not JSON"
    if not isinstance(obj, dict):
        return None, "not a JSON object"
    flat: dict[str, Any] = {}
    bad: list[str] = []
    for key, value in list(obj.items())[:MAX_FIELDS]:
        if isinstance(value, dict | list) or (isinstance(value, str) and len(value) > MAX_TEXT):
            bad.append(str(key)[:40])
        else:
            flat[str(key)] = value
    if len(obj) > MAX_FIELDS:
        bad.append(f"{len(obj) - MAX_FIELDS} more fields")
    return flat, (f"left out: {', '.join(bad)[:200]} (nested or too long)" if bad else None)
