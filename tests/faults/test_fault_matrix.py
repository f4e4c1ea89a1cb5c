"""The fault matrix's short run (`bench/faults.py --quick`): every command kind under 0 % and 30 % link
loss, under burst outages and under 0.5 s radio drops every 1.5 s, a mission + download each; headless
missions with an ESPA reset, the serial line / radio lost during the download, a drop that takes a
replay's first packet, ESPA's safe states (reset under water, Bar02 stuck / failing, TOF dropout, low
battery) and resets at random moments; and the rows of bench/faults_serial.py (USB replugs),
bench/faults_station.py (station kill -9) and bench/faults_profile.py (population floats reset at random
moments, power cuts while ESPA writes its float profile). Against the real float-sim (ESPA + ESPB)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import faults

ROOT = Path(__file__).resolve().parents[2]

pytestmark = [
    pytest.mark.long_pole(100),
    pytest.mark.sim,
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


def test_radio_drops_are_survived_by_resuming_the_download(rows: list[dict[str, Any]]) -> None:
    drops = next(r for r in rows if r["fault"].startswith("radio drops"))
    # a whole replay (1.1 s) never fits between two drops: only a resume can complete it
    assert any(line.startswith("LISTENING_FROM ") for line in drops["download_lines"]), drops
    assert drops["download_complete"] and drops["records_lost"] == 0
    assert drops["duplicates"] == 0 and drops["gave_up"] == 0, drops.get("notes")


def test_a_replay_whose_first_packet_is_lost_is_asked_again_not_run_twice(rows: list[dict[str, Any]]) -> None:
    # The float ran LISTENING and lost its only reply; the station asks again with a new seq: one
    # re-run of a read-only replay, not a duplicate execution, and every record arrives once.
    cut = next(r for r in rows if r["fault"] == "radio drop as the replay starts")
    assert cut["data_reruns"] == 1, cut
    assert cut["duplicates"] == 0 and cut["records_lost"] == 0 and cut["download_complete"], cut


SAFE_PHASE = {  # the event the log must show for each safe-state row, and whether MATE still passes
    "ESPA reset under water, mid-ascent": ("resumed_after_reset:", True),
    "Bar02 stuck 10 s on the way up": ("fault:bar02_stuck:", True),
    "Bar02 reads fail 120 s": ("safe_park:", False),
    "TOF dropout 30 s while moving": ("fault:tof_lost:", True),
    "battery low mid-dive": ("safe_park:", False),
}


def test_each_sensor_or_reset_fault_gets_its_safe_action(rows: list[dict[str, Any]]) -> None:
    by_name = {r["fault"]: r for r in rows}
    for name, (phase, mate) in SAFE_PHASE.items():
        r = by_name[name]
        assert r["safe_action"], name
        assert any(n.startswith(phase) for n in r.get("notes", [])), (name, r.get("notes"))
        assert r["ice_contacts"] == 0 and r["records_lost"] == 0 and r["download_complete"], r
        if mate:
            assert r["mate_pass"], r


def test_an_espa_reset_at_any_moment_still_passes_the_mission(rows: list[dict[str, Any]]) -> None:
    r = next(r for r in rows if r["fault"].startswith("ESPA reset at random moments"))
    assert r["commands"] >= 6
    assert r["mate_pass"] == r["commands"] and r["surface_broken"] == 0 and r["ice_contacts"] == 0, r


def test_population_floats_reset_at_random_moments_still_pass(rows: list[dict[str, Any]]) -> None:
    """Issue 21: floats drawn from bench/control's population (not the default), their team's
    configuration sent before GO: the persisted profile flies again after the reset."""
    r = next(r for r in rows if r["fault"].endswith("(population floats)"))
    assert r["commands"] >= 4 and r.get("bench") == "bench/faults_profile.py"
    assert r["mate_pass"] == r["commands"] and r["records_lost"] == 0 and r["ice_contacts"] == 0, r


def test_a_power_cut_while_writing_the_profile_leaves_the_old_or_the_new_one(
    rows: list[dict[str, Any]],
) -> None:
    r = next(r for r in rows if r["fault"].startswith("power cut while writing the profile"))
    assert r["profile_other"] == 0, r["notes"]
    assert r["profile_old"] + r["profile_new"] == r["commands"] >= 4
    assert r["profile_old"] >= 1 and r["profile_new"] >= 1, "the cuts span the record: some before, one after"
    assert r["mate_pass"] == r["commands"] and r["records_lost"] == 0, r


def test_the_serial_and_station_benches_report_in_the_matrix(rows: list[dict[str, Any]]) -> None:
    for module, _ in faults.PRODUCERS:
        if (ROOT / "bench" / f"{module}.py").exists():
            assert any(r.get("bench") == f"bench/{module}.py" for r in rows), module
    replugs = [r for r in rows if r.get("bench") == "bench/faults_serial.py"]
    assert all(r["reconnects"] >= 1 for r in replugs), replugs  # the station saw the cable come back
