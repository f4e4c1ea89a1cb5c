"""The station's (contract_gen.py) and the dashboard's (contract.js) copies of the contract: plain
data, each command with its optional keys filled in."""

from __future__ import annotations

import json
from typing import Any

from contract_model import BANNER, ack_of, contract_hash, profile_fields, public


def with_defaults(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """Every command with all its keys: the ACK (pseudo-ACK for data replies), confirm, job, and each
    parameter's unit and choices."""
    out = []
    for c in doc["commands"]:
        entry = {**c, "ack": ack_of(doc, c), "confirm": c.get("confirm", ""), "job": c.get("job", "")}
        entry["params"] = [
            {**p, "unit": p.get("unit", ""), "choices": p.get("choices", [])} for p in c["params"]
        ]
        out.append(entry)
    return out


def py_literal(v: Any, indent: str = "") -> str:
    """A Python literal, one item per line (json's layout with Python's None/True/False)."""
    inner = indent + "    "
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = [f"{inner}{json.dumps(k)}: {py_literal(x, inner)}," for k, x in v.items()]
        return "{\n" + "\n".join(items) + f"\n{indent}}}"
    if isinstance(v, list | tuple):
        if not v:
            return "[]"
        items = [f"{inner}{py_literal(x, inner)}," for x in v]
        return "[\n" + "\n".join(items) + f"\n{indent}]"
    if v is None or isinstance(v, bool):
        return repr(v)
    return json.dumps(v, ensure_ascii=False)


def profile(doc: dict[str, Any]) -> dict[str, Any]:
    """The float profile with every field's optional keys filled in."""
    fp = doc["float_profile"]
    return {"version": fp["version"], "groups": fp["groups"], "fields": profile_fields(doc)}


def python(doc: dict[str, Any]) -> str:
    commands = with_defaults(doc)
    phases = public(doc["phases"])
    parts = [
        f'"""{BANNER}.',
        "",
        "The contract as Python data; protocol.py, mate.py and export.py build on it.",
        '"""',
        "",
        "# fmt: off",
        "from typing import Any",
        "",
        f"PROTOCOL_VERSION = {doc['protocol_version']}",
        "# The contract's fingerprint (tools/contract/contract_model.py); float and bridge report theirs.",
        f'CONTRACT_HASH = "{contract_hash(doc)}"',
        f"REPLIES: dict[str, Any] = {py_literal(doc['replies'])}",
        "# ERR lines: ERR <result> <subject> <detail> (RESULTS: what each result means).",
        f"ERROR_RESULTS: dict[str, str] = {py_literal(public(doc['errors']['results']))}",
        f"ERROR_NO_SUBJECT = {py_literal(doc['errors']['no_subject'])}",
        "# Machine signals: SIG <type> key=value ... (signals.py builds its readers from these fields).",
        f"SIGNALS: dict[str, Any] = {py_literal(public(doc['signals']))}",
        "# The flash log's record kinds (what each is) and the ones LISTENING replays.",
        f"RECORD_KINDS: dict[str, str] = {py_literal(public(doc['records']['kinds']))}",
        f"REPLAYED_KINDS: tuple[str, ...] = tuple({py_literal(doc['records']['replayed'])})",
        f"STATUS: dict[str, Any] = {py_literal(public(doc['status']))}",
        f"PRECONDITIONS: dict[str, str] = {py_literal(public(doc['preconditions']))}",
        f"COMMANDS: list[dict[str, Any]] = {py_literal(commands)}",
        f"MATE: dict[str, Any] = {py_literal(public(doc['mate']))}",
        f"PHASES: dict[str, str] = {py_literal({k: v for k, v in phases.items() if isinstance(v, str)})}",
        f"LEGACY_PHASES: dict[str, str] = {py_literal(phases['legacy'])}",
        f"SPEC_COLUMNS: tuple[str, ...] = tuple({py_literal(doc['csv']['spec_columns'])})",
        f"FLASH_COLUMNS: tuple[str, ...] = tuple({py_literal(doc['csv']['flash_columns'])})",
        f"SHEET_COLUMNS: list[dict[str, str]] = {py_literal(doc['csv']['sheet_columns'])}",
        f"FLOAT_PROFILE: dict[str, Any] = {py_literal(profile(doc))}",
        "",
    ]
    return "\n".join(parts)


# ---- JS -----------------------------------------------------------------------------------------


def js(doc: dict[str, Any]) -> str:
    commands = with_defaults(doc)
    phases = public(doc["phases"])
    labels = {k: v for k, v in phases.items() if isinstance(v, str)}

    def lit(v: Any) -> str:
        return json.dumps(v, indent=2, ensure_ascii=False)

    parts = [
        f"// {BANNER}",
        "// The contract's constants for the dashboard (ES module; the station serves the same table).",
        "",
        f"export const PROTOCOL_VERSION = {doc['protocol_version']};",
        "/** The contract's fingerprint: the station compares the float's and the bridge's with its own. */",
        f'export const CONTRACT_HASH = "{contract_hash(doc)}";',
        f"export const REPLIES = Object.freeze({lit(doc['replies'])});",
        "/** ERR lines: `ERR <result> <subject> <detail>`; what each result means. */",
        f"export const ERROR_RESULTS = Object.freeze({lit(public(doc['errors']['results']))});",
        f"export const ERROR_NO_SUBJECT = {lit(doc['errors']['no_subject'])};",
        "/** Machine signals: `SIG <type> key=value ...`, each type's fields (the station parses them). */",
        f"export const SIGNALS = Object.freeze({lit(public(doc['signals']))});",
        "/** The flash log's record kinds (what each is) and the ones LISTENING replays. */",
        f"export const RECORD_KINDS = Object.freeze({lit(public(doc['records']['kinds']))});",
        f"export const REPLAYED_KINDS = Object.freeze({lit(doc['records']['replayed'])});",
        f"export const STATUS = Object.freeze({lit(public(doc['status']))});",
        f"export const COMMANDS = Object.freeze({lit(commands)});",
        "/** MATE Task 4.1 rules (the station's verdict.rules carry the same names). */",
        f"export const MATE = Object.freeze({lit(public(doc['mate']))});",
        f"export const PHASES = Object.freeze({lit(labels)});",
        f"export const LEGACY_PHASES = Object.freeze({lit(phases['legacy'])});",
        "/** The spec's CSV columns, in order. */",
        f"export const SPEC_COLUMNS = Object.freeze({lit(doc['csv']['spec_columns'])});",
        f"export const FLASH_COLUMNS = Object.freeze({lit(doc['csv']['flash_columns'])});",
        "/** The spreadsheet export's columns (name, unit, what): one depth reference per column. */",
        f"export const SHEET_COLUMNS = Object.freeze({lit(doc['csv']['sheet_columns'])});",
        "/** The float profile: every field ESPA persists, in its hash's order (docs/float-profile.md). */",
        f"export const FLOAT_PROFILE = Object.freeze({lit(profile(doc))});",
        "",
    ]
    return "\n".join(parts)
