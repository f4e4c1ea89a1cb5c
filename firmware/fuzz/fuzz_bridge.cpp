// ESPB's BridgeApp end to end on the test doubles: arbitrary USB bytes from the station and
// arbitrary frames "from ESPA", interleaved with time and delivery results. Invariants: no crash;
// every byte ESPB prints belongs to a "\r\n"-terminated line; no line carries '\r', '\n' or NUL (so
// one frame or one request can never forge a second line at the station); lines stay short; the
// output stays proportional to the input.
//
// Input: a sequence of chunks [op][len][len bytes]. op bits: 0x01 frame from the air (else USB
// bytes), 0x02 make it a well-formed ReplyFrame header (version 1, kind 1..6, 248 bytes), 0x0C radio
// mode for ESPB's next sends (deliver, fail, hold, not queued), 0xF0 = milliseconds to advance / 8.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bridge/bridge_app.h"
#include "float_common.h"
#include "fuzz_support.h"
#include "protocol/command_line.h"
#include "support/fakes.h"

namespace {

constexpr size_t kMaxLine =
    16 + (fs::protocol::kErrorLen > fs::kReplyTextLen ? fs::protocol::kErrorLen : fs::kReplyTextLen);

void checkOutput(const std::string& out, size_t& lines) {
  size_t start = 0;
  for (;;) {
    const size_t end = out.find("\r\n", start);
    if (end == std::string::npos) break;
    const char* line = out.data() + start;
    const size_t len = end - start;
    ++lines;
    FUZZ_CHECK(len <= kMaxLine, "ESPB printed a %zu-byte line", len);
    const bool splits = std::memchr(line, '\n', len) != nullptr || std::memchr(line, '\r', len) != nullptr ||
                        std::memchr(line, '\0', len) != nullptr;
    if (splits && !fs::fuzz::tolerated("espb_line_injection")) {
      std::string shown;
      for (size_t i = 0; i < len && i < 120; ++i) {
        const unsigned char c = static_cast<unsigned char>(line[i]);
        char b[8];
        std::snprintf(b, sizeof b, c < 0x20 || c == 0x7f ? "\\x%02x" : "%c", c);
        shown += b;
      }
      FUZZ_CHECK(false, "ESPB printed a line that the station splits in two: \"%s\"", shown.c_str());
    }
    start = end + 2;
  }
  FUZZ_CHECK(start == out.size(), "ESPB left %zu bytes without a line ending", out.size() - start);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fs::test::FakeRadio radio;
  fs::test::FakeConsole usb;
  fs::test::FakeStatusLed led;
  fs::espb::BridgeApp app(fs::espb::BridgeHardware{radio, usb, led});
  uint32_t now = 0;
  app.begin(now);

  size_t inputs = 1;  // units of work that may each print a line (lines, frames, ticks)
  size_t lines_out = 0;
  size_t i = 0;
  while (i + 2 <= size) {
    const uint8_t op = data[i];
    size_t len = data[i + 1];
    i += 2;
    if (len > size - i) len = size - i;
    const uint8_t* chunk = data + i;
    i += len;

    radio.mode = static_cast<fs::test::FakeRadio::Mode>((op >> 2) & 3);
    if ((op & 0x01) != 0 && ((op & 0x02) != 0 || len > 0)) {  // ESP-NOW never delivers 0 bytes
      std::vector<uint8_t> frame(chunk, chunk + len);
      if ((op & 0x02) != 0) {
        frame.resize(sizeof(fs::ReplyFrame), 0);
        frame[0] = fs::kProtocolVersion;
        frame[1] = static_cast<uint8_t>(1 + frame[1] % 6);  // Heartbeat .. Signal
      }
      radio.inbox.push_back(frame);
      ++inputs;
    } else {
      usb.input.append(reinterpret_cast<const char*>(chunk), len);
      for (size_t k = 0; k < len; ++k) inputs += (chunk[k] == '\n' || chunk[k] == '\r') ? 1 : 0;
    }
    const uint32_t advance = static_cast<uint32_t>(op >> 4) * 8u;
    for (uint32_t t = 0; t <= advance; t += 4) {
      now += 4;
      app.tick(now);
      ++inputs;  // a finished send can print once per tick
    }
  }
  for (int k = 0; k < 60; ++k) {  // let every queued send finish (100 ms retry window)
    now += 4;
    app.tick(now);
    ++inputs;
  }
  checkOutput(usb.output, lines_out);
  FUZZ_CHECK(lines_out <= 2 * inputs, "%zu lines out for %zu inputs", lines_out, inputs);
  return 0;
}
