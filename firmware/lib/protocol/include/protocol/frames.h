// Building frames for the air.
#pragma once

#include <cstddef>
#include <cstdint>

#include "float_common.h"

namespace fs::protocol {

// A reply frame with `text` copied (cut to kReplyTextLen - 1 characters, control characters
// replaced by '?') and NUL-padded.
ReplyFrame makeReply(ReplyKind kind, uint16_t seq, uint16_t battery_mv, uint8_t flags, const char* text);

// The all-zero command-0 probe that ESPB's STATUS sends to test the link.
CommandFrame makeProbe();

}  // namespace fs::protocol
