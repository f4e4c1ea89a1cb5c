"""The CLI against a running station, `serve` without float-sim, and the dashboard's static files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import crafted
from fake_espb import FakeEspb
from harness import RunningStation

CLI = [sys.executable, "-m", "float_station.cli"]


def _cli(station: RunningStation, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CLI, args[0], "--url", station.base, *args[1:]], capture_output=True, text=True, timeout=60
    )


def test_cli_send_status_download_missions_export(
    station: RunningStation, espb: FakeEspb, tmp_path: Path
) -> None:
    r = _cli(station, "send", "GO")
    assert r.returncode == 0 and r.stdout.startswith("GO: GO_RECVD"), r.stderr
    station.wait_status(lambda b: b["command"] is None)
    r = _cli(station, "send", "SYRINGE_SET", "u=0.5", "dur_s=2")
    assert r.returncode == 0 and "SYRINGE_SET_RECVD" in r.stdout
    espb.wait_received(lambda line: line == "SYRINGE_SET 0.5 2")
    station.wait_status(lambda b: b["command"] is None)

    r = _cli(station, "send", "COMPANY_SET", "company=1234")  # text that looks like a number stays text
    assert r.returncode == 0, r.stderr
    espb.wait_received(lambda line: line == "COMPANY_SET 1234")
    station.wait_status(lambda b: b["command"] is None)

    r = _cli(station, "status", "--refresh")
    assert r.returncode == 0 and json.loads(r.stdout)["bridge"]["line"] == espb.status_line()

    espb.records = crafted.mission()
    r = _cli(station, "download")
    assert r.returncode == 0 and "39 records, MATE PASS" in r.stdout, r.stderr
    r = _cli(station, "missions")
    assert r.returncode == 0 and r.stdout.startswith("1\t39 records\tcomplete\tMATE PASS")
    out = tmp_path / "m.csv"
    r = _cli(station, "export", "1", "-o", str(out))
    assert r.returncode == 0 and out.read_bytes() == station.http.get("/missions/1.csv").content
    r = _cli(station, "export", "1", "--format", "json")
    assert json.loads(r.stdout)["mission"]["id"] == 1
    # The spreadsheet exports (docs/judges-and-csv.md), each the station's own bytes.
    for fmt, suffix in (("sheet", ".sheet.csv"), ("judge", ".judge.csv"), ("meta", ".meta.json")):
        r = subprocess.run(
            [*CLI, "export", "1", "--format", fmt, "--url", station.base], capture_output=True, timeout=30
        )
        assert r.returncode == 0 and r.stdout == station.http.get(f"/missions/1{suffix}").content, r.stderr


def test_cli_marks_a_hil_mission(station: RunningStation, espb: FakeEspb) -> None:
    espb.records = [line[:-1] + ',"hil":1}' for line in crafted.mission()]
    r = _cli(station, "download")
    assert r.returncode == 0 and "MATE PASS - HIL: simulated depth, not a wet run" in r.stdout, r.stderr
    r = _cli(station, "missions")
    assert r.returncode == 0 and r.stdout.startswith(
        "1\t39 records\tcomplete\tMATE PASS\tHIL (simulated depth)"
    )


def test_cli_reports_errors_with_the_station_message(station: RunningStation) -> None:
    r = _cli(station, "send", "SYRINGE_SET", "u=2", "dur_s=1")
    assert (
        r.returncode != 0 and "HTTP 422" in r.stderr and "parameter u must be a number in [0, 1]" in r.stderr
    )
    r = _cli(station, "send", "PID_STEP", "depth_m=deep")
    assert r.returncode != 0 and "depth_m must be a number in [0.1, 5] m; got 'deep'" in r.stderr
    r = _cli(station, "send", "PID_STEP", "depth")
    assert r.returncode != 0 and "NAME=VALUE" in r.stderr
    r = _cli(station, "export", "42")
    assert r.returncode != 0 and "HTTP 404" in r.stderr
    r = subprocess.run(
        [*CLI, "status", "--url", "http://127.0.0.1:9"], capture_output=True, text=True, timeout=30
    )
    assert r.returncode != 0 and "cannot reach the station" in r.stderr


def test_serve_without_float_sim_says_to_run_make_build(tmp_path: Path) -> None:
    r = subprocess.run(
        [*CLI, "--sim-binary", str(tmp_path / "nope"), "--db", str(tmp_path / "db.sqlite3")],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert r.returncode == 2 and "make build" in r.stderr and str(tmp_path / "nope") in r.stderr


def test_dashboard_and_vendored_chartjs_are_served(station: RunningStation) -> None:
    web = station.settings.web_dir
    r = station.http.get(station.base + "/")
    assert r.status_code == 200 and "text/html" in r.headers["content-type"]
    if (web / "index.html").is_file():
        assert r.text == (web / "index.html").read_text()
        main = station.http.get(station.base + "/src/main.js")
        assert main.status_code == 200 and "javascript" in main.headers["content-type"]
    chart = web / "node_modules/chart.js/dist/chart.umd.js"
    if chart.is_file():
        r = station.http.get(station.base + "/vendor/chart.js")
        assert r.status_code == 200 and r.content == chart.read_bytes()
        assert "javascript" in r.headers["content-type"]
    assert station.http.get(station.base + "/no-such-file.js").status_code == 404
