"""The float profile (contract float_profile, docs/float-profile.md): the field table, the canonical
text and its hash, exactly as ESPA computes them (firmware/lib/float_app/src/float_profile.cpp).

The canonical text is one ``name=value\\n`` line per field in the contract's order: f32 values as C's
``%.9g`` of the float32 value, i32 as ``%d``, text as is. The hash is zlib's CRC-32 of it, as 8
lowercase hex digits. Nothing here talks to the float; the station's profile file, CLI and GO guard
build on it.
"""

from __future__ import annotations

import math
import struct
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from . import contract_gen

VERSION: int = contract_gen.FLOAT_PROFILE["version"]
GROUPS: tuple[str, ...] = tuple(contract_gen.FLOAT_PROFILE["groups"])


@dataclass(frozen=True)
class ProfileField:
    name: str
    type: str  # f32 | i32 | text
    min: float  # text: length bounds
    max: float
    default: float | int | str
    unit: str
    group: str
    set_by: str  # COMPANY_SET, PROFILE_SET.<param>, SURFACE_OFFSET, CONTROLLER_SET, CASCADE_SET, CONFIG_SET
    choices: tuple[str, ...]
    effect: str

    def describe_range(self) -> str:
        if self.type == "text":
            if self.choices:
                return "one of " + ", ".join(self.choices)
            return f"text of {int(self.min)}..{int(self.max)} characters"
        unit = f" {self.unit}" if self.unit else ""
        return f"{self.min:g}..{self.max:g}{unit}"

    def check(self, value: Any) -> str | None:
        """None when ``value`` is valid for this field, else why (naming the field and its range)."""
        bad = f"{self.name} must be {self.describe_range()}; got {value!r}"
        if self.type == "text":
            if not isinstance(value, str) or not self.min <= len(value) <= self.max:
                return bad
            if self.choices and value not in self.choices:
                return bad
            return None
        if isinstance(value, bool) or not isinstance(value, int | float) or not _finite(value):
            return bad
        if self.type == "i32" and float(value) != int(value):
            return bad
        lo, hi = self.min, self.max
        if self.type == "f32":  # as the float compares them: 0.005 and 1.2 are no float32's exactly
            value, lo, hi = f32(value), f32(lo), f32(hi)
        if not lo <= value <= hi:
            return bad
        return None


def _finite(value: float) -> bool:
    """Whether a number is finite; an integer beyond any float (a file's 1000...0 of 400 digits) is not."""
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


FIELDS: tuple[ProfileField, ...] = tuple(
    ProfileField(
        name=f["name"],
        type=f["type"],
        min=float(f["min"]),
        max=float(f["max"]),
        default=f["default"],
        unit=f["unit"],
        group=f["group"],
        set_by=f["set_by"],
        choices=tuple(f["choices"]),
        effect=f["effect"],
    )
    for f in contract_gen.FLOAT_PROFILE["fields"]
)
FIELDS_BY_NAME: dict[str, ProfileField] = {f.name: f for f in FIELDS}


NAME_SLOT_CHARS = 15  # the text slot of CONFIG_SET / CASCADE_SET's name parameter


def fields_set_by(command: str) -> dict[str, ProfileField]:
    """The fields a command writes by name (CASCADE_SET: the cascade's parameters; CONFIG_SET: every
    numeric field that is not PROFILE_SET's, which includes the cascade's)."""
    if command == "CONFIG_SET":
        # ... whose name fits CONFIG_SET's 15-character name slot (surface_offset_m does not: its
        # command is SURFACE_OFFSET)
        return {
            f.name: f
            for f in FIELDS
            if f.type != "text" and not f.set_by.startswith("PROFILE_SET") and len(f.name) <= NAME_SLOT_CHARS
        }
    if command == "CASCADE_TRY":
        command = "CASCADE_SET"
    return {f.name: f for f in FIELDS if f.set_by == command}


F32_MAX = 3.4028234663852886e38


def f32(v: float) -> float:
    """``v`` as the float32 ESPA holds (beyond float32's range: infinity, which no range admits)."""
    v = float(v)
    if abs(v) > F32_MAX:
        return math.copysign(math.inf, v)
    return float(struct.unpack("<f", struct.pack("<f", v))[0])


def defaults() -> dict[str, Any]:
    return {f.name: f.default for f in FIELDS}


def format_value(field: ProfileField, value: Any) -> str:
    if field.type == "f32":
        return "%.9g" % f32(value)  # noqa: UP031 (C's %.9g, the firmware's format)
    if field.type == "i32":
        return str(int(value))
    return str(value)


def canonical_text(values: Mapping[str, Any]) -> str:
    """Every field in the contract's order as ``name=value\\n``; a field missing from ``values`` is a
    KeyError (a profile is whole or it is not a profile)."""
    return "".join(f"{f.name}={format_value(f, values[f.name])}\n" for f in FIELDS)


def profile_hash(values: Mapping[str, Any]) -> str:
    return f"{zlib.crc32(canonical_text(values).encode('ascii')) & 0xFFFFFFFF:08x}"
