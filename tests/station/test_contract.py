"""The contract's generator refuses a bad edit, and missions stored with the old phase labels read as
the new ones (nothing stored is rewritten or lost)."""

from __future__ import annotations

import copy
import importlib.util
import json
import sqlite3
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from float_station.export import mission_csv
from float_station.mate import verdict
from float_station.store import Store

ROOT = Path(__file__).resolve().parents[2]


def _gen() -> ModuleType:
    spec = importlib.util.spec_from_file_location("contract_gen_tool", ROOT / "tools" / "contract" / "gen.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _doc() -> dict[str, Any]:
    return json.loads((ROOT / "contract" / "float_contract.json").read_text(encoding="utf-8"))


def _command(doc: dict[str, Any], name: str) -> dict[str, Any]:
    return next(c for c in doc["commands"] if c["name"] == name)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: _command(d, "CASCADE_SET")["params"][1].update(slot=2), "share payload bytes"),
        (lambda d: _command(d, "PROFILE_SET")["params"][6].update(slot=8), "outside the payload"),
        (lambda d: _command(d, "GO").update(precondition="dry"), "precondition 'dry'"),
        (lambda d: _command(d, "GO").update(reply="maybe"), "reply 'maybe'"),
        (lambda d: _command(d, "HOME_MOTOR").pop("job"), "a 'job' name"),
        (lambda d: _command(d, "LISTENING").update(ack="LISTEN_RECVD"), "an 'ack' string"),
        (lambda d: _command(d, "CASCADE_GET").update(number=len(d["commands"]) + 2), "without gaps"),
        (lambda d: _command(d, "PID_STEP").update(number=1), "used twice"),
    ],
)
def test_generator_refuses_a_bad_contract_naming_the_command(edit: Any, message: str) -> None:
    gen = _gen()
    gen.check(_doc())  # the contract as committed is valid
    doc = copy.deepcopy(_doc())
    edit(doc)
    with pytest.raises(gen.ContractError, match=message):
        gen.check(doc)


def test_adding_a_command_is_one_entry_in_every_output() -> None:
    gen = _gen()
    doc = _doc()
    doc["commands"].append(
        {
            "name": "LED_TEST",
            "number": len(doc["commands"]) + 1,
            "ack": "LED_TEST_RECVD",
            "reply": "ack",
            "runs": "instant",
            "motion": False,
            "precondition": "none",
            "params": [{"name": "ms", "type": "u16", "slot": 0, "min": 10, "max": 5000, "unit": "ms"}],
            "effect": "Blink the LED",
            "group": "Maintenance",
        }
    )
    gen.check(doc)
    out = {path.name: text for path, text in gen.outputs(doc).items()}
    assert f"LedTest = {len(doc['commands'])}," in out["contract_gen.h"]
    assert "X(LedTest)" in out["commands_gen.h"]  # its handler InstantCommands::onLedTest is required
    assert "struct LedTest {" in out["commands_gen.h"] and "a.ms = f.payload.u16[0];" in out["commands_gen.h"]
    assert '"LED_TEST_RECVD"' in out["contract_gen.py"] and '"LED_TEST_RECVD"' in out["contract.js"]


OLD_RECORD = (
    '{{"company_number":"EX01","profile_id":1,"time_s":{t},"pressure_kpa":120.0,"depth_m":2.5,'
    '"phase":"{phase}","sensor_depth_m":1.92,"kind":"judge","seq":{seq},'
    '"depth_top_m":1.9,"depth_bottom_m":2.5}}'
)


def test_missions_stored_with_old_phase_labels_read_as_the_new_ones(tmp_path: Path) -> None:
    db = tmp_path / "missions.sqlite"
    store = Store(db)
    phases = ["hold_2_5m"] * 2 + ["hold_2_5m:held", "hold_40cm"]
    records = [(1.0 + i, OLD_RECORD.format(t=5.0 * i, phase=p, seq=i + 1)) for i, p in enumerate(phases)]
    mission_id, _ = store.add_mission(
        started_at=1.0,
        complete=True,
        records=records,
        predescent=None,
        predescent_live=None,
        predescent_live_at=None,
        port=None,
    )
    read = store.records(mission_id)
    assert [r["packet"]["phase"] for r in read] == [
        "hold_deep",
        "hold_deep",
        "hold_deep:held",
        "hold_shallow",
    ]
    assert len(read) == len(records)  # nothing lost
    csv_rows = mission_csv(read).splitlines()
    assert [row.split(",")[5] for row in csv_rows[1:]] == [
        "hold_deep",
        "hold_deep",
        "hold_deep:held",
        "hold_shallow",
    ]
    evidence = verdict([r["packet"] for r in read])["profiles"][0]["requirements"][0]["evidence"]
    assert evidence and {e["phase"] for e in evidence} <= {"hold_deep", "hold_deep:held", "hold_shallow"}
    store.close()
    raw = [r[0] for r in sqlite3.connect(db).execute("SELECT raw FROM records ORDER BY seq")]
    assert raw == [r for _, r in records]  # the stored lines themselves are untouched
