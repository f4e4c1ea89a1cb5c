"""Fit jobs for the REST route: the least-squares loop runs in a worker thread (never on the event
loop), reporting evaluations against its budget; results stay in memory for the session."""

from __future__ import annotations

import asyncio
import itertools
import threading
import time
from dataclasses import dataclass, field
from typing import Any

from . import log as fitlog
from . import model, report

MAX_JOBS = 16  # finished jobs kept (each holds a plot and a scenario: a few hundred kB)


@dataclass
class FitJob:
    id: int
    source: str
    state: str = "running"  # running | done | failed
    evaluations: int = 0
    max_evaluations: int = field(default_factory=model.plant_runs_budget)
    error: str | None = None
    result: model.FitResult | None = None
    started_at: float = field(default_factory=time.time)
    png: bytes | None = None

    def as_dict(self) -> dict[str, Any]:
        body: dict[str, Any] = {
            "id": self.id,
            "source": self.source,
            "state": self.state,
            "progress": {"plant_runs": self.evaluations, "max": self.max_evaluations},
            "error": self.error,
        }
        if self.result is not None:
            body["report"] = report.report(self.result)
            body["scenario"] = report.scenario(self.result, f"fitted_{self.source}")
            body["plot"] = f"/api/v1/fit/jobs/{self.id}/plot.png"
        return body


class FitJobs:
    def __init__(self) -> None:
        self._jobs: dict[int, FitJob] = {}
        self._ids = itertools.count(1)
        self._lock = threading.Lock()

    def get(self, job_id: int) -> FitJob | None:
        with self._lock:
            return self._jobs.get(job_id)

    def start(self, log: fitlog.FitLog, geo: model.FloatGeometry) -> FitJob:
        """Checks the log now (a bad one is refused at once, with what the fit needs), fits in a thread."""
        fitlog.check(log)
        job = FitJob(next(self._ids), log.source)
        with self._lock:
            self._jobs[job.id] = job
            for old in sorted(self._jobs)[:-MAX_JOBS]:
                if self._jobs[old].state != "running":
                    del self._jobs[old]

        def progress(evaluations: int, _cost: float) -> None:
            job.evaluations = evaluations

        def work() -> None:
            try:
                job.result = model.fit(log, geo, progress=progress)
                job.png = report.plot_png(job.result)
                job.state = "done"
            except (fitlog.FitDataError, ValueError, RuntimeError) as exc:
                job.error = str(exc)
                job.state = "failed"

        asyncio.get_running_loop().run_in_executor(None, work)
        return job
