"""The shapes the station answers with: one pydantic model per REST response and per part of one.

The routes declare them as response models, so the OpenAPI document (/openapi.json, /docs) says what
every answer holds; the WebSocket events (events.py) reuse them. Each model allows extra keys: a field
added by a newer part of the station reaches clients before its model names it, never dropped.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from .profiles.models import MissionProfile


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
    config_hash: str | None = Field(
        None, description="hash of the float profile ESPA flies (STATUS ' | CFG <8 hex>'); None when not sent"
    )
    current_ma: int | None = Field(
        None,
        description="the float's current draw in mA (STATUS ' | CURRENT: <mA>', INA219); None when not sent",
    )
    bridge_contract: str | None = Field(
        None, description="the contract hash ESPB was built from (STATUS ' | CONTRACT <8 hex>')"
    )
    float_contract: str | None = Field(
        None, description="the contract hash ESPA was built from (STATUS ' | CONTRACT <b>/<8 hex>')"
    )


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
    note: str | None = Field(
        default=None, description="an expected condition worth saying, no alarm (radio silent under water)"
    )


class Releases(Shape):
    """Whether float, bridge and station were built from the same contract (releases.py)."""

    station: str = Field(description="the contract hash this station was built from")
    bridge: str | None = Field(description="ESPB's (STATUS ' | CONTRACT <8 hex>')")
    float: str | None = Field(description="ESPA's, from its heartbeat (STATUS '/<8 hex>')")
    agree: bool | None = Field(description="true: all three the same; false: one differs; null: not known")
    detail: str


class FloatJob(Shape):
    """A job the float announced it runs (SIG job), above all the boot homing."""

    job: str = Field(description="e.g. homing")
    cause: Literal["boot", "command"] | None
    since: float = Field(description="when it began (station clock, UTC seconds)")
    expect_s: float | None = Field(description="the float's upper estimate of how long it takes")


class AutoDownloadState(Shape):
    """The post-recovery transmission without asking (auto_download.py)."""

    enabled: bool = Field(description="the station downloads a mission's data by itself (serve default: on)")
    armed: bool = Field(description="a mission started: its data is still to be downloaded")
    state: Literal["idle", "waiting", "downloading", "done", "gave_up", "off"]
    mission_id: int | None = Field(description="the mission it stored (state done)")
    detail: str = Field(description="what it is doing, for a person")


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


class LogFetchProgress(Shape):
    """A LOG_FETCH under way: the mission's flash-log rows held and the float's announced total."""

    type: Literal["log_fetch"] = "log_fetch"
    state: Literal["running", "stored", "incomplete"]
    mission_id: int
    rows: int = Field(description="rows of the mission held (1-Hz samples, packets, events)")
    total_records: int | None = Field(description="rows the whole fetch brings (null: DATA_TOTAL not yet in)")
    attempts: int = Field(description="LOG_FETCH commands sent (a radio drop resumes from the next seq)")
    elapsed_s: float


class FlashLog(Shape):
    """The float's whole flash log kept with a stored mission (LOG_FETCH over the radio)."""

    mission_id: int
    end_seq: int | None = Field(
        description="the next mission's first row, where this one's ended (null: none)"
    )
    first_seq: int
    last_seq: int = Field(description="the highest seq the float sent")
    rows: int
    top_seq: int | None
    total_records: int | None
    complete: bool = Field(description="STOP_DATA came: no row of the mission is missing")
    updated_at: float
    attempts: int | None = Field(None, description="LOG_FETCH commands this fetch sent")
    stopped: bool | None = Field(None, description="true: the operator's STOP ended it; POST again to resume")
    packets: list[dict[str, Any]] | None = Field(None, description="the rows, in seq order (GET only)")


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
    speed: float = Field(default=1.0, description="float-sim's pace: simulated seconds per wall second")


class Status(Shape):
    bridge: Bridge | None
    serial: Serial
    command: Command | None
    last_command: Command | None
    float_idle: str | None = Field(description="the last FLOAT_IDLE / FLOAT_IDLE_W_DATA line")
    consistency: Consistency
    float_job: FloatJob | None = Field(description="what the float runs on its own (null: nothing announced)")
    download: DownloadProgress | None
    held_download: HeldDownload | None
    log_fetch: LogFetchProgress | None = Field(None, description="a flash-log fetch under way (LOG_FETCH)")
    clock_sync: ClockSync
    simulator: Simulator | None = Field(description="the embedded float-sim's float (null: a real ESPB)")
    auto_download: AutoDownloadState
    releases: Releases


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


class DeepBand(Shape):
    name: Literal["plus_minus", "as_written"]
    label: str
    lo_m: float
    hi_m: float
    passed: bool = Field(alias="pass", description="a hold of 7 packets inside this band")


