// ESPA's FloatApp on fakes, with helpers to send command lines and read the frames it sends.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "float_app/float_app.h"
#include "float_common.h"
#include "support/fakes.h"

namespace fs::test {

struct Reply {
  ReplyKind kind;
  uint16_t seq;
  uint8_t flags;
  std::string text;
};

class FloatRig {
 public:
  FakeRadio radio;
  FakeStepper stepper;
  FakeRange range{stepper};
  FakePressure pressure;
  FakeBattery battery;
  MemFileStore files;
  MemKeyValue settings;
  FakeRgbLed led;
  FakeConsole console;
  FakeOta ota;
  std::unique_ptr<espa::FloatApp> app;
  uint32_t now = 0;
  uint16_t next_seq = 1;
  size_t read_index = 0;
  // Called before every tick (scripted depth traces, plant models).
  std::function<void(FloatRig&)> before_tick;

  FloatRig();
  // Constructs and boots the app (zeroing + homing) and runs until it is idle.
  void boot(bool expect_idle = true);
  // Tears the app down and boots a new one on the same storage (a reboot / power loss).
  void reboot(bool expect_idle = true);
  void run(uint32_t ms, uint32_t step = 10);
  // Runs until `pred` holds or `max_ms` passed; returns whether it held.
  bool runUntil(const std::function<bool()>& pred, uint32_t max_ms, uint32_t step = 10);
  // Runs until the float sends an idle heartbeat after the replies seen so far.
  bool runUntilIdle(uint32_t max_ms);

  // Parses a USB command line as ESPB would and delivers its frame; returns the seq used.
  uint16_t command(const std::string& line);
  uint16_t commandWithSeq(const std::string& line, uint16_t seq);
  void probe();

  // Every decoded frame sent since the last call (each attempt once).
  std::vector<Reply> replies();
  std::vector<Reply> all;  // everything decoded so far
  bool sawText(const std::string& text) const;
  int countText(const std::string& text) const;
  int countKind(ReplyKind kind) const;
  const Reply* lastHeartbeat() const;
};

}  // namespace fs::test
