"""Response models of the Simulator panel's routes (api/sim.py), the ground-truth overlay and the
mission replay (api/replay.py). Like schemas.py: documented in the OpenAPI document, extra keys kept."""

from __future__ import annotations

from typing import Any

from pydantic import Field

from .schemas import MissionSummary, Shape


class SimState(Shape):
    """The embedded float-sim as the station drives it (sim_control.py)."""

    embedded: bool
    speed: float
    loss_rate: float | None = Field(description="radio loss rate set by a drill; null: the scenario's")
    unplugged: bool
    active_faults: list[dict[str, Any]] = Field(description="kind, since_s, duration_s, ends_at_s, value")
    drills: list[dict[str, Any]] = Field(description="the fault kinds float-sim knows, from its ready line")
    truth: dict[str, Any] | None = Field(description="the latest ground-truth sample")


class DrillAnswer(Shape):
    """A drill sent: float-sim's answer and the simulator's state after it."""

    reply: dict[str, Any] = Field(description="float-sim's event for the control line")
    sim: SimState


class DrillRow(Shape):
    """One row of the drill journal."""

    id: int
    ts: float
    client: str | None
    command: str = Field(description="the control line sent to float-sim")
    ok: bool
    reply: Any = Field(description="float-sim's answer, or the station's error")


class TruthPoint(Shape):
    t_s: float = Field(description="the float's mission time")
    top_m: float
    bottom_m: float


class TruthSeries(Shape):
    name: str
    label: str
    points: list[TruthPoint]


class TruthOverlay(Shape):
    """float-sim's ground truth for a stored mission, or why there is none."""

    mission_id: int
    available: bool
    reason: str | None = None
    run: dict[str, Any] | None = Field(None, description="id, started_at, samples")
    series: list[TruthSeries]


class ReplaySession(Shape):
    """The session that recorded a mission, as the events the dashboard got live."""

    mission: MissionSummary
    start: float
    end: float
    go_at: float | None = Field(description="the GO that started the flight (null: not in the journal)")
    lines: int
    truncated: bool
    events: list[dict[str, Any]] = Field(description="WebSocket events (events.schema.json), in order")
