"""DOC-004 power figures on the station's side of the line: the STATUS line's ``| CURRENT: <mA>`` (and
the lines of a float of the previous release, which has none), the ``SIG power*`` signals, and the
runs they make, stored in SQLite on disk with DOC-004's table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from float_station import protocol as p
from float_station import signals as s
from float_station.power import PowerRuns, doc004_table, figures
from float_station.profiles import document
from float_station.store import Store

NEW = "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: -63 | HIL | CFG 0a1b2c3d | CURRENT: 65"


def test_status_carries_the_floats_current_after_the_profile_hash() -> None:
    ev = p.parse_line(NEW, 1.0)
    assert isinstance(ev, p.StatusLine)
    assert (ev.status.current_ma, ev.status.config_hash, ev.status.hil) == (65, "0a1b2c3d", True)
    assert ev.status.as_dict()["current_ma"] == 65
    bare = p.parse_line("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: 0 | CURRENT: -3", 1.0)
    assert isinstance(bare, p.StatusLine) and bare.status.current_ma == -3 and bare.status.config_hash is None


@pytest.mark.parametrize(
    "line",
    [
        "UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0",
        "CONNECTED_W_DATA | AUTO_MODE_YES | CONN_OK | BATTERY: 12450 | RSSI: -63",
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | HIL",
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: 0 | HIL | CFG 0a1b2c3d",
    ],
)
def test_a_float_of_the_previous_release_still_parses_without_a_current(line: str) -> None:
    ev = p.parse_line(line, 1.0)
    assert isinstance(ev, p.StatusLine), line
    assert ev.status.current_ma is None
    assert ev.status.as_dict()["current_ma"] is None


@pytest.mark.parametrize(
    "line",
    [
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 1 | RSSI: 1 | CURRENT: 12.5",  # whole mA only
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 1 | RSSI: 1 | CURRENT: ",
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 1 | RSSI: 1 | CURRENT: 65 | CFG 0a1b2c3d",  # order
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 1 | RSSI: 1 | CURRENT: 1234567",  # 7 digits
    ],
)
def test_a_malformed_current_is_not_a_status_line(line: str) -> None:
    assert isinstance(p.parse_line(line, 0.0), p.LogLine), line


def test_a_current_beyond_any_float_is_rejected_with_the_reason() -> None:
    ev = p.parse_line("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12000 | RSSI: 0 | CURRENT: 250000", 0.0)
    assert isinstance(ev, p.RejectedLine)
    assert "CURRENT must be within +-10000 mA" in ev.reason


def test_power_signals_parse_as_typed_events() -> None:
    begin = p.parse_line("SIG power_begin wait_s=5.0 stroke_u=0.300 speed_hz=1496 u=0.0000", 1.0)
    assert isinstance(begin, s.PowerBeginSignal)
    assert (begin.wait_s, begin.stroke_u, begin.speed_hz, begin.u) == (5.0, 0.3, 1496, 0.0)
    mode = p.parse_line(
        "SIG power mode=emptying mean_ma=251.4 peak_ma=254.7 mean_mv=12562 min_mv=12560 n=235 dur_s=4.70", 2.0
    )
    assert isinstance(mode, s.PowerSignal)
    assert (mode.mode, mode.mean_ma, mode.peak_ma, mode.min_mv, mode.n) == (
        "emptying",
        251.4,
        254.7,
        12560,
        235,
    )
    end = p.parse_line("SIG power_end result=aborted cause=stop", 3.0)
    assert isinstance(end, s.PowerEndSignal) and (end.result, end.cause) == ("aborted", "stop")


@pytest.mark.parametrize(
    ("line", "why"),
    [
        ("SIG power mode=holding mean_ma=1 peak_ma=1 mean_mv=1 min_mv=1 n=1 dur_s=1", "mode=holding"),
        ("SIG power mode=waiting mean_ma=nan peak_ma=1 mean_mv=1 min_mv=1 n=1 dur_s=1", "mean_ma"),
        ("SIG power mode=waiting mean_ma=1 peak_ma=1 mean_mv=1 min_mv=1 n=0 dur_s=1", "n=0"),
        ("SIG power mode=waiting mean_ma=1 peak_ma=1 mean_mv=1 min_mv=1 dur_s=1", "n is missing"),
        ("SIG power_end result=maybe", "result=maybe"),
    ],
)
def test_a_bad_power_field_rejects_the_line_saying_which(line: str, why: str) -> None:
    ev = p.parse_line(line, 0.0)
    assert isinstance(ev, p.RejectedLine) and why in ev.reason, ev


def _feed(runs: PowerRuns, lines: list[str], cfg: str | None = "0a1b2c3d") -> dict | None:
    out = None
    for i, line in enumerate(lines):
        ev = p.parse_line(line, 100.0 + i)
        assert isinstance(ev, s.SignalLine), line
        out = runs.on_signal(ev, cfg) or out
    return out


RUN = [
    "SIG power_begin wait_s=5.0 stroke_u=0.300 speed_hz=1496 u=0.0000",
    "SIG power mode=waiting mean_ma=65.0 peak_ma=66.8 mean_mv=12590 min_mv=12588 n=250 dur_s=5.00",
    "SIG power mode=filling mean_ma=240.0 peak_ma=254.9 mean_mv=12564 min_mv=12561 n=200 dur_s=4.00",
    "SIG power mode=emptying mean_ma=260.0 peak_ma=262.0 mean_mv=12561 min_mv=12558 n=300 dur_s=6.00",
    "SIG power_end result=done",
]


def test_a_run_is_stored_on_disk_with_doc004s_table(tmp_path: Path) -> None:
    store = Store(tmp_path / "station.sqlite3")
    stored = _feed(PowerRuns(store), RUN)
    assert stored is not None and stored["result"] == "done"
    store.close()
    again = Store(tmp_path / "station.sqlite3")  # a restarted station still has it
    latest = figures(again)["latest"]
    assert latest is not None
    assert latest["setup"] == {"wait_s": 5.0, "stroke_u": 0.3, "speed_hz": 1496, "u": 0.0}
    assert latest["config_hash"] == "0a1b2c3d"
    rows = {r["mode"]: r for r in latest["table"]}
    assert [r["mode"] for r in latest["table"]] == ["waiting", "buoyancy_change", "filling", "emptying"]
    assert rows["waiting"]["mean_a"] == 0.065 and rows["waiting"]["peak_a"] == 0.0668
    assert rows["waiting"]["mean_v"] == 12.59
    both = rows["buoyancy_change"]
    assert both["peak_a"] == 0.2620, "the higher leg's peak"
    assert both["mean_a"] == pytest.approx((0.240 * 4 + 0.260 * 6) / 10), "weighted by each leg's time"
    assert both["min_v"] == 12.558 and both["samples"] == 500 and both["dur_s"] == 10.0


def test_an_aborted_run_is_listed_but_the_table_stays_the_last_complete_one(tmp_path: Path) -> None:
    store = Store(tmp_path / "station.sqlite3")
    runs = PowerRuns(store)
    _feed(runs, RUN)
    _feed(runs, [RUN[0], RUN[1], "SIG power_end result=aborted cause=stop"])
    f = figures(store)
    assert [r["result"] for r in f["runs"]] == ["aborted", "done"]
    assert f["runs"][0]["cause"] == "stop" and [r["mode"] for r in f["runs"][0]["table"]] == ["waiting"]
    assert f["latest"]["id"] == f["runs"][1]["id"]


def test_a_run_whose_end_never_arrived_is_kept_as_unfinished(tmp_path: Path) -> None:
    store = Store(tmp_path / "station.sqlite3")
    runs = PowerRuns(store)
    _feed(runs, RUN[:3])  # power_end lost
    _feed(runs, RUN)
    f = figures(store)
    assert [(r["result"], r["cause"]) for r in f["runs"]] == [("done", None), ("aborted", "unfinished")]
    assert [r["mode"] for r in f["runs"][1]["table"]] == ["waiting", "filling"], "what it measured is kept"


def test_figures_without_a_begin_are_not_a_run(tmp_path: Path) -> None:
    store = Store(tmp_path / "station.sqlite3")
    runs = PowerRuns(store)
    assert _feed(runs, RUN[1:]) is None, "a station that connected mid-run stores nothing half-seen"
    assert figures(store) == {"latest": None, "runs": []}


def test_doc004_table_needs_both_legs_for_buoyancy_change() -> None:
    one_leg = {
        "filling": {"mean_a": 0.2, "peak_a": 0.3, "mean_v": 12.0, "min_v": 11.9, "samples": 2, "dur_s": 1.0}
    }
    assert [r["mode"] for r in doc004_table(one_leg)] == ["filling"]


def test_the_profile_file_carries_the_figures_and_still_loads() -> None:
    table = {"table": [{"mode": "waiting", "mean_a": 0.065}]}
    profile = document.Profile(dict(document.defaults().values), power=table)
    text = document.dumps(profile)
    assert json.loads(text)["power"] == table
    back = document.parse(text)
    assert back.power == table and back.hash == profile.hash, "the figures never change the profile"
    with pytest.raises(document.ProfileError, match='"power" must be an object'):
        doc = json.loads(text)
        doc["power"] = [table]
        document.from_document(doc)
    deep: dict = {}
    for _ in range(5000):  # a hostile file: nested beyond what json.dumps can write
        deep = {"x": deep}
    for bad in (deep, {"mean_a": float("nan")}, {"big": "x" * 9000}):
        with pytest.raises(document.ProfileError, match='"power" must be an object'):
            document.from_document({**json.loads(text), "power": bad})
