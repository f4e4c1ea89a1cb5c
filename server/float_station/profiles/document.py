"""The team's float-profile file: a versioned JSON document with every field by the contract's name.

    {"format": "float-station/float-profile", "version": 1, "hash": "1a2b3c4d",
     "venue": "fresh pool, 26 C", "fields": {"company": "EX01", "float_length_m": 0.8, ...}}

``format``, ``version`` and ``fields`` are required; ``hash`` (the float's CONFIG_GET hash of these
values), ``venue`` and ``comment`` are for people and are recomputed / kept as they are; ``power`` (the
export's DOC-004 figures, power.py) is an object kept as it is and never applied to the float. A field left
out has the contract's default (a file says the whole profile). Anything else is refused whole, with
the reason naming the field and what is valid: an unknown key, another version, a value out of its
range, NaN or infinity, a number where text belongs. Nothing is half-read.

Exported files are canonical: fields in the contract's order, each f32 as the shortest decimal that is
the same float32 (0.8, not 0.800000012), so station file -> float -> CONFIG_GET -> export gives the
same bytes back.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .schema import (
    BY_NAME,
    DEFAULTS,
    FIELDS,
    VERSION,
    ProfileError,
    Value,
    canonical_text,
    check,
    profile_hash,
    text_of,
)

FORMAT = "float-station/float-profile"
KEYS = ("format", "version", "hash", "venue", "comment", "power", "fields")
MAX_POWER = 8000  # characters of the power figures' JSON
MAX_NOTE = 200  # characters of venue / comment


@dataclass
class Profile:
    """A whole float profile: every field's value, as the float holds it."""

    values: dict[str, Value]
    venue: str | None = None
    comment: str | None = None
    stated_hash: str | None = field(default=None, compare=False)  # the file's "hash", if any
    power: dict[str, Any] | None = field(default=None, compare=False)  # DOC-004 figures (export only)

    @property
    def hash(self) -> str:
        return profile_hash(self.values)

    def canonical(self) -> str:
        return canonical_text(self.values)

    def as_json(self) -> dict[str, Any]:
        return {"hash": self.hash, "venue": self.venue, "fields": dict(self.values)}


def defaults() -> Profile:
    return Profile(dict(DEFAULTS))


def check_values(given: Mapping[str, Any], base: Mapping[str, Value] | None = None) -> dict[str, Value]:
    """Every field checked against its range (unknown names refused); fields not given are taken from
    ``base`` (default: the contract's defaults); then the rules between fields."""
    unknown = [k for k in given if k not in BY_NAME]
    if unknown:
        raise ProfileError(
            f"unknown field {_cut(str(unknown[0]))!r}; the fields of version {VERSION} are: "
            + ", ".join(BY_NAME),
            str(unknown[0]),
        )
    values = dict(base if base is not None else DEFAULTS)
    for name, value in given.items():
        values[name] = check(BY_NAME[name], value)
    _check_together(values)
    return values


def _check_together(v: Mapping[str, Value]) -> None:
    """The rules the float applies between fields (firmware settings.cpp, cascade_params.cpp)."""
    if "u_min" in v and "u_max" in v and not float(v["u_min"]) < float(v["u_max"]):
        raise ProfileError(f"u_min ({v['u_min']:g}) must be below u_max ({v['u_max']:g})", "u_min")
    if "supervisor_on" in v and v["supervisor_on"] not in (0.0, 1.0):
        raise ProfileError(
            f"supervisor_on must be 0 (off) or 1 (on); got {v['supervisor_on']:g}", "supervisor_on"
        )
    need = ("deep_bottom_m", "shallow_top_m", "tolerance_m", "float_length_m")
    if all(k in v for k in need):
        deep, shallow, tol, length = (float(v[k]) for k in need)
        if shallow + length + tol >= deep - tol:
            raise ProfileError(
                f"the shallow band overlaps the deep band: shallow_top_m + float_length_m + 2 x tolerance_m "
                f"({shallow:g} + {length:g} + 2 x {tol:g}) must be below deep_bottom_m ({deep:g})",
                "shallow_top_m",
            )
    if all(k in v for k in ("hold_s", "descent_timeout_s", "ascent_timeout_s")):
        for k in ("descent_timeout_s", "ascent_timeout_s"):
            if float(v[k]) <= float(v["hold_s"]):
                raise ProfileError(f"{k} ({v[k]:g} s) must exceed hold_s ({v['hold_s']:g} s)", k)


def parse(text: str | bytes) -> Profile:
    """A profile file as the station reads it, or ProfileError with the reason."""
    try:
        # NaN / Infinity (and 1e999) are read as numbers so the field's own check names them.
        doc = json.loads(text, parse_constant=float)
    except (ValueError, RecursionError) as exc:
        raise ProfileError(f"not a JSON float-profile file: {_cut(str(exc))}") from exc
    return from_document(doc)


