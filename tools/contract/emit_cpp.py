"""The C++ copies of the contract: contract_gen.h (standalone constants and enums, config.h includes
it) and commands_gen.h (kCommands and the args::<Name> accessors, included by float_common.h)."""

from __future__ import annotations

import json
from typing import Any

from contract_model import (
    BANNER,
    REPLIES,
    RUNS,
    TYPES,
    ack_of,
    camel,
    contract_hash,
    jobs,
    profile_fields,
    public,
)

CPP_KIND = {"f32": "F32", "i32": "I32", "u16": "U16", "u64": "U64", "text": "Text"}
CPP_TYPE = {"f32": "float", "i32": "int32_t", "u16": "uint16_t", "u64": "uint64_t"}
CPP_MEMBER = {"f32": "f", "i32": "i", "u16": "u16", "u64": "u64"}


def cstr(s: str) -> str:
    return json.dumps(s, ensure_ascii=True)


def cnum(v: float) -> str:
    text = repr(float(v))
    return text if ("e" in text or "." in text) else text + ".0"


def cfloat(v: float) -> str:
    return cnum(v) + "f"


PROFILE_TYPE = {"f32": "F32", "i32": "I32", "text": "Text"}


def cpp_profile(doc: dict[str, Any]) -> list[str]:
    """The float profile's field table and the cascade parameters' X-macro (cascade_params.cpp)."""
    fp = doc["float_profile"]
    fields = profile_fields(doc)
    out = [
        "// The float profile (contract float_profile): every field ESPA persists, in the order of its",
        "// hash and of CONFIG_GET (docs/float-profile.md).",
        "namespace profile {",
        f"inline constexpr uint16_t kVersion = {fp['version']};",
        "enum class FieldType : uint8_t { F32, I32, Text };",
        "struct Field {",
        "  const char* name;",
        "  FieldType type;",
        "  double min;  // text: length bounds",
        "  double max;",
        "  double default_number;    // f32 / i32",
        "  const char* default_text;  // text",
        "  const char* unit;",
        "  const char* group;",
        '  const char* set_by;  // the command that writes it ("PROFILE_SET.<param>": that parameter)',
        "  const char* choices;  // text: the values accepted, '|'-separated (\"\": any valid token)",
        "  const char* effect;",
        "};",
        "inline constexpr Field kFields[] = {",
    ]
    for f in fields:
        text = f["type"] == "text"
        out.append(
            "    {"
            + ", ".join(
                [
                    cstr(f["name"]),
                    f"FieldType::{PROFILE_TYPE[f['type']]}",
                    cnum(f["min"]),
                    cnum(f["max"]),
                    "0.0" if text else cnum(f["default"]),
                    cstr(f["default"] if text else ""),
                    cstr(f["unit"]),
                    cstr(f["group"]),
                    cstr(f["set_by"]),
                    cstr("|".join(f["choices"])),
                    cstr(f["effect"]),
                ]
            )
            + "},"
        )
    out += [
        "};",
        "inline constexpr size_t kFieldCount = sizeof(kFields) / sizeof(kFields[0]);",
        "}  // namespace profile",
        "",
        "// The cascade controller's parameters (the profile's CASCADE_SET fields), for",
        "// control/cascade_params.cpp: X(name, CascadeParams member, min, max, default).",
        "#define FS_CASCADE_PARAMS(X) \\",
    ]
    cascade = [f for f in fields if f["set_by"] == "CASCADE_SET"]
    rows = [
        f"  X({cstr(f['name'])}, {f['member']}, "
        f"{cfloat(f['min'])}, {cfloat(f['max'])}, {cfloat(f['default'])})"
        for f in cascade
    ]
    out += [r + " \\" for r in rows[:-1]] + [rows[-1], ""]
    return out


# An enum's name by value; a value outside the enum (a corrupted byte) reads as "?", never past the table.
_BOUNDED_NAME = (
    'static_cast<size_t>(v) < sizeof kNames / sizeof *kNames ? kNames[static_cast<size_t>(v)] : "?";'
)


