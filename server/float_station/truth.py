"""float-sim's ground truth beside a stored mission: the truth overlay of the mission view.

float-sim prints a truth line every half simulated second (``--truth-every``); the station keeps the
lines after each accepted GO as one run (sim_store.py). A downloaded mission is matched to the run of
the flight it holds: the run that began when the station saw that mission's live pre-descent packet
(GO), else the latest run begun before the download that covers the mission's time span. Time is the
float's own mission time (seconds since GO), so the truth lines up with the records' ``time_s``
whatever the simulator's pace.
"""

from __future__ import annotations

import math
from typing import Any

from .sim_store import SimStore

MAX_RUN_S = 3600.0  # mission seconds kept per run: an idle float at the surface needs no more
MATCH_WINDOW_S = 120.0  # wall seconds between the live pre-descent packet and the run's first sample


def _finite(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value) if math.isfinite(value) else None


class TruthRecorder:
    """Truth lines in, runs and samples out (one run per float-sim process and GO)."""

    def __init__(self, store: SimStore) -> None:
        self.store = store
        self._key: tuple[int, int] | None = None
        self._run: int | None = None
        self.last: dict[str, Any] | None = None  # the latest truth line, for the panel

    def on_truth(self, ev: dict[str, Any], sim_pid: int, now: float) -> None:
        go = ev.get("go")
        t = _finite(ev.get("mission_t_s"))
        top, bottom = _finite(ev.get("top_m")), _finite(ev.get("bottom_m"))
        if top is None or bottom is None:
            return  # a broken line: nothing to keep
        self.last = {"t_s": _finite(ev.get("t_s")), "mission_t_s": t, "top_m": top, "bottom_m": bottom}
        if not isinstance(go, int) or isinstance(go, bool) or go < 1 or t is None or t < 0:
            return  # before the first GO: no mission to compare with
        key = (sim_pid, go)
        if key != self._key:
            self._key = key
            self._run = self.store.begin_run(now, sim_pid, go)
        if t > MAX_RUN_S or self._run is None:
            return
        link = ev.get("link_up")
        self.store.add_sample(
            self._run,
            t,
            now,
            top,
            bottom,
            _finite(ev.get("velocity_m_s")),
            link if isinstance(link, bool) else None,
        )


def run_for_mission(
    mission: dict[str, Any], runs: list[dict[str, Any]], last_time_s: float | None
) -> dict[str, Any] | None:
    """The truth run of the flight a stored mission holds, or None."""
    live = _finite(mission.get("predescent_live_at"))
    if live is not None:
        near = [r for r in runs if abs(r["started_at"] - live) <= MATCH_WINDOW_S]
        if near:
            return min(near, key=lambda r: abs(r["started_at"] - live))
    started = _finite(mission.get("started_at"))
    if started is None:
        return None
    before = [r for r in runs if r["started_at"] <= started and r["samples"]]
    if last_time_s is not None:
        # The truth must span the flight the records show (not a GO that was stopped at once).
        before = [r for r in before if (r["last_t_s"] or 0) >= 0.9 * min(last_time_s, MAX_RUN_S)]
    return before[-1] if before else None


def overlay(store: SimStore, mission: dict[str, Any], records: list[dict[str, Any]]) -> dict[str, Any]:
    """The series the mission view draws over the reported trace."""
    times = [t for r in records if (t := _finite((r.get("packet") or {}).get("time_s"))) is not None]
    run = run_for_mission(mission, store.runs(), max(times) if times else None)
    body: dict[str, Any] = {"mission_id": mission["id"], "series": []}
    if run is None:
        body["available"] = False
        body["reason"] = (
            "no ground truth for this mission: it was not flown on this station's embedded float-sim "
            "(a real float, another station, or a flight from before truth was recorded)"
        )
        return body
    body["available"] = True
    body["run"] = {"id": run["id"], "started_at": run["started_at"], "samples": run["samples"]}
    body["series"].append(
        {
            "name": "truth",
            "label": "float-sim ground truth",
            "points": [
                {"t_s": s["mission_t_s"], "top_m": s["top_m"], "bottom_m": s["bottom_m"]}
                for s in store.samples(run["id"])
            ],
        }
    )
    return body
