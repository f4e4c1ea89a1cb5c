"""Generate every language's copy of the contract from contract/float_contract.json.

    python3 tools/contract/gen.py          write the generated files (``make contract``)
    python3 tools/contract/gen.py --check  exit 1 when a generated file differs (``make lint``)

Standard library only. The JSON is checked first (numbers unique and append-only from 1, slots inside
the 32-byte payload and not overlapping, known types, reply kinds, preconditions and jobs), so a bad
edit fails here with the command it is about, not in three compilers.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
CONTRACT = ROOT / "contract" / "float_contract.json"
CPP_CONTRACT = ROOT / "firmware" / "include" / "contract_gen.h"
CPP_COMMANDS = ROOT / "firmware" / "include" / "commands_gen.h"
PYTHON = ROOT / "server" / "float_station" / "contract_gen.py"
JS = ROOT / "web" / "src" / "contract.js"

BANNER = "generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)"
TYPES = {"f32": 4, "i32": 4, "u16": 2, "u64": 8, "text": 16}  # bytes per slot of payload.<type>[]
PAYLOAD_BYTES = 32
MAX_PARAMS = 8
REPLIES = ("ack", "data", "live_packet")
RUNS = ("instant", "job", "stop")
GROUPS = ("Mission", "Tuning", "Bench", "Maintenance")
CPP_KIND = {"f32": "F32", "i32": "I32", "u16": "U16", "u64": "U64", "text": "Text"}
CPP_TYPE = {"f32": "float", "i32": "int32_t", "u16": "uint16_t", "u64": "uint64_t"}
CPP_MEMBER = {"f32": "f", "i32": "i", "u16": "u16", "u64": "u64"}


class ContractError(ValueError):
    pass


def camel(name: str) -> str:
    return "".join(w.capitalize() for w in name.lower().split("_"))


def public(d: dict[str, Any]) -> dict[str, Any]:
    """The entry without its ``$comment``."""
    return {k: v for k, v in d.items() if not k.startswith("$")}


def load(path: Path = CONTRACT) -> dict[str, Any]:
    doc = json.loads(path.read_text(encoding="utf-8"))
    check(doc)
    return doc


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


# ---- C++ ----------------------------------------------------------------------------------------


def cstr(s: str) -> str:
    return json.dumps(s, ensure_ascii=True)


def cnum(v: float) -> str:
    text = repr(float(v))
    return text if ("e" in text or "." in text) else text + ".0"


def cpp_contract(doc: dict[str, Any]) -> str:
    r, mate, phases, csv = doc["replies"], public(doc["mate"]), public(doc["phases"]), public(doc["csv"])
    out = [
        f"// {BANNER}",
        "// The contract's constants: reply strings, the STATUS grammar, MATE rules, phase labels, CSV",
        "// columns, and the command numbers and behaviour enums. Standalone: config.h includes it.",
        "#pragma once",
        "",
        "#include <cstddef>",
        "#include <cstdint>",
        "",
        "// clang-format off",
        "namespace fs {",
        "",
        f"inline constexpr uint8_t kProtocolVersion = {doc['protocol_version']};",
        "",
        "// ESPA command numbers (ESP-NOW). 0 is ESPB's link probe: it carries no command.",
        "enum class Cmd : uint8_t {",
        "  Probe = 0,",
    ]
    out += [f"  {camel(c['name'])} = {c['number']}," for c in doc["commands"]]
    out += [
        "};",
        "",
        "// How a command is answered: an ACK before it commits, or data that is the reply itself.",
        "enum class CommandReply : uint8_t { Ack, Data, LivePacket };",
        "// How it runs once committed: an instant handler, a job ticked until done, or the STOP path.",
        "enum class CommandRun : uint8_t { Instant, Job, Stop };",
        "// What ESPA checks before it acknowledges (contract 'preconditions').",
        "enum class Precondition : uint8_t {",
    ]
    out += [f"  {camel(k)},  // {v}" for k, v in public(doc["preconditions"]).items()]
    out += [
        "};",
        "// The job a command runs as (None: instant or STOP).",
        "enum class JobId : uint8_t {",
        "  None,",
    ]
    out += [f"  {camel(j)}," for j in jobs(doc)]
    out += ["};", "", "// Contract names of the enums above (float-sim --print-protocol)."]
    enums = [
        ("CommandReply", "replyName", list(REPLIES)),
        ("CommandRun", "runName", list(RUNS)),
        ("Precondition", "preconditionName", list(public(doc["preconditions"]))),
        ("JobId", "jobIdName", [""] + jobs(doc)),
    ]
    for enum, fn, names in enums:
        out.append(f"inline constexpr const char* {fn}({enum} v) {{")
        out.append(f"  constexpr const char* kNames[] = {{{', '.join(cstr(n) for n in names)}}};")
        out.append("  return kNames[static_cast<size_t>(v)];")
        out.append("}")
    out += [
        "",
        "// Reply strings (exact, from the seed).",
        f"inline constexpr const char* kFloatIdle = {cstr(r['float_idle'])};",
        f"inline constexpr const char* kFloatIdleWithData = {cstr(r['float_idle_w_data'])};",
        f"inline constexpr const char* kStopData = {cstr(r['stop_data'])};",
        '// The first data packet of a replay: "DATA_TOTAL <records> <bytes>".',
        f"inline constexpr const char* kDataTotal = {cstr(r['data_total'])};",
        f"inline constexpr const char* kErrPrefix = {cstr(r['err_prefix'])};",
        f"inline constexpr const char* kLogPrefix = {cstr(r['log_prefix'])};",
        "// Pseudo-ACKs of the commands whose reply is data (never sent on air).",
        f"inline constexpr const char* kAckIsData = {cstr(r['ack_is_data'])};",
        f"inline constexpr const char* kAckIsLivePacket = {cstr(r['ack_is_live_packet'])};",
        f"inline constexpr const char* kStatusRequest = {cstr(r['status_request'])};",
        f"inline constexpr size_t kMaxLineLen = {r['max_line_len']};",
        "",
        "struct NamedNumber {",
        "  const char* name;",
        "  double value;",
        "};",
        "struct NamedText {",
        "  const char* name;",
        "  const char* value;",
        "};",
        "",
        "// ESPB's STATUS line.",
        "namespace status {",
        f"inline constexpr const char* kFormat = {cstr(doc['status']['format'])};",
        f"inline constexpr const char* kHilSuffix = {cstr(doc['status']['hil_suffix'])};",
        f"inline constexpr const char* kAutoModeYes = {cstr(doc['status']['auto_mode_states'][0])};",
        f"inline constexpr const char* kAutoModeNo = {cstr(doc['status']['auto_mode_states'][1])};",
        f"inline constexpr const char* kConnOk = {cstr(doc['status']['conn_states'][0])};",
        f"inline constexpr const char* kConnLost = {cstr(doc['status']['conn_states'][1])};",
        "struct State {",
        "  const char* name;",
        "  int number;",
        "  bool has_number;  // STATUS_ERROR has none",
        "};",
        "inline constexpr State kStates[] = {",
    ]
    for name, number in doc["status"]["states"].items():
        out.append(
            f"    {{{cstr(name)}, {0 if number is None else number}, "
            f"{'false' if number is None else 'true'}}},"
        )
    out += [
        "};",
        "}  // namespace status",
        "",
        "// MATE ROV 2026 Task 4.1.",
        "namespace mate {",
        f"inline constexpr int kProfiles = {mate['profiles']};",
        f"inline constexpr double kDeepTargetBottomM = {cnum(mate['deep_target_bottom_m'])};",
        f"inline constexpr double kShallowTargetTopM = {cnum(mate['shallow_target_top_m'])};",
        f"inline constexpr double kToleranceM = {cnum(mate['tolerance_m'])};",
        f"inline constexpr double kHoldS = {cnum(mate['hold_s'])};",
        f"inline constexpr uint32_t kPacketPeriodMs = {round(mate['packet_period_s'] * 1000)};",
        f"inline constexpr int kHoldPackets = {mate['hold_packets']};",
        f"inline constexpr int kMinPackets = {mate['min_packets']};",
        f"inline constexpr double kPeriodSlackS = {cnum(mate['period_slack_s'])};",
        f"inline constexpr const char* kCompanyNumber = {cstr(mate['company_number'])};",
        "// Every rule by its contract name (float-sim --print-protocol).",
        "inline constexpr NamedNumber kNumbers[] = {",
    ]
    out += [f"    {{{cstr(k)}, {cnum(v)}}}," for k, v in mate.items() if not isinstance(v, str)]
    out += [
        "};",
        "inline constexpr NamedText kTexts[] = {",
    ]
    out += [f"    {{{cstr(k)}, {cstr(v)}}}," for k, v in mate.items() if isinstance(v, str)]
    out += ["};", "}  // namespace mate", "", "// Phase labels of the mission's rows.", "namespace phase {"]
    labels = {k: v for k, v in phases.items() if isinstance(v, str)}
    out += [f"inline constexpr const char* k{camel(k)} = {cstr(v)};" for k, v in labels.items()]
    out += ["inline constexpr NamedText kLabels[] = {"]
    out += [f"    {{{cstr(k)}, {cstr(v)}}}," for k, v in labels.items()]
    out += [
        "};",
        "// Labels older firmware wrote, and what they are now.",
        "inline constexpr NamedText kLegacy[] = {",
    ]
    out += [f"    {{{cstr(k)}, {cstr(v)}}}," for k, v in phases["legacy"].items()]
    out += ["};", "}  // namespace phase", "", "// CSV columns.", "namespace csv {"]
    out.append("// The spec's seven, first in every export.")
    out.append(
        "inline constexpr const char* kSpecColumns[] = {"
        + ", ".join(cstr(c) for c in csv["spec_columns"])
        + "};"
    )
    out.append("// The flash log's columns, in order (crc last).")
    out.append("inline constexpr const char* kFlashColumns[] = {")
    out += [f"    {cstr(c)}," for c in csv["flash_columns"]]
    out.append("};")
    out.append("// The flash log's header line.")
    out.append(
        "inline constexpr const char* kFlashHeader = "
        f"{cstr(','.join(csv['flash_columns']) + chr(13) + chr(10))};"
    )
    out += ["}  // namespace csv", "", "}  // namespace fs", "// clang-format on", ""]
    return "\n".join(out)


def cpp_commands(doc: dict[str, Any]) -> str:
    out = [
        f"// {BANNER}",
        "// The command table and its typed parameter accessors. Included at the end of float_common.h",
        "// (it needs CommandSpec and CommandFrame); include float_common.h, not this file.",
        "#pragma once",
        "",
        "// clang-format off",
        "namespace fs {",
        "",
        "inline constexpr CommandSpec kCommands[] = {",
    ]
    for c in doc["commands"]:
        params = ", ".join(
            "{"
            + ", ".join(
                [
                    cstr(p["name"]),
                    f"ParamKind::{CPP_KIND[p['type']]}",
                    str(p["slot"]),
                    cnum(p["min"]),
                    cnum(p["max"]),
                    cstr(p.get("unit", "")),
                    cstr("|".join(p.get("choices", []))),
                ]
            )
            + "}"
            for p in c["params"]
        )
        fields = [
            cstr(c["name"]),
            f"Cmd::{camel(c['name'])}",
            cstr(ack_of(doc, c)),
            str(len(c["params"])),
            "{" + params + "}",
            cstr(c["effect"]),
            cstr(c["group"]),
            cstr(c.get("confirm", "")),
            f"CommandReply::{camel(c['reply'])}",
            f"CommandRun::{camel(c['runs'])}",
            f"JobId::{camel(c['job']) if c['runs'] == 'job' else 'None'}",
            "true" if c["motion"] else "false",
            f"Precondition::{camel(c['precondition'])}",
        ]
        out.append("    {" + ",\n     ".join(fields) + "},")
    out += [
        "};",
        "inline constexpr size_t kCommandCount = sizeof(kCommands) / sizeof(kCommands[0]);",
        "",
        "// The commands whose handler is InstantCommands::on<Name>(const CommandFrame&).",
        "#define FS_INSTANT_COMMANDS(X) \\",
    ]
    instant = [camel(c["name"]) for c in doc["commands"] if c["runs"] == "instant"]
    out += [f"  X({n}) \\" for n in instant[:-1]] + [f"  X({instant[-1]})", ""]
    out += [
        "// Typed parameters: args::<Name>::of(frame) reads each from the slot the table gives it.",
        "namespace args {",
    ]
    for c in doc["commands"]:
        if not c["params"]:
            continue
        n = camel(c["name"])
        out.append(f"struct {n} {{")
        for p in c["params"]:
            if p["type"] == "text":
                out.append(f"  char {p['name']}[{int(p['max']) + 1}];")
            else:
                out.append(f"  {CPP_TYPE[p['type']]} {p['name']};")
        out.append(f"  static {n} of(const CommandFrame& f) {{")
        out.append(f"    {n} a{{}};")
        for p in c["params"]:
            if p["type"] == "text":
                cap = int(p["max"]) + 1
                off = p["slot"] * TYPES["text"]
                out.append(
                    f"    for (size_t k = 0; k + 1 < {cap} && f.payload.text[{off} + k] != '\\0'; ++k)"
                )
                out.append(f"      a.{p['name']}[k] = f.payload.text[{off} + k];")
            else:
                out.append(f"    a.{p['name']} = f.payload.{CPP_MEMBER[p['type']]}[{p['slot']}];")
        out += ["    return a;", "  }", "};"]
    out += ["}  // namespace args", "", "}  // namespace fs", "// clang-format on", ""]
    return "\n".join(out)


# ---- Python -------------------------------------------------------------------------------------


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


def python(doc: dict[str, Any]) -> str:
    commands = []
    for c in doc["commands"]:
        entry = {**c, "ack": ack_of(doc, c), "confirm": c.get("confirm", ""), "job": c.get("job", "")}
        entry["params"] = [
            {**p, "unit": p.get("unit", ""), "choices": p.get("choices", [])} for p in c["params"]
        ]
        commands.append(entry)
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
        f"REPLIES: dict[str, Any] = {py_literal(doc['replies'])}",
        f"STATUS: dict[str, Any] = {py_literal(public(doc['status']))}",
        f"PRECONDITIONS: dict[str, str] = {py_literal(public(doc['preconditions']))}",
        f"COMMANDS: list[dict[str, Any]] = {py_literal(commands)}",
        f"MATE: dict[str, Any] = {py_literal(public(doc['mate']))}",
        f"PHASES: dict[str, str] = {py_literal({k: v for k, v in phases.items() if isinstance(v, str)})}",
        f"LEGACY_PHASES: dict[str, str] = {py_literal(phases['legacy'])}",
        f"SPEC_COLUMNS: tuple[str, ...] = tuple({py_literal(doc['csv']['spec_columns'])})",
        f"FLASH_COLUMNS: tuple[str, ...] = tuple({py_literal(doc['csv']['flash_columns'])})",
        "",
    ]
    return "\n".join(parts)


# ---- JS -----------------------------------------------------------------------------------------


def js(doc: dict[str, Any]) -> str:
    commands = [
        {**c, "ack": ack_of(doc, c), "confirm": c.get("confirm", ""), "job": c.get("job", "")}
        for c in doc["commands"]
    ]
    for c in commands:
        c["params"] = [{**p, "unit": p.get("unit", ""), "choices": p.get("choices", [])} for p in c["params"]]
    phases = public(doc["phases"])
    labels = {k: v for k, v in phases.items() if isinstance(v, str)}

    def lit(v: Any) -> str:
        return json.dumps(v, indent=2, ensure_ascii=False)

    parts = [
        f"// {BANNER}",
        "// The contract's constants for the dashboard (ES module; the station serves the same table).",
        "",
        f"export const PROTOCOL_VERSION = {doc['protocol_version']};",
        f"export const REPLIES = Object.freeze({lit(doc['replies'])});",
        f"export const STATUS = Object.freeze({lit(public(doc['status']))});",
        f"export const COMMANDS = Object.freeze({lit(commands)});",
        "/** MATE Task 4.1 rules (the station's verdict.rules carry the same names). */",
        f"export const MATE = Object.freeze({lit(public(doc['mate']))});",
        f"export const PHASES = Object.freeze({lit(labels)});",
        f"export const LEGACY_PHASES = Object.freeze({lit(phases['legacy'])});",
        "/** The spec's CSV columns, in order. */",
        f"export const SPEC_COLUMNS = Object.freeze({lit(doc['csv']['spec_columns'])});",
        f"export const FLASH_COLUMNS = Object.freeze({lit(doc['csv']['flash_columns'])});",
        "",
    ]
    return "\n".join(parts)


def outputs(doc: dict[str, Any]) -> dict[Path, str]:
    return {
        CPP_CONTRACT: cpp_contract(doc),
        CPP_COMMANDS: cpp_commands(doc),
        PYTHON: python(doc),
        JS: js(doc),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail when a generated file is out of date")
    args = ap.parse_args(argv)
    try:
        doc = load()
    except (ContractError, KeyError, json.JSONDecodeError) as exc:
        print(f"{CONTRACT.relative_to(ROOT)}: {exc}", file=sys.stderr)
        return 2
    stale = []
    for path, text in outputs(doc).items():
        current = path.read_text(encoding="utf-8") if path.exists() else None
        if current == text:
            continue
        if args.check:
            stale.append(str(path.relative_to(ROOT)))
        else:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path.relative_to(ROOT)}")
    if stale:
        print("generated files out of date (run `make contract`): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
