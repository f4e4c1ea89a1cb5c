// Test doubles of the hal interfaces: in-memory, deterministic, driven by the test's clock.
#pragma once

#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config.h"
#include "hal/console.h"
#include "hal/led.h"
#include "hal/ota.h"
#include "hal/radio.h"
#include "hal/sensors.h"
#include "hal/stepper.h"
#include "hal/storage.h"

namespace fs::test {

// A radio whose delivery results the test decides. By default every frame is Delivered at once.
class FakeRadio : public hal::Radio {
 public:
  enum class Mode { Deliver, Fail, Hold, NotQueued };
  Mode mode = Mode::Deliver;
  FakeRadio* peer = nullptr;               // when set, delivered frames land in the peer's inbox
  std::vector<std::vector<uint8_t>> sent;  // every attempt, in order
  std::deque<std::vector<uint8_t>> inbox;
  hal::SendResult result = hal::SendResult::Idle;
  int8_t rssi = 0;
  // When set, decides per attempt whether it is delivered (overrides mode Deliver/Fail).
  std::function<bool(const std::vector<uint8_t>&)> deliver_if;
  // A one-way link: delivered frames still reach the peer, but the sender is told they failed (the
  // receiver's MAC ack is lost, as near the waterline).
  bool lose_acks = false;

  bool send(const uint8_t* data, size_t len) override {
    if (mode == Mode::NotQueued) return false;
    std::vector<uint8_t> frame(data, data + len);
    sent.push_back(frame);
    bool ok = mode == Mode::Deliver;
    if (deliver_if) ok = deliver_if(frame);
    if (mode == Mode::Hold) {
      result = hal::SendResult::Pending;
      return true;
    }
    result = ok && !lose_acks ? hal::SendResult::Delivered : hal::SendResult::Failed;
    if (ok && peer != nullptr) peer->inbox.push_back(frame);
    return true;
  }
  hal::SendResult sendResult() const override { return result; }
  size_t receive(uint8_t* buf, size_t cap) override {
    if (inbox.empty()) return 0;
    std::vector<uint8_t> f = inbox.front();
    inbox.pop_front();
    const size_t n = f.size() < cap ? f.size() : cap;
    if (n > 0) std::memcpy(buf, f.data(), n);  // an empty frame has no data() to copy from
    return f.size() <= cap ? f.size() : cap;
  }
  int8_t lastRssi() const override { return rssi; }
};

class FakeConsole : public hal::Console {
 public:
  std::string input;
  std::string output;
  size_t read(char* buf, size_t cap) override {
    const size_t n = input.size() < cap ? input.size() : cap;
    std::memcpy(buf, input.data(), n);
    input.erase(0, n);
    return n;
  }
  void write(const char* data, size_t len) override { output.append(data, len); }
  // Complete output lines (without "\r\n") and clears them.
  std::vector<std::string> takeLines();
};

// Moves toward its target at the set speed (no acceleration) when advanced by the test clock.
class FakeStepper : public hal::Stepper {
 public:
  int32_t pos = 0;
  int32_t target = 0;
  uint32_t speed = 1000;
  bool outputs = false;
  double carry = 0;
  void setSpeedHz(uint32_t s) override { speed = s; }
  void setAcceleration(uint32_t) override {}
  void moveTo(int32_t p) override { target = p; }
  void forceStop() override { target = pos; }
  bool isRunning() const override { return pos != target; }
  int32_t position() const override { return pos; }
  void setPosition(int32_t p) override {
    offset += static_cast<int64_t>(pos) - p;
    pos = p;
    target = p;
  }
  void enableOutputs() override { outputs = true; }
  void disableOutputs() override { outputs = false; }
  void advance(uint32_t dt_ms);
  // Physical position = believed position + offset (homing changes the believed zero). The
  // mechanical stops clamp the physical position: driving into them loses steps, as on the float.
  // 64-bit: any i32 target (TEST_STEPS takes one) must not overflow the double.
  int64_t offset = 0;
  int64_t phys_min = -300;
  int64_t phys_max = config::MOTOR_MAX_STEPS + 300;
  int64_t physical() const { return pos + offset; }
};

// TOF distance from the physical piston position: 76 mm at the back stop, 1 mm less per mm of
// extension (so 41 mm at full travel), as on the float.
class FakeRange : public hal::RangeSensor {
 public:
  explicit FakeRange(const FakeStepper& s) : stepper(s) {}
  const FakeStepper& stepper;
  bool valid = true;
  int override_mm = -1;
  bool readMm(uint16_t& mm) override {
    if (!valid) return false;
    if (override_mm >= 0) {
      mm = static_cast<uint16_t>(override_mm);
      return true;
    }
    const double x_mm = stepper.physical() / config::STEPS_PER_MM;
    const double d = 76.0 - x_mm;
    mm = static_cast<uint16_t>(d < 0 ? 0 : d + 0.5);
    return true;
  }
};

class FakePressure : public hal::PressureSensor {
 public:
  float mbar = 1013.25f;
  bool valid = true;
  // A real Bar02 never repeats a conversion exactly (ESPA takes a frozen value for a stuck sensor):
  // +/-0.004 mbar of dither, 0.04 mm of water. `stuck` returns the very same value every time.
  bool stuck = false;  // every read returns the value of the last read before it was set
  bool read(float& p, float& t) override {
    flip_ = !flip_;
    if (!stuck) last_ = mbar + (flip_ ? 0.004f : -0.004f);
    p = last_;
    t = 20.0f;
    return valid;
  }

