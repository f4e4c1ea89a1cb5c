"""`float-station serve --scenario FIT.scenario.json` flies the scenario's tuned run.setup on the embedded
float-sim, as `rehearse` does: the float's profile read back (CONFIG_GET) has the tuned values once the
station says so; a run.setup line the command table does not take is refused at start, naming it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest
from sim_harness import SIM, needs_sim

from float_station.testing import free_port, stop_process

pytestmark = [needs_sim, pytest.mark.sim]
CLI = Path(sys.executable).parent / "float-station"
TUNED = {"kb_mps2": 0.0612, "drag_per_m": 0.7125, "neutral_initial": 0.4375}


def _scenario(tmp_path: Path, setup: list[str]) -> Path:
    path = tmp_path / "twin.fit.scenario.json"
    path.write_text(json.dumps({"name": "twin", "run": {"setup": setup}}))
    return path


def test_serve_applies_the_scenarios_tuned_setup(tmp_path: Path) -> None:
    setup = [f"CASCADE_SET {k} {v}" for k, v in TUNED.items()] + ["SYRINGE_SET 0.5 10"]
    port = free_port()
    log = tmp_path / "station.log"
    cmd = [str(CLI), "serve", "--scenario", str(_scenario(tmp_path, setup)), "--port", str(port)]
    cmd += [
        "--sim-speed",
        "20",
        "--db",
        str(tmp_path / "st.sqlite3"),
        "--sim-data-dir",
        str(tmp_path / "sim"),
    ]
    with log.open("wb") as out:
        proc = subprocess.Popen(
            cmd, stdout=out, stderr=subprocess.STDOUT, env={**os.environ, "FLOAT_SIM": str(SIM)}
        )
    base = f"http://127.0.0.1:{port}/api/v1"
    try:
        deadline = time.monotonic() + 120
        sent: list[str] = []
        after = 0
        while not all(any(line.startswith(f"CASCADE_SET {k} ") for line in sent) for k in TUNED):
            assert proc.poll() is None, log.read_text()
            assert time.monotonic() < deadline, f"run.setup never sent: {sent} {log.read_text()[-2000:]}"
            try:
                page = httpx.get(
                    f"{base}/journal", params={"after_id": after, "limit": 5000}, timeout=5
                ).json()
            except httpx.HTTPError:
                page = []
            after = max([after, *(r["id"] for r in page)])
            sent += [r["text"] for r in page if r["direction"] == "tx"]
            time.sleep(0.3)
        assert not any(line.startswith("SYRINGE_SET") for line in sent), "a bench job is not flown by serve"
        while httpx.get(f"{base}/status", timeout=5).json().get("command"):
            time.sleep(0.1)
        r = httpx.post(f"{base}/float/read", timeout=60)
        assert r.status_code == 200, r.text
        fields = r.json()["float"]["fields"]
        for name, value in TUNED.items():
            assert fields[name] == pytest.approx(value, rel=1e-5), (name, fields[name])
        assert httpx.get(f"{base}/status", timeout=5).json()["simulator"]["scenario"] == "twin"
    finally:
        stop_process(proc)


def test_serve_refuses_a_setup_line_the_table_does_not_take(tmp_path: Path) -> None:
    bad = _scenario(tmp_path, ["CASCADE_SET kb_mps2 fast"])
    r = subprocess.run(
        [str(CLI), "serve", "--scenario", str(bad), "--port", "1"], capture_output=True, text=True
    )
    assert r.returncode == 2 and "run.setup" in r.stderr and "'CASCADE_SET kb_mps2 fast'" in r.stderr, (
        r.stderr
    )
    bad = _scenario(tmp_path, ["FLY_AWAY 1"])
    r = subprocess.run(
        [str(CLI), "serve", "--scenario", str(bad), "--port", "1"], capture_output=True, text=True
    )
    assert r.returncode == 2 and "FLY_AWAY is no command" in r.stderr, r.stderr
