"""`float-station download`'s progress bar: the station's download progress (records n / N, bytes, ETA
from the float's announced total) polled from GET /status while the download request runs."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, DownloadColumn, Progress, TaskID, TextColumn

POLL_S = 0.5


def describe(dl: dict[str, Any]) -> str:
    """One line for a download progress event: ``12 / 57 records, ETA 9 s`` (no total: ``12 records``)."""
    n, total = dl.get("records", 0), dl.get("total_records")
    text = f"{n} / {total} records" if total is not None else f"{n} records"
    eta = dl.get("eta_s")
    if eta is not None:
        text += f", ETA {eta:.0f} s"
    return text


def run_with_progress(
    download: Callable[[], Any],
    status: Callable[[], dict[str, Any]],
    stored_records: Callable[[Any], int],
    console: Console | None = None,
) -> Any:
    """Runs ``download`` (the blocking POST) in a thread and shows a bar from ``status()["download"]``
    until it returns; returns its result or raises its exception. ``stored_records(result)`` is how
    many records the stored mission holds: the bar ends there (full when it is the announced total)."""
    outcome: dict[str, Any] = {}

    def work() -> None:
        try:
            outcome["result"] = download()
        except BaseException as exc:  # SystemExit from the HTTP helper too: re-raised below
            outcome["error"] = exc

    worker = threading.Thread(target=work, name="download", daemon=True)
    worker.start()
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        DownloadColumn(),
        console=console,
        transient=False,
    ) as bar:
        task = bar.add_task("waiting for the float…", total=None)
        last: dict[str, Any] | None = None
        while worker.is_alive():
            worker.join(POLL_S)
            last = _poll(status) or last
            _update(bar, task, last)
        if "result" in outcome and last is not None:  # the last poll may predate the last records
            n = stored_records(outcome["result"])
            done = {**last, "records": n, "eta_s": None}
            if n == last.get("total_records"):
                done["bytes"] = last.get("total_bytes") or last.get("bytes", 0)
            _update(bar, task, done)
    if "error" in outcome:
        raise outcome["error"]
    return outcome["result"]


def _poll(status: Callable[[], dict[str, Any]]) -> dict[str, Any] | None:
    try:
        dl = status().get("download")
    except (Exception, SystemExit):  # a missed poll only delays the bar; the download itself reports errors
        return None
    return dl if isinstance(dl, dict) else None


def _update(bar: Progress, task: TaskID, dl: dict[str, Any] | None) -> None:
    if dl is None:
        return
    total = dl.get("total_bytes")
    bar.update(task, description=describe(dl), completed=dl.get("bytes", 0), total=total)
