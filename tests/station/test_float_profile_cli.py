"""`float-station float show | diff | apply | export | reset | venue` against a station and a scripted
float that keeps a profile; `export ID -o FILE.csv` writes the mission's profile beside its CSV."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import crafted
import pytest
from fake_espb import FakeEspb
from harness import RunningStation, make_settings, run_station
from profile_float import ProfileFloat
from test_float_profile_station import sent_setters, team_file

from float_station.profiles import document

CLI = [sys.executable, "-m", "float_station.cli"]


@pytest.fixture
def st(tmp_path: Path, espb: FakeEspb) -> Iterator[tuple[RunningStation, ProfileFloat]]:
    pf = ProfileFloat(espb)
    with run_station(make_settings(tmp_path, espb.url)) as s:
        s.wait_linked()
        yield s, pf


def _float(s: RunningStation, *args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CLI, "float", "--url", s.base, *args], capture_output=True, text=True, timeout=60, input=stdin
    )


def test_show_diff_apply_with_its_prompt_and_export(
    st: tuple[RunningStation, ProfileFloat], espb: FakeEspb, tmp_path: Path
) -> None:
    s, pf = st
    team = tmp_path / "team.json"
    team.write_text(team_file())
    r = _float(s, "show")
    assert r.returncode == 0 and f"float hash {pf.hash}" in r.stdout and "expected   - (none)" in r.stdout
    r = _float(s, "diff", str(team))
    assert (
        r.returncode == 0 and "float_length_m" in r.stdout and "-> CASCADE_SET float_length_m 0.8" in r.stdout
    )
    r = _float(s, "apply", str(team), stdin="n\n")  # the prompt, answered no: nothing sent
    assert r.returncode == 1 and "nothing sent" in r.stdout and sent_setters(espb) == []
    r = _float(s, "apply", str(team), stdin="y\n")
    assert r.returncode == 0 and "applied and verified" in r.stdout, r.stderr
    assert pf.hash == json.loads(team.read_text())["hash"]
    out = tmp_path / "exported.json"
    r = _float(s, "export", str(out))
    assert r.returncode == 0 and out.read_bytes() == team.read_bytes()
    r = _float(s, "show")
    assert "differ" not in r.stdout and f"expected   {pf.hash}" in r.stdout


def test_send_go_is_refused_naming_the_field_until_forced(
    st: tuple[RunningStation, ProfileFloat], espb: FakeEspb, tmp_path: Path
) -> None:
    s, pf = st
    team = tmp_path / "team.json"
    team.write_text(team_file())
    assert _float(s, "apply", str(team), "--yes").returncode == 0
    pf.values["syringe_ml"] = 60.0  # the float lost the team's syringe volume
    r = subprocess.run([*CLI, "send", "--url", s.base, "GO"], capture_output=True, text=True, timeout=60)
    assert (
        r.returncode != 0
        and "HTTP 409" in r.stderr
        and "syringe_ml 60 on the float, 100 expected" in r.stderr
    )
    assert "GO" not in espb.received
    r = subprocess.run(
        [*CLI, "send", "--url", s.base, "GO", "--force-profile"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0 and r.stdout.startswith("GO: GO_RECVD"), r.stderr


def test_a_bad_file_is_refused_with_its_reason(
    st: tuple[RunningStation, ProfileFloat], tmp_path: Path
) -> None:
    s, _ = st
    bad = tmp_path / "bad.json"
    bad.write_text(team_file().replace('"version": 1', '"version": 7'))
    r = _float(s, "apply", str(bad), "--yes")
    assert r.returncode != 0 and "version 7 is not one this station reads" in r.stderr


def test_reset_asks_first(st: tuple[RunningStation, ProfileFloat], espb: FakeEspb) -> None:
    s, pf = st
    pf.values["company"] = "EX42"
    r = _float(s, "reset", stdin="\n")
    assert r.returncode == 1 and "CONFIG_RESET" not in espb.received
    r = _float(s, "reset", "--yes")
    assert r.returncode == 0 and pf.values["company"] == "EX01"


def test_venue_presets_set_the_water_and_regional_targets_offline(tmp_path: Path) -> None:
    team = tmp_path / "team.json"
    team.write_text(team_file())
    r = subprocess.run(
        [*CLI, "float", "venue", str(team), "world"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0, r.stderr
    p = document.parse(team.read_text())
    assert p.values["water_kg_m3"] == 1025.0 and "SG 1.025" in (p.venue or "")
    r = subprocess.run(
        [*CLI, "float", "venue", str(team), "fresh", "--temperature-c", "28", "--deep-bottom-m", "2.0"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    p = document.parse(team.read_text())
    assert r.returncode == 0 and p.values["deep_bottom_m"] == 2.0 and 996.0 < p.values["water_kg_m3"] < 996.4
    r = subprocess.run(
        [*CLI, "float", "venue", str(team), "fresh", "--temperature-c", "nan"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and "temperature_c must be a number in [0, 40]" in r.stderr
    assert document.parse(team.read_text()).values["deep_bottom_m"] == 2.0  # unchanged


def test_export_writes_the_missions_profile_beside_its_csv(
    st: tuple[RunningStation, ProfileFloat], espb: FakeEspb, tmp_path: Path
) -> None:
    s, pf = st
    pf.values["company"] = "EX42"  # a team's float (GO refuses the placeholder EX01)
    assert s.http.post("/commands/GO").status_code == 200
    espb.records = crafted.mission()
    m = s.http.post("/missions/download", params={"timeout_s": 10}).json()
    out = tmp_path / "mission.csv"
    r = subprocess.run(
        [*CLI, "export", "--url", s.base, str(m["id"]), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert document.parse((tmp_path / "mission.profile.json").read_text()).hash == pf.hash
