"""The contract's rules and the names the emitters share: what a valid contract/float_contract.json
is (numbers, slots, kinds, behaviour fields), checked before anything is written."""

from __future__ import annotations

import hashlib
import json
import re
from typing import Any

BANNER = "generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)"
TYPES = {"f32": 4, "i32": 4, "u16": 2, "u64": 8, "text": 16}  # bytes per slot of payload.<type>[]
PAYLOAD_BYTES = 32
MAX_PARAMS = 8
REPLIES = ("ack", "data", "live_packet")
RUNS = ("instant", "job", "stop")
GROUPS = ("Mission", "Tuning", "Bench", "Maintenance")


class ContractError(ValueError):
    pass


def without_comments(v: Any) -> Any:
    """The contract's facts: every ``$comment`` (at any depth) left out."""
    if isinstance(v, dict):
        return {k: without_comments(x) for k, x in v.items() if not k.startswith("$")}
    if isinstance(v, list):
        return [without_comments(x) for x in v]
    return v


def contract_hash(doc: dict[str, Any]) -> str:
    """8 hex digits of SHA-256 over the contract's facts in a canonical JSON form (sorted keys, no
    whitespace, comments left out): a release's fingerprint, carried in ESPA's heartbeat and ESPB's
    STATUS so the station sees when float, bridge and station were built from different contracts.
    Rewording a comment keeps it; any command, range, reply, signal string or column changes it."""
    canonical = json.dumps(without_comments(doc), sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()[:8]


def camel(name: str) -> str:
    return "".join(w.capitalize() for w in name.lower().split("_"))


def public(d: dict[str, Any]) -> dict[str, Any]:
    """The entry without its ``$comment``."""
    return {k: v for k, v in d.items() if not k.startswith("$")}


def check(doc: dict[str, Any]) -> None:
    preconditions = public(doc["preconditions"])
    seen: set[int] = set()
    names: set[str] = set()
    for c in doc["commands"]:
        name = c["name"]
        where = f"command {name}"
        if name in names or c["number"] in seen:
            raise ContractError(f"{where}: name or number {c['number']} used twice")
        names.add(name)
        seen.add(c["number"])
        if c["reply"] not in REPLIES:
            raise ContractError(f"{where}: reply {c['reply']!r} is not one of {', '.join(REPLIES)}")
        if (c["reply"] == "ack") != ("ack" in c):
            raise ContractError(f"{where}: an 'ack' string exactly when reply is 'ack'")
        if c["runs"] not in RUNS:
            raise ContractError(f"{where}: runs {c['runs']!r} is not one of {', '.join(RUNS)}")
        if (c["runs"] == "job") != ("job" in c):
            raise ContractError(f"{where}: a 'job' name exactly when runs is 'job'")
        if c["precondition"] not in preconditions:
            raise ContractError(f"{where}: precondition {c['precondition']!r} is not in 'preconditions'")
        if c["group"] not in GROUPS:
            raise ContractError(f"{where}: group {c['group']!r} is not one of {', '.join(GROUPS)}")
        if len(c["params"]) > MAX_PARAMS:
            raise ContractError(f"{where}: at most {MAX_PARAMS} parameters")
        used: dict[int, str] = {}
        for p in c["params"]:
            kind = p["type"]
            if kind not in TYPES:
                raise ContractError(f"{where}: parameter {p['name']} type {kind!r} unknown")
            first = p["slot"] * TYPES[kind]
            if first + TYPES[kind] > PAYLOAD_BYTES:
                raise ContractError(f"{where}: parameter {p['name']} slot {p['slot']} is outside the payload")
            for byte in range(first, first + TYPES[kind]):
                if byte in used:
                    raise ContractError(
                        f"{where}: parameters {used[byte]} and {p['name']} share payload bytes"
                    )
                used[byte] = p["name"]
            if not p["min"] <= p["max"]:
                raise ContractError(f"{where}: parameter {p['name']} has min > max")
            if kind == "text" and p["max"] > TYPES["text"] - 1:
                raise ContractError(f"{where}: text parameter {p['name']} holds at most 15 characters")
    if sorted(seen) != list(range(1, len(seen) + 1)):
        raise ContractError("command numbers must run 1..N without gaps (append-only)")
    check_errors(doc)
    check_signals(doc)
    check_records(doc)
    check_profile(doc)


PROFILE_TYPES = ("f32", "i32", "text")


SIGNAL_KINDS = ("command", "choice", "token", "number", "integer", "flag")
_SIGNAL_NAME = r"[a-z][a-z0-9_]*"


def check_signals(doc: dict[str, Any]) -> None:
    """Signal types and fields: names and keys of the grammar, each once; known kinds; choices for a
    choice, a range for a number; a C++ enum only on a choice, each enum name once."""
    enums: set[str] = set()
    for sig, t in doc["signals"]["types"].items():
        if re.fullmatch(_SIGNAL_NAME, sig) is None:
            raise ContractError(f"signal {sig!r}: a type is [a-z][a-z0-9_]*")
        names: set[str] = set()
        keys: set[str] = set()
        for f in t["fields"]:
            where = f"signal {sig} field {f['name']}"
            key = f.get("key", f["name"])
            if f["name"] in names or key in keys or re.fullmatch(_SIGNAL_NAME, key) is None:
                raise ContractError(f"{where}: name or key {key!r} used twice or not [a-z][a-z0-9_]*")
            names.add(f["name"])
            keys.add(key)
            if f["kind"] not in SIGNAL_KINDS:
                raise ContractError(f"{where}: kind {f['kind']!r} is not one of {', '.join(SIGNAL_KINDS)}")
            if f["kind"] == "choice" and not f.get("choices"):
                raise ContractError(f"{where}: a choice lists its choices")
            if f["kind"] in ("number", "integer") and not f["min"] <= f["max"]:
                raise ContractError(f"{where}: min > max")
            if "enum" in f:
                if f["kind"] != "choice" or f["enum"] in enums:
                    raise ContractError(f"{where}: enum {f['enum']!r} only on a choice, each name once")
                enums.add(f["enum"])


def check_records(doc: dict[str, Any]) -> None:
    """Record kinds: one CSV token each; LISTENING replays only kinds there are; the flash CSV has the
    kind column."""
    kinds = public(doc["records"]["kinds"])
    for k in kinds:
        if re.fullmatch(r"[a-z][a-z_]*", k) is None:
            raise ContractError(f"records.kinds {k!r}: lowercase letters and _ only")
    unknown = [k for k in doc["records"]["replayed"] if k not in kinds]
    if unknown:
        raise ContractError(f"records.replayed: {unknown} are not record kinds")
    if "kind" not in doc["csv"]["flash_columns"]:
        raise ContractError("csv.flash_columns: the record's kind column is missing")


def check_errors(doc: dict[str, Any]) -> None:
    """ERR lines' grammar: results are lowercase words (the wire's second token), the no-subject mark
    is no command's name, and none of them contains a space."""
    errors = doc["errors"]
    results = public(errors["results"])
    if not results:
        raise ContractError("errors.results: at least one result")
    for name in results:
        if re.fullmatch(r"[a-z][a-z_]*", name) is None:
            raise ContractError(f"errors.results {name!r}: lowercase letters and _ only (one wire token)")
    mark = errors["no_subject"]
    if not mark or " " in mark or mark in {c["name"] for c in doc["commands"]}:
        raise ContractError(f"errors.no_subject {mark!r}: one token that names no command")


def check_profile(doc: dict[str, Any]) -> None:
    """The float profile: known types, groups and writers; each default inside its range; a field
    written by a command parameter has exactly that parameter's range (one range, said twice, agreed)."""
    fp = doc["float_profile"]
    commands = {c["name"]: c for c in doc["commands"]}
    names: set[str] = set()
    for f in fp["fields"]:
        where = f"float_profile field {f['name']}"
        if f["name"] in names:
            raise ContractError(f"{where}: name used twice")
        names.add(f["name"])
        if f["set_by"] in ("CASCADE_SET", "CONFIG_SET") and len(f["name"]) > TYPES["text"] - 1:
            raise ContractError(f"{where}: a name set by name travels in a 15-character text slot")
        if f["type"] not in PROFILE_TYPES:
            raise ContractError(f"{where}: type {f['type']!r} is not one of {', '.join(PROFILE_TYPES)}")
        if f["group"] not in fp["groups"]:
            raise ContractError(f"{where}: group {f['group']!r} is not in float_profile.groups")
        if not f["min"] <= f["max"]:
            raise ContractError(f"{where}: min > max")
        default = len(f["default"]) if f["type"] == "text" else f["default"]
        if not f["min"] <= default <= f["max"]:
            raise ContractError(f"{where}: default {f['default']!r} is outside {f['min']}..{f['max']}")
        command, _, param = f["set_by"].partition(".")
        if command not in commands:
            raise ContractError(f"{where}: set_by {f['set_by']!r} names no command")
        if param or command == "SURFACE_OFFSET":
            params = {p["name"]: p for p in commands[command]["params"]}
            p = params.get(param) if param else commands[command]["params"][0]
            if p is None:
                raise ContractError(f"{where}: {command} has no parameter {param!r}")
            if (p["min"], p["max"], p["type"]) != (f["min"], f["max"], f["type"]):
                raise ContractError(f"{where}: range or type differs from {f['set_by']}'s")


def profile_fields(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """Every profile field with all its keys (unit, choices and member filled in)."""
    return [
        {
            **f,
            "unit": f.get("unit", ""),
            "choices": f.get("choices", []),
            "member": f.get("member", f["name"]),
        }
        for f in doc["float_profile"]["fields"]
    ]


def ack_of(doc: dict[str, Any], c: dict[str, Any]) -> str:
    """The acceptance string; the pseudo-ACK naming the data reply for the commands that have none."""
    replies = doc["replies"]
    return {
        "ack": c.get("ack", ""),
        "data": replies["ack_is_data"],
        "live_packet": replies["ack_is_live_packet"],
    }[c["reply"]]


def jobs(doc: dict[str, Any]) -> list[str]:
    out: list[str] = []
    for c in doc["commands"]:
        if c["runs"] == "job" and c["job"] not in out:
            out.append(c["job"])
    return out
