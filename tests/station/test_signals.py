"""Machine signals (``SIG <type> key=value ...``) parsed by type: each known type becomes its typed
event, a bad field or a broken line is rejected with the reason, an unknown type is shown and never
acted on, and the old prose stays a log line."""

from __future__ import annotations

import copy

import pytest

from float_station import protocol as p
from float_station import signals as s


def parse(text: str) -> p.Line:
    return p.parse_line(text, 5.0)


def test_each_signal_type_becomes_its_typed_event() -> None:
    busy = parse("SIG busy cmd=CLEAR_SD state=executing job=GO")
    assert isinstance(busy, s.BusySignal)
    assert (busy.command, busy.state, busy.job) == ("CLEAR_SD", "executing", "GO")
    assert busy.as_event() == {
        "type": "signal",
        "sig": "busy",
        "command": "CLEAR_SD",
        "state": "executing",
        "job": "GO",
        "ts": 5.0,
    }
    booting = parse("SIG busy cmd=GO state=booting")
    assert isinstance(booting, s.BusySignal) and booting.job is None

    nc = parse("SIG not_committed cmd=TEST_FREQ seq=65535 why=no_delivery_report")
    assert isinstance(nc, s.NotCommittedSignal)
    assert (nc.command, nc.seq, nc.why) == ("TEST_FREQ", 65535, "no_delivery_report")

    park = parse("SIG safe_action action=park cause=low_battery_11500mv u=0.562 moved=1")
    assert isinstance(park, s.SafeActionSignal)
    assert (park.action, park.cause, park.u, park.moved) == ("park", "low_battery_11500mv", 0.562, True)
    blocked = parse("SIG safe_action action=motion_blocked cause=boot_under_water moved=0")
    assert isinstance(blocked, s.SafeActionSignal) and blocked.u is None and blocked.moved is False

    begin = parse("SIG bench_begin test=PID_HOLD dur_s=30.0 target_m=1.500 controller=cascade")
    assert isinstance(begin, s.BenchBeginSignal)
    assert (begin.test, begin.dur_s, begin.target_m, begin.u, begin.controller) == (
        "PID_HOLD",
        30.0,
        1.5,
        None,
        "cascade",
    )
    sample = parse("SIG bench_sample t_ms=200 depth_m=1.250 u=0.5000 motor_pos=-1200")
    assert isinstance(sample, s.BenchSampleSignal)
    assert (sample.t_ms, sample.depth_m, sample.u, sample.motor_pos) == (200, 1.25, 0.5, -1200)
    end = parse("SIG bench_end test=PID_STEP result=aborted cause=stop")
    assert isinstance(end, s.BenchEndSignal) and (end.result, end.cause) == ("aborted", "stop")


def test_a_sample_without_a_depth_reading_has_depth_none() -> None:
    sample = parse("SIG bench_sample t_ms=100 u=0.2500 motor_pos=7")
    assert isinstance(sample, s.BenchSampleSignal) and sample.depth_m is None


@pytest.mark.parametrize(
    ("line", "reason"),
    [
        ("SIG bench_sample t_ms=1 depth_m=nan motor_pos=0", "depth_m=nan is not a finite decimal number"),
        ("SIG bench_sample t_ms=1 depth_m=inf motor_pos=0", "depth_m=inf is not a finite decimal number"),
        ("SIG bench_sample t_ms=1 depth_m=-Infinity motor_pos=0", "is not a finite decimal number"),
        ("SIG bench_sample t_ms=1 depth_m=1e999 motor_pos=0", "depth_m=1e999 is not a finite decimal number"),
        ("SIG bench_sample t_ms=1 depth_m=5000 motor_pos=0", "depth_m=5000 is outside [-100, 1000]"),
        ("SIG bench_sample t_ms=-1 motor_pos=0", "t_ms=-1 is outside [0, 4294967295]"),
        ("SIG bench_sample t_ms=1 motor_pos=2147483648", "motor_pos=2147483648 is outside"),
        ("SIG bench_sample t_ms=1", "motor_pos is missing"),
        ("SIG safe_action action=park cause=x u=1.5 moved=1", "u=1.5 is outside [0, 1]"),
        ("SIG safe_action action=park cause=x moved=yes", "moved=yes is not one of 0, 1"),
        ("SIG safe_action action=explode cause=x moved=1", "action=explode is not one of"),
        ("SIG busy cmd=FORMAT_DISK state=executing", "cmd=FORMAT_DISK is not a command of the table"),
        ("SIG busy cmd=go state=executing", "cmd=go is not a command of the table"),
        ("SIG busy state=executing", "cmd is missing"),
        ("SIG not_committed cmd=GO seq=70000 why=superseded", "seq=70000 is outside [0, 65535]"),
        ("SIG bench_end test=GO result=done", "test=GO is not one of SYRINGE_SET, PID_HOLD, PID_STEP"),
    ],
)
def test_a_bad_field_rejects_the_line_with_the_reason(line: str, reason: str) -> None:
    ev = parse(line)
    assert isinstance(ev, p.RejectedLine), ev
    assert ev.reason.startswith("signal rejected: ") and reason in ev.reason
    assert ev.packet is None


