"""The fault matrix's short run (`bench/faults.py --quick`): every command kind under 0 % and 30 % link
loss and under burst outages, a mission + download each, and headless missions with an ESPA reset
and the serial line / radio lost during the download. The radio-drops row is in the full run only
(`make faults`); the resume by record range is tested in test_download_resume.py. Against the real
float-sim (ESPA + ESPB firmware)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("fault_matrix", ROOT / "bench" / "faults.py")
assert _spec is not None and _spec.loader is not None
faults = importlib.util.module_from_spec(_spec)
sys.modules["fault_matrix"] = faults  # dataclasses look their module up here
_spec.loader.exec_module(faults)

pytestmark = [
    pytest.mark.sim,
    pytest.mark.skipif(not faults.SIM.exists(), reason="build/float-sim not built (make build)"),
    pytest.mark.timeout(240),
]


@pytest.fixture(scope="module")
def rows() -> list[dict[str, Any]]:
    return faults.matrix(quick=True, speed=40.0)


def test_every_row_has_the_report_columns(rows: list[dict[str, Any]]) -> None:
    assert len(rows) >= 6
    for r in rows:
        for key in ("fault", "commands", "duplicates", "lost_commands", "records_lost", "recovery_s"):
            assert key in r, (r["fault"], key)


def test_no_command_runs_twice(rows: list[dict[str, Any]]) -> None:
    assert [(r["fault"], r["duplicates"]) for r in rows if r["duplicates"]] == []


def test_no_command_is_left_in_flight_or_acked_without_running(rows: list[dict[str, Any]]) -> None:
    assert [(r["fault"], r["lost_commands"], r.get("notes")) for r in rows if r["lost_commands"]] == []


def test_every_command_kind_is_exercised_and_committed(rows: list[dict[str, Any]]) -> None:
    for r in rows:
        if "committed_once" in r and "gave_up" in r:  # command-cycle rows
            # one attempt per command at least; every logical command got through (after retries)
            assert r["commands"] >= len(faults.TOUR) + 4, r["fault"]
            assert r["gave_up"] == 0, (r["fault"], r.get("notes"))
            assert r["failed_but_executed"] == 0 and r["phantom_commits"] == 0, r["fault"]


def test_no_record_is_lost_and_every_download_completes(rows: list[dict[str, Any]]) -> None:
    assert [(r["fault"], r["records_lost"]) for r in rows if r["records_lost"]] == []
    assert [r["fault"] for r in rows if not r["download_complete"]] == []
    assert all(r["records"] > 0 for r in rows)


def test_an_espa_reset_mid_mission_keeps_the_log(rows: list[dict[str, Any]]) -> None:
    reset = next(r for r in rows if r["fault"].startswith("ESPA reset mid-mission"))
    assert reset["espa_boots"] == 2
    assert reset["records"] > 1 and reset["records_lost"] == 0
