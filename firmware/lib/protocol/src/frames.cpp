#include "protocol/frames.h"

#include <cstring>

#include "protocol/safe_text.h"

namespace fs::protocol {

ReplyFrame makeReply(ReplyKind kind, uint16_t seq, uint16_t battery_mv, uint8_t flags, const char* text) {
  ReplyFrame f;
  std::memset(&f, 0, sizeof f);
  f.version = kProtocolVersion;
  f.kind = static_cast<uint8_t>(kind);
  f.seq = seq;
  f.battery_mv = battery_mv;
  f.flags = flags;
  if (text != nullptr) {
    const size_t n = std::strlen(text);
    std::memcpy(f.text, text, n < kReplyTextLen - 1 ? n : kReplyTextLen - 1);
    replaceControlChars(f.text);  // one frame = one line at the station, whatever was echoed into it
  }
  return f;
}

CommandFrame makeProbe() {
  CommandFrame f;
  std::memset(&f, 0, sizeof f);
  f.version = kProtocolVersion;
  f.command = static_cast<uint8_t>(Cmd::Probe);
  return f;
}

}  // namespace fs::protocol
