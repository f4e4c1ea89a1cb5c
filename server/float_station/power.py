"""DOC-004 power figures: the float's POWER_TEST runs, from its ``SIG power*`` lines to the table.

The float measures (firmware power_test_job.h, docs/power.md): ``SIG power_begin`` opens a run, one
``SIG power`` per mode (waiting, filling, emptying) carries the current's mean and peak and the
battery voltage's mean and lowest, ``SIG power_end`` closes it. A closed run is stored (SQLite,
``power_runs``) whatever its result; the DOC-004 table is the latest run that completed. Buoyancy-change
mode is both legs together: the peak of either, the mean weighted by each leg's duration, the lower
voltage.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from .signals import PowerBeginSignal, PowerEndSignal, PowerSignal, SignalLine
from .store import Store

LEGS = ("filling", "emptying")
UNFINISHED = "unfinished"  # the cause of a run whose power_end the station never saw


@dataclass
class PowerRun:
    started_at: float
    wait_s: float
    stroke_u: float
    speed_hz: int
    u: float
    config_hash: str | None
    modes: dict[str, dict[str, Any]] = field(default_factory=dict)


def _mode(ev: PowerSignal) -> dict[str, Any]:
    return {
        "mean_a": round(ev.mean_ma / 1000.0, 4),
        "peak_a": round(ev.peak_ma / 1000.0, 4),
        "mean_v": round(ev.mean_mv / 1000.0, 3),
        "min_v": round(ev.min_mv / 1000.0, 3),
        "samples": ev.n,
        "dur_s": ev.dur_s,
    }


def doc004_table(modes: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    """DOC-004's rows: waiting mode, then buoyancy-change mode (both legs together), each with its
    peak and mean amps and the battery voltage; then each leg on its own."""
    rows: list[dict[str, Any]] = []
    if "waiting" in modes:
        rows.append({"mode": "waiting", **modes["waiting"]})
    legs = [modes[k] for k in LEGS if k in modes]
    if len(legs) == len(LEGS):
        total_s = sum(m["dur_s"] for m in legs)
        mean = sum(m["mean_a"] * m["dur_s"] for m in legs) / total_s if total_s > 0 else legs[0]["mean_a"]
        mean_v = sum(m["mean_v"] * m["dur_s"] for m in legs) / total_s if total_s > 0 else legs[0]["mean_v"]
        rows.append(
            {
                "mode": "buoyancy_change",
                "mean_a": round(mean, 4),
                "peak_a": max(m["peak_a"] for m in legs),
                "mean_v": round(mean_v, 3),
                "min_v": min(m["min_v"] for m in legs),
                "samples": sum(m["samples"] for m in legs),
                "dur_s": round(total_s, 2),
            }
        )
    rows += [{"mode": k, **modes[k]} for k in LEGS if k in modes]
    return rows


class PowerRuns:
    """Collects the run in progress from the float's signals and stores each one that ends."""

    def __init__(self, store: Store) -> None:
        self._store = store
        self._run: PowerRun | None = None

    def on_signal(self, ev: SignalLine, config_hash: str | None) -> dict[str, Any] | None:
        """Feeds one signal; returns the stored run when ``ev`` closed one."""
        if isinstance(ev, PowerBeginSignal):
            if self._run is not None:  # its end never arrived (a lost frame, a reset): kept, marked
                self._save(self._run, ev.ts, "aborted", UNFINISHED)
            self._run = PowerRun(ev.ts, ev.wait_s, ev.stroke_u, ev.speed_hz, ev.u, config_hash)
        elif isinstance(ev, PowerSignal) and self._run is not None:
            self._run.modes[ev.mode] = _mode(ev)
        elif isinstance(ev, PowerEndSignal) and self._run is not None:
            run, self._run = self._run, None
            return self._save(run, ev.ts, ev.result, ev.cause)
        return None

    def _save(self, run: PowerRun, ended_at: float, result: str, cause: str | None) -> dict[str, Any] | None:
        run_id = self._store.add_power_run(
            started_at=run.started_at,
            ended_at=ended_at,
            result=result,
            cause=cause,
            config_hash=run.config_hash,
            setup=json.dumps(
                {"wait_s": run.wait_s, "stroke_u": run.stroke_u, "speed_hz": run.speed_hz, "u": run.u}
            ),
            modes=json.dumps(run.modes),
        )
        return self._store.power_run(run_id)

    @property
    def running(self) -> bool:
        return self._run is not None


def figures(store: Store, limit: int = 20) -> dict[str, Any]:
    """DOC-004's figures: the latest completed run, and the latest ``limit`` runs of any result."""
    done = store.power_runs(1, done_only=True)
    return {
        "latest": run_body(done[0]) if done else None,
        "runs": [run_body(r) for r in store.power_runs(limit)],
    }


def run_body(row: dict[str, Any]) -> dict[str, Any]:
    """A stored run as REST and the export give it: its setup, result and DOC-004 table."""
    modes = json.loads(row["modes"])
    return {
        "id": row["id"],
        "started_at": row["started_at"],
        "ended_at": row["ended_at"],
        "result": row["result"],
        "cause": row["cause"],
        "config_hash": row["config_hash"],
        "setup": json.loads(row["setup"]),
        "table": doc004_table(modes),
    }
