"""The scripting example (docs/station-api.md) works as printed: it flies a mission on float-sim and
saves the CSV."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "station"))
sys.path.insert(0, str(ROOT / "tests" / "integration"))

from harness import run_station  # noqa: E402
from sim_harness import sim_settings  # noqa: E402


def readme_script() -> str:
    text = (ROOT / "docs" / "station-api.md").read_text()
    section = text.split("## Example script (plain HTTP)", 1)[1]
    return section.split("```python\n", 1)[1].split("```", 1)[0]


@pytest.mark.sim
def test_readme_script_flies_a_mission_and_saves_a_passing_csv(tmp_path: Path) -> None:
    settings = sim_settings(tmp_path)
    with run_station(settings) as st:
        st.wait_status(lambda b: b["serial"]["connected"] and b["bridge"] is not None, timeout=20)
        script = readme_script().replace("http://127.0.0.1:8000", st.base)
        done = subprocess.run(
            [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=240
        )
    assert done.returncode == 0, done.stderr
    assert "MATE PASS" in done.stdout
    (csv,) = tmp_path.glob("mission-*.csv")
    header = csv.read_text().splitlines()[0]
    assert header.startswith("company_number,profile_id,time_s,pressure_kpa,depth_m,phase,sensor_depth_m")
