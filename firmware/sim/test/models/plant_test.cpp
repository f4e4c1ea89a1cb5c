// The plant against docs/physics.md's analytic values: terminal velocity, neutral point, Boyle, emergence,
// ice and floor contact.
#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fs::sim {
namespace {

constexpr double kG = 9.80665;

SimParams cleanParams() {  // no air, no compression, no drift: only the terms under test
  SimParams p;
  p.hull.air_volume_m3 = 0.0;
  p.hull.compression_m3_per_m = 0.0;
  p.pool.ice_enabled = false;
  p.pool.depth_m = 1000.0;
  return p;
}

double runToTerminal(Plant& plant, double u, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) plant.step(1e-3, u);
  return plant.velocityMS();
}

TEST(Plant, TerminalVelocityMatchesDragBalance) {
  const SimParams p = cleanParams();
  Plant plant(p, Rng(1, 1));
  plant.setState(1.0, 0.0);
  const double b = plant.neutralU(1.0);
  const double u = std::min(1.0, b + 0.5);  // half a stroke heavy
  const double v = runToTerminal(plant, u, 60.0);
  // v = sqrt(2 g dV / (Cd A)) with dV the volume deficit (docs/physics.md §1 item 2).
  const double dv = p.actuator.syringe_volume_m3 * (u - b);
  const double expected = std::sqrt(2.0 * kG * dv / (p.hydro.drag_coefficient * p.frontalArea()));
  EXPECT_NEAR(v, expected, 0.005 * expected);
  EXPECT_NEAR(v, 0.23, 0.01);  // docs/physics.md §7.1: terminal speed at half stroke
}

TEST(Plant, OneMillilitreOfErrorDriftsFiveCentimetresPerSecond) {
  const SimParams p = cleanParams();
  Plant plant(p, Rng(1, 1));
  plant.setState(20.0, 0.0);  // deep enough to reach terminal speed (time constant ~30 s) before the top
  const double u = plant.neutralU(20.0) - 1e-6 / p.actuator.syringe_volume_m3;  // 1 mL light: rises
  const double v = runToTerminal(plant, u, 150.0);
  EXPECT_NEAR(v, -0.0527, 0.002);
}

TEST(Plant, DefaultTrimIsNeutralAtHalfStrokeAtOnePointFiveMetres) {
  const SimParams p;  // docs/physics.md §3: m = 4.707 kg is neutral at u = 0.5 with the top at 1.5 m
  Plant plant(p, Rng(1, 1));
  EXPECT_NEAR(plant.neutralU(1.5), 0.5, 0.01);
  EXPECT_NEAR(plant.netDownForceN(1.5, plant.neutralU(1.5)), 0.0, 1e-9);
}

TEST(Plant, NeutralPointMovesWithHullCompressionAndTrappedAir) {
  const SimParams p;
  Plant plant(p, Rng(1, 1));
  // Between the top at 0.4 m and at 2.5 m: hull -0.3 mL/m x 2.1 m = 0.63 mL, 2 mL of air loses
  // 2 x (0.19 - 0.04) = 0.30 mL (docs/physics.md §2.2) -> about 0.93 mL = 0.024 of stroke, heavier deeper.
  const double db = plant.neutralU(0.4) - plant.neutralU(2.5);
  EXPECT_NEAR(db * p.actuator.syringe_volume_m3 * 1e6, 0.93, 0.05);
  EXPECT_GT(db, 0.0);
}

TEST(Plant, BoyleCompressesTrappedAir) {
  SimParams p;
  p.hull.air_volume_m3 = 10e-6;
  Plant plant(p, Rng(1, 1));
  const double rho = plant.density();
  const double patm = p.water.atmosphere_mbar * 100.0;
  EXPECT_NEAR(plant.airVolumeM3(2.5) / plant.airVolumeM3(0.0), patm / (patm + rho * kG * 2.5), 1e-12);
  EXPECT_NEAR((plant.airVolumeM3(0.0) - plant.airVolumeM3(2.5)) * 1e6, 1.94, 0.03);  // docs/physics.md §2.2
  EXPECT_NEAR((plant.airVolumeM3(0.0) - plant.airVolumeM3(0.4)) * 1e6, 0.37, 0.02);
  EXPECT_DOUBLE_EQ(plant.airVolumeM3(-0.1), plant.airVolumeM3(0.0));  // no suction above the surface
}

TEST(Plant, EmergenceRemovesWaterplaneAreaPerMillimetre) {
  const SimParams p = cleanParams();
  Plant plant(p, Rng(1, 1));
  const double per_mm = (plant.displacedVolumeM3(0.0, 0.5) - plant.displacedVolumeM3(-0.001, 0.5)) * 1e6;
  EXPECT_NEAR(per_mm, 7.85, 0.01);  // docs/physics.md §2.6
  EXPECT_DOUBLE_EQ(plant.emergedVolumeM3(0.2), 0.0);
  EXPECT_NEAR(plant.emergedVolumeM3(-1.0), p.frontalArea() * p.hull.length_m, 1e-15);  // fully out
}

