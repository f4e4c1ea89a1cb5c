// ESPA's safe states (issue 8): a reset under water does not home the syringe to u = 0 (a blind rise
// into the ice) but takes its position from the TOF and resumes the mission in flight; Bar02, TOF
// and battery faults are detected, logged as event rows and answered as documented in
// mission_job.h. On fakes and the simple pool; the same faults fly in float-sim's tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "config.h"
#include "sensor_watch.h"
#include "support/float_rig.h"
#include "support/pool_plant.h"

namespace fs {
namespace {

using test::FloatRig;
using test::PoolPlant;

class FloatSafetyTest : public ::testing::Test {
 protected:
  FloatRig rig;
  PoolPlant pool;
  void SetUp() override {
    pool.u_neutral = 0.5;
    pool.physical_u = true;  // a reset loses the believed count, not the piston
    pool.attach(rig);
    rig.boot();
    pool.home_offset = rig.stepper.offset;
  }

  void TearDown() override {
    if (!HasFailure()) return;
    for (const auto& r : rig.all) std::printf("  | %s\n", r.text.c_str());
  }
  int countContaining(const std::string& part, size_t from = 0) const {
    int n = 0;
    for (size_t i = from; i < rig.all.size(); ++i)
      n += rig.all[i].text.find(part) != std::string::npos ? 1 : 0;
    return n;
  }
  // The rows of the flash log that contain `part`.
  int logRows(const std::string& part) {
    const auto it = rig.files.files.find(config::FLASH_LOG_PATH);
    if (it == rig.files.files.end()) return 0;
    int n = 0;
    size_t at = 0;
    while ((at = it->second.find(part, at)) != std::string::npos) {
      ++n;
      at += part.size();
    }
    return n;
  }
  void goAndDiveTo(double top_m) {
    rig.command("GO");
    ASSERT_TRUE(rig.runUntil([&] { return pool.top_m > top_m; }, 120000)) << "the float never dived";
  }
  // A power loss: the stepper driver forgets its count (the piston stays), the app boots again on
  // the same flash and NVS.
  void resetEspa() {
    rig.stepper.setPosition(0);
    rig.all.clear();
    rig.reboot(false);
  }
};

TEST_F(FloatSafetyTest, AResetUnderWaterResumesTheMissionWithoutAHomingStroke) {
  goAndDiveTo(1.2);
  const int64_t piston = rig.stepper.physical();
  const int32_t believed = rig.stepper.pos;
  const double depth = pool.top_m;
  resetEspa();
  int64_t least = piston;  // the piston's most retracted point (u = 0 side) while booting
  ASSERT_TRUE(rig.runUntil(
      [&] {
        least = std::min(least, rig.stepper.physical());
        return countContaining("resumed after an ESPA reset under water") > 0;
      },
      5000));
  EXPECT_GE(least, piston - config::STEPS_PER_MM) << "no homing stroke toward u=0 under water";
  EXPECT_EQ(countContaining("boot under water"), 1);
  EXPECT_EQ(countContaining("homing:tof fix"), 1);
  // The believed position is the TOF's: within 2 mm of the truth (the homing zero is at 75 mm).
  EXPECT_NEAR(static_cast<double>(rig.stepper.pos), static_cast<double>(believed), 2 * config::STEPS_PER_MM);
  // Depths are still measured against the surface zero, not the pressure at boot.
  rig.run(200);
  EXPECT_GT(pool.top_m, depth - 0.2);
  EXPECT_EQ(logRows("resumed_after_reset"), 1);

  // The mission goes on and ends as one: both profiles, then the surface.
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("mission complete") > 0; }, 20 * 60 * 1000));
  EXPECT_EQ(countContaining("P1 deep=pending"), 0) << "the profile in flight was flown again";
  EXPECT_NE(countContaining("P2 deep=held shallow=held"), 0);
}

