#include "control/supervisor.h"

#include <cmath>

namespace fs::control {

namespace {
constexpr float kStepS = 0.1f;
constexpr int kMaxSteps = 600;  // 60 s of look-ahead
}  // namespace

IceCeilingSupervisor::IceCeilingSupervisor(const SupervisorParams& params)
    : params_(params), estimator_(params.estimator) {}

void IceCeilingSupervisor::setParams(const SupervisorParams& params) {
  params_ = params;
  estimator_.setParams(params.estimator);
}

float IceCeilingSupervisor::predictClosestTop(float top, float v, float u, float neutral) const {
  const SupervisorParams& p = params_;
  const float kb_brake = p.estimator.kb_mps2 * p.authority_factor;
  const float kb_rise = p.estimator.kb_mps2 * p.rise_authority_factor;
  const float c = p.estimator.drag_per_m * p.drag_factor;
  const float b = neutral + p.neutral_margin;
  const float rate = p.stroke_s > 0.0f ? 1.0f / p.stroke_s : 1.0f;
  float closest = top;
  float t = 0.0f;
  for (int i = 0; i < kMaxSteps; ++i) {
    if (t >= p.reaction_s) u = std::fmin(1.0f, u + rate * kStepS);
    const float a = (u >= b ? kb_brake : kb_rise) * (u - b) - c * std::fabs(v) * v;
    v += a * kStepS;
    top += v * kStepS;
    t += kStepS;
    if (top < closest) closest = top;
    // Heavy and no longer rising: the top only goes deeper from here.
    if (v >= 0.0f && u >= b) break;
  }
  return closest;
}

float IceCeilingSupervisor::headroomM(float u) const {
  if (!estimator_.initialised()) return 1e3f;
  const float top = estimator_.depth() - params_.estimator.float_length_m;
  const float closest = predictClosestTop(top, estimator_.velocity(), u, estimator_.neutral());
  return closest - (params_.ice_top_m + params_.margin_m);
}

float IceCeilingSupervisor::update(const ControlInput& in, float u_cmd) {
  const float dt = has_time_ ? in.now_s - last_now_s_ : 0.0f;
  last_now_s_ = in.now_s;
  has_time_ = true;
  if (dt > 0.0f && dt < 2.0f) estimator_.predict(dt, 0.5f * (last_u_ + in.u_actual));
  last_u_ = in.u_actual;
  if (in.depth_valid) {
    if (!estimator_.initialised() || std::fabs(in.depth_bottom_m - estimator_.depth()) > 1.0f) {
      estimator_.initialised() ? estimator_.relocate(in.depth_bottom_m)
                               : estimator_.initialise(in.depth_bottom_m);
    } else {
      estimator_.correct(in.depth_bottom_m);
    }
  }
  if (!params_.enabled || !estimator_.initialised()) {
    active_ = false;
    return u_cmd;
  }

  const float top = estimator_.depth() - params_.estimator.float_length_m;
  if (top >= params_.arm_top_m) armed_ = true;
  predicted_top_ = predictClosestTop(top, estimator_.velocity(), in.u_actual, estimator_.neutral());
  if (!armed_) return u_cmd;

  const float guard = params_.ice_top_m + params_.margin_m;
  if (!active_ && predicted_top_ < guard) {
    active_ = true;
    ++interventions_;
  } else if (active_ && estimator_.velocity() >= 0.0f &&
             predicted_top_ >= guard + params_.release_hysteresis_m) {
    active_ = false;
  }
  return active_ ? 1.0f : u_cmd;
}

}  // namespace fs::control
