#include "control/pid.h"

#include "config.h"

namespace fs::control {
namespace {
float clampf(float v, float lo, float hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}
}  // namespace

PidParams defaultPidParams() {
  return PidParams{
      config::PID_KP,        config::PID_KI, config::PID_KD, config::PID_ALPHA_D,  config::PID_INTEGRAL_LIMIT,
      config::PID_U_NEUTRAL, 0.0f,           1.0f,           config::PID_PERIOD_MS};
}

void PidController::setGains(float kp, float ki, float kd) {
  params_.kp = kp;
  params_.ki = ki;
  params_.kd = kd;
}

void PidController::setExt(uint16_t period_ms, float alpha_d) {
  params_.period_ms = period_ms;
  params_.alpha_d = alpha_d;
}

void PidController::reset(const ControlInput& in) {
  have_prev_ = false;
  d_filt_ = 0;
  integral_ = 0;
  last_error_ = 0;
  last_u_ = clampf(in.u_actual, params_.u_min, params_.u_max);
}

float PidController::update(const ControlInput& in) {
  if (!in.depth_valid) return last_u_;
  const float nominal = static_cast<float>(params_.period_ms) / 1000.0f;
  float dt = have_prev_ ? in.now_s - prev_time_ : nominal;
  if (dt <= 0.0f || dt > 1.0f) dt = nominal;

  const float error = in.target_bottom_m - in.depth_bottom_m;  // > 0: too shallow -> more u
  const float raw_rate = have_prev_ ? (in.depth_bottom_m - prev_depth_) / dt : 0.0f;
  d_filt_ = params_.alpha_d * raw_rate + (1.0f - params_.alpha_d) * d_filt_;

  const float p = params_.kp * error;
  const float i = params_.ki * integral_;
  const float d = -params_.kd * d_filt_;
  const float u_raw = params_.u_neutral + p + i + d;
  const float u = clampf(u_raw, params_.u_min, params_.u_max);

  // Anti-windup (conditional integration) against the limits actually applied.
  const bool pushing_high = u_raw >= params_.u_max && error > 0.0f;
  const bool pushing_low = u_raw <= params_.u_min && error < 0.0f;
  if (!pushing_high && !pushing_low) {
    integral_ = clampf(integral_ + error * dt, -params_.integral_limit, params_.integral_limit);
  }

  prev_depth_ = in.depth_bottom_m;
  prev_time_ = in.now_s;
  have_prev_ = true;
  last_error_ = error;
  last_u_ = u;
  return u;
}

}  // namespace fs::control