TEST_F(FloatSafetyTest, AResetAtTheSurfaceDuringAMissionHomesAndDoesNotResume) {
  rig.command("GO");
  rig.run(300);  // GO committed, still at the surface
  ASSERT_LT(pool.top_m, 0.05);
  resetEspa();
  ASSERT_TRUE(rig.runUntil([&] { return rig.lastHeartbeat() != nullptr; }, 60000));
  EXPECT_EQ(countContaining("interrupted by a reset at the surface"), 1);
  EXPECT_EQ(countContaining("homing:complete"), 1);
  EXPECT_EQ(countContaining("resumed after"), 0);
  resetEspa();  // the checkpoint was cleared: a second boot says nothing about it
  ASSERT_TRUE(rig.runUntil([&] { return rig.lastHeartbeat() != nullptr; }, 60000));
  EXPECT_EQ(countContaining("interrupted"), 0);
}

TEST_F(FloatSafetyTest, AResetUnderWaterWithNoMissionParksSlightlyHeavy) {
  pool.attach(rig);
  rig.command("SYRINGE_SET 0.7 20");  // a bench run takes it down
  ASSERT_TRUE(rig.runUntil([&] { return pool.top_m > 1.0; }, 60000));
  resetEspa();
  ASSERT_TRUE(rig.runUntil([&] { return rig.lastHeartbeat() != nullptr; }, 10000));
  EXPECT_EQ(countContaining("no mission in flight: safe park"), 1);
  EXPECT_EQ(countContaining("SIG safe_action action=park cause=boot_under_water u=0.5"), 1) << "as data too";
  rig.run(5000);
  const double u = config::motorPosToU(rig.stepper.pos);
  EXPECT_GT(u, 0.5) << "slightly heavy of the neutral guess";
  EXPECT_LT(u, 0.6);
  EXPECT_GT(pool.top_m, 1.0) << "it did not rise";
}

TEST_F(FloatSafetyTest, AResetUnderWaterWithoutATofReadingBlocksMotion) {
  goAndDiveTo(1.0);
  const int64_t piston = rig.stepper.physical();
  rig.range.valid = false;
  resetEspa();
  ASSERT_TRUE(rig.runUntil([&] { return rig.lastHeartbeat() != nullptr; }, 10000));
  EXPECT_EQ(countContaining("syringe position unknown: motion blocked"), 1);
  EXPECT_EQ(countContaining("SIG safe_action action=motion_blocked cause=boot_under_water moved=0"), 1);
  rig.run(5000);
  EXPECT_EQ(rig.stepper.physical(), piston);
}

TEST_F(FloatSafetyTest, AStuckBar02SinksSlowlyAndControlResumesWhenItRecovers) {
  // Stuck on the way up: a controller that trusted the frozen (deep) reading would keep rising blind.
  goAndDiveTo(1.0);
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("hold_deep:held") > 0; }, 300000));
  const double deep = pool.top_m;
  ASSERT_TRUE(rig.runUntil([&] { return pool.top_m < deep - 0.3; }, 60000))
      << "never rose toward the shallow hold";
  rig.pressure.stuck = true;
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("bar02_stuck") > 0; }, 10000));
  // Blind: the syringe goes to the slow-sink position (learned neutral + 0.05). The stroke takes
  // seconds to turn the float, then it sinks; one that trusted the frozen, deep reading would have
  // risen on into the ice.
  double shallowest = pool.top_m;
  for (int i = 0; i < 300; ++i) {
    rig.run(50);
    shallowest = std::min(shallowest, pool.top_m);
  }
  EXPECT_GT(shallowest, 0.2) << "rose close to the ice";
  const double turned = pool.top_m;
  rig.run(2000);
  EXPECT_GT(pool.top_m, turned) << "still sinking";
  EXPECT_GT(pool.top_m, shallowest + 0.1);
  EXPECT_EQ(logRows("fault:bar02_stuck:slow_sink"), 1);
  EXPECT_EQ(countContaining("SIG safe_action action=slow_sink cause=bar02_stuck u="), 1);
  rig.pressure.stuck = false;
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("Bar02 healthy again") > 0; }, 10000));
  EXPECT_EQ(logRows("fault_cleared:bar02"), 1);
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("mission complete") > 0; }, 20 * 60 * 1000));
}

