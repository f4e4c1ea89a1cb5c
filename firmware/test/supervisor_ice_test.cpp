// The ice-ceiling supervisor keeps a deliberately mis-tuned controller off the ice.
#include <gtest/gtest.h>

#include "control/cascade_controller.h"
#include "control/pid.h"
#include "control/supervisor.h"
#include "support/control_plant.h"

namespace {

using fs::control::CascadeController;
using fs::control::CascadeParams;
using fs::test::ControlPlant;
using fs::test::PlantParams;

constexpr float kShallowBottom = 0.40f + 0.60f;  // 0.40 m top reference

// Far too fast and too stiff: 0.45 m/s cruise, braking from 0.3 m out, a hard inner loop.
CascadeParams misTuned(bool supervisor) {
  CascadeParams p;
  p.v_max_mps = 0.45f;
  p.lambda_per_s = 1.5f;
  p.kw_per_s = 2.0f;
  p.supervisor_enabled = supervisor ? 1.0f : 0.0f;
  return p;
}

struct Flight {
  uint32_t contacts;
  uint32_t interventions;
  double min_top;
};

Flight ascendFromTheDeepHold(bool supervisor, uint32_t seed) {
  PlantParams p;
  p.seed = seed;
  p.air0_m3 = 10e-6;  // trapped air: lighter the higher it gets
  p.neutral_u = 0.5;
  ControlPlant plant(p, 0.0);
  CascadeController c(misTuned(supervisor));
  c.reset(fs::test::firmwareInput(plant, 2.5f));
  // Dive (arms the ice) and settle at the deep target, then go for the shallow one.
  while (plant.time() < 90.0) fs::test::controlTick(plant, c, 2.5f);
  c.reset(fs::test::firmwareInput(plant, kShallowBottom));
  while (plant.time() < 200.0) fs::test::controlTick(plant, c, kShallowBottom);
  return {plant.iceContacts(), c.supervisor().interventions(), plant.minTopAfterArm()};
}

TEST(SupervisorIce, WithoutTheSupervisorTheMisTunedControllerHitsTheIce) {
  // Proves the scenario is dangerous, so the next test can fail.
  const Flight f = ascendFromTheDeepHold(false, 11);
  EXPECT_GT(f.contacts, 0u);
}

TEST(SupervisorIce, PreventsIceContactOfAMisTunedController) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const Flight f = ascendFromTheDeepHold(true, seed);
    EXPECT_EQ(f.contacts, 0u) << "seed " << seed;
    EXPECT_GT(f.min_top, 0.0) << "seed " << seed;
    EXPECT_GT(f.interventions, 0u) << "seed " << seed << ": the supervisor should have had to act";
  }
}

// The seed PID, even with its neutral point set right, is so badly damped that it rises through the
// shallow target into the ice (docs/physics.md §4); the supervisor alone in front of it stops that.
uint32_t seedPidAscentContacts(bool guarded) {
  PlantParams p;
  p.seed = 21;
  p.neutral_u = 0.5;
  ControlPlant plant(p, 1.9);  // top at 1.9 m: bottom at the 2.5 m deep target
  plant.warmUpSensor();
  fs::control::PidParams g = fs::control::defaultPidParams();
  g.u_neutral = static_cast<float>(plant.neutralU(1.9));
  fs::control::PidController pid(g);
  fs::control::SupervisedController supervised(pid);
  fs::control::DepthController& c = guarded ? static_cast<fs::control::DepthController&>(supervised) : pid;
  c.reset(fs::test::firmwareInput(plant, kShallowBottom));
  while (plant.time() < 120.0) fs::test::controlTick(plant, c, kShallowBottom);
  if (guarded) {
    EXPECT_GT(supervised.supervisor().interventions(), 0u);
  }
  return plant.iceContacts();
}

TEST(SupervisorIce, GuardsTheSeedPidToo) {
  EXPECT_GT(seedPidAscentContacts(false), 0u);
  EXPECT_EQ(seedPidAscentContacts(true), 0u);
}

TEST(SupervisorIce, PredictsALongerStopFromAFasterAscentAndALighterSyringe) {
  fs::control::IceCeilingSupervisor s;
  const float slow = s.predictClosestTop(1.0f, -0.05f, 0.5f, 0.5f);
  const float fast = s.predictClosestTop(1.0f, -0.15f, 0.5f, 0.5f);
  const float light = s.predictClosestTop(1.0f, -0.15f, 0.2f, 0.5f);
  EXPECT_LT(slow, 1.0f);
  EXPECT_LT(fast, slow);
  EXPECT_LT(light, fast);
  // Already heavy and sinking: nothing shallower than where it is.
  EXPECT_FLOAT_EQ(s.predictClosestTop(1.0f, 0.05f, 0.9f, 0.5f), 1.0f);
}

TEST(SupervisorIce, StaysQuietBeforeTheFirstDiveThenOverridesARushToTheIceOnce) {
  fs::control::IceCeilingSupervisor s;
  fs::control::ControlInput in{};
  in.depth_valid = true;
  in.u_actual = 0.0f;
  in.target_bottom_m = 2.5f;
  // Floating in the deployment hole with an empty syringe: not armed, command passes through.
  int k = 0;
  for (; k < 20; ++k) {
    in.now_s = 0.05f * k;
    in.depth_bottom_m = 0.60f;
    EXPECT_FLOAT_EQ(s.update(in, 0.3f), 0.3f);
  }
  EXPECT_FALSE(s.armed());
  EXPECT_EQ(s.interventions(), 0u);
  // Dived (top at 1.5 m), then rising at 0.15 m/s with the syringe nearly empty.
  in.u_actual = 0.1f;
  float depth = 2.1f;
  bool overridden = false;
  for (int i = 0; i < 200 && depth > 0.6f; ++i, ++k) {
    in.now_s = 0.05f * k;
    in.depth_bottom_m = depth;
    const float u = s.update(in, 0.1f);
    if (u == 1.0f) overridden = true;
    if (overridden) {
      EXPECT_FLOAT_EQ(u, 1.0f);  // latched until the float is going down again
    }
    depth -= i < 20 ? 0.0f : 0.15f * 0.05f;
  }
  EXPECT_TRUE(s.armed());
  EXPECT_TRUE(overridden);
  EXPECT_EQ(s.interventions(), 1u);
}

}  // namespace
