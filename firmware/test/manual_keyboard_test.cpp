// espA_manual_keyboard bench logic: keys, hold-to-move with auto stop, stop/disable, reports.
#include "manual_keyboard/manual_keyboard.h"

#include <gtest/gtest.h>

#include <deque>
#include <string>

#include "config.h"

namespace {

using fs::bench::ManualKeyboard;
using fs::bench::ManualKeyboardConfig;

class TerminalConsole : public fs::hal::Console {
 public:
  size_t read(char* buf, size_t cap) override {
    size_t n = 0;
    while (n < cap && !input.empty()) {
      buf[n++] = input.front();
      input.pop_front();
    }
    return n;
  }
  void write(const char* data, size_t len) override { output.append(data, len); }
  void type(const std::string& keys) { input.insert(input.end(), keys.begin(), keys.end()); }
  std::string take() {
    std::string out;
    out.swap(output);
    return out;
  }

  std::deque<char> input;
  std::string output;
};

// Moves one step per advance() toward the target while enabled, like a stepper at a fixed rate.
class BenchStepper : public fs::hal::Stepper {
 public:
  void setSpeedHz(uint32_t hz) override { speed = hz; }
  void setAcceleration(uint32_t a) override { accel = a; }
  void moveTo(int32_t p) override {
    target = p;
    running = pos != target;
    ++moves;
  }
  void forceStop() override {
    running = false;
    target = pos;
    ++force_stops;
  }
  bool isRunning() const override { return running; }
  int32_t position() const override { return pos; }
  void setPosition(int32_t p) override { pos = target = p; }
  void enableOutputs() override { enabled = true; }
  void disableOutputs() override { enabled = false; }
  void advance(int32_t steps) {
    for (int32_t i = 0; i < steps && running; ++i) {
      pos += target > pos ? 1 : -1;
      running = pos != target;
    }
  }

  int32_t pos = 12345;  // wherever the piston stood at power-on
  int32_t target = 12345;
  bool running = false;
  bool enabled = false;
  uint32_t speed = 0;
  uint32_t accel = 0;
  int moves = 0;
  int force_stops = 0;
};

class QueuedRange : public fs::hal::RangeSensor {
 public:
  bool readMm(uint16_t& mm) override {
    if (frames.empty()) return false;
    mm = frames.front();
    frames.pop_front();
    return true;
  }
  std::deque<uint16_t> frames;
};

class ManualKeyboardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    kb.begin(now);
    console.take();
    stepper.force_stops = 0;  // begin() stops whatever might be running
  }
  void run(uint32_t ms, uint32_t step = 10) {
    for (uint32_t t = 0; t < ms; t += step) {
      now += step;
      kb.tick(now);
    }
  }
  void press(const std::string& keys) {
    console.type(keys);
    now += 1;
    kb.tick(now);
  }

  ManualKeyboardConfig cfg{};
  TerminalConsole console;
  BenchStepper stepper;
  QueuedRange range;
  uint32_t now = 1000;
  ManualKeyboard kb{console, stepper, range, cfg};
};

const int32_t kHome = fs::config::uToMotorPos(0.0f);
const int32_t kExtension = fs::config::uToMotorPos(1.0f);

TEST(ManualKeyboardBoot, AssignsTheCentreWithoutHomingAndPrintsHelp) {
  TerminalConsole console;
  BenchStepper stepper;
  QueuedRange range;
  ManualKeyboard kb(console, stepper, range);
  kb.begin(0);
  EXPECT_EQ(stepper.position(), ManualKeyboard::centrePosition());
  EXPECT_EQ(ManualKeyboard::centrePosition(), fs::config::uToMotorPos(0.5f));
  EXPECT_EQ(stepper.moves, 0) << "no homing move at boot";
  EXPECT_NE(console.output.find("NO HOMING"), std::string::npos);
  EXPECT_NE(console.output.find("space/x"), std::string::npos) << "help is printed at boot";
}

TEST_F(ManualKeyboardTest, WMovesTowardHomeAndSTowardExtension) {
  press("w");
  EXPECT_TRUE(stepper.enabled);
  EXPECT_EQ(stepper.target, kHome);
  EXPECT_EQ(stepper.speed, cfg.speed_hz);
  EXPECT_NE(console.take().find("move: up"), std::string::npos);
  press(" ");
  press("s");
  EXPECT_EQ(stepper.target, kExtension);
}

TEST_F(ManualKeyboardTest, ArrowKeysAreDecodedInBothCursorModes) {
  press("\x1b[A");
  EXPECT_EQ(stepper.target, kHome);
  press("x");
  press("\x1bOB");
  EXPECT_EQ(stepper.target, kExtension);
  EXPECT_EQ(console.take().find("unknown"), std::string::npos) << "escape bytes are not reported as keys";
}

