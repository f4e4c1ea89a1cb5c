#include "population.h"

#include <random>

#include "config.h"

namespace fs::bench {

namespace {
constexpr double kNominalMassKg = 4.707;
constexpr double kNominalCa = 0.15;
constexpr double kNominalVFull = 4.70e-3;
}  // namespace

FloatDraw drawFloat(uint32_t seed) {
  std::mt19937 rng(seed * 2654435761u + 12345u);
  auto uni = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  FloatDraw f;
  f.seed = seed;
  f.syringe_m3 = uni(0.0, 1.0) < 0.5 ? 38.9e-6 : 67.0e-6;  // 2 x 60 mL or 2 x 100 mL
  f.air0_m3 = uni(0.0, 15.0) * 1e-6;
  f.hull_dvdz_m3_per_m = -uni(0.05, 1.0) * 1e-6;
  f.thermal_m3 = uni(-3.0, 3.0) * 1e-6;
  f.thermal_tau_s = uni(60.0, 300.0);
  f.water_temp_c = uni(20.0, 30.0);
  f.cd = uni(0.8, 1.2);
  f.ca = uni(0.05, 0.25);
  f.b_lin = uni(0.0, 0.3);
  f.noise_mbar = uni(0.016, 0.25);
  f.latency_s = uni(0.03, 0.10);
  f.zero_residual_mbar = uni(-0.3, 0.3);
  f.stepper_speed_hz = uni(940.0, 2940.0);
  f.stepper_accel = uni(2000.0, 20000.0);
  f.missed_step_prob = uni(0.0, 0.01);
  f.neutral_u = uni(0.4, 0.6);  // mass trim
  return f;
}

fs::control::CascadeParams cascadeParamsFor(const FloatDraw& f) {
  fs::control::CascadeParams c;
  const double rho = config::WATER_DENSITY_FRESH;
  c.kb_mps2 = static_cast<float>(rho * config::GRAVITY * f.syringe_m3 /
                                 (kNominalMassKg + kNominalCa * rho * kNominalVFull));
  c.stroke_s = static_cast<float>(config::MOTOR_MAX_STEPS / f.stepper_speed_hz);
  return c;
}

}  // namespace fs::bench
