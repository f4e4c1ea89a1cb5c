"""What kind of flight a stored mission was, and the standard it is judged by.

A MATE run is judged by the MATE rules. A rehearsal is the same MATE mission flown where the depths are
not a pool's (the station's embedded float-sim, or the float in HIL mode): judged by MATE too, listed
as a rehearsal. The fitting test plan (fit/plan.py) flies one profile with its own holds (2.4 m, 0.9 m,
20 s): it is judged on the plan's profile, never listed as a MATE FAIL. The kind is read from what the
station recorded with the mission: the float profile at its GO and where it was flown.
"""

from __future__ import annotations

import math
from dataclasses import replace
from datetime import UTC, datetime
from typing import Any

from . import mate
from .fit import plan

KIND_LABELS = {"mate_run": "MATE run", "fit_plan": "fit test plan", "rehearsal": "rehearsal"}
_PLAN_FIELDS = ("count", "deep_bottom_m", "shallow_top_m", "tolerance_m", "hold_s")


def _same(a: Any, b: Any) -> bool:
    try:
        return math.isclose(float(a), float(b), abs_tol=1e-3)
    except (TypeError, ValueError):
        return False


def is_fit_plan(profile: dict[str, Any] | None) -> bool:
    """The mission profile at its GO is the fitting test plan's (PROFILE_SET 1 2.4 0.9 0.15 20 ...)."""
    fields = (profile or {}).get("fields") or {}
    return all(_same(fields.get(k), plan.PLAN_PROFILE_PARAMS[k]) for k in _PLAN_FIELDS)


def kind_of(mission: dict[str, Any], profile: dict[str, Any] | None) -> str:
    if is_fit_plan(profile):
        return "fit_plan"
    if mission.get("hil") or mission.get("simulated"):
        return "rehearsal"
    return "mate_run"


def plan_rules(base: mate.Rules, profile: dict[str, Any] | None) -> mate.Rules:
    """The fit plan's own standard: its one profile, its targets and tolerance, holds of hold_s."""
    f = (profile or {}).get("fields") or {}
    packets = int(round(float(f.get("hold_s", 20.0)) / base.packet_period_s)) + 1
    deep = float(f.get("deep_bottom_m", plan.PLAN_PROFILE_PARAMS["deep_bottom_m"]))
    tol = float(f.get("tolerance_m", plan.PLAN_PROFILE_PARAMS["tolerance_m"]))
    return replace(
        base,
        profiles=(1,),
        min_packets=2 * packets,
        deep_target_bottom_m=deep,
        shallow_target_top_m=float(f.get("shallow_top_m", plan.PLAN_PROFILE_PARAMS["shallow_top_m"])),
        tolerance_m=tol,
        hold_packets=packets,
        deep_band_as_written_m=(deep - tol, deep + tol),  # the plan states its band one way only
        deep_band="plus_minus",
    )


def go_at(mission: dict[str, Any], profile: dict[str, Any] | None) -> float | None:
    """When GO flew it (station clock, UTC seconds): the GO the station recorded, else the arrival of
    the live pre-descent packet GO makes the float send, else the float's own UTC on the pre-descent
    record."""
    for value in ((profile or {}).get("go_at"), mission.get("predescent_live_at")):
        if isinstance(value, int | float) and math.isfinite(value) and value > 0:
            return float(value)
    utc = (mission.get("predescent") or {}).get("utc_ms")
    if isinstance(utc, int | float) and not isinstance(utc, bool) and math.isfinite(utc) and utc > 0:
        return float(utc) / 1000.0
    return None


def iso_utc(seconds: float | None) -> str | None:
    """ISO 8601 in UTC to the second: 2026-12-22T07:31:05Z."""
    if seconds is None:
        return None
    return datetime.fromtimestamp(seconds, UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def judged(kind: str, mate_verdict: dict[str, Any], plan_verdict: dict[str, Any] | None) -> dict[str, Any]:
    """The verdict the list shows: by MATE for a MATE run or a rehearsal, by the plan for a fit plan."""
    if kind == "fit_plan" and plan_verdict is not None:
        ok = bool(plan_verdict["pass"])
        return {
            "standard": "fit test plan",
            "pass": ok,
            "summary": "plan flown" if ok else "plan not completed",
            "verdict": plan_verdict,
        }
    ok = bool(mate_verdict["pass"])
    return {"standard": "MATE 2026", "pass": ok, "summary": "PASS" if ok else "FAIL", "verdict": None}