TEST_F(ManualKeyboardTest, ASinglePressStopsAfterTheFirstPressHold) {
  press("s");
  run(cfg.first_press_hold_ms - 20);
  EXPECT_EQ(stepper.force_stops, 0);
  EXPECT_TRUE(stepper.running);
  run(40);
  EXPECT_EQ(stepper.force_stops, 1);
  EXPECT_FALSE(stepper.running);
  EXPECT_TRUE(stepper.enabled) << "auto stop keeps holding torque; only space/x disables";
  EXPECT_NE(console.take().find("stop: key released"), std::string::npos);
}

TEST_F(ManualKeyboardTest, RepeatedKeypressesKeepMovingAndReleaseStopsSoon) {
  press("s");
  for (int i = 0; i < 60; ++i) {  // 2.4 s of auto-repeat at 25 Hz
    run(40);
    press("s");
  }
  EXPECT_EQ(stepper.force_stops, 0);
  EXPECT_EQ(stepper.moves, 1) << "repeats only extend the hold, they do not re-command";
  const uint32_t released = now;
  while (stepper.force_stops == 0 && now - released < 2000) run(10);
  EXPECT_EQ(stepper.force_stops, 1);
  EXPECT_LE(now - released, cfg.first_press_hold_ms) << "stops within the hold after the last repeat";
}

TEST_F(ManualKeyboardTest, SpaceAndXStopAtOnceAndDisableOutputs) {
  for (const char* key : {" ", "x"}) {
    press("w");
    ASSERT_TRUE(stepper.running);
    press(key);
    EXPECT_FALSE(stepper.running);
    EXPECT_FALSE(stepper.enabled);
    EXPECT_NE(console.take().find("outputs disabled"), std::string::npos);
  }
}

TEST_F(ManualKeyboardTest, OppositeKeyRetargetsARunningMove) {
  press("w");
  stepper.advance(100);
  press("s");
  EXPECT_EQ(stepper.target, kExtension);
  EXPECT_EQ(stepper.force_stops, 0);
}

TEST_F(ManualKeyboardTest, PPrintsThePositionRelativeToTheStartCentre) {
  stepper.pos = ManualKeyboard::centrePosition() + 671;
  press("p");
  const std::string out = console.take();
  EXPECT_NE(out.find("pos=" + std::to_string(ManualKeyboard::centrePosition() + 671)), std::string::npos)
      << out;
  EXPECT_NE(out.find("+1.00 mm"), std::string::npos) << out;
}

TEST_F(ManualKeyboardTest, TPrintsTheNextFreshReading) {
  press("t");
  EXPECT_EQ(console.take(), "");
  range.frames.push_back(63);
  run(10);
  EXPECT_EQ(console.take(), "tof=63 mm\n");
}

TEST_F(ManualKeyboardTest, TSaysSoWhenNoReadingArrives) {
  press("t");
  run(cfg.tof_wait_ms + 20);
  EXPECT_NE(console.take().find("tof: no valid reading"), std::string::npos);
}

TEST_F(ManualKeyboardTest, ReportsPositionAndTofWhileMoving) {
  press("s");
  range.frames.push_back(55);
  for (int i = 0; i < 10; ++i) {
    stepper.advance(25);
    run(40);
    press("s");
  }
  const std::string out = console.take();
  EXPECT_NE(out.find("tof=55 mm"), std::string::npos) << out;
  const size_t at = out.find("pos=");
  ASSERT_NE(at, std::string::npos) << out;
  const long reported = std::stol(out.substr(at + 4));
  EXPECT_GT(reported, ManualKeyboard::centrePosition()) << "reports the moving position: " << out;
  EXPECT_LE(reported, stepper.pos);
}

TEST_F(ManualKeyboardTest, ReachingTheLogicalEndIsReported) {
  stepper.pos = stepper.target = kExtension - 10;
  press("s");
  stepper.advance(10);
  run(10);
  EXPECT_NE(console.take().find("limit: logical end of travel reached"), std::string::npos);
  press("s");
  EXPECT_NE(console.take().find("already at the logical extension end"), std::string::npos);
  EXPECT_FALSE(stepper.running);
}

TEST_F(ManualKeyboardTest, HelpAndUnknownKeys) {
  press("?");
  EXPECT_NE(console.take().find("p = position"), std::string::npos);
  press("q");
  EXPECT_EQ(console.take(), "unknown key 'q' (h for help)\n");
  press("\r\n");
  EXPECT_EQ(console.take(), "");
}

}  // namespace
