#include "control/cascade_controller.h"

#include <cmath>
#include <cstdio>

#include "config.h"
#include "control/failsafe.h"

namespace fs::control {

namespace {

float clampf(float v, float lo, float hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

}  // namespace

CascadeController::CascadeController(const CascadeParams& params) : params_(params) {
  applyParams();
}

float CascadeController::jerkScale() const {
  const CascadeParams& p = params_;
  const float rate = p.kb_mps2 / p.stroke_s;
  const float ref = p.kb_ref_mps2 / p.stroke_ref_s;
  const float f = std::cbrt(rate / ref);
  return clampf(f, p.jerk_scale_min, p.jerk_scale_max);
}

void CascadeController::applyParams() {
  EstimatorParams e;
  e.kb_mps2 = params_.kb_mps2;
  e.drag_per_m = params_.drag_per_m;
  e.depth_sigma_m = params_.depth_sigma_m;
  e.accel_sigma = params_.accel_sigma;
  e.neutral_walk = params_.neutral_walk;
  e.neutral_initial = params_.neutral_initial;
  e.neutral_initial_sigma = params_.neutral_initial_sigma;
  e.drag_factor_sigma = params_.drag_factor_sigma;
  e.drag_factor_walk = params_.drag_factor_walk;
  e.freeze_top_m = params_.freeze_top_m;
  e.float_length_m = params_.float_length_m;
  estimator_.setParams(e);

  SupervisorParams s;
  s.estimator = e;
  // The supervisor keeps its own three-state model with the configured drag: on the ascent that
  // model reads unmodelled drag as a lighter float, which is the side a stopping-distance guard
  // should err on; the learned drag factor would make it trip early on high-drag, slow-stroke
  // floats and start a limit cycle (bench-control).
  s.estimator.drag_factor_sigma = 0.0f;
  s.estimator.drag_factor_walk = 0.0f;
  s.enabled = params_.supervisor_enabled != 0.0f;
  s.ice_top_m = params_.ice_top_m;
  s.margin_m = params_.ice_margin_m;
  s.arm_top_m = params_.arm_top_m;
  s.authority_factor = params_.guard_authority;
  s.rise_authority_factor = params_.guard_rise_authority;
  s.drag_factor = params_.guard_drag;
  s.neutral_margin = params_.guard_neutral_margin;
  s.stroke_s = params_.stroke_s * params_.guard_stroke_factor;
  supervisor_.setParams(s);
}

bool CascadeController::setParams(const CascadeParams& params, char* err, std::size_t cap) {
  if (!validateCascadeParams(params, err, cap)) return false;
  params_ = params;
  applyParams();
  return true;
}

bool CascadeController::setParam(const char* name, float value, char* err, std::size_t cap) {
  const CascadeParamSpec* spec = findCascadeParam(name);
  if (spec == nullptr) {
    std::snprintf(err, cap, "unknown controller parameter \"%s\"; CASCADE_GET lists the valid names",
                  name == nullptr ? "" : name);
    return false;
  }
  CascadeParams next = params_;
  next.*spec->field = value;
  return setParams(next, err, cap);
}

float CascadeController::dtSince(float now_s) {
  const float nominal = config::PID_PERIOD_MS * 1e-3f;
  const float dt = has_time_ ? now_s - last_now_s_ : nominal;
  last_now_s_ = now_s;
  has_time_ = true;
  // A stalled or jumping clock must not blow up the model; use the nominal tick instead.
  return (dt > 0.0f && dt <= 1.0f) ? dt : nominal;
}

void CascadeController::reset(const ControlInput& in) {
  // A new phase keeps what was learned about the float (neutral point); only the command history
  // restarts from where the syringe really is.
  if (in.depth_valid) {
    if (!estimator_.initialised()) {
      estimator_.initialise(in.depth_bottom_m);
    } else if (std::fabs(in.depth_bottom_m - estimator_.depth()) > 0.5f) {
      estimator_.relocate(in.depth_bottom_m);
    }
    last_valid_s_ = in.now_s;
  }
  last_cmd_ = in.u_actual;
  last_u_actual_ = in.u_actual;
  if (!has_time_) {
    last_now_s_ = in.now_s;
    has_time_ = true;
    last_valid_s_ = in.now_s;
  }
}

float CascadeController::governed(float u_cmd, float u_fastest_heavy) const {
  const float margin = params_.governor_margin_m;
  if (!(margin > 0.0f) || !supervisor_.armed() || !supervisor_.params().enabled) return u_cmd;
  if (supervisor_.headroomM(u_cmd) >= margin) return u_cmd;
  // The guard's stop only gets shorter as u grows: bisect for the lightest position that keeps the
  // margin, and go there as fast as the stepper allows.
  float lo = u_cmd;
  float hi = params_.u_max;
  if (supervisor_.headroomM(hi) < margin) return std::fmin(hi, u_fastest_heavy);
  for (int i = 0; i < 8; ++i) {
    const float mid = 0.5f * (lo + hi);
    (supervisor_.headroomM(mid) >= margin ? hi : lo) = mid;
  }
  return std::fmin(hi, u_fastest_heavy);
}

float CascadeController::update(const ControlInput& in) {
  const bool first = !has_time_;
  const float dt = dtSince(in.now_s);
  if (first) {
    last_cmd_ = in.u_actual;
    last_u_actual_ = in.u_actual;
    last_valid_s_ = in.now_s;
  }
  estimator_.predict(dt, 0.5f * (last_u_actual_ + in.u_actual));
  last_u_actual_ = in.u_actual;

  if (in.depth_valid) {
    last_valid_s_ = in.now_s;
    if (!estimator_.initialised()) {
      estimator_.initialise(in.depth_bottom_m);
    } else if (std::fabs(in.depth_bottom_m - estimator_.depth()) > 1.0f) {
      // Far outside anything the model allows: trust the sensor, keep the neutral point.
      estimator_.relocate(in.depth_bottom_m);
    } else {
      estimator_.correct(in.depth_bottom_m);
    }
  }

  const CascadeParams& p = params_;
  const bool stale = !estimator_.initialised() || (in.now_s - last_valid_s_) > p.depth_timeout_s;
  float u_target;
  if (stale) {
    // Under ice the safe direction is down (failsafe.h, the rule ESPA's blind float uses too).
    if (!failsafe_) ++failsafe_entries_;
    failsafe_ = true;
    u_target = failsafeSinkU(p, estimator_);
    v_ref_ = 0.0f;
  } else {
    failsafe_ = false;
    float z = 0.0f;
    float v = 0.0f;
    estimator_.forecast(p.latency_s, in.u_actual, z, v);
    const float f = jerkScale();
    const float v_max = p.v_max_mps * f;
    const float lambda = p.lambda_per_s * f;
    const float kw = p.kw_per_s * f;
    const float delta = v_max / lambda;
    const float e = in.target_bottom_m - z;  // positive: the float must go down
    const float th = std::tanh(e / delta);
    // The near-target term takes its share of v_max, so the cruise speed far out stays v_max.
    const float v_near = std::fmin(p.near_gain_per_s * f * p.near_band_m, 0.5f * v_max);
    const float th_near = std::tanh(e / p.near_band_m);
    v_ref_ = (v_max - v_near) * th + v_near * th_near;
    // d(v_ref)/dt along the trajectory (e' = -v): feed-forward of the braking profile.
    const float dv_ref =
        -((v_max - v_near) / delta * (1.0f - th * th) + v_near / p.near_band_m * (1.0f - th_near * th_near)) *
        v;
    const float a_ref = kw * (v_ref_ - v) + dv_ref;
    u_target = estimator_.neutral() + (a_ref + estimator_.drag() * std::fabs(v) * v) / p.kb_mps2;
    u_target = std::fmax(u_target, estimator_.neutral() - p.rise_offset_max);
    u_target = clampf(u_target, p.u_min, p.u_max);
  }

  // The stepper moves at most one stroke per stroke_s: a command beyond that only winds up.
  const float step = dt / p.stroke_s;
  float u_cmd = clampf(u_target, last_cmd_ - step, last_cmd_ + step);
  if (!stale) u_cmd = governed(u_cmd, last_cmd_ + step);
  // The slew base is what was really sent, so a supervisor override hands back without a jump.
  last_cmd_ = supervisor_.update(in, clampf(u_cmd, p.u_min, p.u_max));
  return last_cmd_;
}

}  // namespace fs::control
