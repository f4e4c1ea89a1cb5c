"""Properties of the station's ESPB line parser (float_station.protocol.parse_line).

Every line ESPB prints must come back as the event it is (a STATUS line as its five fields, an ACK as
its command, a JSON packet as its object), and no text at all, however broken, may raise: the
station journals every line and a raise would drop the rest of a serial batch.
"""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from float_station import protocol as p

# Deterministic and bounded: the whole file runs in a few seconds.
BOUNDED = settings(
    max_examples=300, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)

STATES = [s for s in p.BRIDGE_STATES]


@st.composite
def status_fields(draw: st.DrawFn) -> tuple[str, bool, bool, int, int]:
    return (
        draw(st.sampled_from(STATES)),
        draw(st.booleans()),
        draw(st.booleans()),
        draw(st.integers(0, 65535)),  # battery mV (u16 in ESPB)
        draw(st.integers(-128, 127)),  # RSSI dBm (int8 from the radio)
    )


def status_text(state: str, am: bool, ok: bool, mv: int, rssi: int) -> str:
    """ESPB's formatStatusLine: `<STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>`."""
    return (
        f"{state} | {'AUTO_MODE_YES' if am else 'AUTO_MODE_NO'} | {'CONN_OK' if ok else 'CONN_LOST'}"
        f" | BATTERY: {mv} | RSSI: {rssi}"
    )


@BOUNDED
@given(status_fields(), st.floats(0, 2e9, allow_nan=False))
def test_status_line_parses_back_to_its_fields(fields: tuple[str, bool, bool, int, int], ts: float) -> None:
    state, am, ok, mv, rssi = fields
    line = status_text(*fields)
    ev = p.parse_line(line, ts)
    assert isinstance(ev, p.StatusLine), line
    s = ev.status
    assert (s.state, s.auto_mode, s.link, s.battery_mv, s.rssi_dbm) == (
        state,
        am,
        "CONN_OK" if ok else "CONN_LOST",
        mv,
        rssi,
    )
    assert s.state_number == p.BRIDGE_STATES[state] and s.line == line and s.received_at == ts
    assert s.idle == (state in ("CONNECTED", "CONNECTED_W_DATA"))


@BOUNDED
@given(status_fields(), st.sampled_from(["", " ", "x", " | extra"]), st.sampled_from(["", "# ", "ERR "]))
def test_a_status_line_with_anything_around_it_is_not_a_status(
    fields: tuple[str, bool, bool, int, int], suffix: str, prefix: str
) -> None:
    line = prefix + status_text(*fields) + suffix
    if not suffix and not prefix:
        return
    assert not isinstance(p.parse_line(line, 0.0), p.StatusLine), line


@pytest.mark.parametrize("spec", [c for c in p.COMMANDS if not c.ack_is_data], ids=lambda c: c.name)
def test_every_ack_names_its_command(spec: p.CommandSpec) -> None:
    ev = p.parse_line(spec.ack, 3.0)
    assert isinstance(ev, p.AckLine) and ev.command == spec.name


def test_idle_and_stop_data_lines() -> None:
    idle = p.parse_line("FLOAT_IDLE", 0.0)
    data = p.parse_line("FLOAT_IDLE_W_DATA", 0.0)
    assert isinstance(idle, p.IdleLine) and not idle.has_data
    assert isinstance(data, p.IdleLine) and data.has_data
    assert isinstance(p.parse_line("STOP_DATA", 0.0), p.StopDataLine)


# Numbers a float can send: finite and within PACKET_NUMBER_MAX (keys with their own limits excluded).
json_scalars = (
    st.none()
    | st.booleans()
    | st.integers(-(2**49), 2**49)
    | st.floats(min_value=-p.PACKET_NUMBER_MAX, max_value=p.PACKET_NUMBER_MAX, allow_nan=False)
    | st.text()
)
free_keys = st.text(max_size=12).filter(lambda k: k not in p.PACKET_LIMITS)
json_values = st.recursive(
    json_scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(free_keys, inner, max_size=4),
    max_leaves=12,
)


@BOUNDED
@given(st.dictionaries(free_keys, json_values, max_size=8))
def test_a_json_object_line_is_a_packet_with_that_object(obj: dict) -> None:
    line = json.dumps(obj, allow_nan=False)
    ev = p.parse_line(line, 1.0)
    assert isinstance(ev, p.PacketLine) and ev.packet == obj
    assert isinstance(ev.kind, str) and ev.kind


@BOUNDED
@given(
    st.dictionaries(free_keys, json_values, max_size=6),
    free_keys,
    st.sampled_from(["NaN", "Infinity", "-Infinity", "1e999", "-2e15", "123456789012345678"]),
)
def test_a_packet_with_a_number_no_float_can_send_is_rejected_with_a_reason(
    obj: dict, key: str, bad: str
) -> None:
    obj.pop(key, None)
    line = json.dumps(obj, allow_nan=False)[:-1] + ("," if obj else "") + json.dumps(key) + ":" + bad + "}"
    ev = p.parse_line(line, 1.0)
    assert isinstance(ev, p.RejectedLine) and ev.reason.startswith("packet rejected: ")


@BOUNDED
@given(st.text(max_size=240))
def test_err_and_log_lines_keep_their_text(text: str) -> None:
    err = p.parse_line("ERR " + text, 0.0)
    log = p.parse_line("# " + text, 0.0)
    assert isinstance(err, p.ErrorLine) and err.text == "ERR " + text
    assert isinstance(log, p.LogLine) and log.known and log.text == "# " + text


# What a noisy serial line delivers: printable junk, bytes decoded with errors="replace", broken JSON,
# grammar words glued together. The serial link splits at "\n" and flushes lines over 4096 bytes.
noise = st.one_of(
    st.text(max_size=400),
    st.binary(max_size=400).map(lambda b: b.decode("utf-8", "replace")),
    st.lists(
        st.sampled_from(
            ["{", "}", "[", "]", '"', ":", ",", "|", " ", "STATUS", "GO_RECVD", "ERR", "#", "\r", "1e999"]
        ),
        max_size=120,
    ).map("".join),
    st.integers(1, 400).map(lambda n: "{" + '"a":[' * n),  # nesting the line length allows, below 500
)


@BOUNDED
@given(noise, st.floats(0, 2e9, allow_nan=False))
def test_arbitrary_text_only_classifies_never_raises(text: str, ts: float) -> None:
    ev = p.parse_line(text, ts)
    assert isinstance(ev, p.Line) and ev.text == text and ev.ts == ts
    if isinstance(ev, p.PacketLine):
        assert isinstance(ev.packet, dict)


# Found raising RecursionError (fuzz.md S4: Station._on_lines then dropped the rest of the batch).
def test_deeply_nested_json_line_only_classifies() -> None:
    text = '{"a":' + "[" * 2000
    assert len(text) < 4096  # a line the serial link delivers whole
    ev = p.parse_line(text, 0.0)
    assert isinstance(ev, p.LogLine) and ev.text == text
