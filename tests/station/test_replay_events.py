"""Replay and truth matching on crafted journals (no simulator): the session's lines come back as the
events the dashboard got live, by the station's own parser, command cycle and MATE verdict; a mission
finds the truth run of its own flight and no other."""

from __future__ import annotations

import asyncio
import concurrent.futures
import json
from typing import Any

from float_station import mate
from float_station.replay import drill_events, events_from_journal, merge, session_window
from float_station.truth import run_for_mission

T = 1_800_000_000.0


def rows(*lines: tuple[float, str, str]) -> list[dict]:
    return [{"id": i, "ts": T + t, "direction": d, "text": text} for i, (t, d, text) in enumerate(lines, 1)]


def record(seq: int, t: float, top: float) -> str:
    return json.dumps(
        {
            "company_number": "EX01",
            "profile_id": 1,
            "time_s": t,
            "pressure_kpa": 101.5 + top * 9.8,
            "depth_m": top,
            "phase": "descending",
            "seq": seq,
            "kind": "judge",
            "ref": "top",
            "depth_top_m": top,
            "depth_bottom_m": top + 0.6,
        }
    )


def test_a_command_goes_through_its_live_phases() -> None:
    events = events_from_journal(
        rows((0, "tx", "GO"), (0.1, "rx", "GO_RECVD"), (60, "rx", "FLOAT_IDLE_W_DATA")), mate.Rules()
    )
    phases = [(e["phase"], round(e["ts"] - T, 3)) for e in events if e["type"] == "command"]
    assert phases == [("awaiting_ack", 0), ("executing", 0.1), ("done", 60)]
    assert [e["type"] for e in events if e["type"] in ("line", "idle")] == ["line", "line", "line", "idle"]


def test_a_command_without_its_ack_fails_at_the_stations_timeout() -> None:
    events = events_from_journal(rows((0, "tx", "BALANCE"), (10, "rx", "FLOAT_IDLE")), mate.Rules(), 3.0)
    failed = [e for e in events if e["type"] == "command" and e["phase"] == "failed"]
    assert len(failed) == 1 and failed[0]["ts"] == T + 3.0 and "within 3 s" in failed[0]["reason"]


def test_a_download_brings_records_provisional_verdicts_and_the_final_one() -> None:
    lines = [(0.0, "tx", "LISTENING")] + [
        (0.1 * (i + 1), "rx", record(i + 1, 5.0 * i, 0.5)) for i in range(3)
    ]
    lines.append((1.0, "rx", "STOP_DATA"))
    events = events_from_journal(rows(*lines), mate.Rules())
    assert [e["seq"] for e in events if e["type"] == "record"] == [0, 1, 2]
    verdicts = [e for e in events if e["type"] == "verdict"]
    assert [v["provisional"] for v in verdicts] == [True, True, True, False]
    assert verdicts[-1]["verdict"]["pass"] is False  # three packets are not a MATE mission
    assert [e["state"] for e in events if e["type"] == "download"][-1] == "stored"


def test_live_packets_outside_a_download_are_not_records() -> None:
    events = events_from_journal(rows((0, "rx", record(1, 0.0, 0.0))), mate.Rules())
    assert [e["type"] for e in events] == ["line", "packet"]


def test_drills_join_the_events_in_time_order() -> None:
    lines = events_from_journal(rows((0, "tx", "STATUS"), (20, "tx", "STATUS")), mate.Rules())
    drills = drill_events(
        [{"ts": T + 10, "command": "fault link_drop 20", "ok": True, "reply": {}}]
        + [{"ts": T + 30, "command": "loss 7", "ok": False, "reply": {"error": "loss needs [0, 1]"}}]
    )
    merged = merge(lines, drills)
    assert [e.get("text") for e in merged] == [
        "STATUS",
        "# sim drill: fault link_drop 20",
        "STATUS",
        '# sim drill: loss 7 (refused: {"error": "loss needs [0, 1]"})',
    ]


def test_the_session_runs_from_before_go_to_after_the_mission_was_stored() -> None:
    mission = {"started_at": T + 300, "stored_at": T + 330, "predescent_live_at": T + 1}
    assert session_window(mission, T) == (T - 10, T + 335)
    assert session_window(mission, None) == (T - 9, T + 335)  # the live pre-descent packet, else
    assert session_window({**mission, "predescent_live_at": None}, None)[0] == T + 300 - 1800


RUNS = [
    {"id": 1, "started_at": T, "samples": 500, "last_t_s": 260.0},
    {"id": 2, "started_at": T + 1000, "samples": 3, "last_t_s": 1.5},  # a GO stopped at once
    {"id": 3, "started_at": T + 2000, "samples": 600, "last_t_s": 300.0},
]


def test_a_mission_gets_the_truth_of_its_own_flight() -> None:
    assert run_for_mission({"predescent_live_at": T + 2000.2, "started_at": T + 2400}, RUNS, 250)["id"] == 3
    assert run_for_mission({"predescent_live_at": T + 0.3, "started_at": T + 3000}, RUNS, 250)["id"] == 1
    # No live pre-descent packet seen: the latest run before the download that spans its records.
    assert run_for_mission({"predescent_live_at": None, "started_at": T + 1500}, RUNS, 250)["id"] == 1
    # A mission from before any run (another station, a real float): no truth rather than a wrong one.
    assert run_for_mission({"predescent_live_at": None, "started_at": T - 50}, RUNS, 250) is None
    assert run_for_mission({"predescent_live_at": T - 5000, "started_at": T - 4000}, RUNS, 250) is None


def test_the_replay_builds_from_inside_a_running_event_loop_too() -> None:
    # The station calls it from an executor thread; a caller on a thread whose loop runs (the browser
    # suite's Playwright keeps one on the main thread) must get the same events, not a RuntimeError.
    journal = rows((0, "tx", "BALANCE"), (0.2, "rx", "CMD3_RECVD"), (5, "rx", "FLOAT_IDLE"))
    plain = events_from_journal(journal, mate.Rules(), 3.0)

    async def inside() -> list[dict[str, Any]]:
        return events_from_journal(journal, mate.Rules(), 3.0)

    # On a thread of its own: this one may already run a loop (after the browser suite).
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        assert pool.submit(asyncio.run, inside()).result() == plain
