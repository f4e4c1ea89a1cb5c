#include "sim/plant.h"

#include <algorithm>
#include <cmath>

namespace fs::sim {

namespace {
constexpr double kKelvin = 273.15;
}

Plant::Plant(const SimParams& params, Rng rng)
    : p_(params),
      rng_(rng),
      rho_(params.waterDensity()),
      area_(params.frontalArea()),
      z_(params.pool.initial_top_depth_m) {}

double Plant::hullTemperatureC() const {
  const double tw = p_.water.temperature_c;
  const double tau = p_.hull.thermal_tau_s > 0.0 ? p_.hull.thermal_tau_s : 1e-9;
  return tw + (p_.hull.initial_temperature_c - tw) * std::exp(-t_ / tau);
}

double Plant::totalMassKg() const {
  return p_.hull.mass_kg + p_.hydro.added_mass_coefficient * rho_ * p_.hull.volume_full_m3;
}

double Plant::airVolumeM3(double top_depth_m) const {
  const double z = std::max(top_depth_m, 0.0);
  const double p_atm = p_.water.atmosphere_mbar * 100.0;
  const double temp_ratio = (p_.water.temperature_c + kKelvin) / (p_.water.reference_temperature_c + kKelvin);
  return p_.hull.air_volume_m3 * p_atm / (p_atm + rho_ * config::GRAVITY * z) * temp_ratio;
}

double Plant::emergedVolumeM3(double top_depth_m) const {
  return area_ * std::clamp(-top_depth_m, 0.0, p_.hull.length_m);
}

double Plant::displacedVolumeM3(double top_depth_m, double u) const {
  const double z = std::max(top_depth_m, 0.0);
  const double thermal = p_.hull.thermal_alpha_per_k * p_.hull.volume_full_m3 *
                         (hullTemperatureC() - p_.water.reference_temperature_c);
  return p_.hull.volume_full_m3 + p_.actuator.syringe_volume_m3 * (1.0 - u) +
         p_.hull.compression_m3_per_m * z + airVolumeM3(top_depth_m) + thermal - emergedVolumeM3(top_depth_m);
}

double Plant::netDownForceN(double top_depth_m, double u) const {
  return p_.hull.mass_kg * config::GRAVITY - rho_ * config::GRAVITY * displacedVolumeM3(top_depth_m, u);
}

double Plant::neutralU(double top_depth_m) const {
  // V_sub is linear in u: solve m = rho * V_sub(z, u).
  const double v0 = displacedVolumeM3(top_depth_m, 0.0);
  const double needed = p_.hull.mass_kg / rho_;
  return (v0 - needed) / p_.actuator.syringe_volume_m3;
}

void Plant::trackContact(ContactSurface surface, double force_n, double penetration_m, int& open_index) {
  if (force_n != 0.0 && penetration_m > 0.0) {
    if (open_index < 0) {
      for (size_t i = contacts_.size(); i-- > 0;) {
        ContactEvent& last = contacts_[i];
        if (last.surface != surface) continue;
        if (last.end_s >= 0.0 && t_ - last.end_s < kContactMergeS) {  // a bounce: same contact
          last.end_s = -1.0;
          ++last.touches;
          open_index = static_cast<int>(i);
        }
        break;
      }
    }
    if (open_index < 0) {
      ContactEvent ev{surface};
      ev.start_s = t_;
      ev.impact_speed_m_s = std::fabs(v_);
      if (!contacts_.push_back(ev)) return;  // storage full: counted, not tracked
      open_index = static_cast<int>(contacts_.size()) - 1;
    }
    ContactEvent& ev = contacts_[static_cast<size_t>(open_index)];
    ev.max_force_n = std::max(ev.max_force_n, std::fabs(force_n));
    ev.max_penetration_m = std::max(ev.max_penetration_m, penetration_m);
  } else if (open_index >= 0) {
    contacts_[static_cast<size_t>(open_index)].end_s = t_;
    open_index = -1;
  }
}

void Plant::step(double dt_s, double u_true) {
  if (held_) {
    t_ += dt_s;
    f_ice_ = f_floor_ = 0.0;
    return;
  }
  const double u = std::clamp(u_true, 0.0, 1.0);
  if (p_.hydro.current_sigma_m_s > 0.0) {
    const double tau = std::max(p_.hydro.current_tau_s, 1e-3);
    w_water_ +=
        -w_water_ / tau * dt_s + p_.hydro.current_sigma_m_s * std::sqrt(2.0 * dt_s / tau) * rng_.normal();
  }
  if (!ice_armed_ && ice_allowed_ && p_.pool.ice_enabled && z_ > p_.pool.ice_arm_top_depth_m)
    ice_armed_ = true;

  const double k = p_.pool.contact_stiffness_n_per_m;
  const double c = p_.pool.contact_damping_n_s_per_m;
  const double ice_pen = p_.pool.ice_depth_m - z_;
  f_ice_ = (ice_armed_ && !ice_cleared_ && ice_pen > 0.0) ? k * ice_pen - c * std::min(v_, 0.0) : 0.0;
  const double floor_pen = bottomDepthM() - p_.pool.depth_m;
  f_floor_ = floor_pen > 0.0 ? -(k * floor_pen + c * std::max(v_, 0.0)) : 0.0;

  const double rel = v_ - w_water_;
  const double drag = 0.5 * rho_ * p_.hydro.drag_coefficient * area_ * std::fabs(rel) * rel +
                      p_.hydro.linear_drag_n_s_per_m * v_ +
                      (z_ < 0.0 && z_ > -p_.hull.length_m ? p_.hydro.surface_damping_n_s_per_m * v_ : 0.0);
  const double force = netDownForceN(z_, u) - drag + f_ice_ + f_floor_;
  v_ += force / totalMassKg() * dt_s;  // semi-implicit Euler: stable for the contact springs at 1 ms
  z_ += v_ * dt_s;
  t_ += dt_s;

  trackContact(ContactSurface::Ice, f_ice_, ice_pen, open_ice_);
  trackContact(ContactSurface::Floor, f_floor_, floor_pen, open_floor_);
}

}  // namespace fs::sim
