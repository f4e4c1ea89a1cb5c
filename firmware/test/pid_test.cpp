// The seed depth PID behind DepthController: signs, saturation, derivative on the measurement with
// its low-pass, anti-windup against the real limits, invalid samples.
#include "control/pid.h"

#include <gtest/gtest.h>

#include "config.h"

namespace fs::control {
namespace {

ControlInput at(float t, float depth, float target, bool valid = true) {
  return ControlInput{t, depth, valid, target, 0};
}

PidParams gains(float kp, float ki, float kd) {
  PidParams p = defaultPidParams();
  p.kp = kp;
  p.ki = ki;
  p.kd = kd;
  p.u_neutral = 0.3f;
  return p;
}

TEST(Pid, DefaultsAreTheSeedsAndItIsADepthController) {
  const PidParams p = defaultPidParams();
  EXPECT_FLOAT_EQ(p.kp, 0.17f);
  EXPECT_FLOAT_EQ(p.ki, 0.0f);
  EXPECT_FLOAT_EQ(p.kd, 0.13f);
  EXPECT_FLOAT_EQ(p.alpha_d, 0.25f);
  EXPECT_EQ(p.period_ms, 50);
  PidController pid(p);
  DepthController& c = pid;
  EXPECT_STREQ(c.name(), "pid");
}

TEST(Pid, TooShallowSinksTooDeepFloats) {
  PidController pid(gains(0.5f, 0, 0));
  pid.reset(at(0, 1.0f, 2.5f));
  EXPECT_NEAR(pid.update(at(0.05f, 2.0f, 2.5f)), 0.3f + 0.25f, 1e-5);  // too shallow -> more u
  EXPECT_NEAR(pid.update(at(0.10f, 2.8f, 2.5f)), 0.3f - 0.15f, 1e-5);  // too deep -> less u
  EXPECT_FLOAT_EQ(pid.update(at(0.15f, 0.0f, 2.5f)), 1.0f);            // saturates at 1
  EXPECT_FLOAT_EQ(pid.update(at(0.20f, 5.0f, 2.5f)), 0.0f);            // and at 0
}

TEST(Pid, DerivativeActsOnTheMeasurementThroughTheLowPass) {
  PidParams p = gains(0, 0, 1.0f);
  p.alpha_d = 0.5f;
  PidController pid(p);
  pid.reset(at(0, 2.0f, 2.0f));
  EXPECT_FLOAT_EQ(pid.update(at(0.0f, 2.0f, 2.0f)), 0.3f);  // first call: no rate yet
  // A target step does not kick the output (no derivative of the error).
  EXPECT_FLOAT_EQ(pid.update(at(0.1f, 2.0f, 2.5f)), 0.3f);
  // Sinking at 0.1 m/s: raw rate 0.1, filtered 0.05 then 0.075 -> u falls to brake.
  EXPECT_NEAR(pid.update(at(0.2f, 2.01f, 2.0f)), 0.3f - 0.05f, 1e-4);
  EXPECT_NEAR(pid.update(at(0.3f, 2.02f, 2.0f)), 0.3f - 0.075f, 1e-4);
  EXPECT_NEAR(pid.filteredRate(), 0.075f, 1e-4);
}

TEST(Pid, AntiWindupUsesTheRealLimits) {
  PidParams p = gains(0.1f, 0.2f, 0);
  p.u_min = 0.2f;
  p.u_max = 0.6f;
  PidController pid(p);
  pid.reset(at(0, 0.5f, 2.5f));
  float t = 0;
  for (int i = 0; i < 200; ++i) pid.update(at(t += 0.05f, 0.5f, 2.5f));  // error +2 m: u_raw far above 0.6
  EXPECT_FLOAT_EQ(pid.update(at(t += 0.05f, 0.5f, 2.5f)), 0.6f);
  // The integrator stopped once the output saturated at 0.6 (not at 1.0): it cannot wind up.
  EXPECT_LT(pid.integral(), 1.0f);
  // So the output leaves the limit as soon as the float overshoots.
  EXPECT_LT(pid.update(at(t += 0.05f, 2.7f, 2.5f)), 0.6f);
}

TEST(Pid, IntegralIsClampedToItsLimit) {
  PidParams p = gains(0, 0.01f, 0);
  p.integral_limit = 1.0f;
  PidController pid(p);
  pid.reset(at(0, 2.4f, 2.5f));
  float t = 0;
  for (int i = 0; i < 1000; ++i) pid.update(at(t += 0.05f, 2.4f, 2.5f));  // +0.1 m for 50 s = 5 m*s
  EXPECT_FLOAT_EQ(pid.integral(), 1.0f);
}

TEST(Pid, AnInvalidSampleHoldsTheOutputAndFreezesTheState) {
  PidController pid(gains(0.5f, 0.1f, 0.5f));
  pid.reset(at(0, 2.0f, 2.5f));
  const float u = pid.update(at(0.05f, 2.0f, 2.5f));
  const float i = pid.integral();
  EXPECT_FLOAT_EQ(pid.update(at(0.10f, 0.0f, 2.5f, false)), u);
  EXPECT_FLOAT_EQ(pid.integral(), i);
}

TEST(Pid, ImplausibleTimeStepsUseTheNominalPeriod) {
  PidController pid(gains(0, 1.0f, 0));
  pid.reset(at(0, 2.0f, 2.5f));
  pid.update(at(10.0f, 2.0f, 2.5f));  // first call: nominal dt
  pid.update(at(5.0f, 2.0f, 2.5f));   // time went backwards: nominal dt
  pid.update(at(50.0f, 2.0f, 2.5f));  // 45 s gap: nominal dt
  EXPECT_NEAR(pid.integral(), 3 * 0.5f * 0.05f, 1e-5);
}

TEST(Pid, RuntimeGainsAndExtParameters) {
  PidController pid(defaultPidParams());
  pid.setGains(1.0f, 0.05f, 2.0f);
  pid.setExt(100, 0.5f);
  EXPECT_FLOAT_EQ(pid.params().kp, 1.0f);
  EXPECT_FLOAT_EQ(pid.params().ki, 0.05f);
  EXPECT_FLOAT_EQ(pid.params().kd, 2.0f);
  EXPECT_EQ(pid.params().period_ms, 100);
  EXPECT_FLOAT_EQ(pid.params().alpha_d, 0.5f);
}

TEST(Pid, UMapsToMotorPositionsHonouringTheLogicalDirection) {
  EXPECT_EQ(config::uToMotorPos(0.0f),
            config::MOTOR_ENDSTOP_MARGIN * (config::MOTOR_INVERT_LOGICAL ? -1 : 1));
  EXPECT_EQ(config::uToMotorPos(1.0f), (config::MOTOR_ENDSTOP_MARGIN + config::MOTOR_USABLE_STEPS) *
                                           (config::MOTOR_INVERT_LOGICAL ? -1 : 1));
  EXPECT_EQ(config::uToMotorPos(2.0f), config::uToMotorPos(1.0f));
  EXPECT_NEAR(config::motorPosToU(config::uToMotorPos(0.37f)), 0.37f, 1e-4);
}

}  // namespace
}  // namespace fs::control
