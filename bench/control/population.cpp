#include "population.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "config.h"
#include "sim/plant.h"
#include "sim/rng.h"

namespace fs::bench {

namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kNominalCa = 0.15;  // what a team would assume (docs/physics.md §2.5)
constexpr double kNominalCd = 0.9;

std::string setLine(const char* name, double value) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "CASCADE_SET %s %.6g", name, value);
  return buf;
}

}  // namespace

double hullVolume(double diameter_m, double length_m, double fill) {
  return fill * kPi * diameter_m * diameter_m / 4.0 * length_m;
}

double linearDrag(double diameter_m, double share) {
  return share * 0.3 * (diameter_m / 0.125) * (diameter_m / 0.125);
}

namespace {
FloatTruth drawTruth(uint32_t seed, uint32_t index) {
  std::mt19937_64 rng((static_cast<uint64_t>(seed) << 32) ^ (index * 0x9E3779B97F4A7C15ull) ^ 0x5EEDull);
  auto uni = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  FloatTruth t;
  t.seed = (static_cast<uint64_t>(seed) << 20) + index + 1;
  // Hull: diameter, length and displaced volume (the hull is not a perfect cylinder: 80-100 % of it).
  for (int tries = 0; tries < 1000; ++tries) {
    t.diameter_m = uni(0.09, 0.15);
    t.volume_m3 = uni(3.0e-3, 9.0e-3);
    t.length_m = t.volume_m3 / hullVolume(t.diameter_m, 1.0, uni(0.80, 1.00));
    if (t.length_m >= 0.45 && t.length_m <= 1.0) break;
  }
  t.cd = uni(0.8, 1.2);
  t.linear_drag = linearDrag(t.diameter_m, uni(0.0, 1.0));
  t.ca = uni(0.05, 0.25);
  t.current_sigma = uni(0.0, 0.01);
  t.syringe_m3 = uni(38.9e-6, 67.0e-6);  // 2 x 60 mL ... 2 x 100 mL
  t.air_m3 = uni(0.0, 15.0e-6);
  t.compression = -uni(0.05e-6, 1.0e-6);
  t.water_c = uni(20.0, 30.0);
  t.thermal_m3 = uni(-3.0e-6, 3.0e-6);
  t.thermal_tau_s = uni(60.0, 300.0);
  t.pool_m = uni(3.2, 5.0);
  t.ice_m = uni(0.0, 0.10);
  t.speed_hz = uni(940.0, 2940.0);
  t.accel = uni(2000.0, 20000.0);
  t.miss = uni(0.0, 0.01);
  t.rate_hz = uni(10.0, 29.0);
  t.latency_s = uni(0.03, 0.10);
  t.noise_mbar = uni(0.016, 0.25);
  t.port_top_m = uni(-0.01, 0.02);
  t.freeboard_m = config::TOP_FREEBOARD_AT_ZERO_M + uni(-0.003, 0.003);
  t.neutral_u = uni(0.40, 0.60);
  t.firmware_rho = uni(995.0, 999.0);  // fresh water 20-30 C, whatever the true temperature
  return t;
}
}  // namespace

FloatCase drawFloat(uint32_t seed, uint32_t index) {
  FloatCase f = makeFloat(drawTruth(seed, index));
  f.index = index;
  f.scenario.name = "bench_float_" + std::to_string(index);
  return f;
}

FloatCase drawWorldChampionshipFloat(uint32_t seed, uint32_t index) {
  const uint32_t venue_seed = seed ^ 0x5A17u;  // floats of their own, not the fresh pool's
  FloatTruth t = drawTruth(venue_seed, index);
  std::mt19937_64 rng((static_cast<uint64_t>(venue_seed) << 32) ^ index ^ 0xC0FFEEull);
  t.water_density = std::uniform_real_distribution<double>(1020.0, 1030.0)(rng);
  t.firmware_rho = 1025.0;  // the team's setting: SG 1.025, as the manual states it
  FloatCase f = makeFloat(t);
  f.index = index;
  f.scenario.name = "wc_float_" + std::to_string(index);
  return f;
}

