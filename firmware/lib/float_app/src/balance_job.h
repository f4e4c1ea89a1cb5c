// BALANCE: purge air by cycling the syringe (extend to u = 1, hold, retract to u = 0, hold) until
// the pressure stays BALANCE_STOP_DELTA_KPA above the starting baseline on 3 samples 50 ms apart
// (the float started sinking). Refused without a prior homing. Unlike the seed it gives up after
// kMaxCycles with a logged outcome instead of looping forever, and each stroke has a 30 s timeout.
#pragma once

#include "context.h"
#include "job.h"

namespace fs::espa {

class BalanceJob final : public Job {
 public:
  explicit BalanceJob(Context& ctx) : ctx_(ctx) {}
  const char* name() const override { return "BALANCE"; }
  LEDState led() const override { return LEDState::MOTOR_MOVING; }
  void start(const CommandFrame& cmd, uint32_t now_ms) override;
  bool tick(uint32_t now_ms) override;
  void abort(uint32_t now_ms) override;

  static constexpr float kStopDeltaKpa = 5.0f;
  static constexpr uint32_t kHoldMs = 5000;
  static constexpr uint32_t kStrokeTimeoutMs = 30000;
  static constexpr uint32_t kSamplePeriodMs = 50;
  static constexpr int kConfirmSamples = 3;
  static constexpr int kMaxCycles = 10;

 private:
  enum class Stroke : uint8_t { Extend, HoldFull, Retract, HoldEmpty };
  void begin(Stroke s, uint32_t now_ms);

  Context& ctx_;
  Stroke stroke_ = Stroke::Extend;
  uint32_t stroke_start_ms_ = 0;
  uint32_t next_sample_ms_ = 0;
  float baseline_kpa_ = 0;
  int above_ = 0;
  int cycles_ = 0;
};

}  // namespace fs::espa
