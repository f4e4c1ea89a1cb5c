"""Rehearsal: the full MATE mission on a scenario (a fitted float's) flown by float-sim headless,
with the scenario's run.setup (the team's configuration and the tuned controller) before GO."""

from __future__ import annotations

from typing import Any

from . import simrun


def rehearse(scenario: dict[str, Any], seed: int = 1) -> dict[str, Any]:
    setup = list((scenario.get("run") or {}).get("setup") or [])
    run = simrun.run(scenario, setup, seed=seed)
    rep = run.report
    holds = [
        {
            "profile": h.get("profile"),
            "kind": h.get("kind"),
            "pass": h.get("pass"),
            "rms_err_m": h.get("rms_err_m"),
            "max_err_m": h.get("max_err_m"),
        }
        for h in rep.get("holds", [])
    ]
    return {
        "scenario": scenario.get("name", "?"),
        "pass": bool(rep["verdict"]["pass"]),
        "failed": [
            {"name": name, "detail": r.get("detail")}
            for name, r in (rep["verdict"].get("requirements") or {}).items()
            if not r.get("pass")
        ],
        "mission_time_s": rep.get("mission_time_s"),
        "hold_mission_time_s": rep.get("hold_mission_time_s"),
        "holds": holds,
        "ice_contacts": rep.get("judged_ice_contacts"),
        "surface_breaches": rep.get("surface_breaches"),
    }


def text(s: dict[str, Any]) -> str:
    lines = [f"rehearsal on {s['scenario']}: predicted MATE {'PASS' if s['pass'] else 'FAIL'}"]
    for h in s["holds"]:
        rms = h["rms_err_m"]
        mx = h["max_err_m"]
        lines.append(
            f"  profile {h['profile']} {h['kind']:<8} {'pass' if h['pass'] else 'FAIL'}  "
            f"hold error RMS {rms * 100 if rms is not None else float('nan'):.1f} cm, "
            f"max {mx * 100 if mx is not None else float('nan'):.1f} cm"
        )
    t = s["mission_time_s"]
    lines.append(f"  mission time {t:.0f} s" if t is not None else "  mission time: not completed")
    lines.append(f"  ice contacts {s['ice_contacts']}, surface breaches {s['surface_breaches']}")
    for r in s["failed"]:
        lines.append(f"  failed: {r.get('name')}: {r.get('detail')}")
    return "\n".join(lines)