TEST(Plant, FloatsWithTheTopJustAboveTheWaterAtEmptySyringes) {
  SimParams p;
  p.pool.ice_enabled = false;
  Plant plant(p, Rng(1, 1));
  plant.setState(0.3, 0.0);
  for (int i = 0; i < 200000; ++i) plant.step(1e-3, 0.0);
  // Static balance: emerged volume = buoyancy excess at the surface (about 2.5 mm, docs/physics.md §2.6).
  const double excess = plant.displacedVolumeM3(0.0, 0.0) - p.hull.mass_kg / plant.density();
  EXPECT_NEAR(-plant.topDepthM(), excess / p.frontalArea(), 2e-4);
  EXPECT_NEAR(-plant.topDepthM(), 0.0025, 0.0008);
  EXPECT_TRUE(plant.contacts().empty());
}

TEST(Plant, IceSheetContactIsLoggedWithItsForce) {
  SimParams p;
  Plant plant(p, Rng(1, 1));
  plant.allowIce();          // the mission has begun
  plant.setState(1.0, 0.0);  // below the arming depth: the sheet is over the float
  for (int i = 0; i < 120000; ++i) plant.step(1e-3, 0.0);
  ASSERT_TRUE(plant.iceArmed());
  ASSERT_FALSE(plant.contacts().empty());
  const ContactEvent& ev = plant.contacts().front();
  EXPECT_EQ(ev.surface, ContactSurface::Ice);
  EXPECT_GT(ev.start_s, 1.0);
  EXPECT_GT(ev.impact_speed_m_s, 0.05);
  // Resting against the ice: the sheet carries the whole buoyancy excess at the surface.
  const double static_force = -plant.netDownForceN(plant.topDepthM(), 0.0);
  EXPECT_NEAR(plant.iceForceN(), static_force, 0.01 * static_force);
  EXPECT_GE(ev.max_force_n, static_force);
  EXPECT_GT(plant.topDepthM(), -0.001);  // the top never got through the sheet
}

TEST(Plant, PoolFloorStopsASinkingFloat) {
  SimParams p;
  Plant plant(p, Rng(1, 1));
  plant.setState(2.0, 0.0);
  for (int i = 0; i < 60000; ++i) plant.step(1e-3, 1.0);
  ASSERT_FALSE(plant.contacts().empty());
  EXPECT_EQ(plant.contacts().back().surface, ContactSurface::Floor);
  EXPECT_NEAR(plant.bottomDepthM(), p.pool.depth_m, 0.005);
  EXPECT_NEAR(-plant.floorForceN(), plant.netDownForceN(plant.topDepthM(), 1.0), 0.01);
}

TEST(Plant, WarmHullDriftsTheNeutralPointTowardTheWater) {
  SimParams p;
  p.hull.initial_temperature_c = 30.0;  // float carried in warm air, water at 25 C
  Plant plant(p, Rng(1, 1));
  plant.setState(1.5, 0.0);
  const double b0 = plant.neutralU(1.5);
  // Warm hull = larger volume = more buoyant = needs more water in the syringes.
  const double expected =
      p.hull.thermal_alpha_per_k * p.hull.volume_full_m3 * 5.0 / p.actuator.syringe_volume_m3;
  EXPECT_NEAR(b0 - 0.5, expected, 0.01);
  for (int i = 0; i < 600000; ++i) plant.step(1e-3, b0);  // 600 s = 5 tau
  EXPECT_NEAR(plant.neutralU(1.5), 0.5 + (plant.hullTemperatureC() - 25.0) * expected / 5.0, 0.01);
  EXPECT_LT(plant.hullTemperatureC(), 25.05);
}

TEST(Plant, SaltWaterIsDenser) {
  SimParams p;
  p.water.kind = "salt";
  EXPECT_NEAR(p.waterDensity(), 1023.3, 0.01);
  p.water.kind = "fresh";
  p.water.temperature_c = 21.0;
  EXPECT_NEAR(p.waterDensity(), 997.07 + 0.256 * 4.0, 1e-9);
}

TEST(Plant, SameSeedSameTrajectoryWithCurrents) {
  SimParams p;
  p.hydro.current_sigma_m_s = 0.01;
  Plant a(p, Rng(7, 1)), b(p, Rng(7, 1)), c(p, Rng(8, 1));
  for (Plant* pl : {&a, &b, &c}) pl->setState(1.0, 0.0);
  for (int i = 0; i < 20000; ++i) {
    a.step(1e-3, 0.5);
    b.step(1e-3, 0.5);
    c.step(1e-3, 0.5);
  }
  EXPECT_EQ(a.topDepthM(), b.topDepthM());
  EXPECT_NE(a.topDepthM(), c.topDepthM());
}

}  // namespace
}  // namespace fs::sim