FloatCase makeFloat(const FloatTruth& t) {
  FloatCase f;
  fs::sim::SimParams& p = f.scenario.sim;
  p.seed = t.seed;
  const double d = t.diameter_m, l = t.length_m, v = t.volume_m3;
  p.hull.diameter_m = d;
  p.hull.length_m = l;
  p.hull.volume_full_m3 = v;
  p.hydro.drag_coefficient = t.cd;
  p.hydro.linear_drag_n_s_per_m = t.linear_drag;
  p.hydro.added_mass_coefficient = t.ca;
  p.hydro.current_sigma_m_s = t.current_sigma;
  p.hydro.current_tau_s = 5.0;
  p.actuator.syringe_volume_m3 = t.syringe_m3;
  p.hull.air_volume_m3 = t.air_m3;
  p.hull.compression_m3_per_m = t.compression;
  p.water.temperature_c = t.water_c;
  p.water.reference_temperature_c = t.water_c;  // drift only from the hull/water difference
  p.water.density_kg_m3 = t.water_density;
  // Thermal drift of the neutral point: the hull starts off the water temperature (air vs water).
  p.hull.thermal_tau_s = t.thermal_tau_s;
  p.hull.initial_temperature_c = t.water_c - t.thermal_m3 / (p.hull.thermal_alpha_per_k * v);
  p.pool.depth_m = t.pool_m;
  p.pool.ice_depth_m = t.ice_m;
  // The firmware commands its stepper's speed (stroke_s) and acceleration; the motor pulls out
  // above 2940 steps/s and misses steps near it.
  p.actuator.miss_probability = t.miss;
  p.pressure.rate_hz = t.rate_hz;
  p.pressure.latency_s = t.latency_s;
  p.pressure.noise_mbar = t.noise_mbar;
  p.pressure.port_below_top_m = t.port_top_m;
  // Zeroing residual: the float's freeboard while the zero is taken differs from the 2 mm the
  // firmware assumes (+- 3 mm = +- 0.3 mbar in the population).
  p.pool.initial_top_depth_m = -t.freeboard_m;
  // Mass trim: neutral at u_n with the top at 1.5 m, at GO (hull still at its initial temperature).
  {
    const fs::sim::Plant probe(p, fs::sim::Rng(p.seed, 1));
    p.hull.mass_kg -= probe.netDownForceN(1.5, t.neutral_u) / config::GRAVITY;
  }
  const double rho = p.waterDensity();
  const double m_total = p.hull.mass_kg + p.hydro.added_mass_coefficient * rho * v;
  const double kb_true = rho * config::GRAVITY * p.actuator.syringe_volume_m3 / m_total;
  const double drag_true = 0.5 * rho * p.hydro.drag_coefficient * kPi * d * d / 4.0 / m_total;
  f.drawn = {{"hull_diameter_m", d},
             {"hull_length_m", l},
             {"hull_volume_l", v * 1e3},
             {"dry_mass_kg", p.hull.mass_kg},
             {"neutral_u_at_1_5m", t.neutral_u},
             {"drag_coefficient", p.hydro.drag_coefficient},
             {"linear_drag_n_s_per_m", p.hydro.linear_drag_n_s_per_m},
             {"added_mass_coefficient", p.hydro.added_mass_coefficient},
             {"syringe_ml", p.actuator.syringe_volume_m3 * 1e6},
             {"true_kb_mps2", kb_true},
             {"true_drag_per_m", drag_true},
             {"trapped_air_ml", p.hull.air_volume_m3 * 1e6},
             {"hull_compression_ml_per_m", p.hull.compression_m3_per_m * 1e6},
             {"thermal_drift_ml", t.thermal_m3 * 1e6},
             {"thermal_tau_s", p.hull.thermal_tau_s},
             {"water_temperature_c", p.water.temperature_c},
             {"water_density_kg_m3", rho},
             {"current_sigma_m_s", p.hydro.current_sigma_m_s},
             {"pool_depth_m", p.pool.depth_m},
             {"ice_depth_m", p.pool.ice_depth_m},
             {"stepper_speed_hz", t.speed_hz},
             {"stepper_accel_steps_s2", t.accel},
             {"missed_step_probability", p.actuator.miss_probability},
             {"sensor_rate_hz", p.pressure.rate_hz},
             {"sensor_latency_s", p.pressure.latency_s},
             {"sensor_noise_mbar", p.pressure.noise_mbar},
             {"zero_freeboard_m", t.freeboard_m},
             {"port_below_top_m", p.pressure.port_below_top_m},
             {"firmware_density_kg_m3", t.firmware_rho}};

  // What the team knows and enters: its measured geometry (a cylinder of D and L, neutrally trimmed,
  // nominal added mass and drag), the syringe size, its stepper's speed and acceleration.
  const double rho_team = t.firmware_rho;
  const double v_nominal = kPi * d * d / 4.0 * l;
  const double m_nominal = rho_team * v_nominal * (1.0 + kNominalCa);
  const double kb = rho_team * config::GRAVITY * p.actuator.syringe_volume_m3 / m_nominal;
  const double drag = 0.5 * rho_team * kNominalCd * kPi * d * d / 4.0 / m_nominal;
  f.config = {
      setLine("float_length_m", l), setLine("port_top_m", p.pressure.port_below_top_m),
      // A port above the waterline at the zero reads the atmosphere: 0.
      setLine("port_zero_m", std::max(0.0, p.pressure.port_below_top_m - config::TOP_FREEBOARD_AT_ZERO_M)),
      setLine("stroke_s", config::MOTOR_MAX_STEPS / t.speed_hz), setLine("accel_steps_s2", t.accel),
      setLine("kb_mps2", kb), setLine("drag_per_m", drag), setLine("water_kg_m3", rho_team)};
  return f;
}

FloatCase nominalFloat() {
  FloatCase f;
  f.scenario.name = "default";
  return f;
}

std::vector<std::string> setupFor(const FloatCase& f, const std::string& controller) {
  std::vector<std::string> lines;
  if (controller == "pid") lines.push_back("CONTROLLER_SET pid");
  lines.insert(lines.end(), f.config.begin(), f.config.end());
  return lines;
}

}  // namespace fs::bench
