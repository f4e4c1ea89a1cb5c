"""Lines <-> typed events and the command table's validation, as ESPB's grammar defines them."""

from __future__ import annotations

import math

import pytest

from float_station import protocol as p


def test_table_matches_the_seed_numbering_and_acks() -> None:
    assert [c.number for c in p.COMMANDS] == list(range(1, 33))  # 1..18 seed, 19.. appended
    assert p.COMMANDS_BY_NAME["GO"].ack == "GO_RECVD"
    assert p.COMMANDS_BY_NAME["PARAMS"].ack == "CHNG_PARMS_RECVD"
    assert p.COMMANDS_BY_NAME["SURFACE_OFFSET"].ack == "SURFACE_OFF_RECVD"
    assert p.COMMANDS_BY_NAME["LISTENING"].ack_is_data and p.COMMANDS_BY_NAME["SEND_PACKAGE"].ack_is_data
    assert len(p.ACKS) == 28  # every command except the four whose reply is data (replays, log, live)
    # LOG_FETCH's reply is data too, but it is no mission download: its rows go with a stored mission.
    assert {"LISTENING", "LISTENING_FROM"} == p.DOWNLOAD_COMMANDS
    assert {"LISTENING", "LISTENING_FROM", "LOG_FETCH"} == p.DATA_COMMANDS


@pytest.mark.parametrize(
    ("line", "state", "num", "am", "link", "batt", "rssi"),
    [
        (
            "UNKNOWN | AUTO_MODE_NO | CONN_LOST | BATTERY: 0 | RSSI: 0",
            "UNKNOWN",
            -1,
            False,
            "CONN_LOST",
            0,
            0,
        ),
        (
            "CONNECTED_W_DATA | AUTO_MODE_YES | CONN_OK | BATTERY: 12450 | RSSI: -63",
            "CONNECTED_W_DATA",
            1,
            True,
            "CONN_OK",
            12450,
            -63,
        ),
        (
            "EXECUTING_CMD | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70",
            "EXECUTING_CMD",
            2,
            False,
            "CONN_OK",
            12001,
            -70,
        ),
        (
            "STATUS_ERROR | AUTO_MODE_NO | CONN_OK | BATTERY: 1 | RSSI: -1",
            "STATUS_ERROR",
            None,
            False,
            "CONN_OK",
            1,
            -1,
        ),
    ],
)
def test_status_line_parses_all_five_fields(line, state, num, am, link, batt, rssi) -> None:
    ev = p.parse_line(line, 1.0)
    assert isinstance(ev, p.StatusLine)
    s = ev.status
    assert (s.state, s.state_number, s.auto_mode, s.link, s.battery_mv, s.rssi_dbm) == (
        state,
        num,
        am,
        link,
        batt,
        rssi,
    )


def test_status_line_hil_suffix_marks_simulated_depth() -> None:
    plain = p.parse_line("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70", 1.0)
    assert isinstance(plain, p.StatusLine) and plain.status.hil is False
    hil = p.parse_line("CONNECTED_W_DATA | AUTO_MODE_NO | CONN_OK | BATTERY: 12001 | RSSI: -70 | HIL", 1.0)
    assert isinstance(hil, p.StatusLine)
    assert hil.status.hil is True and hil.status.as_dict()["hil"] is True
    assert (hil.status.state, hil.status.rssi_dbm) == ("CONNECTED_W_DATA", -70)
    # Only that exact suffix: anything else after RSSI is not a STATUS line.
    junk = p.parse_line("CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 1 | RSSI: 1 | HILL", 0.0)
    assert isinstance(junk, p.LogLine)


@pytest.mark.parametrize(
    "line",
    [
        "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 1",  # four fields
        "CONNECTED|AUTO_MODE_NO|CONN_OK|BATTERY: 1|RSSI: 1",  # no spaces
        "CONNECTED | AUTO_MODE_MAYBE | CONN_OK | BATTERY: 1 | RSSI: 1",
    ],
)
def test_malformed_status_lines_are_not_status(line) -> None:
    ev = p.parse_line(line, 0.0)
    assert isinstance(ev, p.LogLine) and not ev.known


