// Stepper trapezoid, hard stops, missed steps (believed vs true), TOF from the piston.
#include "sim/actuator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fs::sim {
namespace {

double runUntilStopped(SimStepper& s, double limit_s = 60.0) {
  double t = 0.0;
  while (s.isRunning() && t < limit_s) {
    s.advance(1e-3);
    t += 1e-3;
  }
  return t;
}

ActuatorParams homeStart() {
  ActuatorParams p;
  p.initial_position_mm = 0.0;
  return p;
}

TEST(Stepper, FullStrokeTakesTheTrapezoidTime) {
  SimStepper s(homeStart(), Rng(1, 1));
  s.setSpeedHz(1500);
  s.setAcceleration(6000);
  s.moveTo(config::MOTOR_MAX_STEPS);
  const double t = runUntilStopped(s);
  // distance / v_max + v_max / a (ramp up and down): 15.66 + 0.25 s (docs/physics.md §2.7)
  EXPECT_NEAR(t, config::MOTOR_MAX_STEPS / 1500.0 + 0.25, 0.02);
  EXPECT_EQ(s.position(), config::MOTOR_MAX_STEPS);
  EXPECT_NEAR(s.truePositionMm(), config::MOTOR_MAX_STEPS / config::STEPS_PER_MM, 1e-9);
  EXPECT_NEAR(s.trueU(), 1.0, 1e-3);
}

TEST(Stepper, RespectsSpeedLimitAndRetargets) {
  SimStepper s(homeStart(), Rng(1, 1));
  s.setSpeedHz(1000);
  s.setAcceleration(4000);
  s.moveTo(20000);
  double peak = 0.0;
  for (int i = 0; i < 3000; ++i) {
    s.advance(1e-3);
    peak = std::max(peak, std::fabs(s.velocityHz()));
  }
  EXPECT_LE(peak, 1000.0);
  s.moveTo(1000);  // reverse mid-move: brake, come back
  runUntilStopped(s);
  EXPECT_EQ(s.position(), 1000);
  EXPECT_EQ(s.missedSteps(), 0);
}

TEST(Stepper, InjectedLossesSeparateBelievedFromTrue) {
  SimStepper s(homeStart(), Rng(1, 1));
  s.loseSteps(500);
  s.moveTo(10000);
  runUntilStopped(s);
  EXPECT_EQ(s.position(), 10000);
  EXPECT_EQ(s.injectedLosses(), 500);
  EXPECT_NEAR(s.truePositionMm() * config::STEPS_PER_MM, 9500.0, 0.5);
}

TEST(Stepper, HardStopBlocksTheTruePiston) {
  ActuatorParams p = homeStart();
  SimStepper s(p, Rng(1, 1));
  s.moveTo(config::MOTOR_MAX_STEPS + 2000);
  runUntilStopped(s);
  EXPECT_GT(s.blockedSteps(), 0);
  EXPECT_NEAR(s.truePositionMm(), p.front_stop_mm, 0.01);
}

TEST(Stepper, DisabledDriverDoesNotMoveThePiston) {
  SimStepper s(homeStart(), Rng(1, 1));
  s.disableOutputs();
  s.moveTo(300);
  runUntilStopped(s);
  EXPECT_EQ(s.position(), 300);
  EXPECT_EQ(s.truePositionMm(), 0.0);
  EXPECT_EQ(s.missedSteps(), 300);
}

TEST(Stepper, OverspeedLosesSteps) {
  ActuatorParams p = homeStart();
  p.max_speed_hz = 1000.0;
  SimStepper s(p, Rng(1, 1));
  s.setSpeedHz(1500);
  s.moveTo(6000);
  runUntilStopped(s);
  EXPECT_GT(s.missedSteps(), 3000);
}

TEST(Tof, ReadsThePistonDistanceWithNoiseAndDropouts) {
  ActuatorParams p = homeStart();
  SimStepper s(p, Rng(1, 1));
  SimTof tof(p, s, Rng(1, 2));
  uint16_t mm = 0;
  EXPECT_FALSE(tof.readMm(mm));  // no frame yet
  tof.advance(0.0);
  ASSERT_TRUE(tof.readMm(mm));
  EXPECT_NEAR(mm, config::TOF_HOMING_THRESHOLD, 4);
  s.moveTo(config::MOTOR_MAX_STEPS);
  runUntilStopped(s);
  tof.advance(1.0);
  ASSERT_TRUE(tof.readMm(mm));
  EXPECT_NEAR(mm, config::TOF_SAFE_RANGE_MIN_MM, 4);  // full extension (spec: ~40 mm)

  p.tof_dropout_probability = 1.0;
  SimTof blind(p, s, Rng(1, 3));
  blind.advance(0.0);
  EXPECT_FALSE(blind.readMm(mm));
}

}  // namespace
}  // namespace fs::sim
