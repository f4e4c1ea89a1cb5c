"""`float-station wait` and `export last` against a station on float-sim: wait says what the float is
busy with and gives up with exit status 1 at its timeout, returns 0 once the float is back; `export
last` names what to do when nothing is stored yet."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))
from harness import run_station  # noqa: E402
from sim_harness import needs_sim, sim_settings  # noqa: E402

CLI = Path(sys.executable).parent / "float-station"
pytestmark = [pytest.mark.sim, needs_sim]


def cli(base: str, *args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "FLOAT_STATION_URL": base}
    env.pop("FLOAT_STATION_TOKEN", None)
    return subprocess.run([str(CLI), *args], capture_output=True, text=True, timeout=timeout, env=env)


def test_wait_times_out_during_the_dive_then_returns_once_the_float_is_back(tmp_path: Path) -> None:
    with run_station(sim_settings(tmp_path)) as st:
        none_yet = cli(st.base, "export", "last", "-o", str(tmp_path / "m.csv"))
        assert none_yet.returncode != 0 and "no mission stored yet" in none_yet.stderr
        assert cli(st.base, "wait", "--timeout", "120").returncode == 0  # the boot homing
        assert cli(st.base, "send", "COMPANY_SET", "company=R07").returncode == 0
        assert cli(st.base, "wait", "--timeout", "60").returncode == 0
        assert cli(st.base, "send", "GO").returncode == 0
        busy = cli(st.base, "wait", "--timeout", "0.5")
        assert busy.returncode == 1, busy.stdout + busy.stderr
        assert "GO executing" in busy.stderr and "not idle after 0.5 s" in busy.stderr
        back = cli(st.base, "wait", "--timeout", "240")
        assert back.returncode == 0, back.stderr
        assert "float idle: CONNECTED_W_DATA" in back.stdout
        assert st.status()["bridge"]["state"] == "CONNECTED_W_DATA"
