#include "sim/power.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config.h"

namespace fs::sim {

double PowerModel::pistonAreaM2() const {
  return a_.syringe_volume_m3 / (a_.travel_mm / 1000.0);
}

double PowerModel::plungerForceN(const PowerState& s) const {
  if (s.plunger_m_s == 0.0) return 0.0;
  const double hydro = std::max(0.0, s.gauge_pressure_pa) * pistonAreaM2();
  const double f = s.plunger_m_s < 0.0 ? p_.plunger_friction_n + hydro : p_.plunger_friction_n - hydro;
  return std::max(0.0, f);  // a load that helps leaves the motor braking, which returns nothing
}

double PowerModel::currentA(const PowerState& s, double volts) const {
  double amps = p_.boards_a + p_.driver_quiescent_a;
  if (!s.outputs_enabled || volts <= 0.0) return amps;
  const double coil_w = p_.phase_current_a * p_.phase_current_a * (p_.coil_ohm + p_.driver_ohm);
  const double work_w =
      plungerForceN(s) * std::fabs(s.plunger_m_s) / (p_.screw_efficiency * p_.gear_efficiency);
  return amps + (coil_w + work_w) / volts;
}

PowerModel::Steady PowerModel::steady(const PowerState& s, double open_v, double internal_ohm) const {
  double v = open_v;
  double i = currentA(s, v);
  for (int k = 0; k < 50; ++k) {  // a contraction: R_internal * dI/dV is far below 1
    const double next_v = open_v - i * internal_ohm;
    const double next_i = currentA(s, next_v);
    const bool settled = std::fabs(next_v - v) < 1e-9;
    v = next_v;
    i = next_i;
    if (settled) break;
  }
  return {i, v};
}

std::string powerModelJson(const SimParams& p, double speed_hz) {
  const PowerModel m(p.power, p.actuator);
  const double bottom_m = p.pool.initial_top_depth_m + p.hull.length_m;
  const double gauge_pa = p.waterDensity() * config::GRAVITY * std::max(0.0, bottom_m);
  const double v = m.plungerSpeedMS(speed_hz);
  auto mode = [&](bool enabled, double plunger_m_s) {
    PowerState s;
    s.outputs_enabled = enabled;
    s.plunger_m_s = plunger_m_s;
    s.gauge_pressure_pa = gauge_pa;
    const PowerModel::Steady st = m.steady(s, p.battery.full_v, p.battery.internal_ohm);
    return nlohmann::json{{"current_a", st.current_a}, {"volts", st.volts}, {"force_n", m.plungerForceN(s)}};
  };
  nlohmann::json j = {
      {"speed_hz", speed_hz},        {"plunger_m_s", v},
      {"bottom_depth_m", bottom_m},  {"gauge_pressure_pa", gauge_pa},
      {"waiting", mode(false, 0.0)}, {"holding", mode(true, 0.0)},
      {"filling", mode(true, v)},    {"emptying", mode(true, -v)},
  };
  return j.dump();
}

}  // namespace fs::sim