def from_document(doc: Any) -> Profile:
    if not isinstance(doc, dict):
        raise ProfileError(
            f'a float-profile file is a JSON object {{"format": "{FORMAT}", "version": {VERSION}, ...}}'
        )
    unknown = [k for k in doc if k not in KEYS]
    if unknown:
        raise ProfileError(
            f"unknown key {_cut(str(unknown[0]))!r} in the file; valid keys: {', '.join(KEYS)}",
            str(unknown[0]),
        )
    if doc.get("format") != FORMAT:
        raise ProfileError(f'"format" must be "{FORMAT}"; got {_cut(repr(doc.get("format")))}', "format")
    version = doc.get("version")
    if isinstance(version, bool) or version != VERSION:
        raise ProfileError(
            f"version {_cut(repr(version))} is not one this station reads: it reads version {VERSION} "
            "(export the float's profile with this station to get one)",
            "version",
        )
    fields = doc.get("fields")
    if not isinstance(fields, dict):
        raise ProfileError('"fields" must be an object of field name -> value', "fields")
    notes: dict[str, str | None] = {}
    for key in ("venue", "comment", "hash"):
        value = doc.get(key)
        if value is not None and (not isinstance(value, str) or len(value) > MAX_NOTE):
            raise ProfileError(f'"{key}" must be text of at most {MAX_NOTE} characters', key)
        notes[key] = value
    power = doc.get("power")
    if power is not None and (not isinstance(power, dict) or _json_len(power) > MAX_POWER):
        raise ProfileError(f'"power" must be an object of at most {MAX_POWER} characters of JSON', "power")
    return Profile(
        check_values(fields),
        venue=notes["venue"],
        comment=notes["comment"],
        stated_hash=notes["hash"],
        power=power,
    )


def _json_len(value: Any) -> int:
    """Characters of ``value`` as JSON; beyond any limit when it cannot be written (NaN, too deep)."""
    try:
        return len(json.dumps(value, allow_nan=False))
    except (ValueError, TypeError, RecursionError):
        return MAX_POWER + 1


def dumps(profile: Profile) -> str:
    """The canonical file: the same profile always gives the same bytes."""
    lines = [
        "{",
        f'  "format": "{FORMAT}",',
        f'  "version": {VERSION},',
        f'  "hash": "{profile.hash}",',
    ]
    if profile.venue:
        lines.append(f'  "venue": {json.dumps(profile.venue)},')
    if profile.comment:
        lines.append(f'  "comment": {json.dumps(profile.comment)},')
    if profile.power is not None:
        lines.append(f'  "power": {json.dumps(profile.power, sort_keys=True)},')
    lines.append('  "fields": {')
    body = []
    for f in FIELDS:
        v = profile.values[f.name]
        body.append(f"    {json.dumps(f.name)}: {json.dumps(v) if f.type == 'text' else text_of(f, v)}")
    lines.append(",\n".join(body))
    lines += ["  }", "}"]
    return "\n".join(lines) + "\n"


def mission_profile_file(mission_id: int, profile: dict[str, Any] | None) -> str | None:
    """A stored mission's profile (store.for_mission) as a float-profile file, or None if unknown."""
    if not profile or not profile.get("fields"):
        return None
    try:
        values = check_values(profile["fields"])
    except ProfileError:
        values = {f.name: profile["fields"].get(f.name) for f in FIELDS}  # as flown, even if refused now
    when = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(float(profile.get("go_at") or 0)))
    note = f"mission {mission_id}: the float's profile at GO ({when})"
    if profile.get("forced"):
        note += ", flown with force_profile although it differed from the expected profile"
    return dumps(Profile(values, comment=note))


def differences(have: Mapping[str, Value], want: Mapping[str, Value]) -> list[dict[str, Any]]:
    """The fields whose values differ (as the float holds them), in the contract's order."""
    out = []
    for f in FIELDS:
        a, b = have.get(f.name), want.get(f.name)
        if a != b:
            out.append(
                {
                    "name": f.name,
                    "group": f.group,
                    "float": a,
                    "file": b,
                    "unit": f.unit,
                    "set_by": f.set_by,
                }
            )
    return out


def describe_differences(diffs: list[dict[str, Any]], have: str = "float", want: str = "expected") -> str:
    """``float_length_m 0.6 on the float, 0.8 expected; company ...``"""
    parts = [f"{d['name']} {_v(d['float'])} on the {have}, {_v(d['file'])} {want}" for d in diffs[:8]]
    more = f"; and {len(diffs) - 8} more" if len(diffs) > 8 else ""
    return "; ".join(parts) + more


def _v(value: Any) -> str:
    return "-" if value is None else (f"{value:g}" if isinstance(value, float) else str(value))


def _cut(text: str, limit: int = 80) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."
