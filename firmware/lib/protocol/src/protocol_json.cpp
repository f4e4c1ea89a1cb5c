#include "protocol/protocol_json.h"

#include <sstream>
#include <string>

#include "float_common.h"
#include "protocol/params.h"

namespace fs::protocol {
namespace {

void writeString(std::ostream& out, const char* s) {
  out << '"';
  for (const char* p = s; *p != '\0'; ++p) {
    const char c = *p;
    if (c == '"' || c == '\\') {
      out << '\\' << c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out << ' ';
    } else {
      out << c;
    }
  }
  out << '"';
}

void writeNumber(std::ostream& out, double v) {
  char buf[40];
  formatNumber(v, buf, sizeof buf);
  out << buf;
}

template <typename T, size_t N>
void writeStrings(std::ostream& out, const T (&items)[N]) {
  out << '[';
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) out << ',';
    writeString(out, items[i]);
  }
  out << ']';
}

void writeValue(std::ostream& out, const NamedNumber& n) {
  writeNumber(out, n.value);
}

void writeValue(std::ostream& out, const NamedText& t) {
  writeString(out, t.value);
}

// {"name":value,...} over one or more named tables.
template <typename... Tables>
void writeNamed(std::ostream& out, const Tables&... tables) {
  out << '{';
  bool first = true;
  auto one = [&](const auto& table) {
    for (const auto& item : table) {
      if (!first) out << ',';
      first = false;
      writeString(out, item.name);
      out << ':';
      writeValue(out, item);
    }
  };
  (one(tables), ...);
  out << '}';
}

}  // namespace

