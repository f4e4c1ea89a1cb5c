#include "control/cascade_params.h"

#include <cstdio>
#include <cstring>

namespace fs::control {

namespace {

// Names are at most 15 characters: CASCADE_SET carries them in a 15-character text slot.
constexpr CascadeParamSpec kSpecs[] = {
    {"kb_mps2", &CascadeParams::kb_mps2, 0.005f, 1.0f},
    {"drag_per_m", &CascadeParams::drag_per_m, 0.0f, 5.0f},
    // 7.9-110 s: the motor speeds config.h allows for the mission (MOTOR_MISSION_SPEED_*_HZ).
    {"stroke_s", &CascadeParams::stroke_s, 7.9f, 110.0f},
    {"depth_sigma_m", &CascadeParams::depth_sigma_m, 0.0002f, 0.1f},
    {"accel_sigma", &CascadeParams::accel_sigma, 0.0001f, 1.0f},
    {"neutral_walk", &CascadeParams::neutral_walk, 0.0f, 0.05f},
    {"neutral_initial", &CascadeParams::neutral_initial, 0.0f, 1.0f},
    {"neutral_sigma", &CascadeParams::neutral_initial_sigma, 0.001f, 1.0f},
    {"drag_sigma", &CascadeParams::drag_factor_sigma, 0.0f, 2.0f},
    {"drag_walk", &CascadeParams::drag_factor_walk, 0.0f, 0.1f},
    {"freeze_top_m", &CascadeParams::freeze_top_m, 0.0f, 2.0f},
    {"latency_s", &CascadeParams::latency_s, 0.0f, 1.0f},
    {"v_max_mps", &CascadeParams::v_max_mps, 0.01f, 0.6f},
    {"lambda_per_s", &CascadeParams::lambda_per_s, 0.01f, 2.0f},
    {"kw_per_s", &CascadeParams::kw_per_s, 0.01f, 5.0f},
    {"near_gain_per_s", &CascadeParams::near_gain_per_s, 0.0f, 2.0f},
    {"near_band_m", &CascadeParams::near_band_m, 0.005f, 1.0f},
    {"stroke_ref_s", &CascadeParams::stroke_ref_s, 2.0f, 120.0f},
    {"kb_ref_mps2", &CascadeParams::kb_ref_mps2, 0.005f, 1.0f},
    {"jerk_scale_min", &CascadeParams::jerk_scale_min, 0.1f, 1.0f},
    {"jerk_scale_max", &CascadeParams::jerk_scale_max, 1.0f, 2.0f},
    {"u_min", &CascadeParams::u_min, 0.0f, 1.0f},
    {"u_max", &CascadeParams::u_max, 0.0f, 1.0f},
    {"rise_offset_max", &CascadeParams::rise_offset_max, 0.05f, 1.0f},
    {"governor_m", &CascadeParams::governor_margin_m, 0.0f, 1.0f},
    {"failsafe_heavy", &CascadeParams::failsafe_heavy, 0.005f, 0.5f},
    {"depth_timeout_s", &CascadeParams::depth_timeout_s, 0.05f, 10.0f},
    {"supervisor_on", &CascadeParams::supervisor_enabled, 0.0f, 1.0f},
    {"ice_top_m", &CascadeParams::ice_top_m, -1.0f, 3.0f},
    {"ice_margin_m", &CascadeParams::ice_margin_m, 0.0f, 1.0f},
    {"arm_top_m", &CascadeParams::arm_top_m, 0.0f, 3.0f},
    {"guard_authority", &CascadeParams::guard_authority, 0.1f, 2.0f},
    {"guard_rise_auth", &CascadeParams::guard_rise_authority, 0.5f, 5.0f},
    {"guard_drag", &CascadeParams::guard_drag, 0.0f, 2.0f},
    {"guard_b_margin", &CascadeParams::guard_neutral_margin, 0.0f, 0.5f},
    {"guard_stroke", &CascadeParams::guard_stroke_factor, 0.5f, 5.0f},
    {"float_length_m", &CascadeParams::float_length_m, 0.30f, 1.20f},
    {"port_top_m", &CascadeParams::port_top_m, -0.10f, 0.30f},
    {"port_zero_m", &CascadeParams::port_zero_m, 0.0f, 0.50f},  // out of the water: 0
    // Fresh water 0-40 C is 992-1000 kg/m^3; sea water up to about 1030.
    {"water_kg_m3", &CascadeParams::water_kg_m3, 980.0f, 1050.0f},
    {"accel_steps_s2", &CascadeParams::accel_steps_s2, 500.0f, 50000.0f},
};

}  // namespace

const CascadeParamSpec* cascadeParamSpecs(std::size_t& count) {
  count = sizeof(kSpecs) / sizeof(kSpecs[0]);
  return kSpecs;
}

const CascadeParamSpec* findCascadeParam(const char* name) {
  if (name == nullptr) return nullptr;
  for (const CascadeParamSpec& spec : kSpecs) {
    if (std::strcmp(spec.name, name) == 0) return &spec;
  }
  return nullptr;
}

bool validateCascadeParams(const CascadeParams& params, char* err, std::size_t cap) {
  for (const CascadeParamSpec& spec : kSpecs) {
    const float value = params.*spec.field;
    // Written so that NaN fails too.
    if (!(value >= spec.min && value <= spec.max)) {
      std::snprintf(err, cap, "%s=%g out of range: valid %g..%g", spec.name, static_cast<double>(value),
                    static_cast<double>(spec.min), static_cast<double>(spec.max));
      return false;
    }
  }
  if (!(params.u_min < params.u_max)) {
    std::snprintf(err, cap, "u_min=%g must be below u_max=%g", static_cast<double>(params.u_min),
                  static_cast<double>(params.u_max));
    return false;
  }
  if (params.supervisor_enabled != 0.0f && params.supervisor_enabled != 1.0f) {
    std::snprintf(err, cap, "supervisor_on=%g: valid 0 (off) or 1 (on)",
                  static_cast<double>(params.supervisor_enabled));
    return false;
  }
  return true;
}

}  // namespace fs::control
