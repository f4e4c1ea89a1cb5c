"""The contract (contract/float_contract.json) reaches every language unchanged: the firmware's table
and constants as `float-sim --print-protocol` prints them from the compiled C++, the station's
(protocol.py / contract_gen.py) and the dashboard's (web/src/contract.js, imported by node) agree, and
the generated files are what the generator writes today."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from functools import cache
from pathlib import Path
from typing import Any

import pytest
from sim_harness import SIM, needs_sim

from float_station import contract_gen
from float_station.mate import Rules
from float_station.protocol import BRIDGE_STATES, DATA_TOTAL, STOP_DATA, table_as_json

pytestmark = [needs_sim, pytest.mark.sim]

ROOT = Path(__file__).resolve().parents[2]
CONTRACT = ROOT / "contract" / "float_contract.json"


@cache
def _firmware() -> dict[str, Any]:
    out = subprocess.run(
        [str(SIM), "--print-protocol"], capture_output=True, text=True, timeout=30, check=True
    )
    return json.loads(out.stdout)


@cache
def _dashboard() -> dict[str, Any]:
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed")
    script = (
        "const c = await import(process.argv[1]);"
        "process.stdout.write(JSON.stringify({commands: c.COMMANDS, mate: c.MATE, phases: c.PHASES,"
        " legacy: c.LEGACY_PHASES, spec: c.SPEC_COLUMNS, flash: c.FLASH_COLUMNS, replies: c.REPLIES,"
        " status: c.STATUS, version: c.PROTOCOL_VERSION, hash: c.CONTRACT_HASH, profile: c.FLOAT_PROFILE,"
        " errors: c.ERROR_RESULTS, no_subject: c.ERROR_NO_SUBJECT, signals: c.SIGNALS,"
        " kinds: c.RECORD_KINDS, replayed: c.REPLAYED_KINDS}));"
    )
    url = (ROOT / "web" / "src" / "contract.js").as_uri()
    out = subprocess.run(
        [node, "--input-type=module", "-e", script, url],
        capture_output=True,
        text=True,
        timeout=30,
        check=True,
    )
    return json.loads(out.stdout)


def _norm(c: dict[str, Any]) -> dict[str, Any]:
    """One command as all three languages can say it (the JSON's optional keys filled in)."""
    return {
        "name": c["name"],
        "number": int(c["number"]),
        "ack": c.get("ack", ""),
        "params": [
            {
                "name": p["name"],
                "kind": str(p.get("kind", p.get("type"))).lower(),
                "slot": int(p["slot"] if "slot" in p else c["slots"][i]),  # float-sim: a list beside
                "min": float(p["min"]),
                "max": float(p["max"]),
                "unit": p.get("unit", ""),
                "choices": list(p.get("choices", [])),
            }
            for i, p in enumerate(c.get("params", []))
        ],
        "effect": c["effect"],
        "group": c["group"],
        "confirm": c.get("confirm", ""),
        "reply": c["reply"],
        "runs": c["runs"],
        "job": c.get("job", ""),
        "motion": bool(c["motion"]),
        "precondition": c["precondition"],
    }


def _by_name(commands: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {c["name"]: _norm(c) for c in commands}


def _source_commands() -> dict[str, dict[str, Any]]:
    doc = json.loads(CONTRACT.read_text(encoding="utf-8"))
    replies = doc["replies"]
    pseudo = {"data": replies["ack_is_data"], "live_packet": replies["ack_is_live_packet"]}
    return _by_name([{**c, "ack": c.get("ack") or pseudo[c["reply"]]} for c in doc["commands"]])


def test_command_tables_agree_across_cpp_python_and_js() -> None:
    source = _source_commands()
    firmware = _by_name(_firmware()["commands"])
    station = _by_name(table_as_json(behaviour=True))
    dashboard = _by_name(_dashboard()["commands"])
    assert list(firmware) == list(source), "the firmware's table order and names"
    for name, spec in source.items():
        assert firmware[name] == spec, f"C++ {name}"
        assert station[name] == spec, f"Python {name}"
        assert dashboard[name] == spec, f"JS {name}"


def test_behaviour_fields_say_what_each_command_is() -> None:
    """A sample a user relies on: GO is ACK-gated and moves the float once homed, LISTENING answers
    with data, STOP has its own path, CASCADE_SET is checked before its ACK."""
    firmware = _by_name(_firmware()["commands"])
    assert (firmware["GO"]["reply"], firmware["GO"]["runs"], firmware["GO"]["job"]) == (
        "ack",
        "job",
        "mission",
    )
    assert firmware["GO"]["motion"] and firmware["GO"]["precondition"] == "motion_allowed"
    assert firmware["LISTENING"]["reply"] == firmware["LISTENING_FROM"]["reply"] == "data"
    assert firmware["SEND_PACKAGE"]["reply"] == "live_packet"
    assert firmware["STOP"]["runs"] == "stop"
    assert firmware["CASCADE_SET"]["precondition"] == "cascade_param"
    assert firmware["CASCADE_SET"]["params"][1]["slot"] == 4  # behind the 16-byte name
    assert firmware["PROFILE_GET"]["runs"] == "instant"


def test_mate_rules_phases_and_columns_agree() -> None:
    firmware, dashboard = _firmware(), _dashboard()
    assert firmware["mate"] == contract_gen.MATE == dashboard["mate"]
    assert firmware["phases"] == contract_gen.PHASES == dashboard["phases"]
    assert firmware["phases"]["deep_hold"] == "hold_deep"
    assert firmware["phases"]["shallow_hold"] == "hold_shallow"
    assert firmware["legacy_phases"] == contract_gen.LEGACY_PHASES == dashboard["legacy"]
    assert firmware["spec_columns"] == list(contract_gen.SPEC_COLUMNS) == dashboard["spec"]
    assert firmware["flash_columns"] == list(contract_gen.FLASH_COLUMNS) == dashboard["flash"]
    rules = Rules()  # the station's verdict flies the same numbers
    assert (rules.deep_target_bottom_m, rules.shallow_target_top_m, rules.tolerance_m) == (
        firmware["mate"]["deep_target_bottom_m"],
        firmware["mate"]["shallow_target_top_m"],
        firmware["mate"]["tolerance_m"],
    )
    assert (rules.hold_packets, rules.min_packets, len(rules.profiles)) == (
        firmware["mate"]["hold_packets"],
        firmware["mate"]["min_packets"],
        firmware["mate"]["profiles"],
    )


def test_reply_tokens_and_status_grammar_agree() -> None:
    firmware, dashboard = _firmware(), _dashboard()
    assert firmware["stop_data"] == STOP_DATA == dashboard["replies"]["stop_data"]
    assert firmware["data_total"] == DATA_TOTAL == dashboard["replies"]["data_total"]
    assert firmware["idle"] == [dashboard["replies"]["float_idle"], dashboard["replies"]["float_idle_w_data"]]
    assert firmware["status_states"] == BRIDGE_STATES == dashboard["status"]["states"]
    assert firmware["auto_mode_states"] == dashboard["status"]["auto_mode_states"]
    assert firmware["conn_states"] == dashboard["status"]["conn_states"]
    assert firmware["max_line_len"] == dashboard["replies"]["max_line_len"]
    assert firmware["protocol_version"] == contract_gen.PROTOCOL_VERSION == dashboard["version"]


def test_error_results_agree_across_cpp_python_and_js() -> None:
    """ERR <result> <subject> <detail>: the results and the no-subject mark, one list in three languages."""
    firmware, dashboard = _firmware(), _dashboard()
    assert firmware["error_results"] == list(contract_gen.ERROR_RESULTS) == list(dashboard["errors"])
    assert firmware["error_no_subject"] == contract_gen.ERROR_NO_SUBJECT == dashboard["no_subject"] == "-"
    assert dashboard["errors"] == contract_gen.ERROR_RESULTS  # what each means, for the API document


def test_signal_types_agree_across_cpp_python_and_js() -> None:
    """The firmware's signal types, the station's readers and the dashboard's table are the contract's
    (each emitter's lines parse into their typed events: test_signal_contract.py)."""
    from float_station import signals

    firmware, dashboard = _firmware(), _dashboard()
    types = list(contract_gen.SIGNALS["types"])
    assert firmware["signal_types"] == types == list(signals.SIGNALS) == list(dashboard["signals"]["types"])
    assert dashboard["signals"] == contract_gen.SIGNALS


def test_record_kinds_agree_across_cpp_python_and_js() -> None:
    """The flash log's kind column and what LISTENING replays: one list in the firmware (the record
    writer and the replay job), the station (testing.REPLAYED_KINDS, mate's judge kind) and the page."""
    from float_station import testing

    firmware, dashboard = _firmware(), _dashboard()
    assert firmware["record_kinds"] == list(contract_gen.RECORD_KINDS) == list(dashboard["kinds"])
    assert firmware["replayed_kinds"] == list(contract_gen.REPLAYED_KINDS) == dashboard["replayed"]
    assert (
        set(firmware["replayed_kinds"]) == testing.REPLAYED_KINDS and "sample" not in testing.REPLAYED_KINDS
    )


def test_the_contract_hash_is_the_same_in_cpp_python_and_js() -> None:
    """Float, bridge and station compare this hash (releases.py): the compiled firmware, the station and
    the dashboard must carry the one the generator computes from the JSON."""
    sys.path.insert(0, str(ROOT / "tools" / "contract"))
    from contract_model import contract_hash

    want = contract_hash(json.loads(CONTRACT.read_text(encoding="utf-8")))
    firmware = _firmware()
    assert firmware["contract_hash"] == contract_gen.CONTRACT_HASH == _dashboard()["hash"] == want
    assert firmware["contract_suffix"] == contract_gen.STATUS["contract_suffix"] == " | CONTRACT "


def test_generated_files_are_up_to_date() -> None:
    """Editing the JSON without `make contract` fails here (and in `make lint`)."""
    gen = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "contract" / "gen.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert gen.returncode == 0, gen.stderr


def test_float_profile_agrees_across_cpp_python_and_js() -> None:
    """The float profile's fields (order, types, ranges, defaults, writers) are the contract's in the
    firmware's compiled table, the station's and the dashboard's; the station's per-name table of
    CASCADE_SET is exactly the firmware's cascade parameters."""
    doc = json.loads(CONTRACT.read_text(encoding="utf-8"))["float_profile"]

    def norm(f: dict[str, Any]) -> dict[str, Any]:
        choices = f.get("choices", [])
        return {
            "name": f["name"],
            "type": f["type"],
            "min": float(f["min"]),
            "max": float(f["max"]),
            "default": f["default"] if f["type"] == "text" else float(f["default"]),
            "unit": f.get("unit", ""),
            "group": f["group"],
            "set_by": f["set_by"],
            "choices": choices.split("|") if isinstance(choices, str) and choices else list(choices),
            "effect": f["effect"],
        }

    source = [norm(f) for f in doc["fields"]]
    firmware = _firmware()["float_profile"]
    dashboard = _dashboard_profile()
    assert (
        firmware["version"] == doc["version"] == contract_gen.FLOAT_PROFILE["version"] == dashboard["version"]
    )
    assert [norm(f) for f in firmware["fields"]] == source, "C++"
    assert [norm(f) for f in contract_gen.FLOAT_PROFILE["fields"]] == source, "Python"
    assert [norm(f) for f in dashboard["fields"]] == source, "JS"
    assert _firmware()["cfg_suffix"] == contract_gen.STATUS["cfg_suffix"] == " | CFG "
    from float_station.float_profile import fields_set_by

    cascade = {n: (f.min, f.max) for n, f in fields_set_by("CASCADE_SET").items()}
    assert "float_length_m" in cascade and "water_kg_m3" in cascade and "hull_diameter_m" not in cascade


def _dashboard_profile() -> dict[str, Any]:
    return _dashboard()["profile"]
