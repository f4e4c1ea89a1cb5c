// ESPA's FloatApp on the test doubles, fed arbitrary ESP-NOW frames after a (time-warped) boot.
// Invariants: no crash; every frame ESPA sends is a well-formed ReplyFrame; no reply text can split
// or forge a line at the station (no control characters); every data reply is STOP_DATA, a replay's
// total (DATA_TOTAL <records> <bytes>) or one valid JSON object; every ACK is a table ACK and answers a frame
// we sent with that seq; a frame ESPA acknowledges is one that ESPB could have produced from a station line.
//
// Input: chunks [op][...]. op bit 0: a command frame of 36 bytes from the input with version 1 and
// the command number reduced to the table (else [len][len raw bytes]); bits 2-3: radio mode for
// ESPA's sends (deliver, fail, hold, not queued); bits 4-7: time to run afterwards, x 50 ms.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "config.h"
#include "float_app/float_app.h"
#include "float_common.h"
#include "fuzz_support.h"
#include "hal/sensors.h"
#include "hal/stepper.h"
#include "protocol/command_line.h"
#include "support/fakes.h"

namespace {

// "DATA_TOTAL <digits> <digits>" and nothing else.
bool isDataTotal(const char* text) {
  const size_t n = std::strlen(fs::kDataTotal);
  if (std::strncmp(text, fs::kDataTotal, n) != 0) return false;
  const char* p = text + n;
  for (int field = 0; field < 2; ++field) {
    if (*p++ != ' ') return false;
    if (*p < '0' || *p > '9') return false;
    while (*p >= '0' && *p <= '9') ++p;
  }
  return *p == '\0';
}

// A stepper double that never overflows, whatever target ESPA asks for (TEST_STEPS takes any i32):
// the believed and physical positions are 64-bit, the mechanical stops clamp the physical one.
class Stepper : public fs::hal::Stepper {
 public:
  int64_t pos = 0, target = 0, offset = 5000;  // piston mid-travel, position unknown at boot
  uint32_t speed = 1000;
  double carry = 0;
  void setSpeedHz(uint32_t s) override { speed = s; }
  void setAcceleration(uint32_t) override {}
  void moveTo(int32_t p) override { target = p; }
  void forceStop() override { target = pos; }
  bool isRunning() const override { return pos != target; }
  int32_t position() const override { return static_cast<int32_t>(pos); }
  void setPosition(int32_t p) override {
    offset += pos - p;
    pos = target = p;
  }
  void enableOutputs() override {}
  void disableOutputs() override {}
  int64_t physical() const { return pos + offset; }
  void advance(uint32_t dt_ms) {
    if (pos == target) return;
    carry += speed * static_cast<double>(dt_ms) / 1000.0;
    const int64_t steps = static_cast<int64_t>(carry);
    carry -= static_cast<double>(steps);
    const int64_t dist = target - pos;
    pos = (dist > 0 ? dist : -dist) <= steps ? target : pos + (dist > 0 ? steps : -steps);
    const int64_t lo = -300, hi = fs::config::MOTOR_MAX_STEPS + 300;  // the mechanical stops
    if (physical() > hi) offset = hi - pos;
    if (physical() < lo) offset = lo - pos;
  }
};

// TOF from the physical piston: 76 mm at the back stop, 1 mm less per mm of extension.
class Range : public fs::hal::RangeSensor {
 public:
  explicit Range(const Stepper& s) : stepper_(s) {}
  bool readMm(uint16_t& mm) override {
    const double d = 76.0 - static_cast<double>(stepper_.physical()) / fs::config::STEPS_PER_MM;
    mm = static_cast<uint16_t>(d < 0 ? 0 : d + 0.5);
    return true;
  }

 private:
  const Stepper& stepper_;
};

struct Rig {
  fs::test::FakeRadio radio;
  Stepper stepper;
  Range range{stepper};
  fs::test::FakePressure pressure;
  fs::test::FakeBattery battery;
  fs::test::MemFileStore files;
  fs::test::MemKeyValue settings;
  fs::test::FakeRgbLed led;
  fs::test::FakeConsole console;
  fs::test::FakeOta ota;
  fs::espa::FloatApp app{
      fs::espa::FloatHardware{radio, stepper, pressure, range, battery, files, settings, led, console, &ota}};
  uint32_t now = 0;
  size_t read = 0;
  std::map<std::pair<uint16_t, uint8_t>, fs::CommandFrame> sent;  // last frame delivered per (seq, command)
  std::map<std::pair<uint16_t, uint8_t>, int> payloads;           // distinct payloads sent per (seq, command)

  void tick(uint32_t step_ms, uint32_t motor_warp) {
    now += step_ms;
    stepper.advance(step_ms * motor_warp);
    app.tick(now);
    console.output.clear();
  }

