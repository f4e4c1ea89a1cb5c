// POWER_TEST (power_test_job.h, docs/power.md): the routine's phases in order with their figures, its
// two legs at the mission speed and back to where it started, STOP at any moment, and its refusals.
// The fake INA219 draws what this test's load script says for the stepper's state.
#include "power_test_job.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <string>

#include "config.h"
#include "support/float_rig.h"

namespace fs::test {
namespace {

constexpr float kWaitingMa = 62.0f;
constexpr float kFillingMa = 240.0f;
constexpr float kEmptyingMa = 265.0f;
constexpr float kHoldingMa = 230.0f;

class PowerTestJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rig.boot();
    // The load script: the current follows the stepper (outputs, direction of travel); the battery
    // sags 0.2 V per ampere.
    rig.before_tick = [this](FloatRig& r) {
      const int32_t dir = r.stepper.target - r.stepper.pos;
      const int32_t fill = config::MOTOR_INVERT_LOGICAL ? -dir : dir;
      float ma = kWaitingMa;
      if (r.stepper.outputs) ma = fill > 0 ? kFillingMa : (fill < 0 ? kEmptyingMa : kHoldingMa);
      if (spike_at >= 0 && r.now >= static_cast<uint32_t>(spike_at) &&
          r.now < static_cast<uint32_t>(spike_at) + 20)
        ma += 100.0f;
      r.battery.ma = ma;
      r.battery.mv = static_cast<uint16_t>(12600 - ma * 0.2f);
      speeds[r.stepper.speed]++;
    };
  }

  // The key=value fields of the first signal line of `type` (after `from`), empty when none.
  std::map<std::string, std::string> signal(const std::string& type, const std::string& mode = "",
                                            size_t from = 0) const {
    const std::string head = "SIG " + type + " ";
    for (size_t i = from; i < rig.all.size(); ++i) {
      const std::string& t = rig.all[i].text;
      if (rig.all[i].kind != ReplyKind::Signal || t.rfind(head, 0) != 0) continue;
      std::map<std::string, std::string> f;
      size_t p = head.size();
      while (p < t.size()) {
        const size_t sp = t.find(' ', p);
        const std::string kv = t.substr(p, sp == std::string::npos ? std::string::npos : sp - p);
        const size_t eq = kv.find('=');
        f[kv.substr(0, eq)] = kv.substr(eq + 1);
        if (sp == std::string::npos) break;
        p = sp + 1;
      }
      if (!mode.empty() && f["mode"] != mode) continue;
      return f;
    }
    return {};
  }
  int countSignals(const std::string& type, size_t from = 0) const {
    int n = 0;
    for (size_t i = from; i < rig.all.size(); ++i)
      n += rig.all[i].kind == ReplyKind::Signal && rig.all[i].text.rfind("SIG " + type + " ", 0) == 0;
    return n;
  }
  static double num(const std::map<std::string, std::string>& f, const char* key) {
    return std::atof(f.at(key).c_str());
  }

  FloatRig rig;
  int spike_at = -1;
  std::map<uint32_t, int> speeds;
};

TEST_F(PowerTestJobTest, MeasuresWaitingThenBothDirectionsAtMissionSpeedAndReturns) {
  const int32_t start_pos = rig.stepper.pos;
  const float start_u = config::motorPosToU(start_pos);
  ASSERT_LE(start_u, 0.5f) << "homed at the empty end: the routine fills first";
  spike_at = static_cast<int>(rig.now) + 1000;  // one 100 mA spike, 1 s into the waiting phase
  const size_t from = rig.all.size();
  rig.command("POWER_TEST 3 0.3");
  ASSERT_TRUE(rig.runUntilIdle(30000));
  EXPECT_TRUE(rig.sawText("POWER_TEST_RECVD"));

  const auto begin = signal("power_begin", "", from);
  ASSERT_FALSE(begin.empty());
  EXPECT_EQ(begin.at("wait_s"), "3.0");
  EXPECT_NEAR(num(begin, "stroke_u"), 0.3, 1e-3);
  const uint32_t mission_hz = static_cast<uint32_t>(std::atol(begin.at("speed_hz").c_str()));
  EXPECT_GE(mission_hz, config::MOTOR_MISSION_SPEED_MIN_HZ);

  const auto waiting = signal("power", "waiting", from);
  const auto filling = signal("power", "filling", from);
  const auto emptying = signal("power", "emptying", from);
  ASSERT_FALSE(waiting.empty());
  ASSERT_FALSE(filling.empty());
  ASSERT_FALSE(emptying.empty());
  // Waiting: 3 s at 50 Hz, the stepper's outputs off; the spike shows in the peak, barely in the mean.
  EXPECT_NEAR(num(waiting, "n"), 150, 2);
  EXPECT_NEAR(num(waiting, "dur_s"), 3.0, 0.05);
  EXPECT_NEAR(num(waiting, "mean_ma"), kWaitingMa, 1.0);
  EXPECT_NEAR(num(waiting, "peak_ma"), kWaitingMa + 100.0f, 0.05);
  EXPECT_NEAR(num(waiting, "mean_mv"), 12600 - kWaitingMa * 0.2, 1.5);
  EXPECT_NEAR(num(filling, "mean_ma"), kFillingMa, 0.05);
  EXPECT_NEAR(num(filling, "peak_ma"), kFillingMa, 0.05);
  EXPECT_NEAR(num(emptying, "mean_ma"), kEmptyingMa, 0.05);
  EXPECT_NEAR(num(emptying, "min_mv"), 12600 - kEmptyingMa * 0.2, 1.0);
  // Each leg moves 0.3 of the stroke at the mission speed.
  const double leg_s = 0.3 * config::MOTOR_USABLE_STEPS / mission_hz;
  EXPECT_NEAR(num(filling, "dur_s"), leg_s, 0.3);
  EXPECT_NEAR(num(emptying, "dur_s"), leg_s, 0.3);
  EXPECT_GT(speeds[mission_hz], 0) << "the legs run at the mission speed";
  EXPECT_FALSE(signal("power_end", "", from).empty());
  EXPECT_EQ(signal("power_end", "", from).at("result"), "done");
  EXPECT_EQ(countSignals("power", from), 3);
  EXPECT_NEAR(rig.stepper.pos, config::uToMotorPos(start_u), 2) << "back where it started";
  EXPECT_FALSE(rig.stepper.outputs) << "outputs off at the end";
}

