// ESPB's USB serial parser (fs::protocol::LineAssembler + parseCommandLine) on arbitrary bytes.
// Invariants: no crash or overread; a line longer than 95 characters is an error; every error says
// why in one printable line; a parsed command re-formatted canonically parses back to the same
// frame; empty and STATUS lines are recognised exactly.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "float_common.h"
#include "fuzz_support.h"
#include "protocol/command_line.h"
#include "protocol/line_assembler.h"
#include "protocol/params.h"

namespace {

using fs::fuzz::canonicalLine;
using fs::protocol::LineKind;
using fs::protocol::ParsedLine;

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

std::vector<std::string> tokens(const char* s, size_t n) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < n) {
    while (i < n && isSpace(s[i])) ++i;
    const size_t start = i;
    while (i < n && !isSpace(s[i])) ++i;
    if (i > start) out.emplace_back(s + start, i - start);
  }
  return out;
}

bool sameParams(const fs::CommandSpec& spec, const fs::CommandFrame& a, const fs::CommandFrame& b) {
  for (uint8_t i = 0; i < spec.param_count; ++i) {
    const fs::ParamSpec& p = spec.params[i];
    if (p.kind == fs::ParamKind::Text) {
      char x[40], y[40];
      fs::protocol::paramText(a, p, x, sizeof x);
      fs::protocol::paramText(b, p, y, sizeof y);
      if (std::strcmp(x, y) != 0) return false;
    } else if (p.kind == fs::ParamKind::U64) {
      if (std::memcmp(&a.payload.u64[p.slot], &b.payload.u64[p.slot], sizeof(uint64_t)) != 0) return false;
    } else {
      const size_t width = p.kind == fs::ParamKind::U16 ? 2 : 4;
      const uint8_t* pa = reinterpret_cast<const uint8_t*>(&a.payload) + p.slot * width;
      const uint8_t* pb = reinterpret_cast<const uint8_t*>(&b.payload) + p.slot * width;
      if (std::memcmp(pa, pb, width) != 0) return false;
    }
  }
  return true;
}

void checkLine(const char* line, size_t len) {
  const ParsedLine r = fs::protocol::parseCommandLine(line, len);
  const std::vector<std::string> toks = tokens(line, len);

  if (len > fs::protocol::kMaxLineLen) {
    FUZZ_CHECK(r.kind == LineKind::Error, "a %zu-character line was not rejected", len);
    FUZZ_CHECK(std::strstr(r.error, "line too long") != nullptr, "error: %s", r.error);
  }
  switch (r.kind) {
    case LineKind::Empty:
      FUZZ_CHECK(toks.empty(), "a line with %zu tokens was ignored as empty", toks.size());
      return;
    case LineKind::Status:
      FUZZ_CHECK(toks.size() == 1 && toks[0] == fs::protocol::kStatusCommand, "STATUS misrecognised");
      return;
    case LineKind::Error: {
      const size_t n = strnlen(r.error, sizeof r.error);
      FUZZ_CHECK(n > 0 && n < sizeof r.error, "error text empty or unterminated (%zu)", n);
      // The reason is printed as one "ERR ..." line: it must not split the USB line. The parser may
      // echo what it was sent, but lines arrive already split at \r and \n.
      for (size_t i = 0; i < n; ++i) {
        FUZZ_CHECK(r.error[i] != '\r' && r.error[i] != '\n', "error text splits the USB line: %s", r.error);
      }
      return;
    }
    case LineKind::Command:
      break;
  }

  FUZZ_CHECK(len <= fs::protocol::kMaxLineLen, "accepted a line of %zu characters", len);
  FUZZ_CHECK(r.spec != nullptr, "command without spec");
  FUZZ_CHECK(r.frame.version == fs::kProtocolVersion, "version %u", r.frame.version);
  FUZZ_CHECK(r.frame.command == static_cast<uint8_t>(r.spec->number), "frame command %u for %s",
             r.frame.command, r.spec->name);
  FUZZ_CHECK(r.frame.seq == 0, "parser set seq %u", r.frame.seq);
  FUZZ_CHECK(toks.size() == 1u + r.spec->param_count, "%s accepted with %zu tokens", r.spec->name,
             toks.size());
  FUZZ_CHECK(toks[0] == r.spec->name, "name token %s parsed as %s", toks[0].c_str(), r.spec->name);

  // ESPA's range check must not misbehave on anything ESPB lets through.
  char err[200] = {};
  if (!fs::protocol::checkParamRanges(r.frame, *r.spec, err, sizeof err)) {
    FUZZ_CHECK(err[0] != '\0', "range rejection without a reason for %s", r.spec->name);
  }

  // Round trip: the canonical line of the frame parses back to the same values.
  const std::string canon = canonicalLine(*r.spec, r.frame);
  const ParsedLine again = fs::protocol::parseCommandLine(canon.data(), canon.size());
  // Known defect espb_nul_in_token: a NUL byte passes the token character checks.
  if (std::memchr(line, '\0', len) != nullptr && fs::fuzz::tolerated("espb_nul_in_token")) return;
  if (canon.size() <= fs::protocol::kMaxLineLen) {
    FUZZ_CHECK(again.kind == LineKind::Command, "canonical line \"%s\" rejected: %s", canon.c_str(),
               again.error);
    FUZZ_CHECK(again.spec == r.spec, "canonical line changed the command");
    FUZZ_CHECK(sameParams(*r.spec, r.frame, again.frame), "\"%s\" does not round-trip", canon.c_str());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // 1. The input as one line, exactly as long as it is (ASan catches any read past it).
  checkLine(reinterpret_cast<const char*>(data), size);

  // 2. The input as a serial stream, split by ESPB's line assembler.
  fs::protocol::LineAssembler lines;
  for (size_t i = 0; i < size; ++i) {
    if (!lines.push(static_cast<char>(data[i]))) continue;
    const size_t len = lines.length();
    FUZZ_CHECK(lines.overflowed() == (len >= fs::protocol::LineAssembler::kCap), "overflow flag wrong at %zu",
               len);
    if (lines.overflowed()) {
      // Only the buffer's worth is readable; the parser must reject on length before reading.
      const ParsedLine r = fs::protocol::parseCommandLine(lines.line(), len);
      FUZZ_CHECK(r.kind == LineKind::Error, "overflowed line of %zu characters accepted", len);
    } else {
      FUZZ_CHECK(std::strlen(lines.line()) <= len, "assembled line longer than its length");
      checkLine(lines.line(), len);
    }
  }
  return 0;
}
