#include "motion/motion.h"

#include <cstdio>
#include <cstring>

#include "config.h"

namespace fs::espa {

int32_t Motion::extendSign() const {
  return config::uToMotorPos(1.0f) > config::uToMotorPos(0.0f) ? 1 : -1;
}

void Motion::begin() {
  stepper_.setSpeedHz(config::MOTOR_MAX_SPEED_HZ);
  stepper_.setAcceleration(config::MOTOR_ACCEL);
  stepper_.disableOutputs();
}

float Motion::uActual() const {
  return config::motorPosToU(stepper_.position());
}

void Motion::beginPositionSearch(Phase first, const char* detail, uint32_t now_ms) {
  latched_ = false;
  homed_ = false;
  extend_blocked_ = false;
  guarded_move_ = false;
  homing_ = HomingStatus::Running;
  phase_ = first;
  phase_start_ms_ = now_ms;
  std::snprintf(homing_detail_, sizeof homing_detail_, "%s", detail);
  stepper_.forceStop();
}

void Motion::startHoming(uint32_t now_ms) {
  beginPositionSearch(Phase::Approach, "phase1", now_ms);
  confirm_ = 0;
  stepper_.setPosition(0);
  stepper_.setSpeedHz(config::MOTOR_HOMING_SPEED_HZ);
  stepper_.setAcceleration(config::MOTOR_ACCEL);
  stepper_.enableOutputs();
  stepper_.moveTo(extendSign() * 2 * config::MOTOR_MAX_STEPS);
}

void Motion::startTofFix(uint32_t now_ms) {
  beginPositionSearch(Phase::TofFix, "tof_fix", now_ms);
  fix_count_ = 0;
}

void Motion::tofFixTick(uint32_t now_ms, bool have_sample, uint16_t mm) {
  if (have_sample && fix_count_ < kFixSamples) {
    int i = fix_count_++;  // insertion sort: the median needs the samples in order
    while (i > 0 && fix_mm_[i - 1] > mm) {
      fix_mm_[i] = fix_mm_[i - 1];
      --i;
    }
    fix_mm_[i] = mm;
  }
  if (fix_count_ >= kFixSamples) {
    const uint16_t median = fix_mm_[kFixSamples / 2];
    double steps = (static_cast<double>(config::TOF_HOMING_THRESHOLD) - median) * config::STEPS_PER_MM;
    if (steps < 0) steps = 0;
    if (steps > config::MOTOR_MAX_STEPS) steps = config::MOTOR_MAX_STEPS;
    const int32_t pos = extendSign() * static_cast<int32_t>(steps + 0.5);
    stepper_.setPosition(pos);
    stepper_.setSpeedHz(config::MOTOR_MAX_SPEED_HZ);
    homed_ = true;
    homing_ = HomingStatus::Done;
    phase_ = Phase::None;
    std::snprintf(homing_detail_, sizeof homing_detail_, "tof fix pos=%ld tof=%umm", static_cast<long>(pos),
                  static_cast<unsigned>(median));
  } else if (now_ms - phase_start_ms_ > kFixTimeoutMs) {
    failHoming("tof_fix_no_reading");
  }
}

void Motion::failHoming(const char* detail) {
  std::snprintf(homing_detail_, sizeof homing_detail_, "%s", detail);
  homing_ = HomingStatus::Failed;
  phase_ = Phase::None;
  char reason[48];
  std::snprintf(reason, sizeof reason, "homing %s", detail);
  emergencyStop(reason);
}

void Motion::homingTick(uint32_t now_ms, bool have_sample, uint16_t mm) {
  const uint32_t elapsed = now_ms - phase_start_ms_;
  switch (phase_) {
    case Phase::Approach:
      if (have_sample) confirm_ = mm < config::TOF_HOMING_APPROACH_MM ? confirm_ + 1 : 0;
      if (confirm_ >= kHomingConfirm) {
        stepper_.forceStop();
        phase_ = Phase::Settle;
        phase_start_ms_ = now_ms;
      } else if (elapsed > kHomingPhaseTimeoutMs) {
        failHoming("phase1_timeout");
      } else if (!stepper_.isRunning()) {
        failHoming("phase1_no_approach");
      }
      return;
    case Phase::Settle:
      if (!stepper_.isRunning() && elapsed >= kHomingSettleMs) {
        phase_ = Phase::Release;
        phase_start_ms_ = now_ms;
        confirm_ = 0;
        std::snprintf(homing_detail_, sizeof homing_detail_, "phase2");
        stepper_.moveTo(stepper_.position() - extendSign() * 2 * config::MOTOR_MAX_STEPS);
      } else if (elapsed > 2000) {
        failHoming("settle_timeout");
      }
      return;
    case Phase::Release:
      if (have_sample) confirm_ = mm > config::TOF_HOMING_THRESHOLD ? confirm_ + 1 : 0;
      if (confirm_ >= kHomingConfirm) {
        stepper_.forceStop();
        phase_ = Phase::Finish;
        phase_start_ms_ = now_ms;
      } else if (elapsed > kHomingPhaseTimeoutMs) {
        failHoming("phase2_timeout");
      } else if (!stepper_.isRunning()) {
        failHoming("phase2_no_release");
      }
      return;
    case Phase::Finish:
      if (!stepper_.isRunning()) {
        stepper_.setPosition(0);
        stepper_.disableOutputs();
        stepper_.setSpeedHz(config::MOTOR_MAX_SPEED_HZ);
        homed_ = true;
        homing_ = HomingStatus::Done;
        phase_ = Phase::None;
        std::snprintf(homing_detail_, sizeof homing_detail_, "complete pos=0");
      } else if (elapsed > 2000) {
        failHoming("finish_timeout");
      }
      return;
    case Phase::None:
    case Phase::TofFix:
      return;
  }
}

GuardEvent Motion::guard(uint16_t mm) {
  close_count_ = mm < config::TOF_SAFE_RANGE_MIN_MM ? close_count_ + 1 : 0;
  far_count_ = mm > config::TOF_SAFE_RANGE_MAX_MM ? far_count_ + 1 : 0;
  if (far_count_ >= config::TOF_CONFIRM_SAMPLES) {
    far_count_ = 0;
    char reason[48];
    std::snprintf(reason, sizeof reason, "TOF above safe range tof=%umm", static_cast<unsigned>(mm));
    emergencyStop(reason);
    return GuardEvent::TooFar;
  }
  if (close_count_ >= config::TOF_CONFIRM_SAMPLES) {
    close_count_ = 0;
    stepper_.forceStop();
    extend_blocked_ = true;
    extend_block_pos_ = stepper_.position();
    guarded_move_ = false;
    return GuardEvent::TooClose;
  }
  return GuardEvent::None;
}

GuardEvent Motion::tick(uint32_t now_ms) {
  bool have_sample = false;
  uint16_t mm = 0;
  if (!tof_sampled_ || now_ms - last_tof_ms_ >= kTofPeriodMs) {
    tof_sampled_ = true;
    last_tof_ms_ = now_ms;
    const bool active = homing_ == HomingStatus::Running || stepper_.isRunning();
    if (active && range_.readMm(mm)) {
      have_sample = true;
      last_tof_mm_ = mm;
      tof_misses_ = 0;
    } else if (active) {
      ++tof_misses_;
    }
  }
  if (homing_ == HomingStatus::Running) {
    if (phase_ == Phase::TofFix) {
      tofFixTick(now_ms, have_sample, mm);
    } else {
      homingTick(now_ms, have_sample, mm);
    }
    return GuardEvent::None;
  }
  if (guarded_move_ && !stepper_.isRunning()) {
    guarded_move_ = false;
    close_count_ = 0;
    far_count_ = 0;
  }
  if (guarded_move_ && have_sample) return guard(mm);
  return GuardEvent::None;
}

bool Motion::moveToU(float u) {
  if (!motionAllowed()) return false;
  int32_t target = config::uToMotorPos(u);
  if (extend_blocked_ && (target - extend_block_pos_) * extendSign() > 0) target = extend_block_pos_;
  stepper_.enableOutputs();
  stepper_.moveTo(target);
  guarded_move_ = true;
  return true;
}

int32_t Motion::relativeTarget(int32_t steps) const {
  // 64-bit: position + any i32 would overflow (and, wrapped, reverse the move into the back stop).
  const int64_t want = static_cast<int64_t>(stepper_.position()) + steps;
  const int64_t lo = config::MOTOR_INVERT_LOGICAL ? -int64_t{config::MOTOR_MAX_STEPS} : 0;
  const int64_t hi = config::MOTOR_INVERT_LOGICAL ? 0 : int64_t{config::MOTOR_MAX_STEPS};
  return static_cast<int32_t>(want < lo ? lo : (want > hi ? hi : want));
}

bool Motion::moveRelative(int32_t steps, uint32_t speed_hz) {
  if (!motionAllowed()) return false;
  const int32_t target = relativeTarget(steps);
  if (extend_blocked_ && (target - extend_block_pos_) * extendSign() > 0) return false;
  stepper_.setSpeedHz(speed_hz);
  stepper_.setAcceleration(speed_hz);
  stepper_.enableOutputs();
  stepper_.moveTo(target);
  guarded_move_ = true;
  return true;
}

void Motion::useMissionSpeed() {
  stepper_.setSpeedHz(mission_speed_hz_);
  stepper_.setAcceleration(mission_accel_);
}

void Motion::setMissionSpeed(uint32_t speed_hz, uint32_t accel) {
  const uint32_t lo = config::MOTOR_MISSION_SPEED_MIN_HZ, hi = config::MOTOR_MISSION_SPEED_MAX_HZ;
  mission_speed_hz_ = speed_hz < lo ? lo : (speed_hz > hi ? hi : speed_hz);
  mission_accel_ = accel > 0 ? accel : config::MOTOR_ACCEL;
}

void Motion::stop() {
  stepper_.forceStop();
  stepper_.disableOutputs();
  guarded_move_ = false;
  if (homing_ == HomingStatus::Running) {
    homing_ = HomingStatus::Failed;
    phase_ = Phase::None;
    std::snprintf(homing_detail_, sizeof homing_detail_, "aborted");
  }
}

void Motion::emergencyStop(const char* reason) {
  const bool was_homing = homing_ == HomingStatus::Running;
  stop();
  if (was_homing) homed_ = false;
  if (!latched_) std::snprintf(latch_reason_, sizeof latch_reason_, "%s", reason);
  latched_ = true;
}

}  // namespace fs::espa