 private:
  bool flip_ = false;
  float last_ = 0;

 public:
  // Sets the pressure so that the float's bottom is at `bottom_m` (surface zero 1013.25 mbar).
  void setBottomDepth(double bottom_m);
  void setTopDepth(double top_m);
};

class FakeBattery : public hal::Battery {
 public:
  uint16_t mv = 12450;
  float ma = 65.0f;
  bool current_ok = true;
  bool readMillivolts(uint16_t& v) override {
    v = mv;
    return true;
  }
  bool readMilliamps(float& a) override {
    if (current_ok) a = ma;
    return current_ok;
  }
};

class MemFileStore : public hal::FileStore {
 public:
  std::map<std::string, std::string> files;
  bool fail_appends = false;
  bool append(const char* path, const char* data, size_t len) override {
    if (fail_appends) return false;
    files[path].append(data, len);
    return true;
  }
  size_t read(const char* path, size_t offset, char* buf, size_t cap) override {
    auto it = files.find(path);
    if (it == files.end() || offset >= it->second.size()) return 0;
    const size_t n = std::min(cap, it->second.size() - offset);
    std::memcpy(buf, it->second.data() + offset, n);
    return n;
  }
  long size(const char* path) override {
    auto it = files.find(path);
    return it == files.end() ? -1 : static_cast<long>(it->second.size());
  }
  bool remove(const char* path) override { return files.erase(path) > 0; }
  bool rename(const char* from, const char* to) override {
    auto it = files.find(from);
    if (it == files.end()) return false;
    files[to] = it->second;
    files.erase(from);
    return true;
  }
};

class MemKeyValue : public hal::KeyValueStore {
 public:
  std::map<std::string, std::vector<uint8_t>> values;
  size_t get(const char* key, void* buf, size_t cap) override {
    auto it = values.find(key);
    if (it == values.end() || it->second.size() > cap) return 0;
    std::memcpy(buf, it->second.data(), it->second.size());
    return it->second.size();
  }
  bool put(const char* key, const void* data, size_t len) override {
    const uint8_t* p = static_cast<const uint8_t*>(data);
    values[key] = std::vector<uint8_t>(p, p + len);
    return true;
  }
};

class FakeRgbLed : public hal::RgbLed {
 public:
  uint8_t r = 0, g = 0, b = 0;
  void set(uint8_t rr, uint8_t gg, uint8_t bb) override {
    r = rr;
    g = gg;
    b = bb;
  }
};

class FakeStatusLed : public hal::StatusLed {
 public:
  bool on = false;
  void set(bool v) override { on = v; }
};

class FakeOta : public hal::OtaPortal {
 public:
  bool can_open = true;
  bool is_open = false;
  int opens = 0, closes = 0, polls = 0;
  std::string status_json;
  std::string log_path;
  bool open(const char* path) override {
    if (!can_open) return false;
    ++opens;
    is_open = true;
    log_path = path;
    return true;
  }
  void close() override {
    ++closes;
    is_open = false;
  }
  bool isOpen() const override { return is_open; }
  void setStatusJson(const char* json) override { status_json = json; }
  void poll() override { ++polls; }
};

}  // namespace fs::test
