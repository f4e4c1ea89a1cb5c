"""Each record's UTC from the pre-descent packet's (utc.py)."""

from __future__ import annotations

from float_station.export import mission_csv
from float_station.utc import record_utc_ms

PRE = {"kind": "pre_descent", "time_s": 0.0}


def test_a_record_without_utc_gets_the_pre_descent_utc_plus_its_mission_time() -> None:
    packets = [{**PRE, "utc_ms": 1_800_000_000_000}, {"kind": "judge", "time_s": 5.01}]
    assert record_utc_ms(packets) == [1_800_000_000_000, 1_800_000_005_010]


def test_a_record_that_carries_utc_keeps_its_own() -> None:
    packets = [
        {**PRE, "utc_ms": 1_800_000_000_000},
        {"kind": "judge", "time_s": 5.0, "utc_ms": 1_800_000_004_999},
    ]
    assert record_utc_ms(packets)[1] == 1_800_000_004_999


def test_the_live_pre_descent_packet_stands_in_when_the_replayed_one_left_utc_out() -> None:
    packets = [dict(PRE), {"kind": "judge", "time_s": 10.0}]
    live = {"type": "pre_descent", "utc_ms": 1_800_000_000_000, "time_s": 0.0}
    assert record_utc_ms(packets, live) == [1_800_000_000_000, 1_800_000_010_000]


def test_a_float_whose_clock_was_never_set_has_no_utc() -> None:
    packets = [{**PRE, "utc_ms": 0}, {"kind": "judge", "time_s": 5.0}]
    assert record_utc_ms(packets, {"utc_ms": 0}) == [None, None]


def test_two_missions_in_one_log_each_count_from_their_own_pre_descent_packet() -> None:
    packets = [
        {**PRE, "utc_ms": 1_000_000},
        {"kind": "judge", "time_s": 1.0},
        {"kind": "pre_descent", "time_s": 100.0, "utc_ms": 5_000_000},
        {"kind": "judge", "time_s": 101.0},
    ]
    assert record_utc_ms(packets) == [1_000_000, 1_001_000, 5_000_000, 5_001_000]


def test_the_csv_has_the_flash_logs_utc_ms_column_for_every_record() -> None:
    raws = ['{"kind":"pre_descent","time_s":0.00,"utc_ms":1000}', '{"kind":"judge","time_s":2.00}']
    text = mission_csv([{"raw": raws[0], "utc_ms": 1000}, {"raw": raws[1], "utc_ms": 3000}])
    header, first, second = (line.split(",") for line in text.strip().split("\r\n"))
    col = header.index("utc_ms")
    assert (first[col], second[col]) == ("1000", "3000")
