// The ground-truth judge on synthetic trajectories: holds in order, their error statistics, and
// surface breaches.
#include "sim/judge.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fs::sim {
namespace {

constexpr double kL = config::FLOAT_LENGTH_M;

// Feeds a piecewise-linear top-depth trajectory sampled at 10 Hz; returns the end time.
double fly(MissionJudge& j, double t, double from_top, double to_top, double seconds, double wobble = 0.0) {
  for (double s = 0.0; s < seconds; s += 0.1, t += 0.1) {
    const double top = from_top + (to_top - from_top) * s / seconds + wobble * std::sin(s);
    j.sample(t, top, top + kL);
  }
  return t;
}

TEST(Judge, FindsBothHoldsOfTwoProfilesWithTheirErrors) {
  MissionJudge j;
  double t = 0.0;
  t = fly(j, t, 0.0, 0.1, 5.0);  // at the surface before the dive: no profile yet
  EXPECT_FALSE(j.started());
  for (int p = 0; p < 2; ++p) {
    t = fly(j, t, 0.1, 2.5 - kL + 0.05, 20.0);              // descend to bottom 2.55 m
    t = fly(j, t, 2.5 - kL + 0.05, 2.5 - kL + 0.05, 40.0);  // hold 5 cm deep
    t = fly(j, t, 2.5 - kL + 0.05, 0.38, 20.0);             // ascend to top 0.38 m
    t = fly(j, t, 0.38, 0.38, 40.0, 0.01);                  // hold with 1 cm wobble
  }
  ASSERT_TRUE(j.complete());
  ASSERT_EQ(j.holds().size(), 4u);
  const HoldResult& deep = j.holds()[0];
  EXPECT_EQ(deep.kind, "deep");
  EXPECT_EQ(deep.profile, 1);
  EXPECT_NEAR(deep.end_s - deep.start_s, 30.0, 0.11);
  // The window opens when the bottom enters the band (2.17 m) on the way down: 4.1 s of ramp from
  // -0.33 to +0.05 m, then 25.9 s at +0.05 m -> mean (4.1 * -0.14 + 25.9 * 0.05) / 30 = 0.024 m.
  EXPECT_NEAR(deep.mean_err_m, 0.024, 0.003);
  EXPECT_NEAR(deep.max_err_m, 0.33, 0.01);
  const HoldResult& shallow = j.holds()[3];
  EXPECT_EQ(shallow.kind, "shallow");
  EXPECT_EQ(shallow.profile, 2);
  EXPECT_DOUBLE_EQ(shallow.target_m, 0.40);
  ASSERT_EQ(j.profiles().size(), 2u);
  EXPECT_FALSE(j.profiles()[0].surface_breach);
  EXPECT_TRUE(j.profiles()[1].deep_hold && j.profiles()[1].shallow_hold);
}

TEST(Judge, HoldStatisticsOfASteadyOffset) {
  JudgeRules rules;
  rules.profiles = 1;
  MissionJudge j(rules);
  double t = fly(j, 0.0, 0.6, 0.6, 1.0);                // dive start
  t = fly(j, t, 2.5 - kL - 0.1, 2.5 - kL - 0.1, 31.0);  // jump straight to 10 cm shallow of target, hold
  ASSERT_EQ(j.holds().size(), 1u);
  EXPECT_NEAR(j.holds()[0].mean_err_m, -0.1, 1e-9);
  EXPECT_NEAR(j.holds()[0].rms_err_m, 0.1, 1e-9);
  EXPECT_NEAR(j.holds()[0].max_err_m, 0.1, 1e-9);
  EXPECT_EQ(j.holds()[0].samples, 301);
}

TEST(Judge, LeavingTheBandRestartsTheHoldAndBreakingTheSurfaceIsABreach) {
  JudgeRules rules;
  rules.profiles = 1;
  MissionJudge j(rules);
  double t = fly(j, 0.0, 1.9, 1.9, 20.0);  // in band 20 s
  t = fly(j, t, 1.0, 1.0, 1.0);            // out
  t = fly(j, t, 1.9, 1.9, 20.0);           // in band 20 s again: still no hold
  EXPECT_TRUE(j.holds().empty());
  t = fly(j, t, 1.9, 1.9, 11.0);
  ASSERT_EQ(j.holds().size(), 1u);
  t = fly(j, t, 1.9, -0.01, 10.0);  // shoots through the shallow band to the surface
  ASSERT_EQ(j.profiles().size(), 1u);
  EXPECT_TRUE(j.profiles()[0].surface_breach);
  EXPECT_LE(j.profiles()[0].min_top_m, 0.0);
}

}  // namespace
}  // namespace fs::sim
