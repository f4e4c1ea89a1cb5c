"""The float profile's fields (float_profile.py: the contract's ``float_profile`` section) as the
station's file reads them: each value checked against its field's range and normalised to what the
float holds (an f32 as the shortest decimal of its float32), or refused naming the field."""

from __future__ import annotations

import math
from typing import Any

from ..float_profile import FIELDS, FIELDS_BY_NAME, VERSION, ProfileField, canonical_text, profile_hash
from ..protocol import TEXT_RE, f32_text

__all__ = ["BY_NAME", "DEFAULTS", "FIELDS", "VERSION", "ProfileError", "ProfileField", "Value", "check"]
__all__ += ["canonical_text", "describe", "profile_hash", "text_of"]

Value = float | int | str
BY_NAME = FIELDS_BY_NAME


class ProfileError(ValueError):
    """A profile value or file the station refuses; ``field`` names the field (None: the file)."""

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field


def describe(f: ProfileField) -> str:
    """What is valid, in words: ``0.3..1.2 m``, ``one of cascade, pid``."""
    if f.type == "text" and not f.choices:
        return f"text of {int(f.min)}..{int(f.max)} characters from A-Z a-z 0-9 _ -"
    return f.describe_range()


def check(f: ProfileField, value: Any) -> Value:
    """The value as the float would hold it, or ProfileError naming the field and what is valid.
    Non-finite numbers, booleans and text for a number are refused."""
    if f.type != "text" and isinstance(value, float) and not math.isfinite(value):
        raise ProfileError(f"{f.name} must be a finite number, {describe(f)}; got {value!r}", f.name)
    why = f.check(value)
    if why is None and f.type == "text" and not TEXT_RE.fullmatch(value):
        why = f"{f.name} must be {describe(f)}; got {value!r}"
    if why is not None:
        raise ProfileError(why if len(why) <= 160 else why[:157] + "...", f.name)
    if f.type == "i32":
        return int(value)
    if f.type == "f32":
        # The shortest decimal that is the same float32: equal values compare equal, JSON shows 0.8.
        return float(f32_text(float(value)))
    return str(value)


def text_of(f: ProfileField, value: Value) -> str:
    """The value in the file and on the command line: the shortest decimal that is the same float32."""
    if f.type == "f32":
        return f32_text(float(value))
    return str(value)


DEFAULTS: dict[str, Value] = {f.name: check(f, f.default) for f in FIELDS}
