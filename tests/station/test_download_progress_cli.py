"""`float-station download`'s progress bar: n / N records, bytes and ETA from the station's progress,
ending at the stored mission's count; an older float (no total) shows the count only."""

from __future__ import annotations

import io
import threading
from typing import Any

import crafted
from fake_espb import FakeEspb
from harness import RunningStation
from rich.console import Console
from test_download_total import _numbered

from float_station import cli
from float_station.download_progress import describe, run_with_progress


def test_describe_reads_like_the_dashboard() -> None:
    assert describe({"records": 12, "total_records": 57, "eta_s": 9.4}) == "12 / 57 records, ETA 9 s"
    assert describe({"records": 12, "total_records": None}) == "12 records"


def test_the_bar_ends_at_the_stored_count() -> None:
    polls = iter(
        [{"download": {"records": 5, "bytes": 1000, "total_records": 57, "total_bytes": 13000, "eta_s": 9}}]
        + [{"download": None}] * 1000
    )
    polled_twice = threading.Semaphore(0)

    def poll() -> dict[str, Any]:
        polled_twice.release()
        return next(polls)

    def download() -> str:
        # the download lasts until the bar has shown the progress poll and polled once more
        for _ in range(2):
            assert polled_twice.acquire(timeout=30)
        return "stored"

    out = io.StringIO()
    assert run_with_progress(download, poll, lambda _: 57, Console(file=out, width=100)) == "stored"
    assert "57 / 57 records" in out.getvalue() and "13.0/13.0 kB" in out.getvalue()


def test_an_error_from_the_download_is_raised_after_the_bar() -> None:
    def download() -> Any:
        raise SystemExit("float-station: HTTP 504: download not finished")

    try:
        run_with_progress(download, lambda: {}, lambda _: 0, Console(file=io.StringIO()))
    except SystemExit as exc:
        assert "504" in str(exc)
    else:
        raise AssertionError("the download's error was swallowed")


def test_cli_download_against_a_station(station: RunningStation, espb: FakeEspb, capsys: Any) -> None:
    espb.records = _numbered(crafted.mission())
    espb.announce_total = True
    assert cli.main(["download", "--url", station.base, "--timeout", "10"]) == 0
    out = capsys.readouterr().out
    assert f"mission 1: {len(espb.records)} records" in out
