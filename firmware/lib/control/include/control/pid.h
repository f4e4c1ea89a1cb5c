// The seed's depth PID behind DepthController: positional, u in [0, 1], gains in travel fraction
// per metre of bottom-depth error. Differences from the reference, each on purpose:
// - the derivative acts on the measurement through a first-order low-pass (alpha_d), so target
//   steps do not kick the syringe;
// - anti-windup is judged against the limits the mission really applies (u_min..u_max), not
//   against [0, 1], so the integrator cannot wind up inside a band the output never reaches;
// - an invalid depth sample holds the last output and freezes the integrator and the filter.
#pragma once

#include <cstdint>

#include "control/depth_controller.h"

namespace fs::control {

struct PidParams {
  float kp;
  float ki;
  float kd;
  float alpha_d;         // derivative low-pass: 1 = no filtering
  float integral_limit;  // |integral of error| in m*s
  float u_neutral;       // feed-forward: the syringe fraction that is roughly neutral
  float u_min;           // the real output limits (saturation and anti-windup)
  float u_max;
  uint16_t period_ms;  // nominal tick, used when the measured dt is implausible
};

PidParams defaultPidParams();

class PidController final : public DepthController {
 public:
  explicit PidController(const PidParams& params) : params_(params) {}

  const char* name() const override { return "pid"; }
  void reset(const ControlInput& in) override;
  float update(const ControlInput& in) override;

  void setGains(float kp, float ki, float kd);
  void setExt(uint16_t period_ms, float alpha_d);
  const PidParams& params() const { return params_; }

  // Diagnostics of the last update.
  float lastError() const { return last_error_; }
  float integral() const { return integral_; }
  float filteredRate() const { return d_filt_; }

 private:
  PidParams params_;
  bool have_prev_ = false;
  float prev_depth_ = 0;
  float prev_time_ = 0;
  float d_filt_ = 0;
  float integral_ = 0;
  float last_u_ = 0;
  float last_error_ = 0;
};

}  // namespace fs::control