TEST_F(PowerTestJobTest, FromTheFullSideItEmptiesFirst) {
  rig.command("SYRINGE_SET 0.8 15");
  ASSERT_TRUE(rig.runUntilIdle(20000));
  ASSERT_NEAR(config::motorPosToU(rig.stepper.pos), 0.8f, 0.002f);
  const size_t from = rig.all.size();
  rig.command("POWER_TEST 2 0.5");
  ASSERT_TRUE(rig.runUntilIdle(40000));
  size_t emptying_at = 0, filling_at = 0;
  for (size_t i = from; i < rig.all.size(); ++i) {
    if (rig.all[i].text.rfind("SIG power mode=emptying", 0) == 0) emptying_at = i;
    if (rig.all[i].text.rfind("SIG power mode=filling", 0) == 0) filling_at = i;
  }
  ASSERT_GT(emptying_at, 0u);
  ASSERT_GT(filling_at, 0u);
  EXPECT_LT(emptying_at, filling_at);
  EXPECT_NEAR(config::motorPosToU(rig.stepper.pos), 0.8f, 0.002f);
}

TEST_F(PowerTestJobTest, StopInAnyPhaseEndsTheRoutineAtOnce) {
  // 500 ms into the waiting phase, then 1 s into the first leg.
  for (const uint32_t stop_after_ms : {500u, 3000u + 1000u}) {
    rig.command("HOME_MOTOR");  // clears the latch of the previous STOP
    ASSERT_TRUE(rig.runUntilIdle(60000));
    const size_t from = rig.all.size();
    rig.command("POWER_TEST 3 0.5");
    rig.run(stop_after_ms);
    const bool moving = rig.stepper.isRunning();
    EXPECT_EQ(moving, stop_after_ms > 3000u) << stop_after_ms;
    rig.command("STOP");
    rig.run(300);
    const auto end = signal("power_end", "", from);
    ASSERT_FALSE(end.empty()) << stop_after_ms;
    EXPECT_EQ(end.at("result"), "aborted");
    EXPECT_EQ(end.at("cause"), "stop");
    EXPECT_FALSE(rig.stepper.isRunning()) << "the stepper stops with STOP";
    EXPECT_FALSE(rig.stepper.outputs);
    const size_t after = rig.all.size();
    rig.run(8000);
    EXPECT_EQ(countSignals("power", after), 0) << "nothing measured after STOP";
    EXPECT_EQ(countSignals("power_end", after), 0);
    EXPECT_TRUE(rig.sawText("STOP_RECVD"));
    EXPECT_EQ(countSignals("power", from), stop_after_ms > 3000u ? 1 : 0) << "only the phases that finished";
  }
}

TEST_F(PowerTestJobTest, APhaseWithoutAReadingEndsItWithThatCause) {
  rig.battery.current_ok = false;
  const size_t from = rig.all.size();
  rig.command("POWER_TEST 2 0.2");
  ASSERT_TRUE(rig.runUntilIdle(10000));
  const auto end = signal("power_end", "", from);
  ASSERT_FALSE(end.empty());
  EXPECT_EQ(end.at("cause"), "no_reading");
  EXPECT_EQ(countSignals("power", from), 0) << "no figures without a reading";
  EXPECT_FALSE(rig.stepper.isRunning()) << "the legs never started";
}

TEST_F(PowerTestJobTest, RefusedWithoutAHomedSyringeOrOutOfRange) {
  rig.command("STOP");
  rig.run(100);
  const size_t from = rig.all.size();
  rig.command("POWER_TEST 3 0.3");
  rig.run(600);
  EXPECT_EQ(countSignals("power_begin", from), 0) << "an emergency stop is latched";
  rig.command("POWER_TEST 1 0.3");
  rig.run(600);
  bool range_error = false;
  for (size_t i = from; i < rig.all.size(); ++i)
    range_error |= rig.all[i].kind == ReplyKind::Error && rig.all[i].text.find("wait_s") != std::string::npos;
  EXPECT_TRUE(range_error) << "wait_s below 2 s";
}

TEST(PowerTally, MeanPeakAndLowestOfWhatItWasGiven) {
  espa::PowerTally t;
  t.reset(protocol::PowerMode::Filling, 1000);
  EXPECT_TRUE(t.empty());
  t.add(100.0f, 12000);
  t.add(300.0f, 11800);
  t.add(200.0f, 11900);
  const protocol::PowerFigures f = t.figures(2500);
  EXPECT_EQ(f.mode, protocol::PowerMode::Filling);
  EXPECT_FLOAT_EQ(f.mean_ma, 200.0f);
  EXPECT_FLOAT_EQ(f.peak_ma, 300.0f);
  EXPECT_EQ(f.mean_mv, 11900);
  EXPECT_EQ(f.min_mv, 11800);
  EXPECT_EQ(f.n, 3u);
  EXPECT_FLOAT_EQ(f.dur_s, 1.5f);
}

}  // namespace
}  // namespace fs::test
