"""Typed command routes: validated parameters (422 naming the parameter and its range), /docs."""

from __future__ import annotations

import pytest
from fake_espb import FakeEspb
from harness import RunningStation


def test_valid_parameters_reach_espb_as_one_line(station: RunningStation, espb: FakeEspb) -> None:
    r = station.http.post("/commands/SYRINGE_SET", json={"params": {"u": 0.25, "dur_s": 12}})
    assert r.status_code == 200, r.text
    assert r.json()["line"] == "SYRINGE_SET 0.25 12" and r.json()["ack"] == "SYRINGE_SET_RECVD"
    espb.wait_received(lambda line: line == "SYRINGE_SET 0.25 12")


def test_integer_parameters(station: RunningStation, espb: FakeEspb) -> None:
    r = station.http.post("/commands/TEST_STEPS", json={"params": {"n": -1500}})
    assert r.status_code == 200 and r.json()["line"] == "TEST_STEPS -1500"
    espb.wait_received(lambda line: line == "TEST_STEPS -1500")


@pytest.mark.parametrize(
    ("name", "body", "needles"),
    [
        (
            "SYRINGE_SET",
            {"params": {"u": 1.5, "dur_s": 10}},
            ["parameter u must be a number in [0, 1]", "1.5"],
        ),
        ("SYRINGE_SET", {"params": {"u": 0.5}}, ["parameter dur_s is missing", "[0.5, 300] s"]),
        ("SYRINGE_SET", {}, ["body", "u (a number in [0, 1])", "dur_s"]),
        (
            "SYRINGE_SET",
            {"params": {"u": 0.5, "dur_s": 5, "speed": 2}},
            ["unknown parameter speed", "u, dur_s"],
        ),
        ("PID_HOLD", {"params": {"depth_m": 9, "dur_s": 10}}, ["depth_m must be a number in [0.1, 5] m"]),
        ("PID_STEP", {"params": {"depth_m": "deep"}}, ["depth_m must be a number in [0.1, 5] m", "deep"]),
        ("TEST_STEPS", {"params": {"n": 2.5}}, ["parameter n must be an integer"]),
        ("TEST_STEPS", {"params": {"n": False}}, ["parameter n must be an integer", "False"]),
        ("SYRINGE_SET", {"params": {"u": True, "dur_s": 1}}, ["parameter u must be a number", "True"]),
        ("TEST_FREQ", {"params": {"freq": 70000}}, ["freq must be an integer in [0, 65535] steps/s"]),
        (
            "PARAMS_EXT",
            {"params": {"period_ms": 10, "alpha_d": 0.5}},
            ["period_ms must be a number in [20, 500] ms"],
        ),
        ("GO", {"params": {"fast": True}}, ["GO: unknown parameter fast", "none"]),
        ("COMPANY_SET", {"params": {"company": "EX 01"}}, ["company must be text of 1..15 characters"]),
        ("COMPANY_SET", {"params": {"company": "X" * 16}}, ["company must be text of 1..15"]),
        (
            "TIME_SYNC",
            {"params": {"unix_ms": 5}},
            ["unix_ms must be an integer in [1577836800000, 4102444800000] ms"],
        ),
    ],
)
def test_bad_parameters_are_422_naming_parameter_and_range(
    station: RunningStation, espb: FakeEspb, name: str, body: dict, needles: list[str]
) -> None:
    n = len(espb.received)
    r = station.http.post(f"/commands/{name}", json=body)
    assert r.status_code == 422, r.text
    detail = r.json()["detail"]
    for needle in needles:
        assert needle in detail, detail
    assert not [x for x in espb.received[n:] if x.startswith(name)]  # nothing was sent


def test_text_and_u64_parameters(station: RunningStation, espb: FakeEspb) -> None:
    r = station.http.post("/commands/COMPANY_SET", json={"params": {"company": "EX_42"}})
    assert r.status_code == 200 and r.json()["line"] == "COMPANY_SET EX_42"
    espb.wait_received(lambda line: line == "COMPANY_SET EX_42")
    station.wait_status(lambda b: b["command"] is None)
    r = station.http.post("/commands/TIME_SYNC", json={"params": {"unix_ms": 1797198957177}})
    assert r.status_code == 200 and r.json()["line"] == "TIME_SYNC 1797198957177"


def test_malformed_json_body_is_422(station: RunningStation) -> None:
    r = station.http.post(
        "/commands/SYRINGE_SET", content=b"{not json", headers={"content-type": "application/json"}
    )
    assert r.status_code == 422


def test_command_table_route(station: RunningStation) -> None:
    table = station.http.get("/commands").json()
    by_name = {c["name"]: c for c in table}
    assert len(table) == 32 and by_name["GO"]["number"] == 1 and by_name["GO"]["ack"] == "GO_RECVD"
    assert by_name["SYRINGE_SET"]["params"] == [
        {"name": "u", "kind": "f32", "min": 0.0, "max": 1.0, "unit": "", "choices": []},
        {"name": "dur_s", "kind": "f32", "min": 0.5, "max": 300.0, "unit": "s", "choices": []},
    ]
    assert by_name["SYRINGE_SET"]["group"] == "Bench" and by_name["SYRINGE_SET"]["confirm"] == ""
    assert by_name["CONTROLLER_SET"]["params"][0]["choices"] == ["cascade", "pid"]
    assert {c["name"] for c in table if c["confirm"]} == {
        "GO",
        "BALANCE",
        "CLEAR_SD",
        "TRY_UPLOAD",
        "CONFIG_RESET",
    }


def test_openapi_documents_every_command_with_ranges(station: RunningStation) -> None:
    spec = station.http.get(station.base + "/openapi.json").json()
    for name in ("GO", "LISTENING", "SYRINGE_SET", "SURFACE_OFFSET"):
        assert f"/api/v1/commands/{name}" in spec["paths"]
    schema = spec["components"]["schemas"]["SyringeSetParams"]["properties"]["u"]
    assert schema["minimum"] == 0 and schema["maximum"] == 1
    assert station.http.get(station.base + "/docs").status_code == 200


def test_link_down_is_503(station: RunningStation, espb: FakeEspb) -> None:
    espb.go_away()
    station.wait_status(lambda b: not b["serial"]["connected"])
    r = station.http.post("/commands/GO")
    assert r.status_code == 503 and "down" in r.json()["detail"]
    r = station.http.post("/status/refresh")
    assert r.status_code == 503


def test_non_finite_json_numbers_are_422(station: RunningStation) -> None:
    for literal in ("NaN", "Infinity", "1e999"):
        body = f'{{"params": {{"u": {literal}, "dur_s": 1}}}}'.encode()
        r = station.http.post(
            "/commands/SYRINGE_SET", content=body, headers={"content-type": "application/json"}
        )
        assert r.status_code == 422, (literal, r.text)
        assert "parameter u must be a number in [0, 1]" in r.json()["detail"]