  void checkReplies() {
    for (; read < radio.sent.size(); ++read) {
      const std::vector<uint8_t>& raw = radio.sent[read];
      fs::ReplyFrame f;
      FUZZ_CHECK(fs::decodeReplyFrame(raw.data(), raw.size(), f), "ESPA sent a malformed %zu-byte frame",
                 raw.size());
      const size_t n = std::strlen(f.text);
      if (!fs::fuzz::isOneLine(f.text, n) && !fs::fuzz::tolerated("espa_echoes_control_chars")) {
        FUZZ_CHECK(false, "ESPA reply (kind %u) has a control character: %s", f.kind, f.text);
      }
      const auto kind = static_cast<fs::ReplyKind>(f.kind);
      if (kind == fs::ReplyKind::Data && std::strcmp(f.text, fs::kStopData) != 0 && !isDataTotal(f.text)) {
        if (!fs::fuzz::isJsonObject(f.text, n) && fs::fuzz::tolerated("espa_json_injection")) continue;
        FUZZ_CHECK(fs::fuzz::isJsonObject(f.text, n), "ESPA data reply is not one JSON object: %s", f.text);
      }
      if (kind == fs::ReplyKind::Ack) {
        bool known = false;
        for (const fs::CommandSpec& c : fs::kCommands) known = known || std::strcmp(c.ack, f.text) == 0;
        FUZZ_CHECK(known, "ACK text %s is not in the table", f.text);
        const fs::CommandFrame* cmd = nullptr;
        const fs::CommandSpec* spec = nullptr;
        for (const auto& [key, frame] : sent) {
          const fs::CommandSpec* s = fs::findCommand(static_cast<fs::Cmd>(key.second));
          if (key.first == f.seq && s != nullptr && std::strcmp(s->ack, f.text) == 0) {
            cmd = &frame;
            spec = s;
          }
        }
        FUZZ_CHECK(cmd != nullptr, "ACK %s for seq %u: no such command was sent", f.text, f.seq);
        // Known defect espa_retry_payload: ESPA takes any frame with the seq and command of the one
        // it is executing for a retry, whatever its parameters (ESPB restarts its seq at 1 on reset).
        const auto variants = payloads.find({f.seq, static_cast<uint8_t>(spec->number)});
        if (variants != payloads.end() && variants->second > 1 && fs::fuzz::tolerated("espa_retry_payload"))
          continue;
        const std::string line = fs::fuzz::canonicalLine(*spec, *cmd);
        const auto p = fs::protocol::parseCommandLine(line.data(), line.size());
        bool has_text = false;
        for (uint8_t k = 0; k < spec->param_count; ++k)
          has_text = has_text || spec->params[k].kind == fs::ParamKind::Text;
        if (p.kind != fs::protocol::LineKind::Command &&
            !(has_text && fs::fuzz::tolerated("espa_text_charset"))) {
          FUZZ_CHECK(false, "ESPA acknowledged %s that ESPB cannot send: \"%s\" -> %s", spec->name,
                     line.c_str(), p.error);
        }
      }
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Rig rig;
  rig.app.begin(rig.now);
  // Boot: 1 s of pressure zeroing, then homing with the motor sped up 30x (same logic, less time).
  bool idle = false;
  for (int k = 0; k < 400 && !idle; ++k) {
    rig.tick(20, 30);
    for (const std::vector<uint8_t>& raw : rig.radio.sent) {  // the first heartbeat: idle
      idle = idle || (raw.size() > 1 && raw[1] == static_cast<uint8_t>(fs::ReplyKind::Heartbeat));
    }
  }
  FUZZ_CHECK(idle, "ESPA did not boot to idle");
  rig.checkReplies();

  size_t i = 0;
  int chunks = 0;
  while (i < size && chunks++ < 48) {
    const uint8_t op = data[i++];
    std::vector<uint8_t> frame;
    if ((op & 0x01) != 0) {
      frame.assign(sizeof(fs::CommandFrame), 0);
      const size_t n = size - i < frame.size() ? size - i : frame.size();
      std::memcpy(frame.data(), data + i, n);
      i += n;
      frame[0] = fs::kProtocolVersion;
      frame[1] = static_cast<uint8_t>(frame[1] % (fs::kCommandCount + 1));
    } else {
      size_t len = i < size ? data[i++] : 0;
      if (len > size - i) len = size - i;
      frame.assign(data + i, data + i + len);
      i += len;
    }
    if (frame.size() == sizeof(fs::CommandFrame)) {
      fs::CommandFrame f;
      std::memcpy(&f, frame.data(), sizeof f);
      // Known defect motion_target_overflow: Motion::moveRelative adds n to the position in int32_t
      // (UB; wraps on the board, reversing the move). UBSan stops there, so while it is open the run
      // keeps TEST_STEPS away from the overflow.
      if (f.command == static_cast<uint8_t>(fs::Cmd::TestSteps) &&
          fs::fuzz::tolerated("motion_target_overflow")) {
        f.payload.i[0] /= 65536;
        std::memcpy(frame.data(), &f, sizeof f);
      }
      if (f.version == fs::kProtocolVersion) {
        const auto key = std::make_pair(f.seq, f.command);
        const auto it = rig.sent.find(key);
        if (it == rig.sent.end() || std::memcmp(&it->second, &f, sizeof f) != 0) ++rig.payloads[key];
        rig.sent[key] = f;
      }
    }
    if (!frame.empty()) rig.radio.inbox.push_back(frame);  // ESP-NOW never delivers 0 bytes
    rig.radio.mode = static_cast<fs::test::FakeRadio::Mode>((op >> 2) & 3);
    const uint32_t run_ms = 20 + static_cast<uint32_t>(op >> 4) * 50u;
    for (uint32_t t = 0; t < run_ms; t += 20) rig.tick(20, 1);
    rig.checkReplies();
  }
  rig.radio.mode = fs::test::FakeRadio::Mode::Deliver;
  for (int k = 0; k < 50; ++k) rig.tick(20, 1);
  rig.checkReplies();
  return 0;
}
