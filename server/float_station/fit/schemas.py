"""Response models of the fit routes (api/fit.py). Like schemas.py: in the OpenAPI document, extra keys
kept (a report field added later is never dropped)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from ..schemas import Shape


class FitProgress(Shape):
    plant_runs: int = Field(description="runs of float-sim's plant so far")
    max: int = Field(description="the fit's budget of plant runs")


class FitJobView(Shape):
    """A fit: running, done (with its report, scenario and plot) or failed (with why)."""

    id: int
    source: str = Field(description="the mission or file fitted")
    state: Literal["running", "done", "failed"]
    progress: FitProgress
    error: str | None
    report: dict[str, Any] | None = Field(
        None,
        description="each parameter's value, sigma and unit; the fitted parameters' correlation; "
        "residual_rms_m; controller settings",
    )
    scenario: dict[str, Any] | None = Field(None, description="float-sim scenario JSON for this float")
    plot: str | None = Field(None, description="where the measured vs refitted plot is")


class AppliedSetting(Shape):
    name: str
    value: float
    ack: str | None


class FitApplied(Shape):
    """The fit's controller settings, each sent as CASCADE_SET."""

    applied: list[AppliedSetting]
    persisted: bool = Field(
        description="true: the float stored them in its profile (CONFIG_GET read back) and the station "
        "expects that profile from now on"
    )
    note: str


class FitPlanRun(Shape):
    """The fitting test plan flown and downloaded; the MATE profile put back."""

    mission: dict[str, Any] = Field(description="the downloaded mission (as POST /missions/download)")
    flash_log: dict[str, Any] | None = Field(
        None, description="its whole flash log fetched over the radio (as POST /missions/{id}/flash-log)"
    )
    profile_restored: dict[str, Any]
    next: str = Field(description="what to do next (fit the mission from its radio log)")
