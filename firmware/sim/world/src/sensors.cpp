#include "sim/sensors.h"

#include <algorithm>
#include <cmath>

namespace fs::sim {

SimBar02::SimBar02(const SimParams& params, Rng rng)
    : p_(params.pressure), rho_(params.waterDensity()), atm_mbar_(params.water.atmosphere_mbar), rng_(rng) {}

double SimBar02::truePressureMbar(double top_depth_m) const {
  const double port_depth = std::max(0.0, top_depth_m + p_.port_below_top_m);
  return atm_mbar_ + rho_ * config::GRAVITY * port_depth / 100.0;
}

void SimBar02::advance(double now_s, double top_depth_m, double temperature_c) {
  if (now_s >= next_conversion_s_) {
    next_conversion_s_ = now_s + 1.0 / std::max(0.5, p_.rate_hz);
    double mbar = truePressureMbar(top_depth_m) + p_.bias_mbar + rng_.normal(p_.noise_mbar);
    if (p_.quantum_mbar > 0.0) mbar = std::round(mbar / p_.quantum_mbar) * p_.quantum_mbar;
    mbar = std::clamp(mbar, 0.0, p_.max_mbar);
    pending_.push_back({now_s + p_.latency_s, static_cast<float>(mbar), static_cast<float>(temperature_c)});
  }
  while (!pending_.empty() && pending_.front().ready_s <= now_s) {
    if (!stuck_) {
      mbar_ = pending_.front().mbar;
      temp_c_ = pending_.front().temp_c;
      valid_ = true;
    }
    pending_.pop_front();
  }
}

void SimBar02::setStuck(bool stuck) {
  stuck_ = stuck;
}

bool SimBar02::read(float& pressure_mbar, float& temperature_c) {
  if (failing_) {
    ++failed_reads_;
    return false;
  }
  if (!valid_) return false;
  pressure_mbar = mbar_;
  temperature_c = temp_c_;
  last_read_mbar_ = mbar_;
  ++reads_;
  if (stuck_) ++stuck_reads_;
  return true;
}

double SimBattery::openVolts() const {
  return p_.full_v - p_.drain_v_per_h * now_s_ / 3600.0 - extra_sag_v_;
}

void SimBattery::update(double now_s, const PowerState& load) {
  now_s_ = now_s;
  const PowerModel::Steady st = model_.steady(load, openVolts(), p_.internal_ohm);
  amps_ = st.current_a;
  volts_ = st.volts;
}

bool SimBattery::readMillivolts(uint16_t& mv) {
  const double v_mv = std::clamp(trueVolts() * 1000.0 + rng_.normal(p_.noise_mv), 0.0, 65535.0);
  mv = static_cast<uint16_t>(std::lround(v_mv));
  last_mv_ = mv;
  return true;
}

bool SimBattery::readMilliamps(float& ma) {
  // The INA219's current register: 0.1 mA per bit with the 32 V / 2 A calibration.
  const double raw = amps_ * 1000.0 + rng_.normal(noise_ma_);
  ma = static_cast<float>(std::round(raw * 10.0) / 10.0);
  return true;
}

}  // namespace fs::sim
