// The syringe: homing, guarded moves and the emergency latch, all non-blocking.
//
// TOF position fix (after a reset under water, where homing is not allowed: it ends at u = 0 and the
// float would rise blindly): the syringe does not move; the median of kFixSamples TOF readings gives
// the position, as homing defines it (TOF_HOMING_THRESHOLD = position 0, 1 mm = STEPS_PER_MM steps).
// No reading within kFixTimeoutMs: the fix fails and latches like a failed homing.
//
// Homing (two phases, seed thresholds): phase 1 extends toward the TOF until it reads below
// TOF_HOMING_APPROACH_MM on 2 consecutive samples; phase 2 retracts until it reads above
// TOF_HOMING_THRESHOLD on 2 consecutive samples; that point is position 0. Each phase fails after
// 30 s or when the move ends without the reading; failure latches the emergency stop.
//
// TOF guard (every guarded move, sampled every 50 ms): out of [TOF_SAFE_RANGE_MIN_MM,
// TOF_SAFE_RANGE_MAX_MM] on TOF_CONFIRM_SAMPLES consecutive valid samples (invalid samples neither
// count nor reset). Too close = the mechanical extension limit: clean stop, and targets further out
// than that point are refused until the next homing. Too far = lost steps or wrong direction:
// emergency stop.
#pragma once

#include <cstdint>

#include "config.h"
#include "hal/sensors.h"
#include "hal/stepper.h"

namespace fs::espa {

enum class HomingStatus : uint8_t { Idle, Running, Done, Failed };
enum class GuardEvent : uint8_t { None, TooClose, TooFar };

class Motion {
 public:
  Motion(hal::Stepper& stepper, hal::RangeSensor& range) : stepper_(stepper), range_(range) {}

  static constexpr uint32_t kTofPeriodMs = 50;
  static constexpr uint32_t kHomingPhaseTimeoutMs = 30000;
  static constexpr uint32_t kHomingSettleMs = 200;
  static constexpr int kHomingConfirm = 2;

  void begin();

  bool homed() const { return homed_; }
  bool latched() const { return latched_; }
  const char* latchReason() const { return latch_reason_; }
  void clearLatch() { latched_ = false; }
  // Motion commands need a known position and no latched emergency.
  bool motionAllowed() const { return homed_ && !latched_; }

  void startHoming(uint32_t now_ms);
  void startTofFix(uint32_t now_ms);
  static constexpr int kFixSamples = 5;
  static constexpr uint32_t kFixTimeoutMs = 2000;
  HomingStatus homingStatus() const { return homing_; }
  const char* homingDetail() const { return homing_detail_; }

  // Guarded moves; false when refused (not homed, latched, or beyond the extension block).
  bool moveToU(float u);
  // Relative moves are clamped to the mechanical travel [0, MOTOR_MAX_STEPS] (negated when
  // MOTOR_INVERT_LOGICAL): relativeTarget() is where moveRelative(steps) will go.
  bool moveRelative(int32_t steps, uint32_t speed_hz);
  int32_t relativeTarget(int32_t steps) const;
  void useMissionSpeed();
  // The speed and acceleration missions fly (clamped to config.h's mission speed limits).
  void setMissionSpeed(uint32_t speed_hz, uint32_t accel);
  uint32_t missionSpeedHz() const { return mission_speed_hz_; }
  void stop();                             // clean stop, outputs off
  void emergencyStop(const char* reason);  // latch + stop + outputs off

  // Call every tick: runs homing and the TOF guard. Returns a guard event the caller reports.
  GuardEvent tick(uint32_t now_ms);

  bool moving() const { return stepper_.isRunning(); }
  float uActual() const;
  int32_t position() const { return stepper_.position(); }
  int lastTofMm() const { return last_tof_mm_; }
  // Failed TOF reads in a row while homing or moving (0 after a good one): the guard is blind.
  int tofMisses() const { return tof_misses_; }

 private:
  uint32_t mission_speed_hz_ = config::MOTOR_MAX_SPEED_HZ;
  uint32_t mission_accel_ = config::MOTOR_ACCEL;
  enum class Phase : uint8_t { None, Approach, Settle, Release, Finish, TofFix };
  void homingTick(uint32_t now_ms, bool have_sample, uint16_t mm);
  // Homing and the TOF fix both forget the position and the latch, then search from a standstill.
  void beginPositionSearch(Phase first, const char* detail, uint32_t now_ms);
  void failHoming(const char* detail);
  void tofFixTick(uint32_t now_ms, bool have_sample, uint16_t mm);
  GuardEvent guard(uint16_t mm);
  int32_t extendSign() const;

  hal::Stepper& stepper_;
  hal::RangeSensor& range_;
  bool homed_ = false;
  bool latched_ = false;
  char latch_reason_[48] = {};
  HomingStatus homing_ = HomingStatus::Idle;
  Phase phase_ = Phase::None;
  uint32_t phase_start_ms_ = 0;
  int confirm_ = 0;
  char homing_detail_[48] = {};
  uint32_t last_tof_ms_ = 0;
  bool tof_sampled_ = false;
  int last_tof_mm_ = -1;
  int tof_misses_ = 0;
  uint16_t fix_mm_[kFixSamples] = {};
  int fix_count_ = 0;
  int close_count_ = 0;
  int far_count_ = 0;
  bool extend_blocked_ = false;
  int32_t extend_block_pos_ = 0;
  bool guarded_move_ = false;
};

}  // namespace fs::espa