def test_each_line_kind() -> None:
    assert isinstance(p.parse_line("FLOAT_IDLE", 0), p.IdleLine)
    idle = p.parse_line("FLOAT_IDLE_W_DATA", 0)
    assert isinstance(idle, p.IdleLine) and idle.has_data
    ack = p.parse_line("CMD3_RECVD", 0)
    assert isinstance(ack, p.AckLine) and ack.command == "BALANCE"
    assert isinstance(p.parse_line("STOP_DATA", 0), p.StopDataLine)
    assert isinstance(p.parse_line("ERR busy: GO executing", 0), p.ErrorLine)  # outside the grammar: kept
    err = p.parse_line("ERR refused SYRINGE_SET u=1.5 outside [0, 1]", 0)
    assert isinstance(err, p.ErrorLine)
    assert (err.result, err.command, err.detail) == ("refused", "SYRINGE_SET", "u=1.5 outside [0, 1]")
    err = p.parse_line("ERR bad_line - line too long (120 characters, max 95)", 0)
    assert isinstance(err, p.ErrorLine) and (err.result, err.command) == ("bad_line", None)
    err = p.parse_line("ERR busy: GO executing", 0)
    assert isinstance(err, p.ErrorLine) and (err.result, err.command) == (None, None)
    log = p.parse_line("# homing:complete pos=0", 0)
    assert isinstance(log, p.LogLine) and log.known
    pkt = p.parse_line('{"profile_id":1,"phase":"hold_deep","time_s":35.00}', 0)
    assert isinstance(pkt, p.PacketLine) and pkt.kind == "record" and pkt.packet["time_s"] == 35.0
    assert p.parse_line('{"phase":"live"}', 0).kind == "live"  # type: ignore[attr-defined]
    assert p.parse_line('{"phase":"deployed"}', 0).kind == "predescent"  # type: ignore[attr-defined]
    # the firmware's own labels
    assert p.parse_line('{"type":"live","depth_m":0.1}', 0).kind == "live"  # type: ignore[attr-defined]
    assert p.parse_line('{"type":"pre_descent","time":"0:00:12 FLOAT"}', 0).kind == "predescent"  # type: ignore[attr-defined]
    assert p.parse_line('{"kind":"pre_descent","profile_id":0}', 0).kind == "predescent"  # type: ignore[attr-defined]
    assert p.parse_line('{"kind":"judge","profile_id":1}', 0).kind == "record"  # type: ignore[attr-defined]
    assert p.parse_line('{"type":"profile","count":2}', 0).kind == "profile"  # type: ignore[attr-defined]
    broken = p.parse_line('{"phase":"hold', 0)
    assert isinstance(broken, p.LogLine) and not broken.known  # shown, not dropped


def test_command_line_formats_each_kind() -> None:
    c = p.COMMANDS_BY_NAME
    assert p.command_line(c["GO"], None) == "GO"
    assert p.command_line(c["SYRINGE_SET"], {"u": 0.5, "dur_s": 10}) == "SYRINGE_SET 0.5 10"
    assert p.command_line(c["TEST_STEPS"], {"n": -2000}) == "TEST_STEPS -2000"
    assert p.command_line(c["TEST_FREQ"], {"freq": 800.0}) == "TEST_FREQ 800"
    assert p.command_line(c["PARAMS"], {"kp": 0.17, "ki": 0, "kd": 0.13}) == "PARAMS 0.17 0 0.13"
    assert p.command_line(c["COMPANY_SET"], {"company": "EX-12"}) == "COMPANY_SET EX-12"
    assert p.command_line(c["TIME_SYNC"], {"unix_ms": 1797198957177}) == "TIME_SYNC 1797198957177"


@pytest.mark.parametrize(
    ("name", "params", "bad", "needle"),
    [
        ("SYRINGE_SET", {"u": 1.5, "dur_s": 10}, "u", "[0, 1]"),
        ("SYRINGE_SET", {"u": 0.5}, "dur_s", "missing"),
        ("SYRINGE_SET", {"u": 0.5, "dur_s": 10, "x": 1}, "x", "valid parameters: u, dur_s"),
        ("PID_HOLD", {"depth_m": 0.05, "dur_s": 10}, "depth_m", "[0.1, 5] m"),
        ("TEST_STEPS", {"n": 1.5}, "n", "an integer"),
        ("TEST_STEPS", {"n": 2**31}, "n", "[-2147483648, 2147483647]"),
        ("TEST_FREQ", {"freq": -1}, "freq", "[0, 65535] steps/s"),
        ("PARAMS", {"kp": math.nan, "ki": 0, "kd": 0}, "kp", "a number"),
        ("PARAMS", {"kp": "fast", "ki": 0, "kd": 0}, "kp", "'fast'"),
        ("SURFACE_OFFSET", {"m": True}, "m", "True"),
        ("COMPANY_SET", {"company": "EX 1"}, "company", "A-Z a-z 0-9 _ -"),
        ("COMPANY_SET", {"company": ""}, "company", "1..15 characters"),
        ("COMPANY_SET", {"company": 12}, "company", "12"),
        ("TIME_SYNC", {"unix_ms": 1.5e12 + 0.5}, "unix_ms", "an integer"),
    ],
)
def test_bad_parameters_name_the_parameter_and_range(name, params, bad, needle) -> None:
    with pytest.raises(p.ParamError) as err:
        p.command_line(p.COMMANDS_BY_NAME[name], params)
    assert err.value.param == bad
    assert bad in str(err.value) and needle in str(err.value)


def test_deeply_nested_json_is_shown_not_raised() -> None:
    ev = p.parse_line("{" + '"a":' * 1 + "[" * 5000, 0.0)
    assert isinstance(ev, p.LogLine) and not ev.known
    ev = p.parse_line('{"a":' + "[" * 3000 + "]" * 3000 + "}", 0.0)
    assert isinstance(ev, p.LogLine | p.PacketLine)
