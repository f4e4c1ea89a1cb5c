// The fit's C API (fit/plant_capi.h) is the plant float-sim flies, not a copy: same trajectory,
// same neutral point, and bad input refused.
#include "plant_capi.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/plant.h"

namespace {

fs_plant_params defaults() {
  fs::sim::SimParams s;
  fs_plant_params p{};
  p.length_m = s.hull.length_m;
  p.diameter_m = s.hull.diameter_m;
  p.volume_full_m3 = s.hull.volume_full_m3;
  p.mass_kg = s.hull.mass_kg;
  p.compression_m3_per_m = s.hull.compression_m3_per_m;
  p.air_volume_m3 = s.hull.air_volume_m3;
  p.drag_coefficient = s.hydro.drag_coefficient;
  p.added_mass_coefficient = s.hydro.added_mass_coefficient;
  p.linear_drag_n_s_per_m = 0.1;
  p.syringe_volume_m3 = s.actuator.syringe_volume_m3;
  p.water_density_kg_m3 = s.waterDensity();
  p.water_temperature_c = s.water.temperature_c;
  p.atmosphere_mbar = s.water.atmosphere_mbar;
  p.pool_depth_m = s.pool.depth_m;
  return p;
}

}  // namespace

TEST(PlantCapi, ReplaysTheSameTrajectoryAsThePlant) {
  const fs_plant_params p = defaults();
  fs::sim::SimParams s;
  s.hydro.linear_drag_n_s_per_m = 0.1;
  s.pool.ice_enabled = false;
  s.pool.held_until_mission = false;
  s.water.density_kg_m3 = p.water_density_kg_m3;
  fs::sim::Plant plant(s, fs::sim::Rng(1, 1));
  plant.setState(1.0, 0.0);
  std::vector<double> t, u, want;
  for (int i = 0; i <= 600; ++i) {  // 60 s at 10 Hz, syringe ramping heavy then light
    t.push_back(i * 0.1);
    u.push_back(i < 300 ? 0.5 + 0.001 * i : 0.8 - 0.0015 * (i - 300));
  }
  want.push_back(plant.topDepthM());
  for (size_t i = 1; i < t.size(); ++i) {
    for (int k = 0; k < 50; ++k) plant.step(0.002, u[i - 1] + (u[i] - u[i - 1]) * (k + 0.5) / 50.0);
    want.push_back(plant.topDepthM());
  }
  std::vector<int> seg(t.size(), 0);
  const double z0 = 1.0, v0 = 0.0;
  std::vector<double> got(t.size()), vel(t.size());
  ASSERT_EQ(fs_plant_simulate(&p, 0.002, t.size(), t.data(), u.data(), seg.data(), 1, &z0, &v0, got.data(),
                              vel.data()),
            0);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9) << "sample " << i;
  EXPECT_GT(got.back(), 1.1);  // it moved: the comparison is not of two resting floats
  EXPECT_NEAR(vel.back(), plant.velocityMS(), 1e-9);
}

TEST(PlantCapi, NeutralPointTrimAndControllerNumbers) {
  fs_plant_params p = defaults();
  p.mass_kg = fs_plant_trim_mass(&p, 1.5, 0.42);
  EXPECT_NEAR(fs_plant_neutral_u(&p, 1.5), 0.42, 1e-9);
  EXPECT_LT(fs_plant_neutral_u(&p, 2.5), 0.42);  // heavier when deeper (compression, air)
  const double m_total = p.mass_kg + p.added_mass_coefficient * p.water_density_kg_m3 * p.volume_full_m3;
  EXPECT_NEAR(fs_plant_kb_mps2(&p), p.water_density_kg_m3 * 9.80665 * p.syringe_volume_m3 / m_total, 1e-12);
  EXPECT_NEAR(fs_plant_drag_per_m(&p),
              0.5 * p.water_density_kg_m3 * p.drag_coefficient * 3.141592653589793 * 0.01 / 4.0 / m_total,
              1e-12);
}

TEST(PlantCapi, RefusesBadInput) {
  fs_plant_params p = defaults();
  const double t[] = {0.0, 1.0, 0.5};
  const double u[] = {0.5, 0.5, 0.5};
  const int seg[] = {0, 0, 0};
  const int bad_seg[] = {0, 1, 0};
  const double z0 = 1.0, v0 = 0.0;
  double out[3];
  EXPECT_EQ(fs_plant_simulate(&p, 0.002, 3, t, u, seg, 1, &z0, &v0, out, nullptr), -1);      // time goes back
  EXPECT_EQ(fs_plant_simulate(&p, 0.002, 2, t, u, bad_seg, 1, &z0, &v0, out, nullptr), -1);  // no segment 1
  EXPECT_EQ(fs_plant_simulate(&p, 0.0, 2, t, u, seg, 1, &z0, &v0, out, nullptr), -1);        // dt
  EXPECT_EQ(fs_plant_simulate(&p, 0.002, 2, t, u, seg, 1, &z0, &v0, out, nullptr), 0);
  p.mass_kg = NAN;
  EXPECT_EQ(fs_plant_simulate(&p, 0.002, 2, t, u, seg, 1, &z0, &v0, out, nullptr), -1);
  EXPECT_TRUE(std::isnan(fs_plant_neutral_u(&p, 1.0)));
  EXPECT_EQ(fs_plant_abi(), FS_PLANT_ABI);
}
