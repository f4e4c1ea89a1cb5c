// Bench services: TEST_STEPS, SYRINGE_SET, PID_HOLD and PID_STEP. Their logs are CSV lines prefixed
// like the seed's (`# SYRINGE_SET ...` header, rows, `# done`), printed on ESPA's console and sent
// to the station as log frames. All need a homed syringe and no latched emergency stop.
#pragma once

#include "context.h"
#include "job.h"

namespace fs::espa {

// TEST_STEPS n: a relative move at the TEST_FREQ speed, TOF-guarded, with a timeout of twice the
// nominal move time plus 2 s (the seed had none). A target beyond the travel is clamped to its end
// (logged), never wrapped.
class TestStepsJob final : public Job {
 public:
  explicit TestStepsJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return "TEST_STEPS"; }
  LEDState led() const override { return LEDState::MOTOR_MOVING; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

 private:
  Context& ctx_;
  uint32_t start_ms_ = 0;
  uint32_t timeout_ms_ = 0;
  int32_t from_ = 0;
  bool refused_ = false;
};

// SYRINGE_SET u dur_s: drive to u (no PID) and log t_ms,depth_m,motor_pos every 100 ms for dur_s.
class SyringeSetJob final : public Job {
 public:
  explicit SyringeSetJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return "SYRINGE_SET"; }
  LEDState led() const override { return LEDState::MOTOR_MOVING; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  static constexpr uint32_t kLogPeriodMs = 100;

 private:
  Context& ctx_;
  uint32_t start_ms_ = 0;
  uint32_t dur_ms_ = 0;
  uint32_t next_log_ms_ = 0;
};

// PID_HOLD depth_m dur_s (5 Hz log) and PID_STEP depth_m (60 s, 10 Hz log): the depth controller
// on a bottom-referenced target; log t_ms,depth_m,target_m,error_m,u_norm,motor_pos.
class PidBenchJob final : public Job {
 public:
  PidBenchJob(Context& ctx, bool step) : ctx_(ctx), step_(step) {}
  const char* name() const override { return step_ ? "PID_STEP" : "PID_HOLD"; }
  LEDState led() const override { return LEDState::PID_CONTROL; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  static constexpr uint32_t kStepDurationMs = 60000;

 private:
  Context& ctx_;
  bool step_;
  float target_ = 0;
  uint32_t start_ms_ = 0;
  uint32_t dur_ms_ = 0;
  uint32_t log_period_ms_ = 200;
  uint32_t next_log_ms_ = 0;
  uint32_t next_control_ms_ = 0;
  float last_u_ = -1.0f;
};

}  // namespace fs::espa