void writeProtocolJson(std::ostream& out) {
  out << "{\"protocol_version\":" << static_cast<int>(kProtocolVersion) << ",\"commands\":[";
  bool first = true;
  for (const CommandSpec& c : kCommands) {
    if (!first) out << ',';
    first = false;
    out << "{\"name\":";
    writeString(out, c.name);
    out << ",\"number\":" << static_cast<int>(c.number) << ",\"ack\":";
    writeString(out, c.ack);
    out << ",\"params\":[";
    for (uint8_t i = 0; i < c.param_count; ++i) {
      const ParamSpec& p = c.params[i];
      if (i > 0) out << ',';
      out << "{\"name\":";
      writeString(out, p.name);
      out << ",\"kind\":";
      writeString(out, kindName(p.kind));
      out << ",\"min\":";
      writeNumber(out, p.min);
      out << ",\"max\":";
      writeNumber(out, p.max);
      out << ",\"unit\":";
      writeString(out, p.unit);
      out << ",\"choices\":[";
      for (const char *c = p.choices, *start = c;; ++c) {  // "a|b" -> ["a","b"]
        if (*c != '|' && *c != '\0') continue;
        if (c > start) {
          if (start != p.choices) out << ',';
          out << '"' << std::string(start, static_cast<size_t>(c - start)) << '"';
        }
        if (*c == '\0') break;
        start = c + 1;
      }
      out << "]}";
    }
    out << "],\"slots\":[";  // each parameter's payload slot, in order
    for (uint8_t i = 0; i < c.param_count; ++i)
      out << (i > 0 ? "," : "") << static_cast<int>(c.params[i].slot);
    out << "],\"effect\":";
    writeString(out, c.effect);
    out << ",\"group\":";
    writeString(out, c.group);
    out << ",\"confirm\":";
    writeString(out, c.confirm);
    out << ",\"reply\":";
    writeString(out, replyName(c.reply));
    out << ",\"runs\":";
    writeString(out, runName(c.runs));
    out << ",\"job\":";
    writeString(out, jobIdName(c.job));
    out << ",\"motion\":" << (c.motion ? "true" : "false") << ",\"precondition\":";
    writeString(out, preconditionName(c.precondition));
    out << '}';
  }
  out << "],\"idle\":[";
  writeString(out, kFloatIdle);
  out << ',';
  writeString(out, kFloatIdleWithData);
  out << "],\"stop_data\":";
  writeString(out, kStopData);
  out << ",\"data_total\":";
  writeString(out, kDataTotal);
  out << ",\"status_states\":{";
  bool first_state = true;
  for (const status::State& st : status::kStates) {
    if (!first_state) out << ',';
    first_state = false;
    writeString(out, st.name);
    out << ':';
    if (st.has_number) {
      out << st.number;
    } else {
      out << "null";
    }
  }
  const char* const auto_mode_states[] = {status::kAutoModeYes, status::kAutoModeNo};
  const char* const conn_states[] = {status::kConnOk, status::kConnLost};
  out << "},\"auto_mode_states\":";
  writeStrings(out, auto_mode_states);
  out << ",\"conn_states\":";
  writeStrings(out, conn_states);
  out << ",\"status_format\":";
  writeString(out, status::kFormat);
  out << ",\"err_prefix\":";
  writeString(out, kErrPrefix);
  out << ",\"error_results\":[";
  for (size_t i = 0; i < kErrResultCount; ++i) {
    if (i > 0) out << ',';
    writeString(out, errResultName(static_cast<ErrResult>(i)));
  }
  out << "],\"error_no_subject\":";
  writeString(out, kErrNoSubject);
  out << ",\"signal_types\":";
  writeStrings(out, sig::kTypes);
  out << ",\"record_kinds\":[";
  bool first_kind = true;
  for (record::Kind k : record::kAll) {
    if (!first_kind) out << ',';
    first_kind = false;
    writeString(out, record::name(k));
  }
  out << "],\"replayed_kinds\":[";
  first_kind = true;
  for (record::Kind k : record::kAll) {
    if (!record::replayed(k)) continue;
    if (!first_kind) out << ',';
    first_kind = false;
    writeString(out, record::name(k));
  }
  out << ']';
  out << ",\"log_prefix\":";
  writeString(out, kLogPrefix);
  out << ",\"max_line_len\":" << kMaxLineLen << ",\"mate\":";
  writeNamed(out, mate::kNumbers, mate::kTexts);
  out << ",\"phases\":";
  writeNamed(out, phase::kLabels);
  out << ",\"legacy_phases\":";
  writeNamed(out, phase::kLegacy);
  out << ",\"spec_columns\":";
  writeStrings(out, csv::kSpecColumns);
  out << ",\"flash_columns\":";
  writeStrings(out, csv::kFlashColumns);
  out << ",\"cfg_suffix\":";
  writeString(out, status::kCfgSuffix);
  out << ",\"contract_suffix\":";
  writeString(out, status::kContractSuffix);
  out << ",\"contract_hash\":";
  writeString(out, kContractHash);
  out << ",\"float_profile\":{\"version\":" << profile::kVersion << ",\"fields\":[";
  const char* const types[] = {"f32", "i32", "text"};
  bool first_field = true;
  for (const profile::Field& f : profile::kFields) {
    if (!first_field) out << ',';
    first_field = false;
    out << "{\"name\":";
    writeString(out, f.name);
    out << ",\"type\":";
    writeString(out, types[static_cast<int>(f.type)]);
    out << ",\"min\":";
    writeNumber(out, f.min);
    out << ",\"max\":";
    writeNumber(out, f.max);
    out << ",\"default\":";
    if (f.type == profile::FieldType::Text) {
      writeString(out, f.default_text);
    } else {
      writeNumber(out, f.default_number);
    }
    out << ",\"unit\":";
    writeString(out, f.unit);
    out << ",\"group\":";
    writeString(out, f.group);
    out << ",\"set_by\":";
    writeString(out, f.set_by);
    out << ",\"choices\":";
    writeString(out, f.choices);
    out << ",\"effect\":";
    writeString(out, f.effect);
    out << '}';
  }
  out << "]}}";
}

std::string protocolJson() {
  std::ostringstream out;
  writeProtocolJson(out);
  return out.str();
}

}  // namespace fs::protocol