class Requirement(Shape):
    id: str
    passed: bool = Field(alias="pass")
    detail: str
    evidence: list[Evidence]
    judged_on: str | None = Field(None, description="deep_hold: the band reading pass/fail is judged on")
    bands: list[DeepBand] | None = Field(
        None, description="deep_hold: both ways the 2026 manual states the deep band, each judged"
    )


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
    standard: str | None = Field(None, description="what it was judged by: MATE 2026, or the fit test plan")


class Judged(Shape):
    """A mission judged by its kind's own standard (mission_kind.py): MATE for a MATE run or a
    rehearsal, the plan's own profile for a fit test plan."""

    standard: Literal["MATE 2026", "fit test plan"]
    passed: bool = Field(alias="pass")
    summary: str = Field(description="PASS / FAIL, or plan flown / plan not completed")
    verdict: Verdict | None = Field(None, description="fit test plan: its verdict on the plan's own rules")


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
    simulated: bool | None = Field(
        None, description="flown by the station's embedded float-sim (null: stored before this was kept)"
    )
    kind: Literal["mate_run", "fit_plan", "rehearsal"] | None = Field(
        None, description="MATE run, fit test plan (its GO profile is the plan's), rehearsal (float-sim, HIL)"
    )
    kind_label: str | None = None
    go_at: float | None = Field(None, description="when GO flew it (UTC, unix seconds; null: not known)")
    go_at_utc: str | None = Field(None, description="go_at as ISO 8601 UTC")
    judged: Judged | None = Field(None, description="the verdict by the kind's own standard")
    profile: MissionProfile | None = Field(
        None,
        description="the float's profile at the GO that flew it (null: this station saw no GO before it)",
    )


class MissionSummary(Mission):
    """A stored mission with its MATE pass/fail (None: the verdict could not be computed)."""

    mate_pass: bool | None


class MissionListItem(Mission):
    mate_pass: bool | None = Field(description="the MATE verdict; null for a fit test plan (not a MATE run)")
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


class SheetColumn(Shape):
    name: str
    unit: str
    what: str


class MissionMetadata(Shape):
    """What a mission's spreadsheet CSV does not say (sheet.py, docs/judges-and-csv.md)."""

    format: Literal["float-station/mission-metadata"]
    version: int
    mission: int
    kind: Literal["mate_run", "fit_plan", "rehearsal"]
    kind_label: str
    go_at_utc: str | None
    company_number: str | None
    complete: bool | None
    record_count: int | None
    judge_packets: int = Field(description="the rows of the judge-only CSV")
    judged: dict[str, Any] = Field(description="standard, pass and summary by the kind's own standard")
    mate_pass: bool | None
    float_profile: dict[str, Any] | None = Field(description="hash and fields at the GO that flew it")
    sensor: dict[str, Any] | None = Field(
        description="the Bar02 port's place in the hull and the bands as the sensor reads them"
    )
    rules: dict[str, Any]
    columns: list[SheetColumn] = Field(description="the sheet CSV's columns (contract csv.sheet_columns)")
    files: dict[str, str]


class DownloadResult(MissionSummary):
    """A download's outcome: the mission it stored."""

    duplicate: bool = Field(description="the same records were stored before; that mission is named")
    verified: bool = Field(description="complete, and every record's seq in order, none twice")
    attempts: int = Field(description="replays it took (a cut replay resumes with LISTENING_FROM)")
    stopped: bool | None = Field(
        None,
        description="true when the operator's STOP ended it: the records so far are kept as this "
        "incomplete mission, and the next LISTENING continues it",
    )


class JournalLine(Shape):
    id: int
    ts: float
    direction: Literal["rx", "tx"]
    text: str
    note: str | None = Field(None, description="why the station rejected the line, if it did")


# ---- DOC-004 power figures (power.py) ---------------------------------------------------------------


class PowerRow(Shape):
    """One row of DOC-004's table: a mode's current and the battery voltage meanwhile."""

    mode: Literal["waiting", "buoyancy_change", "filling", "emptying"] = Field(
        description="waiting; buoyancy_change = filling and emptying together; then each leg"
    )
    mean_a: float
    peak_a: float
    mean_v: float = Field(description="battery voltage, mean over the mode")
    min_v: float = Field(description="battery voltage, lowest sample")
    samples: int
    dur_s: float


class PowerRun(Shape):
    """One POWER_TEST run as the float reported it."""

    id: int
    started_at: float
    ended_at: float
    result: Literal["done", "aborted"]
    cause: str | None = Field(
        description="stop, tof_guard, timeout or no_reading when aborted; unfinished: its end never arrived"
    )
    config_hash: str | None = Field(description="the float profile it flew, if the station knew it")
    setup: dict[str, Any] = Field(description="wait_s, stroke_u, speed_hz (mission speed), u (start)")
    table: list[PowerRow]


class PowerFigures(Shape):
    """DOC-004: the latest completed run's table, and the latest runs (any result), newest first."""

    latest: PowerRun | None = Field(description="the latest run that completed; None before the first")
    runs: list[PowerRun]
