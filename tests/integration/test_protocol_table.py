"""The station's command table (protocol.py) agrees with the firmware's (float_common.h), as printed by
`float-sim --print-protocol`."""

from __future__ import annotations

import json
import subprocess
from typing import Any

import pytest
from sim_harness import SIM, needs_sim

from float_station.protocol import DATA_TOTAL, STOP_DATA, table_as_json

pytestmark = [needs_sim, pytest.mark.sim]


def _firmware_table() -> list[dict[str, Any]]:
    out = subprocess.run(
        [str(SIM), "--print-protocol"], capture_output=True, text=True, timeout=30, check=True
    )
    doc = json.loads(out.stdout)
    return doc["commands"] if isinstance(doc, dict) else doc


def _norm(c: dict[str, Any]) -> dict[str, Any]:
    return {
        "name": c["name"],
        "number": int(c["number"]),
        "ack": c["ack"],
        "params": [
            {
                "name": p["name"],
                "kind": str(p["kind"]).lower(),
                "min": float(p["min"]),
                "max": float(p["max"]),
                "unit": p.get("unit", ""),
                "choices": list(p["choices"]),
            }
            for p in c.get("params", [])
        ],
        "group": c["group"],
        "confirm": c["confirm"],
    }


def test_station_table_equals_firmware_table() -> None:
    firmware = {c["name"]: _norm(c) for c in _firmware_table()}
    station = {c["name"]: _norm(c) for c in table_as_json()}
    assert sorted(firmware) == sorted(station)
    for name in station:
        assert station[name] == firmware[name], name


def test_station_reply_tokens_equal_firmware_tokens() -> None:
    out = subprocess.run(
        [str(SIM), "--print-protocol"], capture_output=True, text=True, timeout=30, check=True
    )
    doc = json.loads(out.stdout)
    assert doc["stop_data"] == STOP_DATA
    assert doc["data_total"] == DATA_TOTAL
