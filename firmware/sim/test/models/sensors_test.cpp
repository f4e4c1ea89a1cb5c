// Bar02: baseline, noise, quantisation, latency, stuck fault; battery sag.
#include "sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fs::sim {
namespace {

TEST(Bar02, ReadsAtmosphereAtTheSurfaceAndDepthBelow) {
  SimParams p;
  p.pressure.noise_mbar = 0.0;
  SimBar02 bar(p, Rng(1, 1));
  float mbar = 0, temp = 0;
  EXPECT_FALSE(bar.read(mbar, temp));  // first conversion not finished
  for (double t = 0; t < 0.2; t += 1e-3) bar.advance(t, -0.05, 25.0);
  ASSERT_TRUE(bar.read(mbar, temp));
  EXPECT_NEAR(mbar, 1013.25, 0.006);  // port out of the water
  for (double t = 0.2; t < 0.4; t += 1e-3) bar.advance(t, 1.0, 25.0);
  ASSERT_TRUE(bar.read(mbar, temp));
  // fresh water 25 C: 1 mbar = 1.022 cm (docs/physics.md §2.8); port 2 cm below the top
  EXPECT_NEAR(mbar - 1013.25, 102.0 / 1.022, 0.1);
  EXPECT_FLOAT_EQ(temp, 25.0f);
}

TEST(Bar02, NoiseAndQuantisation) {
  SimParams p;
  SimBar02 bar(p, Rng(3, 1));
  double sum = 0, sq = 0;
  int n = 0;
  float last = -1.0f;
  for (double t = 0; t < 100.0; t += 1e-3) {
    bar.advance(t, 1.0, 25.0);
    float mbar, temp;
    if (!bar.read(mbar, temp) || mbar == last) continue;
    last = mbar;
    const double hundredths = mbar * 100.0;
    EXPECT_NEAR(hundredths, std::round(hundredths), 0.02);  // 0.01 mbar steps
    sum += mbar;
    sq += mbar * mbar;
    ++n;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sq / n - mean * mean);
  EXPECT_GT(n, 1500);  // 20 Hz over 100 s (repeats of the same value skipped)
  EXPECT_NEAR(mean, bar.truePressureMbar(1.0), 0.02);
  EXPECT_NEAR(sd, 0.15, 0.02);
}

TEST(Bar02, ConversionLatencyDelaysADepthStep) {
  SimParams p;
  p.pressure.noise_mbar = 0.0;
  p.pressure.latency_s = 0.04;
  SimBar02 bar(p, Rng(1, 1));
  double t = 0.0;
  for (; t < 1.0; t += 1e-3) bar.advance(t, 1.0, 25.0);
  const double step_at = t;
  float mbar = 0, temp = 0;
  double seen_at = -1.0;
  for (; t < 2.0; t += 1e-3) {
    bar.advance(t, 2.0, 25.0);
    bar.read(mbar, temp);
    if (seen_at < 0 && mbar > bar.truePressureMbar(1.5)) seen_at = t;
  }
  ASSERT_GT(seen_at, 0.0);
  EXPECT_GE(seen_at - step_at, 0.04 - 1e-6);
  EXPECT_LE(seen_at - step_at, 0.04 + 1.0 / 20.0 + 2e-3);
}

TEST(Bar02, StuckSensorKeepsReturningTheFrozenValue) {
  SimParams p;
  SimBar02 bar(p, Rng(1, 1));
  for (double t = 0; t < 1.0; t += 1e-3) bar.advance(t, 1.0, 25.0);
  float frozen, temp, now;
  ASSERT_TRUE(bar.read(frozen, temp));
  bar.setStuck(true);
  for (double t = 1.0; t < 3.0; t += 1e-3) bar.advance(t, 2.0, 25.0);
  ASSERT_TRUE(bar.read(now, temp));
  EXPECT_EQ(now, frozen);
  EXPECT_EQ(bar.stuckReads(), 1u);
  bar.setStuck(false);
  for (double t = 3.0; t < 3.2; t += 1e-3) bar.advance(t, 2.0, 25.0);
  ASSERT_TRUE(bar.read(now, temp));
  EXPECT_GT(now, frozen + 90.0f);
}

TEST(Battery, SagsUnderTheFloatsLoadWithTimeAndByFault) {
  BatteryParams bp;
  bp.noise_mv = 0.0;
  const PowerParams pp;
  SimBattery bat(bp, PowerModel(pp, ActuatorParams{}), 0.0, Rng(1, 1));
  PowerState idle_load, holding;
  holding.outputs_enabled = true;
  uint16_t idle = 0, loaded = 0, later = 0, sagged = 0;
  bat.update(0.0, idle_load);
  bat.readMillivolts(idle);
  const double idle_a = bat.trueAmps();
  bat.update(0.0, holding);
  bat.readMillivolts(loaded);
  EXPECT_NEAR(idle - loaded, 1000.0 * (bat.trueAmps() - idle_a) * bp.internal_ohm, 1.0);
  EXPECT_GT(bat.trueAmps(), idle_a + 0.1) << "the coils draw far more than the boards";
  bat.update(3600.0, idle_load);
  bat.readMillivolts(later);
  EXPECT_NEAR(idle - later, 1000.0 * bp.drain_v_per_h, 1.0);
  bat.setExtraSagV(1.5);
  bat.update(3600.0, idle_load);
  bat.readMillivolts(sagged);
  EXPECT_NEAR(later - sagged, 1500.0, 1.0);
}

TEST(Battery, ReadsTheModelsCurrentToTheInaLsb) {
  BatteryParams bp;
  PowerParams pp;
  SimBattery bat(bp, PowerModel(pp, ActuatorParams{}), 0.0, Rng(1, 1));
  bat.update(0.0, PowerState{});
  float ma = 0.0f;
  ASSERT_TRUE(bat.readMilliamps(ma));
  EXPECT_NEAR(ma, 1000.0 * (pp.boards_a + pp.driver_quiescent_a), 0.05);
}

}  // namespace
}  // namespace fs::sim
