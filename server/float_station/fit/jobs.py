"""Fit jobs for the REST route: the least-squares loop runs in a worker process of its own (spawned:
CPU-bound work never holds the interpreter lock the event loop needs, nor a thread of the station's
pool), reporting evaluations against its budget over a pipe; at most MAX_RUNNING fits run at once and
the others wait their turn; results stay in memory for the session."""

from __future__ import annotations

import itertools
import multiprocessing
import threading
import time
from dataclasses import dataclass, field
from typing import Any

from . import log as fitlog
from . import model, report, simrun

MAX_JOBS = 16  # finished jobs kept (each holds a plot and a scenario: a few hundred kB)
MAX_RUNNING = 1  # fits at once (2 cores: one for the station and the float-sim it runs)
_SPAWN = multiprocessing.get_context("spawn")


def _fit_in_child(
    conn: Any,
    log: fitlog.FitLog,
    geo: model.FloatGeometry,
    flown: list[str] | None,
    truth: list[tuple[float, float]] | None,
) -> None:
    """The child's side: progress as ("progress", n), then ("done", result, png, twin) or ("failed", why).
    ``flown``: the mission's settings; the twin then flies them (predict.py)."""
    from ..heavy import lower_priority

    lower_priority()  # the station's event loop gets the CPU first
    try:
        result = model.fit(log, geo, progress=lambda n, _cost: conn.send(("progress", n)))
        twin: dict[str, Any] | None = None
        if flown is not None:
            from . import predict

            try:
                twin = predict.predict(result, flown)
            except (simrun.SimRunError, fitlog.FitDataError, ValueError, OSError) as exc:
                twin = {"error": f"the twin could not fly the mission: {exc}"}
        conn.send(("done", result, report.plot_png(result, twin=twin, truth=truth), twin))
    except (fitlog.FitDataError, ValueError, RuntimeError) as exc:
        conn.send(("failed", str(exc)))
    finally:
        conn.close()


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
    geometry: dict[str, Any] | None = None  # geometry.resolve's account: inputs, sources, what they move
    twin: dict[str, Any] | None = None  # predict.py: the twin flying the mission's settings
    truth_samples: int = 0  # float-sim's ground truth drawn in the plot (embedded float-sim only)

    def as_dict(self) -> dict[str, Any]:
        body: dict[str, Any] = {
            "id": self.id,
            "source": self.source,
            "state": self.state,
            "progress": {"plant_runs": self.evaluations, "max": self.max_evaluations},
            "error": self.error,
        }
        if self.result is not None:
            body["report"] = report.report(self.result, self.geometry)
            body["report"]["truth_samples"] = self.truth_samples
            if self.twin is not None:
                body["report"]["twin"] = {k: v for k, v in self.twin.items() if k not in ("t_s", "top_m")}
            body["scenario"] = report.scenario(self.result, f"fitted_{self.source}")
            body["plot"] = f"/api/v1/fit/jobs/{self.id}/plot.png"
        return body


class FitJobs:
    def __init__(self) -> None:
        self._jobs: dict[int, FitJob] = {}
        self._ids = itertools.count(1)
        self._lock = threading.Lock()
        self._turns = threading.BoundedSemaphore(MAX_RUNNING)
        self._children: set[Any] = set()

    def close(self) -> None:
        """Ends every running fit at once (the station is stopping)."""
        for child in list(self._children):
            child.terminate()

    def get(self, job_id: int) -> FitJob | None:
        with self._lock:
            return self._jobs.get(job_id)

    def start(
        self,
        log: fitlog.FitLog,
        geo: model.FloatGeometry,
        geometry: dict[str, Any] | None = None,
        flown: list[str] | None = None,
        truth: list[tuple[float, float]] | None = None,
    ) -> FitJob:
        """Checks the log now (a bad one is refused at once, with what the fit needs), fits in a thread."""
        fitlog.check(log)
        job = FitJob(next(self._ids), log.source, geometry=geometry, truth_samples=len(truth or []))
        with self._lock:
            self._jobs[job.id] = job
            for old in sorted(self._jobs)[:-MAX_JOBS]:
                if self._jobs[old].state != "running":
                    del self._jobs[old]

        def work() -> None:
            with self._turns:
                job.state = "running"
                parent, child_end = _SPAWN.Pipe(duplex=False)
                child = _SPAWN.Process(
                    target=_fit_in_child, args=(child_end, log, geo, flown, truth), daemon=True
                )
                child.start()
                child_end.close()
                self._children.add(child)
                try:
                    self._follow(job, parent)
                finally:
                    self._children.discard(child)
                    child.join(timeout=5)

        threading.Thread(target=work, name=f"fit-{job.id}", daemon=True).start()
        return job

    @staticmethod
    def _follow(job: FitJob, conn: Any) -> None:
        while True:
            try:
                msg = conn.recv()
            except (EOFError, OSError):
                if job.state == "running":
                    job.error, job.state = "the fit's worker process ended without a result", "failed"
                return
            if msg[0] == "progress":
                job.evaluations = int(msg[1])
            elif msg[0] == "done":
                job.result, job.png, job.twin, job.state = msg[1], msg[2], msg[3], "done"
                return
            else:
                job.error, job.state = str(msg[1]), "failed"
                return
