// Two-phase TOF homing and the TOF safe-range guard with confirmation samples.
#include "motion/motion.h"

#include <gtest/gtest.h>

#include "config.h"
#include "support/fakes.h"

namespace fs::espa {
namespace {

class MotionTest : public ::testing::Test {
 protected:
  test::FakeStepper stepper;
  test::FakeRange range{stepper};
  Motion motion{stepper, range};
  uint32_t now = 0;

  void SetUp() override {
    stepper.offset = 8000;  // physically 11.9 mm extended; the firmware does not know it yet
    motion.begin();
  }
  GuardEvent step(uint32_t ms = 10) {
    now += ms;
    stepper.advance(ms);
    return motion.tick(now);
  }
  HomingStatus home(uint32_t max_ms = 60000) {
    motion.startHoming(now);
    for (uint32_t t = 0; t < max_ms && motion.homingStatus() == HomingStatus::Running; t += 10) step();
    return motion.homingStatus();
  }
};

TEST_F(MotionTest, HomingFindsTheReleasePointAndCallsItZero) {
  EXPECT_FALSE(motion.homed());
  ASSERT_EQ(home(), HomingStatus::Done) << motion.homingDetail();
  EXPECT_TRUE(motion.homed());
  EXPECT_STREQ(motion.homingDetail(), "complete pos=0");
  EXPECT_EQ(stepper.position(), 0);
  EXPECT_FALSE(stepper.outputs);
  // Zero is where the TOF first read above 75 mm: at most ~1 mm from the physical back stop.
  const double x_mm = stepper.physical() / config::STEPS_PER_MM;
  EXPECT_GT(x_mm, -0.3);
  EXPECT_LT(x_mm, 1.2);
  EXPECT_TRUE(motion.motionAllowed());
}

TEST_F(MotionTest, HomingFromFullyRetractedStillApproachesFirst) {
  stepper.offset = 0;
  ASSERT_EQ(home(), HomingStatus::Done);
  EXPECT_LT(stepper.physical() / config::STEPS_PER_MM, 1.2);
}

TEST_F(MotionTest, HomingWithoutATofReadingFailsAndLatches) {
  range.valid = false;
  EXPECT_EQ(home(), HomingStatus::Failed);
  EXPECT_FALSE(motion.homed());
  EXPECT_TRUE(motion.latched());
  EXPECT_STREQ(motion.latchReason(), "homing phase1_timeout");
  EXPECT_FALSE(motion.moveToU(0.5f));
}

TEST_F(MotionTest, HomingFailsWhenPhaseTwoNeverSeesTheThreshold) {
  motion.startHoming(now);
  for (int i = 0; i < 4000 && motion.homingStatus() == HomingStatus::Running; ++i) {
    // Always "close": phase 1 succeeds, phase 2 never reads above 75 mm.
    range.override_mm = 45;
    step();
  }
  EXPECT_EQ(motion.homingStatus(), HomingStatus::Failed);
  const std::string detail = motion.homingDetail();
  EXPECT_TRUE(detail == "phase2_timeout" || detail == "phase2_no_release") << detail;
}

TEST_F(MotionTest, StopAbortsHoming) {
  motion.startHoming(now);
  for (int i = 0; i < 50; ++i) step();
  motion.emergencyStop("remote stop");
  EXPECT_EQ(motion.homingStatus(), HomingStatus::Failed);
  EXPECT_FALSE(motion.homed());
  EXPECT_FALSE(stepper.isRunning());
  EXPECT_STREQ(motion.latchReason(), "remote stop");
}

TEST_F(MotionTest, TooCloseStopsCleanlyAfterThreeSamplesAndBlocksExtension) {
  ASSERT_EQ(home(), HomingStatus::Done);
  ASSERT_TRUE(motion.moveToU(0.5f));
  for (int i = 0; i < 300; ++i) step();  // 3 s: about u = 0.19
  range.override_mm = 39;
  EXPECT_EQ(step(50), GuardEvent::None);
  EXPECT_EQ(step(50), GuardEvent::None);
  EXPECT_EQ(step(50), GuardEvent::TooClose);
  EXPECT_FALSE(stepper.isRunning());
  EXPECT_FALSE(motion.latched()) << "the extension limit is not an emergency";
  const int32_t limit = stepper.position();
  range.override_mm = -1;
  ASSERT_TRUE(motion.moveToU(1.0f));
  EXPECT_EQ(stepper.target, limit) << "deeper targets are clamped to the limit";
  ASSERT_TRUE(motion.moveToU(0.1f));
  EXPECT_EQ(stepper.target, config::uToMotorPos(0.1f)) << "retreating targets are fine";
}

TEST_F(MotionTest, TooFarIsAnEmergency) {
  ASSERT_EQ(home(), HomingStatus::Done);
  ASSERT_TRUE(motion.moveToU(0.5f));
  range.override_mm = 90;
  step(50);
  step(50);
  EXPECT_EQ(step(50), GuardEvent::TooFar);
  EXPECT_TRUE(motion.latched());
  EXPECT_FALSE(stepper.outputs);
  EXPECT_FALSE(motion.moveToU(0.2f));
}

TEST_F(MotionTest, InvalidAndInRangeSamplesInterruptTheConfirmation) {
  ASSERT_EQ(home(), HomingStatus::Done);
  ASSERT_TRUE(motion.moveToU(0.9f));
  range.override_mm = 90;
  step(50);
  step(50);
  range.valid = false;  // invalid samples neither count nor reset
  step(50);
  step(50);
  range.valid = true;
  range.override_mm = 60;  // an in-range sample resets
  step(50);
  range.override_mm = 90;
  EXPECT_EQ(step(50), GuardEvent::None);
  EXPECT_EQ(step(50), GuardEvent::None);
  EXPECT_EQ(step(50), GuardEvent::TooFar);
}

TEST_F(MotionTest, UMapsToTheSeedPositions) {
  ASSERT_EQ(home(), HomingStatus::Done);
  ASSERT_TRUE(motion.moveToU(1.0f));
  for (int i = 0; i < 3000 && stepper.isRunning(); ++i) step();
  EXPECT_EQ(stepper.position(), config::uToMotorPos(1.0f));
  EXPECT_NEAR(motion.uActual(), 1.0f, 1e-4);
  // At full extension the TOF reads about TOF_SAFE_RANGE_MIN_MM (40 mm) but stays inside the range.
  EXPECT_FALSE(motion.latched());
}

}  // namespace
}  // namespace fs::espa
