#include "sim/actuator.h"

#include <algorithm>
#include <cmath>

namespace fs::sim {

SimStepper::SimStepper(const ActuatorParams& params, Rng rng)
    : p_(params),
      rng_(rng),
      true_steps_(std::llround(params.initial_position_mm * params.steps_per_mm)),
      back_stop_(std::llround(params.back_stop_mm * params.steps_per_mm)),
      front_stop_(std::llround(params.front_stop_mm * params.steps_per_mm)) {}

void SimStepper::moveTo(int32_t position) {
  target_ = position;
  if (position != believed_ || v_ != 0.0) running_ = true;
}

void SimStepper::forceStop() {
  running_ = false;
  v_ = 0.0;
  pos_ = believed_;
  target_ = believed_;
}

void SimStepper::setPosition(int32_t position) {
  believed_ = position;
  pos_ = position;
  target_ = position;
}

void SimStepper::powerCycle() {
  forceStop();
  setPosition(0);
  speed_hz_ = config::MOTOR_MAX_SPEED_HZ;
  accel_ = config::MOTOR_ACCEL;
  enabled_ = true;
}

double SimStepper::trueU() const {
  const double x = truePositionMm() / p_.travel_mm;
  return std::clamp(x, 0.0, 1.0);
}

double SimStepper::believedU() const {
  return config::motorPosToU(believed_);
}

void SimStepper::emitStep(int dir) {
  believed_ += dir;
  const int phys = config::MOTOR_INVERT_LOGICAL ? -dir : dir;
  if (!enabled_) {
    ++missed_;
    return;
  }
  if (pending_losses_ > 0) {
    --pending_losses_;
    ++injected_;
    return;
  }
  const double speed = std::fabs(v_);
  if (speed > p_.max_speed_hz ||
      (speed > p_.miss_speed_fraction * p_.max_speed_hz && rng_.chance(p_.miss_probability))) {
    ++missed_;
    return;
  }
  const int64_t next = true_steps_ + phys;
  if (next < back_stop_ || next > front_stop_) {
    ++blocked_;
    return;
  }
  true_steps_ = next;
}

void SimStepper::advance(double dt_s) {
  if (!running_) return;
  const double vmax = static_cast<double>(speed_hz_);
  const double a = std::max(1.0, static_cast<double>(accel_));
  const double dist = static_cast<double>(target_) - pos_;
  const double dir = dist > 0.0 ? 1.0 : (dist < 0.0 ? -1.0 : 0.0);
  if (v_ * dist < 0.0) {
    // Retargeted behind us: brake first.
    const double dv = std::min(std::fabs(v_), a * dt_s);
    v_ -= (v_ > 0.0 ? 1.0 : -1.0) * dv;
  } else {
    const double stopping = v_ * v_ / (2.0 * a);
    if (std::fabs(dist) <= stopping + std::fabs(v_) * dt_s) {
      const double dv = std::min(std::fabs(v_), a * dt_s);
      v_ -= (v_ > 0.0 ? 1.0 : -1.0) * dv;
      if (std::fabs(v_) < a * dt_s) v_ = dir * a * dt_s;  // creep to the target
    } else {
      v_ = std::clamp(v_ + dir * a * dt_s, -vmax, vmax);
    }
  }
  double next = pos_ + v_ * dt_s;
  bool arrived = false;
  if ((static_cast<double>(target_) - next) * dir <= 0.0 || vmax <= 0.0) {
    next = target_;
    arrived = true;
  }
  pos_ = next;
  const int32_t whole = static_cast<int32_t>(std::floor(pos_ + 0.5));
  while (believed_ < whole) emitStep(+1);
  while (believed_ > whole) emitStep(-1);
  if (arrived) {
    v_ = 0.0;
    running_ = false;
  }
}

SimTof::SimTof(const ActuatorParams& params, const SimStepper& stepper, Rng rng)
    : p_(params), stepper_(stepper), rng_(rng) {}

double SimTof::trueDistanceMm() const {
  return p_.tof_home_mm - stepper_.truePositionMm();
}

void SimTof::advance(double now_s) {
  if (now_s < next_frame_s_) return;
  next_frame_s_ = now_s + 1.0 / std::max(0.1, p_.tof_rate_hz);
  if (rng_.chance(p_.tof_dropout_probability)) {
    valid_ = false;
    return;
  }
  const double mm = std::clamp(trueDistanceMm() + rng_.normal(p_.tof_noise_mm), 0.0, 4000.0);
  last_mm_ = static_cast<uint16_t>(std::lround(mm));
  valid_ = true;
}

bool SimTof::readMm(uint16_t& distance_mm) {
  if (failing_) {
    ++failed_reads_;
    return false;
  }
  if (!valid_) return false;
  distance_mm = last_mm_;
  return true;
}

}  // namespace fs::sim
