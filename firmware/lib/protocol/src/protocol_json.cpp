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
    out << "],\"effect\":";
    writeString(out, c.effect);
    out << ",\"group\":";
    writeString(out, c.group);
    out << ",\"confirm\":";
    writeString(out, c.confirm);
    out << '}';
  }
  out << "],\"idle\":[\"" << kFloatIdle << "\",\"" << kFloatIdleWithData << "\"],\"stop_data\":\""
      << kStopData << "\",\"data_total\":\"" << kDataTotal
      << "\",\"status_states\":{\"UNKNOWN\":-1,\"CONNECTED\":0,\"CONNECTED_W_DATA\":1,\"EXECUTING_CMD\":2,"
         "\"STATUS_ERROR\":null},\"auto_mode_states\":[\"AUTO_MODE_YES\",\"AUTO_MODE_NO\"],"
         "\"conn_states\":[\"CONN_OK\",\"CONN_LOST\"],"
         "\"status_format\":\"<STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>\","
         "\"err_prefix\":\"ERR \",\"log_prefix\":\"# \",\"max_line_len\":95}";
}

std::string protocolJson() {
  std::ostringstream out;
  writeProtocolJson(out);
  return out.str();
}

}  // namespace fs::protocol
