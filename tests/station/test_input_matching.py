"""Inputs matched whole (issue 15): text parameters by the line builder and the request model, CSV
header cells neutralised like data cells."""

from __future__ import annotations

import time

import httpx
import pytest
from fake_espb import FakeEspb
from harness import RunningStation

from float_station.export import mission_csv
from float_station.protocol import COMMANDS_BY_NAME, ParamError, command_line


def test_csv_header_cells_are_neutralised_like_data_cells() -> None:
    raw = '{"company_number":"EX01","=HYPERLINK(\\"http://x\\")":"=1+1","-1+cmd":-0.5}'
    header, row = mission_csv([{"raw": raw}]).splitlines()[:2]
    assert "'=HYPERLINK" in header and ",'-1+cmd" in header
    assert "'=1+1" in row and "-0.5" in row


def test_text_parameters_are_matched_whole() -> None:
    with pytest.raises(ParamError):
        command_line(COMMANDS_BY_NAME["COMPANY_SET"], {"company": "EX01\n"})
    assert command_line(COMMANDS_BY_NAME["COMPANY_SET"], {"company": "EX01"}) == "COMPANY_SET EX01"


def test_a_text_parameter_is_matched_whole_by_the_request_model(
    station: RunningStation, espb: FakeEspb
) -> None:
    start = len(espb.received)
    for bad in ("EX 01", "EX01!", "x;GO"):
        r = station.http.post("/commands/COMPANY_SET", json={"params": {"company": bad}})
        assert r.status_code == 422, (bad, r.text)
        out = r.json()
        assert out["errors"] and out["errors"][0]["loc"][-1] == "company"  # the request model's error
    pattern = httpx.get(station.base + "/openapi.json", timeout=5).json()["components"]["schemas"][
        "CompanySetParams"
    ]["properties"]["company"]["pattern"]
    assert pattern.startswith("^") and pattern.endswith("$")
    time.sleep(0.1)
    assert not any(line.startswith("COMPANY_SET") for line in espb.received[start:])
