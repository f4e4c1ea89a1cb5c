// Runtime parameters of the cascade depth controller, as one flat table so a PARAMS-style command
// can set any of them by name with range checking (CASCADE_SET <name> <value>, CASCADE_GET).
#pragma once

#include <cstddef>

#include "config.h"

namespace fs::control {

struct CascadeParams {
  // Plant model (docs/physics.md §2.1; defaults: 2 x 60 mL syringes, 4.7 kg float).
  float kb_mps2 = 0.070f;
  float drag_per_m = 0.65f;
  float stroke_s = 15.7f;  // full syringe stroke at the stepper's speed: slew limit of u
  // Estimator.
  float depth_sigma_m = 0.003f;
  float accel_sigma = 0.001f;
  float neutral_walk = 0.006f;
  float neutral_initial = 0.5f;
  float neutral_initial_sigma = 0.3f;
  // Learned factor on drag_per_m (C_d guess, unknown linear drag): first-guess uncertainty and drift.
  float drag_factor_sigma = 0.5f;
  float drag_factor_walk = 0.002f;
  float freeze_top_m = 0.30f;
  float latency_s = 0.10f;  // state forecast before the guidance uses it
  // Guidance and inner loop (docs/physics.md §5.2–5.3). Tuned with bench/control over 200 floats: v_max
  // 0.15 at lambda 0.25 already trips the supervisor on slow-stroke floats.
  float v_max_mps = 0.13f;
  float lambda_per_s = 0.25f;  // braking starts about v_max / lambda before the target
  float kw_per_s = 0.30f;
  // Within about near_band_m of the target the guidance is steeper by near_gain_per_s (small
  // errors need little syringe, so the stroke limit that bounds the gains far out does not apply).
  float near_gain_per_s = 0.10f;
  float near_band_m = 0.05f;
  // The gains above are for a float whose syringe changes its acceleration at kb_ref / stroke_ref
  // per second (the default float). A float with less authority or a slower stroke cannot brake as
  // hard or as soon: a manoeuvre of a given size takes a time ~ (that rate)^(-1/3), so cruise speed,
  // braking rate and velocity gain all scale by f = cbrt((kb / stroke) / (kb_ref / stroke_ref)),
  // limited to [jerk_scale_min, jerk_scale_max]. Without it such floats fall into a ~40 s limit cycle on the
  // ascent.
  float stroke_ref_s = 15.7f;
  float kb_ref_mps2 = 0.070f;
  float jerk_scale_min = 0.4f;
  float jerk_scale_max = 1.15f;
  float u_min = 0.0f;
  float u_max = 1.0f;
  // The inner loop asks for at most this much lighter than neutral. Flying a float that is still
  // sinking up toward a far target, it would otherwise drive the syringe to u = 0 while the stroke
  // lags; the float then rises faster than it can brake and the ice supervisor takes over, in a
  // cycle. (Found after an ESPA reset mid-ascent; nominal flights never ask for more, bench-control.)
  float rise_offset_max = 0.30f;
  // Governor: never command a syringe position from which the ice supervisor's worst-case stop
  // would come closer than this to its trip level; the float rises slower instead. Without it a
  // high-drag float on a slow stroke, lightened hard to cruise up, trips the supervisor's full sink
  // again and again: a limit cycle under the shallow target (bench-control). 0 turns it off.
  float governor_margin_m = 0.10f;
  // Fail-safe on invalid depth: slightly heavy, a slow sink (never u = 0 under ice).
  float failsafe_heavy = 0.05f;
  float depth_timeout_s = 0.5f;
  // Ice-ceiling supervisor.
  float supervisor_enabled = 1.0f;  // 1 on, 0 off (bench comparisons only)
  float ice_top_m = 0.0f;
  float ice_margin_m = 0.15f;
  float arm_top_m = 0.25f;
  float guard_authority = 0.8f;
  float guard_rise_authority = 1.2f;
  float guard_drag = 0.5f;
  float guard_neutral_margin = 0.02f;
  float guard_stroke_factor = 1.1f;
  // The float as the team measured it (not control gains, but set the same way, CASCADE_SET):
  // hull length top to bottom, Bar02 port below the top (negative: above), and the port's depth
  // below the waterline while the surface zero is taken (config.h PORT_DEPTH_AT_ZERO_M).
  float float_length_m = static_cast<float>(config::FLOAT_LENGTH_M);
  float port_top_m = static_cast<float>(config::FLOAT_TOP_TO_SENSOR_M);
  float port_zero_m = static_cast<float>(config::PORT_DEPTH_AT_ZERO_M);
  // Water density the depth is computed with (fresh water at the pool's temperature).
  float water_kg_m3 = static_cast<float>(config::WATER_DENSITY_FRESH);
  // Mission acceleration of the stepper, steps/s^2 (the speed follows stroke_s).
  float accel_steps_s2 = static_cast<float>(config::MOTOR_ACCEL);
};

struct CascadeParamSpec {
  const char* name;
  float CascadeParams::* field;
  float min;
  float max;
};

// All parameters with their valid ranges, in a fixed order (for CASCADE_GET listings).
const CascadeParamSpec* cascadeParamSpecs(std::size_t& count);
const CascadeParamSpec* findCascadeParam(const char* name);

// True when every field is inside its range and the set is consistent; otherwise false and `err`
// names the first offending field and its valid range.
bool validateCascadeParams(const CascadeParams& params, char* err, std::size_t cap);

}  // namespace fs::control
