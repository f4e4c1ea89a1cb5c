"""The shapes the station answers with: one pydantic model per REST response and per part of one.

The routes declare them as response models, so the OpenAPI document (/openapi.json, /docs) says what
every answer holds; the WebSocket events (events.py) reuse them. Each model allows extra keys: a field
added by a newer part of the station reaches clients before its model names it, never dropped.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field


class Shape(BaseModel):
    model_config = ConfigDict(extra="allow", populate_by_name=True)


Packet = dict[str, Any]  # a packet as the float sent it (JSON object; non-finite values read as null)


# ---- status -----------------------------------------------------------------------------------------


class Bridge(Shape):
    """ESPB's last STATUS reply, parsed."""

    state: str = Field(description="CONNECTED, CONNECTED_W_DATA, EXECUTING_CMD, UNKNOWN or STATUS_ERROR")
    state_number: int | None
    auto_mode: bool
    link: str = Field(description="CONN_OK or CONN_LOST")
    battery_mv: int
    rssi_dbm: int
    line: str = Field(description="the STATUS line as received")
    received_at: float
    hil: bool = Field(False, description="the float runs in HIL mode: its depth is simulated")


class Serial(Shape):
    """The serial link to ESPB, with its history since the station started."""

    connected: bool
    state: Literal["connected", "reconnecting", "connecting"]
    port: str | None
    embedded_sim: bool
    lines_rx: int
    lines_tx: int
    disconnects: int
    reconnects: int
    last_disconnect_at: float | None
    last_connect_at: float | None


class Command(Shape):
    """A command in flight (or the last one) in the station's command cycle."""

    name: str
    line: str
    phase: Literal["awaiting_ack", "executing", "done", "failed"]
    ack: str | None
    started_at: float
    accepted_at: float | None
    ended_at: float | None
    reason: str | None
    failure: str | None = Field(description="timeout, wrong_ack, busy, link, refused, not_delivered, ...")
    rejected: str | None


class Consistency(Shape):
    consistent: bool
    reason: str | None = Field(description="why ESPB's cached state cannot be trusted, when it cannot")
    auto_mode_risk: bool


class DownloadProgress(Shape):
    """A LISTENING download: records and bytes so far, the float's announced totals and an ETA."""

    type: Literal["download"] = "download"
    state: Literal["running", "stored", "incomplete", "empty", "failed"]
    records: int
    bytes: int
    total_records: int | None
    total_bytes: int | None
    eta_s: float | None
    elapsed_s: float


class HeldDownload(Shape):
    """An unfinished download kept on disk that the next download resumes."""

    records: int
    last_seq: int | None
    started_at: float


class ClockSyncAttempt(Shape):
    at: float
    ok: bool
    unix_ms: int | None = None
    reason: str | None = None


class ClockSync(Shape):
    enabled: bool
    needed: bool
    last: ClockSyncAttempt | None


class Simulator(Shape):
    scenario: str | None = Field(description="the scenario float-sim runs (null: its default float)")


class Status(Shape):
    bridge: Bridge | None
    serial: Serial
    command: Command | None
    last_command: Command | None
    float_idle: str | None = Field(description="the last FLOAT_IDLE / FLOAT_IDLE_W_DATA line")
    consistency: Consistency
    download: DownloadProgress | None
    held_download: HeldDownload | None
    clock_sync: ClockSync
    simulator: Simulator | None = Field(description="the embedded float-sim's float (null: a real ESPB)")


class Access(Shape):
    control: Literal["local", "token", "watch-only"]
    token_accepted: bool = Field(description="whether entering a token could ever help this client")
    token: Literal["none", "right", "wrong"]
    detail: str


# ---- commands ---------------------------------------------------------------------------------------


class CommandParam(Shape):
    name: str
    kind: str = Field(description="f32, i32 or text")
    min: float
    max: float
    unit: str
    choices: list[str]


class CommandEntry(Shape):
    """One row of the command table."""

    name: str
    number: int
    ack: str | None
    params: list[CommandParam]
    effect: str
    group: str
    confirm: str | None


# ---- missions and verdicts --------------------------------------------------------------------------


class Evidence(Shape):
    seq: int
    time_s: float
    depth_top_m: float
    depth_bottom_m: float
    phase: str


class Requirement(Shape):
    id: str
    passed: bool = Field(alias="pass")
    detail: str
    evidence: list[Evidence]


class ProfileVerdict(Shape):
    profile_id: int
    passed: bool = Field(alias="pass")
    packets: int
    requirements: list[Requirement]


class Verdict(Shape):
    """The MATE check (mate.py) per requirement and per profile, with evidence."""

    passed: bool = Field(alias="pass")
    requirements: list[Requirement]
    profiles: list[ProfileVerdict]
    rules: dict[str, Any] = Field(description="the rules it was judged by (mate.Rules)")


class VerdictBrief(Shape):
    passed: bool = Field(alias="pass")


class Mission(Shape):
    """A stored mission (without its records)."""

    id: int
    complete: bool
    record_count: int
    started_at: float | None = None
    stored_at: float | None = None
    byte_count: int | None = None
    company_number: str | None = None
    predescent: Packet | None = None
    predescent_live: Packet | None = None
    predescent_live_at: float | None = None
    port: str | None = None
    hil: bool | None = Field(None, description="flown in HIL mode: the depths are simulated")


class MissionSummary(Mission):
    """A stored mission with its MATE pass/fail (None: the verdict could not be computed)."""

    mate_pass: bool | None


class MissionListItem(Mission):
    mate_pass: bool
    verdict: VerdictBrief


class MissionRecord(Shape):
    seq: int = Field(description="order of arrival in the download")
    received_at: float
    packet: Packet
    raw: str = Field(description="the JSON line exactly as received")
    utc_ms: int | None = Field(description="UTC: the record's own, or the pre-descent packet's plus its time")


class MissionDetail(Mission):
    records: list[MissionRecord]
    verdict: Verdict


class MissionExport(Shape):
    mission: Mission
    records: list[Packet]
    verdict: Verdict


class DownloadResult(MissionSummary):
    """A download's outcome: the mission it stored."""

    duplicate: bool = Field(description="the same records were stored before; that mission is named")
    verified: bool = Field(description="complete, and every record's seq in order, none twice")
    attempts: int = Field(description="replays it took (a cut replay resumes with LISTENING_FROM)")


class JournalLine(Shape):
    id: int
    ts: float
    direction: Literal["rx", "tx"]
    text: str
    note: str | None = Field(None, description="why the station rejected the line, if it did")
