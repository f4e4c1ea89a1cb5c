"""Response shapes of the float profile a stored mission carries (REST mission model's ``profile``)."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class MissionProfile(BaseModel):
    """The float's profile at the GO that flew the mission (CONFIG_GET before GO)."""

    model_config = ConfigDict(extra="allow")

    go_at: float = Field(description="unix seconds GO was accepted")
    hash: str | None = Field(description="the float's profile hash (null: it could not be read before GO)")
    fields: dict[str, Any] | None = Field(description="every field of the profile, by the contract's names")
    source: str | None = Field(description="stored, defaults, migrated or refused:<reason> (CONFIG_GET)")
    experiment: bool = Field(description="a RAM-only control-tuning experiment (CASCADE_TRY) was on")
    expected_hash: str | None = Field(description="the profile the station expected then (null: none)")
    forced: bool = Field(description="GO was sent with force_profile despite a mismatch")
    differences: list[dict[str, Any]] = Field(
        description="the fields that differed from the expected profile"
    )


class ProfileFile(BaseModel):
    """A float-profile file (the team keeps it in its repository)."""

    model_config = ConfigDict(extra="forbid")

    format: str = Field(description="float-station/float-profile")
    version: int = Field(description="the contract's float_profile version")
    hash: str | None = Field(None, description="CRC-32 of the canonical text, 8 hex digits (recomputed)")
    venue: str | None = None
    comment: str | None = None
    fields: dict[str, Any] = Field(description="every field by the contract's name")


class FloatCopy(BaseModel):
    """The float's profile as CONFIG_GET answered it."""

    hash: str
    source: str = Field(description="stored, defaults, migrated or refused:<reason>")
    experiment: bool = Field(description="a RAM-only CASCADE_TRY is on: the stored profile differs")
    read_at: float
    fields: dict[str, Any]


class ExpectedProfile(BaseModel):
    hash: str
    venue: str | None
    fields: dict[str, Any]
    path: str = Field(description="the file in the station's data dir")


class FieldDifference(BaseModel):
    name: str
    group: str
    float: Any = Field(description="the value on the float (or the first profile)")
    file: Any = Field(description="the value in the file (or the expected profile)")
    unit: str
    set_by: str = Field(description="the command that sets it")


class FloatState(BaseModel):
    float: FloatCopy | None = Field(description="the last CONFIG_GET answer (null: not read yet)")
    read_error: str | None
    status_hash: str | None = Field(description="the hash in ESPB's STATUS line (` | CFG`); null: none")
    float_copy_current: bool = Field(description="the copy held has the hash STATUS reports")
    expected: ExpectedProfile | None
    expected_error: str | None
    matches: bool | None = Field(description="the float's profile is the expected one (null: unknown)")
    differences: list[FieldDifference]


class PlannedCommand(BaseModel):
    command: str
    params: dict[str, Any]


class FloatDiff(BaseModel):
    float_hash: str
    file_hash: str
    same: bool
    differences: list[FieldDifference]
    commands: list[PlannedCommand] = Field(description="what apply would send, in order")
    stale_file_hash: bool = Field(description="the file's own hash is not the hash of its values")


class SentCommand(BaseModel):
    command: str
    line: str | None
    ack: str | None


class FloatApplied(BaseModel):
    sent: list[SentCommand]
    verified: bool = Field(description="CONFIG_GET afterwards has the file's hash")
    hash: str
    file_hash: str
    remaining: list[FieldDifference]
    expected_saved: bool = Field(description="the file is now the profile the station expects")
    float: FloatCopy


class FloatReset(BaseModel):
    ack: str | None
    float: FloatCopy


class FloatAdopted(BaseModel):
    float: FloatCopy
    expected: bool = Field(description="false: a RAM-only experiment is on, nothing was adopted")


class ProfileFieldSpec(BaseModel):
    name: str
    type: str
    unit: str
    min: float
    max: float
    default: Any
    group: str
    set_by: str
    effect: str
    valid: str


class Venue(BaseModel):
    name: str
    label: str
    what: str


class ProfileFields(BaseModel):
    format: str
    version: int
    fields: list[ProfileFieldSpec]
    venues: list[Venue]
