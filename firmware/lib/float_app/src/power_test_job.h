// POWER_TEST wait_s stroke_u: DOC-004's full-load amps (docs/power.md). A non-blocking state machine:
//   Waiting    wait_s with the stepper's outputs off, as the float waits for a command
//   FirstLeg   the syringe over stroke_u at the mission speed, toward the side with more room
//   SecondLeg  back to where it started, at the same speed
// Each phase samples the INA219 (current and battery voltage) every kSamplePeriodMs and ends with a
// `SIG power mode=...` line (mean and peak current, mean and lowest voltage); the routine ends with
// `SIG power_end`. STOP at any moment ends it (the cycle latches the emergency stop, which stops the
// stepper); a TOF guard event, a leg that overruns twice its nominal time plus 2 s, or a phase without
// one good reading ends it too, each with its cause.
#pragma once

#include "context.h"
#include "job.h"
#include "protocol/signals.h"

namespace fs::espa {

// The running figures of one phase (mean by sum, peak and lowest by comparison).
class PowerTally {
 public:
  void reset(protocol::PowerMode mode, uint32_t now_ms);
  void add(float ma, uint16_t mv);
  bool empty() const { return n_ == 0; }
  protocol::PowerFigures figures(uint32_t now_ms) const;

 private:
  protocol::PowerMode mode_ = protocol::PowerMode::Waiting;
  uint32_t start_ms_ = 0;
  uint32_t n_ = 0;
  double sum_ma_ = 0.0;
  double sum_mv_ = 0.0;
  float peak_ma_ = 0.0f;
  uint16_t min_mv_ = 0;
};

class PowerTestJob final : public Job {
 public:
  explicit PowerTestJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return "POWER_TEST"; }
  LEDState led() const override { return LEDState::MOTOR_MOVING; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  static constexpr uint32_t kSamplePeriodMs = 20;  // 50 Hz: two short I2C reads each

  enum class Phase : uint8_t { Idle, Waiting, FirstLeg, SecondLeg };
  Phase phase() const { return phase_; }

 private:
  void sample(uint32_t now_ms);
  // Reports the phase's figures; false (and the routine ends) when it had no good reading.
  bool reportPhase(uint32_t now_ms);
  bool startLeg(float to_u, uint32_t now_ms);
  bool end(protocol::PowerEnd how);
  protocol::PowerMode legMode(float to_u) const;

  Context& ctx_;
  Phase phase_ = Phase::Idle;
  PowerTally tally_;
  uint32_t phase_start_ms_ = 0;
  uint32_t wait_ms_ = 0;
  uint32_t leg_timeout_ms_ = 0;
  uint32_t next_sample_ms_ = 0;
  float from_u_ = 0.0f;
  float far_u_ = 0.0f;
  float leg_from_u_ = 0.0f;
};

}  // namespace fs::espa
