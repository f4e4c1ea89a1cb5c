"""Properties of the line grammar: nothing ESPB can print crashes the parser or is dropped, and every
valid parameter set becomes a line that carries the values exactly."""

from __future__ import annotations

import struct

from hypothesis import assume, given
from hypothesis import strategies as st

from float_station import protocol as p
from float_station.float_profile import fields_set_by


@given(st.text(max_size=300))
def test_any_line_parses_to_some_typed_event(text: str) -> None:
    ev = p.parse_line(text, 1.0)
    assert isinstance(ev, p.Line) and ev.text == text


def _value(spec: p.ParamSpec) -> st.SearchStrategy:
    if spec.kind == "f32":
        return st.floats(spec.min, spec.max, allow_nan=False, allow_infinity=False)
    if spec.kind == "text" and spec.choices:
        return st.sampled_from(spec.choices)
    if spec.kind == "text":
        return st.from_regex(rf"[A-Za-z0-9_-]{{{int(spec.min)},{int(spec.max)}}}", fullmatch=True)
    return st.integers(int(spec.min), int(spec.max))


@st.composite
def command_and_params(draw: st.DrawFn) -> tuple[p.CommandSpec, dict]:
    spec = draw(st.sampled_from(p.COMMANDS))
    if spec.name in p.PROFILE_FIELD_COMMANDS:
        # name=value commands: the value's range is the named float-profile field's own.
        field = draw(st.sampled_from(list(fields_set_by(spec.name).values())))
        value = draw(st.floats(field.min, field.max, allow_nan=False, allow_infinity=False))
        value = int(value) if field.type == "i32" else value
        assume(field.check(value) is None)  # at a range's end the float32 may fall just outside it
        return spec, {"name": field.name, "value": value}
    return spec, {q.name: draw(_value(q)) for q in spec.params}


@given(command_and_params())
def test_valid_parameters_round_trip_through_the_line(case: tuple[p.CommandSpec, dict]) -> None:
    spec, params = case
    try:
        line = p.command_line(spec, params)
    except p.ParamError as err:  # only ever for a line ESPB could not take
        assert "at most 95" in str(err)
        return
    tokens = line.split(" ")
    assert tokens[0] == spec.name and len(tokens) == 1 + len(spec.params)
    for q, tok in zip(spec.params, tokens[1:], strict=True):
        if q.kind == "f32":
            # ESPB parses with strtof: the float32 nearest to the token is the float32 of the value.
            assert struct.pack("f", float(tok)) == struct.pack("f", params[q.name])
        elif q.kind == "text":
            assert tok == params[q.name]
        else:
            assert int(tok) == params[q.name]
    assert len(line) <= 95  # ESPB's line limit


def test_a_text_parameter_with_choices_refuses_any_other_name() -> None:
    spec = p.COMMANDS_BY_NAME["CONTROLLER_SET"]
    assert p.command_line(spec, {"name": "pid"}) == "CONTROLLER_SET pid"
    try:
        p.command_line(spec, {"name": "lqr"})
    except p.ParamError as err:
        assert "one of cascade, pid" in str(err) and "'lqr'" in str(err)
    else:
        raise AssertionError("CONTROLLER_SET lqr was accepted")


def test_typical_profile_set_fits_the_line() -> None:
    spec = p.COMMANDS_BY_NAME["PROFILE_SET"]
    line = p.command_line(
        spec,
        {
            "count": 2,
            "deep_bottom_m": 2.5,
            "shallow_top_m": 0.4,
            "tolerance_m": 0.33,
            "hold_s": 30,
            "descent_timeout_s": 180,
            "ascent_timeout_s": 120,
        },
    )
    assert line == "PROFILE_SET 2 2.5 0.4 0.33 30 180 120"
    assert p.f32_text(0.1) == "0.1" and p.f32_text(1e-05) == "1e-05"
    # found by hypothesis: formatting the double instead of its float32 rounded the other way
    tol = 0.11534215862641264
    assert struct.pack("f", float(p.f32_text(tol))) == struct.pack("f", tol)
    x = 0.8137306724109015
    assert len(p.f32_text(x)) == 10 and struct.pack("f", float(p.f32_text(x))) == struct.pack("f", x)