def cpp_signals(doc: dict[str, Any]) -> list[str]:
    """Machine signals: the line's limits, each type's name and the enums of the choices the firmware
    passes around (protocol/signals.h aliases them), with their wire names."""
    sg = doc["signals"]
    out = [
        "// Machine signals: SIG <type> key=value ... (protocol/signals.h).",
        "namespace sig {",
        f"inline constexpr const char* kPrefix = {cstr(sg['prefix'])};",
        f"inline constexpr size_t kMaxLen = {sg['max_len']};  // characters, without the NUL",
        f"inline constexpr size_t kValueLen = {sg['value_len']};",
    ]
    out += [f"inline constexpr const char* k{camel(t)} = {cstr(t)};" for t in sg["types"]]
    names = ", ".join(f"k{camel(t)}" for t in sg["types"])
    out.append(f"inline constexpr const char* kTypes[] = {{{names}}};")
    for t in sg["types"].values():
        for f in t["fields"]:
            if "enum" not in f:
                continue
            out.append(f"enum class {f['enum']} : uint8_t {{ {', '.join(camel(c) for c in f['choices'])} }};")
            out.append(f"inline constexpr const char* name({f['enum']} v) {{")
            out.append(f"  constexpr const char* kNames[] = {{{', '.join(cstr(c) for c in f['choices'])}}};")
            out.append(f"  return {_BOUNDED_NAME}")
            out.append("}")
    out += ["}  // namespace sig"]
    return out


def cpp_records(doc: dict[str, Any]) -> list[str]:
    """The flash log's record kinds, their CSV names and which LISTENING replays."""
    kinds = list(public(doc["records"]["kinds"]))
    replayed = doc["records"]["replayed"]
    return [
        "// The flash log's record kinds (its kind column; mission_log/record.h).",
        "namespace record {",
        f"enum class Kind : uint8_t {{ {', '.join(camel(k) for k in kinds)} }};",
        "inline constexpr const char* name(Kind v) {",
        f"  constexpr const char* kNames[] = {{{', '.join(cstr(k) for k in kinds)}}};",
        f"  return {_BOUNDED_NAME}",
        "}",
        f"inline constexpr Kind kAll[] = {{{', '.join(f'Kind::{camel(k)}' for k in kinds)}}};",
        "// LISTENING replays these; LOG_FETCH every kind.",
        "inline constexpr bool replayed(Kind v) {",
        f"  return {' || '.join(f'v == Kind::{camel(k)}' for k in replayed)};",
        "}",
        "}  // namespace record",
    ]


def cpp_contract(doc: dict[str, Any]) -> str:
    r, mate, phases, csv = doc["replies"], public(doc["mate"]), public(doc["phases"]), public(doc["csv"])
    results = list(public(doc["errors"]["results"]))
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
        "// The contract's fingerprint (8 hex digits): ESPA sends it in its heartbeat, ESPB in STATUS.",
        f'inline constexpr const char* kContractHash = "{contract_hash(doc)}";',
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
        '// Every error line is "ERR <result> <subject> <detail>" (protocol/error_line.h).',
        "enum class ErrResult : uint8_t {",
        *[f"  {camel(n)}," for n in results],
        "};",
        "inline constexpr const char* errResultName(ErrResult v) {",
        f"  constexpr const char* kNames[] = {{{', '.join(cstr(n) for n in results)}}};",
        f"  return {_BOUNDED_NAME}",
        "}",
        f"inline constexpr size_t kErrResultCount = {len(results)};",
        "// The subject of an error line about no command.",
        f"inline constexpr const char* kErrNoSubject = {cstr(doc['errors']['no_subject'])};",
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
        "// Then the float profile's hash from ESPA's heartbeat, 8 lowercase hex digits.",
        f"inline constexpr const char* kCfgSuffix = {cstr(doc['status']['cfg_suffix'])};",
        "// Then the float's current draw in whole mA from ESPA's heartbeat (docs/power.md).",
        f"inline constexpr const char* kCurrentSuffix = {cstr(doc['status']['current_suffix'])};",
        "// Last, always: ESPB's contract hash, then '/' and the float's once a heartbeat carried it.",
        f"inline constexpr const char* kContractSuffix = {cstr(doc['status']['contract_suffix'])};",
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
        *cpp_signals(doc),
        "",
        *cpp_records(doc),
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
    out += ["}  // namespace csv", ""]
    out += cpp_profile(doc)
    out += ["}  // namespace fs", "// clang-format on", ""]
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
