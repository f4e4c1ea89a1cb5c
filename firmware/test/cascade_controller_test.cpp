// Behaviour of the cascade depth controller a mission relies on: slew-limited commands, slow-sink
// fail-safe on invalid depth, parameter validation with clear errors.
#include "control/cascade_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "control/failsafe.h"
#include "support/control_plant.h"

namespace {

using fs::control::CascadeController;
using fs::control::CascadeParams;
using fs::control::ControlInput;

TEST(CascadeController, CommandChangesNoFasterThanTheStepperStrokes) {
  CascadeController c;  // stroke_s 15.7
  ControlInput in{};
  in.depth_valid = true;
  in.depth_bottom_m = 0.62f;
  in.target_bottom_m = 2.5f;
  in.u_actual = 0.0f;
  c.reset(in);
  float last = 0.0f;
  for (int k = 1; k <= 40; ++k) {
    in.now_s = 0.05f * k;
    const float u = c.update(in);
    EXPECT_LE(std::fabs(u - last), 0.05f / 15.7f + 1e-5f);
    last = u;
    in.u_actual = u;
  }
  EXPECT_GT(last, 0.1f);  // heading down: more water
}

TEST(CascadeController, InvalidDepthMakesTheFloatSlightlyHeavyNeverEmpty) {
  fs::test::PlantParams p;
  p.seed = 5;
  p.neutral_u = 0.45;
  fs::test::ControlPlant plant(p, 1.5);
  plant.warmUpSensor();  // first pressure samples
  CascadeController c;
  const float target = 2.1f;
  c.reset(fs::test::firmwareInput(plant, target));
  while (plant.time() < 80.0) fs::test::controlTick(plant, c, target);
  ASSERT_FALSE(c.failsafe());
  ASSERT_EQ(c.failsafeEntries(), 0u);
  const float neutral = c.estimator().neutral();
  const double depth_before = plant.bottomDepth();

  plant.setSensorFailed(true);
  float u = 0.0f;
  while (plant.time() < 110.0) u = fs::test::controlTick(plant, c, target);
  EXPECT_TRUE(c.failsafe());
  EXPECT_EQ(c.failsafeEntries(), 1u);
  // The heavier of the learned (0.45) and the configured (0.5) neutral point, plus failsafe_heavy.
  EXPECT_NEAR(u, std::fmax(neutral, c.params().neutral_initial) + c.params().failsafe_heavy, 0.01f);
  EXPECT_NEAR(u, fs::control::failsafeSinkU(c.params(), c.estimator()), 1e-4f) << "the one rule";
  EXPECT_GT(plant.bottomDepth(), depth_before);  // sinking, not rising to the ice
  EXPECT_LT(plant.velocity(), 0.25);             // slowly

  plant.setSensorFailed(false);
  while (plant.time() < 111.0) fs::test::controlTick(plant, c, target);
  EXPECT_FALSE(c.failsafe());
}

TEST(Failsafe, SinksFromTheHeavierOfTheLearnedAndTheConfiguredNeutralPoint) {
  CascadeParams p;  // neutral_initial 0.5, failsafe_heavy 0.05
  fs::control::DepthEstimator e;
  EXPECT_FLOAT_EQ(fs::control::failsafeSinkU(p, e), 0.55f) << "no estimate yet: the configured one";
  e.initialise(1.0f);
  e.seedNeutral(0.40f, 0.03f);  // learned lighter: a drifting estimate must not let the float rise
  EXPECT_FLOAT_EQ(fs::control::failsafeSinkU(p, e), 0.55f);
  e.seedNeutral(0.70f, 0.03f);  // learned heavier: heavier still
  EXPECT_FLOAT_EQ(fs::control::failsafeSinkU(p, e), 0.75f);
  p.u_max = 0.6f;
  EXPECT_FLOAT_EQ(fs::control::failsafeSinkU(p, e), 0.6f) << "never beyond the travel";
}

TEST(CascadeController, RejectsOutOfRangeParametersWithTheValidRange) {
  CascadeController c;
  char err[128];
  ASSERT_FALSE(c.setParam("v_max_mps", 3.0f, err, sizeof err));
  EXPECT_NE(std::string(err).find("v_max_mps"), std::string::npos);
  EXPECT_NE(std::string(err).find("0.01..0.6"), std::string::npos);
  EXPECT_FLOAT_EQ(c.params().v_max_mps, CascadeParams{}.v_max_mps);  // unchanged

  ASSERT_FALSE(c.setParam("kp", 1.0f, err, sizeof err));
  EXPECT_NE(std::string(err).find("unknown"), std::string::npos);

  ASSERT_FALSE(c.setParam("lambda_per_s", NAN, err, sizeof err));

  CascadeParams bad;
  bad.u_min = 0.8f;
  bad.u_max = 0.2f;
  ASSERT_FALSE(c.setParams(bad, err, sizeof err));
  EXPECT_NE(std::string(err).find("u_min"), std::string::npos);

  EXPECT_TRUE(c.setParam("v_max_mps", 0.1f, err, sizeof err));
  EXPECT_FLOAT_EQ(c.params().v_max_mps, 0.1f);
}

TEST(CascadeController, EveryParameterIsListedByName) {
  std::size_t n = 0;
  const fs::control::CascadeParamSpec* specs = fs::control::cascadeParamSpecs(n);
  EXPECT_GE(n, 20u);
  const CascadeParams defaults;
  char err[128];
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(fs::control::findCascadeParam(specs[i].name), &specs[i]);
    const float v = defaults.*specs[i].field;
    EXPECT_TRUE(v >= specs[i].min && v <= specs[i].max) << specs[i].name << " default out of its own range";
  }
  EXPECT_TRUE(fs::control::validateCascadeParams(defaults, err, sizeof err)) << err;
}

}  // namespace

namespace {

// CASCADE_SET carries the name in a 15-character text slot: a longer name could never be set.
TEST(CascadeController, EveryParameterNameFitsTheCascadeSetCommand) {
  std::size_t count = 0;
  const fs::control::CascadeParamSpec* specs = fs::control::cascadeParamSpecs(count);
  ASSERT_GT(count, 0u);
  for (std::size_t i = 0; i < count; ++i) EXPECT_LE(std::strlen(specs[i].name), 15u) << specs[i].name;
}

}  // namespace