TEST_F(FloatSafetyTest, ABar02LostForLongEndsTheMissionInASafePark) {
  goAndDiveTo(1.0);
  rig.pressure.valid = false;
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("mission parked") > 0; }, 60000));
  EXPECT_EQ(logRows("fault:bar02_invalid:slow_sink"), 1);
  EXPECT_EQ(logRows("safe_park:bar02_invalid"), 1);
  rig.run(5000);
  EXPECT_GT(config::motorPosToU(rig.stepper.pos), 0.5) << "parked heavy, never emptied to rise";
  EXPECT_TRUE(rig.app != nullptr);
  // Idle again: a command is accepted once the radio reaches it.
  ASSERT_NE(rig.lastHeartbeat(), nullptr);
}

TEST_F(FloatSafetyTest, ALowBatteryMidMissionParksButAMotorSagDoesNot) {
  goAndDiveTo(1.0);
  const uint16_t normal = rig.battery.mv;
  rig.battery.mv = 11500;  // 20 s of sag: no action
  rig.run(20000);
  rig.battery.mv = normal;
  rig.run(2000);
  EXPECT_EQ(countContaining("battery low"), 0);
  rig.battery.mv = 11500;
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("mission parked") > 0; }, 40000));
  EXPECT_EQ(countContaining("battery low: 11500 mV"), 1);
  EXPECT_EQ(logRows("safe_park:low_battery_11500mv"), 1);
  EXPECT_EQ(countContaining("SIG safe_action action=park cause=low_battery_11500mv u="), 1);
}

TEST_F(FloatSafetyTest, ATofDropoutIsLoggedAndTheMissionGoesOn) {
  goAndDiveTo(0.5);
  rig.range.valid = false;
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("TOF lost") > 0; }, 120000));
  EXPECT_EQ(logRows("fault:tof_lost:guard_blind"), 1);
  rig.range.valid = true;
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("TOF back") > 0; }, 60000));
  ASSERT_TRUE(rig.runUntil([&] { return countContaining("mission complete") > 0; }, 20 * 60 * 1000));
}

// The watch on its own: the timings docs/reliability.md documents.
espa::DepthReading sample(uint32_t at_ms, float kpa, bool valid = true) {
  espa::DepthReading d;
  d.valid = valid;
  d.pressure_kpa = kpa;
  d.at_ms = at_ms;
  return d;
}

TEST(SensorWatchTest, TheSameValueForOneSecondIsStuckAndFiveHealthySecondsClearIt) {
  espa::SensorWatch w;
  uint32_t t = 0;
  for (; t < 900; t += 50) EXPECT_FALSE(w.update(t, sample(t, 110.0f), 0, 12500).depth_lost);
  bool lost = false;
  for (; t < 1200; t += 50) lost |= w.update(t, sample(t, 110.0f), 0, 12500).depth_lost;
  EXPECT_TRUE(lost);
  EXPECT_STREQ(w.depthFault(), "bar02_stuck");
  bool back = false;
  const uint32_t healthy_from = t;
  for (; t < healthy_from + 4900; t += 50)
    back |= w.update(t, sample(t, 110.0f + t * 1e-4f), 0, 12500).depth_back;
  EXPECT_FALSE(back);
  for (; t < healthy_from + 5200; t += 50)
    back |= w.update(t, sample(t, 110.0f + t * 1e-4f), 0, 12500).depth_back;
  EXPECT_TRUE(back);
  EXPECT_TRUE(w.depthTrusted());
}

TEST(SensorWatchTest, FailedReadsForOneSecondAreInvalidAndTwentyTofMissesAreADropout) {
  espa::SensorWatch w;
  EXPECT_FALSE(w.update(0, sample(0, 101.3f, false), 0, 12500).depth_lost);
  EXPECT_FALSE(w.update(950, sample(950, 101.3f, false), 19, 12500).depth_lost);
  const espa::SensorEvents ev = w.update(1000, sample(1000, 101.3f, false), 20, 12500);
  EXPECT_TRUE(ev.depth_lost);
  EXPECT_STREQ(w.depthFault(), "bar02_invalid");
  EXPECT_TRUE(ev.tof_lost);
  EXPECT_TRUE(w.update(1050, sample(1050, 101.3f, false), 0, 12500).tof_back);
}

}  // namespace
}  // namespace fs
