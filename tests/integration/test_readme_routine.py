"""README's deck routine followed literally: its shell block runs line by line, as printed, against a
station on float-sim, and flies GO -> the dive -> download -> CSV. The CSV it writes must hold the
stored mission's packets, every judge packet of every hold among them. A routine edited into
something that does not work (a command that fails, a step dropped or out of order) fails here."""

from __future__ import annotations

import csv
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "station"))
from harness import run_station  # noqa: E402
from sim_harness import needs_sim, sim_settings  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.executable).parent  # float-station is installed beside the interpreter
BLOCK = re.compile(r"<!-- deck-routine:begin -->\n```sh\n(.*?)```\n<!-- deck-routine:end -->", re.S)

pytestmark = pytest.mark.sim


def routine() -> list[str]:
    found = BLOCK.search((ROOT / "README.md").read_text())
    assert found, "README.md has no deck routine between <!-- deck-routine:begin/end --> in a ```sh block"
    return [line for line in found[1].splitlines() if line.strip() and not line.lstrip().startswith("#")]


def words(line: str) -> list[str]:
    return shlex.split(line, comments=True)


def step_index(lines: list[str], test: object) -> int:
    for i, line in enumerate(lines):
        if test(words(line)):  # type: ignore[operator]
            return i
    raise AssertionError(f"the deck routine lacks a step; it has {lines}")


def test_the_routine_flies_go_then_waits_downloads_and_writes_the_csv() -> None:
    lines = routine()
    assert all(words(line)[0] == "float-station" for line in lines), lines
    go = step_index(lines, lambda w: w[1:3] == ["send", "GO"])
    back = step_index(lines[go:], lambda w: w[1] == "wait") + go
    download = step_index(lines[back:], lambda w: w[1] == "download") + back
    export = step_index(lines[download:], lambda w: w[1] == "export" and "-o" in w) + download
    assert go < back < download < export, lines


@needs_sim
def test_the_readme_deck_routine_as_printed_stores_the_mission_and_its_csv(tmp_path: Path) -> None:
    lines = routine()
    export = next(words(line) for line in lines if words(line)[1] == "export")
    csv_file = tmp_path / export[export.index("-o") + 1]
    # As `make run` starts it: the automatic download on (the README's step 7 says so).
    with run_station(sim_settings(tmp_path, auto_download=True)) as st:
        env = {**os.environ, "FLOAT_STATION_URL": st.base}
        env["PATH"] = f"{VENV_BIN}{os.pathsep}{env.get('PATH', '')}"
        env.pop("FLOAT_STATION_TOKEN", None)
        for line in lines:
            done = subprocess.run(
                ["bash", "-c", line], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
            )
            assert done.returncode == 0, f"README's `{line}` failed:\n{done.stdout}\n{done.stderr}"
        (listed,) = st.http.get("/missions").json()
        mission = st.http.get(f"/missions/{listed['id']}").json()

    assert mission["complete"] and mission["verdict"]["pass"], mission["verdict"]
    with csv_file.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == mission["record_count"] == len(mission["records"]) > 0
    in_csv = {(round(float(r["time_s"]), 2), r["phase"]) for r in rows}
    judged = [
        (round(e["time_s"], 2), e["phase"])
        for profile in mission["verdict"]["profiles"]
        for req in profile["requirements"]
        for e in req["evidence"]
    ]
    assert len(judged) >= 2 * 2 * 7, mission["verdict"]["profiles"]  # two profiles, two holds of seven
    assert not [p for p in judged if p not in in_csv], "judge packets missing from README's CSV"
    assert csv_file.with_suffix(".profile.json").is_file()
