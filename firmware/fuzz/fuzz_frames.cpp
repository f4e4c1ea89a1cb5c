// ESP-NOW frame decoders (decodeCommandFrame / decodeReplyFrame) and ESPA's parameter validation on
// arbitrary bytes. Invariants: only exact-size, current-version frames (and known reply kinds) are
// accepted; a rejected decode leaves the output untouched; a decoded reply's text is terminated;
// a command frame that passes ESPA's checks is one ESPB could have sent (its canonical USB line
// parses back to the same values), so nothing reaches the float that the station could not type.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "float_common.h"
#include "fuzz_support.h"
#include "protocol/command_line.h"
#include "protocol/params.h"

namespace {

void checkCommand(const uint8_t* data, size_t size) {
  fs::CommandFrame out;
  std::memset(&out, 0xA5, sizeof out);
  fs::CommandFrame before = out;
  const bool ok = fs::decodeCommandFrame(data, size, out);
  const bool expect = size == sizeof(fs::CommandFrame) && data[0] == fs::kProtocolVersion;
  FUZZ_CHECK(ok == expect, "decodeCommandFrame(len %zu, version %u) = %d", size, size ? data[0] : 0, ok);
  if (!ok) {
    FUZZ_CHECK(std::memcmp(&out, &before, sizeof out) == 0, "rejected command frame changed the output");
    return;
  }
  FUZZ_CHECK(std::memcmp(&out, data, sizeof out) == 0, "decoded command frame differs from the bytes");

  const fs::CommandSpec* spec = fs::findCommand(static_cast<fs::Cmd>(out.command));
  if (spec == nullptr) return;  // ESPA answers "unknown command number N"
  FUZZ_CHECK(static_cast<uint8_t>(spec->number) == out.command, "findCommand(%u) gave %s", out.command,
             spec->name);

  char err[200] = {};
  const bool in_range = fs::protocol::checkParamRanges(out, *spec, err, sizeof err);
  if (!in_range) {
    const size_t n = strnlen(err, sizeof err);
    FUZZ_CHECK(n > 0 && n < sizeof err, "range rejection without a terminated reason");
    FUZZ_CHECK(fs::fuzz::isOneLine(err, n), "range rejection splits the line: %s", err);
    return;
  }
  for (uint8_t i = 0; i < spec->param_count; ++i) {
    char text[64];
    fs::protocol::paramText(out, spec->params[i], text, sizeof text);
    FUZZ_CHECK(strnlen(text, sizeof text) < sizeof text, "paramText unterminated");
  }

  // Accepted by ESPA: ESPB must have been able to produce it.
  const std::string line = fs::fuzz::canonicalLine(*spec, out);
  const fs::protocol::ParsedLine p = fs::protocol::parseCommandLine(line.data(), line.size());
  bool has_text = false;
  for (uint8_t i = 0; i < spec->param_count; ++i)
    has_text = has_text || spec->params[i].kind == fs::ParamKind::Text;
  if (p.kind != fs::protocol::LineKind::Command && has_text && fs::fuzz::tolerated("espa_text_charset"))
    return;
  FUZZ_CHECK(p.kind == fs::protocol::LineKind::Command,
             "ESPA's checkParamRanges accepts %s whose values ESPB cannot send: line \"%s\" -> %s",
             spec->name, line.c_str(), p.error);
}

void checkReply(const uint8_t* data, size_t size) {
  fs::ReplyFrame out;
  std::memset(&out, 0x5A, sizeof out);
  fs::ReplyFrame before = out;
  const bool ok = fs::decodeReplyFrame(data, size, out);
  const bool expect = size == sizeof(fs::ReplyFrame) && data[0] == fs::kProtocolVersion && data[1] >= 1 &&
                      data[1] <= static_cast<uint8_t>(fs::ReplyKind::Signal);
  FUZZ_CHECK(ok == expect, "decodeReplyFrame(len %zu) = %d", size, ok);
  if (!ok) {
    FUZZ_CHECK(std::memcmp(&out, &before, sizeof out) == 0, "rejected reply frame changed the output");
    return;
  }
  FUZZ_CHECK(out.text[fs::kReplyTextLen - 1] == '\0', "reply text not terminated");
  FUZZ_CHECK(std::memcmp(&out, data, sizeof out - 1) == 0, "decoded reply differs from the bytes");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  checkCommand(data, size);
  checkReply(data, size);
  // Reach the validation more often: the same bytes as a well-formed command frame.
  if (size >= 2) {
    uint8_t frame[sizeof(fs::CommandFrame)] = {};
    std::memcpy(frame, data, size < sizeof frame ? size : sizeof frame);
    frame[0] = fs::kProtocolVersion;
    frame[1] = static_cast<uint8_t>(frame[1] % (fs::kCommandCount + 2));
    checkCommand(frame, sizeof frame);
  }
  return 0;
}