@pytest.mark.parametrize(
    "line",
    [
        "SIG",
        "SIG ",
        "SIG Busy cmd=GO",
        "SIG busy  cmd=GO state=booting",
        "SIG busy cmd=GO state=booting ",
        "SIG busy cmd",
        "SIG busy cmd=",
        'SIG busy cmd="GO" state=booting',
        "SIG busy cmd=GO\tstate=booting",
        "SIG busy cmd=GO state=booting\x00",
        "SIG busy cmd=G;O state=booting",
        "SIG busy cmd=" + "A" * 33,
        "SIG busy cmd=GO state=booting " + "k=v " * 60,
    ],
)
def test_a_line_that_breaks_the_grammar_is_rejected(line: str) -> None:
    ev = parse(line)
    assert isinstance(ev, p.RejectedLine), ev
    assert ev.reason.startswith("signal rejected: ")


def test_a_repeated_key_is_rejected() -> None:
    ev = parse("SIG busy cmd=GO state=booting cmd=STOP")
    assert isinstance(ev, p.RejectedLine) and "cmd appears twice" in ev.reason


def test_a_newer_floats_signal_is_shown_but_not_acted_on() -> None:
    # An unknown type (a newer float): journaled with its fields, nothing acts on it.
    ev = parse("SIG tide_report level_m=0.3")
    assert type(ev) is s.UnknownSignal
    assert ev.as_event() == {"type": "signal", "sig": "tide_report", "fields": {"level_m": "0.3"}, "ts": 5.0}
    # A key a known type does not define is ignored, so a newer float may add one.
    busy = parse("SIG busy cmd=GO state=booting eta_ms=300")
    assert isinstance(busy, s.BusySignal) and busy.command == "GO"


@pytest.mark.parametrize(
    "line",
    [
        "# busy: ignored GO while booting",
        "# TEST_FREQ not committed: the float got no delivery report for its ACK",
        "# signal frame dropped as a signal: SIG busy cmd=CLEAR SD",
        "SIGNAL lost",
        "SIGbusy cmd=GO",
    ],
)
def test_prose_and_look_alikes_stay_log_lines(line: str) -> None:
    assert isinstance(parse(line), p.LogLine)


def test_the_readers_are_the_contracts_fields(monkeypatch: pytest.MonkeyPatch) -> None:
    """A signal's range is one edit to the contract: the readers are built from it, and a type whose
    event class does not have the contract's fields fails at import, not on the deck."""
    changed = copy.deepcopy(s.CONTRACT_SIGNALS)
    mean = next(f for f in changed["types"]["power"]["fields"] if f["name"] == "mean_ma")
    mean["max"] = 500.0
    monkeypatch.setattr(s, "CONTRACT_SIGNALS", changed)
    _, fields = s._build()["power"]
    key, read = fields["mean_ma"]
    assert key == "mean_ma" and read(key, {"mean_ma": "499.5"}) == 499.5
    with pytest.raises(s.SignalError, match=r"mean_ma=600 is outside \[-10000, 500\]"):
        read(key, {"mean_ma": "600"})
    changed["types"]["busy"]["fields"].append({"name": "extra", "kind": "token"})
    with pytest.raises(RuntimeError, match="signal busy: the contract's fields"):
        s._build()
