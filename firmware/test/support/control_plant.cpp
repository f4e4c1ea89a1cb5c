#include "support/control_plant.h"

#include <algorithm>
#include <cmath>

#include "config.h"

namespace fs::test {

namespace {
constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double waterDensity(double temp_c) {
  return 997.07 - 0.256 * (temp_c - 25.0);
}

ControlPlant::ControlPlant(const PlantParams& params, double start_top_m)
    : p_(params), stepper_(*this), sensor_(*this), rng_(params.seed), z_(start_top_m) {
  const double rho = waterDensity(p_.water_temp_c);
  m_eff_ = p_.mass_kg + p_.ca * rho * p_.v_full_m3;
  speed_hz_ = p_.stepper_speed_hz;
  accel_ = p_.stepper_accel;
  for (double& h : history_) h = z_;
}

double ControlPlant::displacedVolume(double top, double u, double t) const {
  const double rho = waterDensity(p_.water_temp_c);
  const double area = kPi * p_.diameter_m * p_.diameter_m / 4.0;
  const double mid = std::max(0.0, top + 0.5 * p_.length_m);
  const double p_atm = p_.p_atm_mbar * 100.0;
  double v = p_.v_full_m3 + p_.syringe_m3 * (1.0 - u);
  v += p_.hull_dvdz_m3_per_m * mid;
  v += p_.air0_m3 * p_atm / (p_atm + rho * kG * mid);
  if (p_.thermal_tau_s > 0.0) v += p_.thermal_m3 * (1.0 - std::exp(-t / p_.thermal_tau_s));
  v -= area * std::clamp(-top, 0.0, p_.length_m);
  return v;
}

void trimMassForNeutral(PlantParams& p, double u, double top_depth_m) {
  const double rho = waterDensity(p.water_temp_c);
  // Buoyancy does not depend on the mass: probe the displaced volume at t = 0 (no thermal drift).
  const ControlPlant probe(p, top_depth_m);
  p.mass_kg = rho * probe.displacedVolume(top_depth_m, u, 0.0);
}

double ControlPlant::neutralU(double top_m) const {
  const double rho = waterDensity(p_.water_temp_c);
  const double v_at_full = displacedVolume(top_m, 1.0, t_);
  return 1.0 - (p_.mass_kg / rho - v_at_full) / p_.syringe_m3;
}

void ControlPlant::Stepper::forceStop() {
  plant_.target_steps_ = static_cast<int32_t>(std::lround(plant_.steps_bel_));
  plant_.step_v_ = 0.0;
}

bool ControlPlant::Stepper::isRunning() const {
  return std::fabs(plant_.step_v_) > 0.0 || std::fabs(plant_.target_steps_ - plant_.steps_bel_) >= 0.5;
}

void ControlPlant::stepActuator(double dt) {
  if (!enabled_) {
    step_v_ = 0.0;
    return;
  }
  const double err = target_steps_ - steps_bel_;
  const double vmax = speed_hz_;
  double desired = std::copysign(std::min(vmax, std::sqrt(2.0 * accel_ * std::fabs(err))), err);
  if (std::fabs(err) < 0.5) desired = 0.0;
  const double dv = accel_ * dt;
  step_v_ += std::clamp(desired - step_v_, -dv, dv);
  if (std::fabs(err) < 0.5 && std::fabs(step_v_) <= dv) {
    step_v_ = 0.0;
    steps_bel_ = target_steps_;
    return;
  }
  const double move = step_v_ * dt;
  steps_bel_ += move;
  double true_move = move;
  // Resonance and speed make a stepper lose steps: the firmware never learns about them.
  if (p_.missed_step_prob > 0.0 && std::fabs(step_v_) > 0.8 * vmax &&
      uniform_(rng_) < std::fabs(move) * p_.missed_step_prob) {
    true_move -= std::copysign(1.0, move);
  }
  const double before = steps_true_;
  steps_true_ = std::clamp(steps_true_ + true_move, 0.0, static_cast<double>(p_.max_steps));
  travel_steps_ += std::fabs(steps_true_ - before);
}

void ControlPlant::sample() {
  const double rho = waterDensity(p_.water_temp_c);
  int lag = static_cast<int>(std::lround(p_.latency_s / history_dt_));
  lag = std::clamp(lag, 0, kHistory - 1);
  const double z_lag = history_[(history_head_ - lag + kHistory) % kHistory];
  const double port = std::max(0.0, z_lag + p_.port_below_top_m);
  double mbar =
      p_.p_atm_mbar + rho * kG * port / 100.0 + p_.noise_mbar * noise_(rng_) + p_.zero_residual_mbar;
  if (p_.quant_mbar > 0.0) mbar = std::round(mbar / p_.quant_mbar) * p_.quant_mbar;
  sample_mbar_ = mbar;
  has_sample_ = true;
}

bool ControlPlant::Sensor::read(float& pressure_mbar, float& temperature_c) {
  if (plant_.sensor_failed_ || !plant_.has_sample_) return false;
  pressure_mbar = static_cast<float>(plant_.sample_mbar_);
  temperature_c = static_cast<float>(plant_.p_.water_temp_c);
  return true;
}

void ControlPlant::step(double dt) {
  history_dt_ = dt;
  stepActuator(dt);
  const double rho = waterDensity(p_.water_temp_c);
  const double area = kPi * p_.diameter_m * p_.diameter_m / 4.0;
  double f = p_.mass_kg * kG - rho * kG * displacedVolume(z_, trueU(), t_);
  f -= 0.5 * rho * p_.cd * area * std::fabs(v_) * v_ + p_.b_lin * v_;
  if (!ice_active_ && z_ >= p_.ice_arm_top_m) ice_active_ = true;
  if (ice_active_ && z_ < p_.ice_top_m) {
    f += p_.contact_k * (p_.ice_top_m - z_) - p_.contact_c * std::min(v_, 0.0);
    if (!in_contact_) ++contacts_;
    in_contact_ = true;
  } else if (in_contact_ && z_ > p_.ice_top_m + 0.005) {
    in_contact_ = false;
  }
  const double bottom = z_ + p_.length_m;
  if (bottom > p_.pool_depth_m) {
    f -= p_.contact_k * (bottom - p_.pool_depth_m) + p_.contact_c * std::max(v_, 0.0);
  }
  // Semi-implicit Euler: stable for the stiff contact springs at millisecond steps.
  v_ += f / m_eff_ * dt;
  z_ += v_ * dt;
  t_ += dt;
  // Closest approach to the ice once the float has really dived (the first metre of the first
  // descent starts at the surface).
  if (z_ >= 1.0) dived_ = true;
  if (dived_) min_top_ = std::min(min_top_, z_);
  history_head_ = (history_head_ + 1) % kHistory;
  history_[history_head_] = z_;
  if (t_ >= next_sample_t_) {
    sample();
    next_sample_t_ += p_.sample_period_s;
  }
}

fs::control::ControlInput firmwareInput(ControlPlant& plant, float target_bottom_m) {
  float mbar = 0.0f;
  float temp = 0.0f;
  fs::control::ControlInput in{};
  in.now_s = static_cast<float>(plant.time());
  in.depth_valid = plant.pressure().read(mbar, temp);
  in.depth_bottom_m = in.depth_valid
                          ? static_cast<float>((mbar - plant.params().p_atm_mbar) * 100.0 /
                                                   (config::WATER_DENSITY_FRESH * config::GRAVITY) +
                                               config::SENSOR_TO_BOTTOM_M)
                          : 0.0f;
  in.target_bottom_m = target_bottom_m;
  in.u_actual = config::motorPosToU(plant.stepper().position());
  return in;
}

float controlTick(ControlPlant& plant, fs::control::DepthController& controller, float target_bottom_m) {
  const float u = controller.update(firmwareInput(plant, target_bottom_m));
  plant.stepper().moveTo(config::uToMotorPos(u));
  const int steps = static_cast<int>(config::PID_PERIOD_MS / 2);
  for (int i = 0; i < steps; ++i) plant.step(0.002);
  return u;
}

}  // namespace fs::test
