// Lookups and exact-size decoding for the shared protocol declared in float_common.h.
#include "float_common.h"

#include <cstring>

namespace fs {

const CommandSpec* findCommand(const char* name, size_t len) {
  if (name == nullptr) return nullptr;
  for (const CommandSpec& spec : kCommands) {
    if (std::strlen(spec.name) == len && std::memcmp(spec.name, name, len) == 0) return &spec;
  }
  return nullptr;
}

const CommandSpec* findCommand(Cmd number) {
  for (const CommandSpec& spec : kCommands) {
    if (spec.number == number) return &spec;
  }
  return nullptr;
}

bool decodeCommandFrame(const uint8_t* data, size_t len, CommandFrame& out) {
  if (data == nullptr || len != sizeof(CommandFrame) || data[0] != kProtocolVersion) return false;
  std::memcpy(&out, data, sizeof(CommandFrame));
  return true;
}

bool decodeReplyFrame(const uint8_t* data, size_t len, ReplyFrame& out) {
  if (data == nullptr || len != sizeof(ReplyFrame) || data[0] != kProtocolVersion) return false;
  ReplyFrame frame;
  std::memcpy(&frame, data, sizeof(ReplyFrame));
  if (frame.kind < static_cast<uint8_t>(ReplyKind::Heartbeat) ||
      frame.kind > static_cast<uint8_t>(ReplyKind::Signal)) {
    return false;
  }
  frame.text[kReplyTextLen - 1] = '\0';  // never trust the sender's terminator
  out = frame;
  return true;
}

}  // namespace fs
